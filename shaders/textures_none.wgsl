// Scenes without textures: composed instead of textures.wgsl (its bindings disappear).
const TEXTURES: bool = false;
fn material_at(m: Material, tri: u32, b1: f32, b2: f32) -> Material {
    return m;
}

fn emission_scale(m: Material, tri: u32, b1: f32, b2: f32) -> vec3f {
    return vec3f(1.0);
}

fn material_alpha(m: Material, tri: u32, b1: f32, b2: f32) -> f32 {
    return m.base_alpha;
}
