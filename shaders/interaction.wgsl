// The surface point a hit stands for: position with its rounding error bound, geometric and
// shading normals, material and emitter id.

struct Interaction {
    p: vec3f,
    p_err: vec3f,
    ng: vec3f,
    ns: vec3f,
    material: u32,
    light: u32,
}

fn tri_geometric_normal(tri: u32) -> vec3f {
    let p0 = tri_vertex(tri, 0u);
    return normalize(cross(tri_vertex(tri, 1u) - p0, tri_vertex(tri, 2u) - p0));
}

fn make_interaction(hit: Hit) -> Interaction {
    let p0 = tri_vertex(hit.tri, 0u);
    let p1 = tri_vertex(hit.tri, 1u);
    let p2 = tri_vertex(hit.tri, 2u);
    let b0 = 1.0 - hit.b1 - hit.b2;
    // Barycentric interpolation is accurate to γ(7) of Σ|bᵢpᵢ| (pbrt-v4 §6.8.5).
    let p = b0 * p0 + hit.b1 * p1 + hit.b2 * p2;
    let p_err = gamma(7.0) * (abs(b0 * p0) + abs(hit.b1 * p1) + abs(hit.b2 * p2));
    let ng = normalize(cross(p1 - p0, p2 - p0));
    var ns = shading_normal(hit.tri, hit.b1, hit.b2, ng);
    if dot(ns, ng) < 0.0 {
        ns = -ns; // the shading normal lies in the geometric normal's hemisphere
    }
    let material = tri_material(hit.tri);
    // A mapped normal that turns below the geometric surface is not used (no light through it).
    let nm = apply_normal_map(load_material(material), hit.tri, hit.b1, hit.b2, ns, ng);
    if dot(nm, ng) > 0.0 {
        ns = nm;
    }
    let light = bitcast<u32>(tri_texel(hit.tri, 1u).w);
    return Interaction(p, p_err, ng, ns, material, light);
}
