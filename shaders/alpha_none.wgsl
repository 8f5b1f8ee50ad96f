// Opaque scenes: composed instead of alpha.wgsl; every surface is there for every ray.
fn alpha_present(tri: u32, b1: f32, b2: f32, o: vec3f, d: vec3f) -> bool {
    return true;
}

fn light_coverage(tri: u32, b1: f32, b2: f32) -> f32 {
    return 1.0;
}
