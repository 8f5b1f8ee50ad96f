// Scenes without an environment: composed instead of environment.wgsl (its bindings disappear).
const HAS_ENVIRONMENT: bool = false;

fn env_le(w: vec3f) -> vec3f {
    return vec3f(0.0);
}

fn env_pdf(w: vec3f) -> f32 {
    return 0.0;
}

fn env_sample(u: vec3f) -> vec4f {
    return vec4f(0.0);
}
