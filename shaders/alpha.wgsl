// Alpha MASK and BLEND (scene-semantics.md): a MASK surface is absent where alpha < cutoff,
// for every ray; a BLEND surface is met with probability alpha, decided per ray and triangle
// by a hash of both (deterministic, independent of scheduling). Only composed where a material
// is not OPAQUE: opaque scenes trace as before.

// The fraction of the surface at (tri, b1, b2) that is there: 1 (OPAQUE), 0 or 1 (MASK), alpha
// (BLEND). Light sampling weights by it, so a cut-out emitter point is a miss and a BLEND one
// counts with the coverage a hit would find.
fn light_coverage(tri: u32, b1: f32, b2: f32) -> f32 {
    let m = load_material(tri_material(tri));
    if m.alpha_mode == ALPHA_OPAQUE {
        return 1.0;
    }
    let a = material_alpha(m, tri, b1, b2);
    if m.alpha_mode == ALPHA_MASK {
        return select(0.0, 1.0, a >= m.alpha_cutoff);
    }
    return clamp(a, 0.0, 1.0);
}

// Whether the surface at hit (tri, b1, b2) is there for the ray (o, d): with probability
// equal to its coverage (certainly for OPAQUE and MASK).
fn alpha_present(tri: u32, b1: f32, b2: f32, o: vec3f, d: vec3f) -> bool {
    let c = light_coverage(tri, b1, b2);
    if c >= 1.0 || c <= 0.0 {
        return c >= 1.0;
    }
    let h = pcg_hash(tri ^ pcg_hash(bitcast<u32>(o.x) ^ pcg_hash(bitcast<u32>(o.y) ^ pcg_hash(bitcast<u32>(o.z)
        ^ pcg_hash(bitcast<u32>(d.x) ^ pcg_hash(bitcast<u32>(d.y) ^ pcg_hash(bitcast<u32>(d.z))))))));
    return f32(h >> 8u) * (1.0 / 16777216.0) < c;
}
