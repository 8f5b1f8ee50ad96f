//! WGSL composition: a stage's shader is the concatenation of the modules it needs, chosen from
//! the scene's features (a module left out takes its bindings and code with it), specialised
//! further by `override` constants.

macro_rules! modules {
    ($($name:literal),* $(,)?) => {
        &[$(($name, include_str!(concat!("../../shaders/", $name, ".wgsl")))),*]
    };
}

pub const MODULES: &[(&str, &str)] = modules![
    "types",
    "bindings_scene",
    "bindings_wavefront",
    "bindings_control",
    "bindings_bdpt",
    "normals",
    "normals_none",
    "environment",
    "environment_none",
    "textures",
    "textures_none",
    "passes",
    "rng",
    "math",
    "sampling",
    "bvh",
    "camera",
    "interaction",
    "lights",
    "microfacet",
    "bsdf",
    "mis",
    "splat",
    "connection",
    "stages/generate",
    "stages/intersect",
    "stages/shade",
    "stages/advance",
    "stages/shadow",
    "stages/accumulate",
    "stages/generate_light",
    "stages/shade_light",
    "stages/connect",
    "stages/generate_camera",
    "stages/shade_camera",
    "stages/splat",
    "display",
    "tests/trace_rays",
    "tests/bsdf_probe",
    "tests/light_probe",
];

pub fn module(name: &str) -> &'static str {
    MODULES
        .iter()
        .find(|(n, _)| *n == name)
        .map(|(_, s)| *s)
        .unwrap_or_else(|| panic!("no WGSL module '{name}' (src/gpu/shader.rs lists them)"))
}

pub fn compose(names: &[&str]) -> String {
    let mut out = String::new();
    for n in names {
        out.push_str("// ---- module ");
        out.push_str(n);
        out.push_str(" ----\n");
        out.push_str(module(n));
        out.push('\n');
    }
    out
}

/// The subset of `constants` that `source` declares as `override`s (wgpu rejects unknown ones).
pub fn declared_overrides<'a>(source: &str, constants: &[(&'a str, f64)]) -> Vec<(&'a str, f64)> {
    constants
        .iter()
        .filter(|(name, _)| source.contains(&format!("override {name}:")))
        .copied()
        .collect()
}

pub fn create_module(device: &wgpu::Device, label: &str, source: &str) -> wgpu::ShaderModule {
    device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some(label),
        source: wgpu::ShaderSource::Wgsl(source.into()),
    })
}
