// Scenes without normal maps: composed instead of normal_map.wgsl (its binding disappears).
const NORMAL_MAPS: bool = false;
fn apply_normal_map(m: Material, tri: u32, b1: f32, b2: f32, ns: vec3f, ng: vec3f) -> vec3f {
    return ns;
}
