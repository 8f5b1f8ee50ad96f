// Tangent-space normal maps (scene-semantics.md): n = normalize((2·rgb − 1) × (s, s, 1)) in the
// frame of the interpolated tangent (w: the bitangent's sign) and shading normal. The result is a
// shading normal like NORMAL's (the adjoint correction and the geometric-side checks apply).
// Three vec4 per triangle: each corner's tangent xyz and sign.
const NORMAL_MAPS: bool = true;
@group(0) @binding(14) var tri_tangents: texture_storage_2d_array<rgba32uint, read>;

fn tri_tangent(k: u32) -> vec4f {
    return bitcast<vec4f>(data_texel(tri_tangents, k));
}

fn apply_normal_map(m: Material, tri: u32, b1: f32, b2: f32, ns: vec3f, ng: vec3f) -> vec3f {
    if m.normal_tex == NO_TEXTURE {
        return ns;
    }
    let b0 = 1.0 - b1 - b2;
    let t4 = b0 * tri_tangent(3u * tri) + b1 * tri_tangent(3u * tri + 1u) + b2 * tri_tangent(3u * tri + 2u);
    // Gram–Schmidt against the shading normal; a tangent along it (degenerate uv) leaves ns.
    let t_o = t4.xyz - ns * dot(ns, t4.xyz);
    let lt = length(t_o);
    if !(lt > 1e-6 * length(t4.xyz)) {
        return ns;
    }
    let t = t_o / lt;
    let b = select(1.0, -1.0, tri_tangent(3u * tri).w < 0.0) * cross(ns, t);
    let c = tex_lookup(m.normal_tex, tri, b1, b2).rgb * 2.0 - 1.0;
    let n = t * (c.x * m.normal_scale) + b * (c.y * m.normal_scale) + ns * c.z;
    let l = length(n);
    if !(l > 0.0) {
        return ns;
    }
    return n / l;
}
