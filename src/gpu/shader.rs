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
    "bindings_aov",
    "normals",
    "normals_none",
    "environment",
    "environment_none",
    "textures",
    "textures_none",
    "normal_map",
    "normal_map_none",
    "alpha",
    "alpha_none",
    "passes",
    "slots",
    "largest_sample",
    "rng",
    "math",
    "sampling",
    "bvh",
    "traversal_count",
    "traversal_count_none",
    "camera",
    "interaction",
    "lights",
    "microfacet",
    "bsdf",
    "path",
    "mis",
    "splat",
    "connection",
    "light_path",
    "camera_path",
    "subpaths",
    "scan",
    "merging",
    "merging_none",
    "stages/generate",
    "stages/intersect",
    "stages/shade",
    "stages/advance",
    "stages/megakernel",
    "stages/megakernel_light",
    "stages/megakernel_camera",
    "stages/shadow",
    "stages/accumulate",
    "stages/generate_light",
    "stages/shade_light",
    "stages/connect",
    "stages/cache_light_vertices",
    "stages/index_light_vertices",
    "stages/grid_count",
    "stages/grid_scan",
    "stages/grid_scatter",
    "stages/grid_sort",
    "stages/generate_camera",
    "stages/shade_camera",
    "stages/intersect_shade_camera",
    "stages/splat",
    "stages/aov",
    "display",
    "tests/trace_rays",
    "tests/bsdf_probe",
    "tests/light_probe",
    "tests/sampling_probe",
    "tests/div_mod_probe",
    "tests/splat_probe",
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
/// Panics on a name that no module declares: dropped silently, a misspelt name would leave the
/// shader's default in force (most switches default to on, so the images stay right and only
/// the speed is lost).
pub fn declared_overrides<'a>(source: &str, constants: &[(&'a str, f64)]) -> Vec<(&'a str, f64)> {
    let declares = |src: &str, name: &str| src.contains(&format!("override {name}:"));
    for (name, _) in constants {
        assert!(
            MODULES.iter().any(|(_, m)| declares(m, name)),
            "override constant {name} is declared by no shader module"
        );
    }
    constants.iter().filter(|(name, _)| declares(source, name)).copied().collect()
}

/// Builds a module with naga's runtime checks (index clamping, loop counters, integer-division
/// guards) only when `checks` is set. Without them every dynamic index must be in range by
/// construction: buffer indices come from host-built data (triangle, material, light, texel
/// indices all bounded when the scene is uploaded), the traversal stack is bounded by the
/// builder's depth limit (`bvh::MAX_DEPTH`), vector components by `% 3`; every loop ends by
/// construction (finite trees, bounded depths). The driver's robust buffer access stays on. The
/// tests render both ways and require bitwise-identical images (tests/shader_checks.rs).
pub fn create_module(device: &wgpu::Device, label: &str, source: &str, checks: bool) -> wgpu::ShaderModule {
    let desc = wgpu::ShaderModuleDescriptor { label: Some(label), source: wgpu::ShaderSource::Wgsl(source.into()) };
    if checks {
        device.create_shader_module(desc)
    } else {
        // SAFETY: the WGSL is ours and in-range by construction, as argued above; wgpu still
        // validates the module.
        unsafe { device.create_shader_module_trusted(desc, wgpu::ShaderRuntimeChecks::unchecked()) }
    }
}
