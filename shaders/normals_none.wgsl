// Scenes without NORMAL: composed instead of normals.wgsl, so the binding disappears.
const INTERPOLATED_NORMALS: bool = false;
fn shading_normal(tri: u32, b1: f32, b2: f32, ng: vec3f) -> vec3f {
    return ng;
}
