// Shading normals from glTF NORMAL, interpolated and renormalised (scene-semantics.md).
const INTERPOLATED_NORMALS: bool = true;
@group(0) @binding(6) var tri_normals: texture_storage_2d_array<rgba32uint, read>;

fn tri_normal(k: u32) -> vec3f {
    return bitcast<vec4f>(data_texel(tri_normals, k)).xyz;
}

fn shading_normal(tri: u32, b1: f32, b2: f32, ng: vec3f) -> vec3f {
    let n = (1.0 - b1 - b2) * tri_normal(3u * tri) + b1 * tri_normal(3u * tri + 1u)
        + b2 * tri_normal(3u * tri + 2u);
    let l = length(n);
    if !(l > 0.0) {
        return ng;
    }
    return n / l;
}
