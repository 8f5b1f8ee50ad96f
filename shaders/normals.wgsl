// Shading normals from glTF NORMAL, interpolated and renormalised (scene-semantics.md).
@group(0) @binding(6) var<storage, read> tri_normals: array<vec4f>;

fn shading_normal(tri: u32, b1: f32, b2: f32, ng: vec3f) -> vec3f {
    let n = (1.0 - b1 - b2) * tri_normals[3u * tri].xyz + b1 * tri_normals[3u * tri + 1u].xyz
        + b2 * tri_normals[3u * tri + 2u].xyz;
    let l = length(n);
    if !(l > 0.0) {
        return ng;
    }
    return n / l;
}
