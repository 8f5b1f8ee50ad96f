//! Every #[repr(C)] struct shared with WGSL has naga's reflected size and member offsets.

mod common;

use duality::gpu::{layout::shared_layouts, shader};

#[test]
fn rust_structs_match_naga_layout() {
    let src = shader::compose(&[
        "types", "bindings_scene", "normals_none", "environment_none", "textures", "alpha_none", "math", "bvh", "traversal_count_none", "tests/trace_rays", "sampling", "microfacet", "bsdf", "tests/bsdf_probe", "lights", "tests/light_probe", "tests/sampling_probe", "display",
    ]);
    let module = naga::front::wgsl::parse_str(&src).expect("WGSL parses");
    let mut layouter = naga::proc::Layouter::default();
    layouter.update(module.to_ctx()).expect("layout");
    for (name, size, fields) in shared_layouts() {
        let (handle, ty) = module
            .types
            .iter()
            .find(|(_, t)| t.name.as_deref() == Some(name))
            .unwrap_or_else(|| panic!("WGSL has no struct {name}"));
        let naga::TypeInner::Struct { members, span } = &ty.inner else { panic!("{name} is not a struct") };
        assert_eq!(*span as usize, size, "{name}: WGSL size {span}, Rust {size}");
        assert_eq!(layouter[handle].size as usize, size, "{name}: layouter size");
        assert_eq!(members.len(), fields.len(), "{name}: member count");
        for (m, (f, off)) in members.iter().zip(&fields) {
            assert_eq!(m.name.as_deref(), Some(*f), "{name}: member order");
            assert_eq!(m.offset as usize, *off, "{name}.{f}: WGSL offset {}, Rust {off}", m.offset);
        }
    }
}

/// Every stage (the first-hit stage too), composed for either feature variant, is valid WGSL
/// that naga accepts.
#[test]
fn every_stage_validates() {
    for (label, src) in common::stage_sources() {
        let module = naga::front::wgsl::parse_str(&src).unwrap_or_else(|e| panic!("{label}: {}", e.emit_to_string(&src)));
        naga::valid::Validator::new(naga::valid::ValidationFlags::all(), naga::valid::Capabilities::all())
            .validate(&module)
            .unwrap_or_else(|e| panic!("{label}: {e:?}"));
    }
}

/// Constants this project keeps in both languages have the same value in each.
#[test]
fn shared_constants_match() {
    use duality::gpu::layout;
    let src = shader::compose(&["types", "bindings_scene", "normals_none", "environment_none", "textures_none", "alpha_none", "math", "bvh", "traversal_count_none"]);
    let module = naga::front::wgsl::parse_str(&src).expect("WGSL parses");
    let value = |name: &str| -> u64 {
        let (_, c) = module.constants.iter().find(|(_, c)| c.name.as_deref() == Some(name)).unwrap_or_else(|| panic!("WGSL has no const {name}"));
        match module.global_expressions[c.init] {
            naga::Expression::Literal(naga::Literal::U32(v)) => v as u64,
            naga::Expression::Literal(naga::Literal::AbstractInt(v)) => v as u64,
            ref e => panic!("{name}: not a u32 literal: {e:?}"),
        }
    };
    assert_eq!(value("STACK_SIZE"), duality::bvh::wide::STACK_SIZE as u64);
    assert_eq!(value("STACK_REGS"), duality::bvh::wide::STACK_REGS as u64);
    // The GPU's node codes an empty slot in its link word (src/bvh/wide.rs `Bvh4Node::gpu`).
    assert_eq!(value("EMPTY_SLOT"), duality::bvh::wide::GPU_EMPTY as u64);
    assert_eq!(value("LINK_CODE_BITS"), duality::bvh::wide::GPU_CODE_BITS as u64);
    assert_eq!(value("WORKGROUP"), layout::WORKGROUP as u64);
    assert_eq!(value("CACHE_GROUP"), duality::render::CACHE_GROUP as u64);
    assert_eq!(1u64 << value("DATA_ROW_SHIFT"), duality::render::DATA_ROW as u64);
    assert_eq!(value("MEGAKERNEL_PATHS"), layout::MEGAKERNEL_PATHS as u64);
    assert_eq!(value("RUN_LANES"), layout::RUN_LANES as u64);
    for (name, v) in [("Q_SLOTS", layout::Q_SLOTS), ("Q_COUNT", layout::Q_COUNT)] {
        assert_eq!(value(name), v as u64, "{name}");
    }
    for (name, v) in [("S_TRAVERSALS", layout::S_TRAVERSALS), ("S_NODE_VISITS", layout::S_NODE_VISITS), ("S_TRI_TESTS", layout::S_TRI_TESTS), ("S_MAX_SAMPLE", layout::S_MAX_SAMPLE), ("S_COUNT", layout::S_COUNT)] {
        assert_eq!(value(name), v as u64, "{name}");
    }
}

/// `load_node`, `load_material` and `load_light` (shaders/bindings_scene.wgsl) read these records
/// from data textures field by field, 16 bytes a texel: a changed size means they must change too.
#[test]
fn data_texture_records_have_the_texel_counts_the_loaders_read() {
    use duality::gpu::layout::{Light, Material, TexInfo, TexRef};
    assert_eq!(std::mem::size_of::<duality::bvh::wide::Bvh4Node>(), 8 * 16);
    assert_eq!(std::mem::size_of::<Material>(), 7 * 16);
    assert_eq!(std::mem::size_of::<Light>(), 5 * 16);
    assert_eq!(std::mem::size_of::<TexRef>(), 2 * 16);
    assert_eq!(std::mem::size_of::<TexInfo>(), 16);
    assert_eq!(std::mem::size_of::<duality::gpu::layout::AliasEntry>(), 8);
}

/// A constant the host sets that no module declares is refused, not dropped: a misspelt name
/// would leave the shader's default in force (switches default to on: right images, lost speed).
/// Every render in the other tests passes its constants through the same check.
#[test]
#[should_panic(expected = "HAS_LIGTHS is declared by no shader module")]
fn an_undeclared_override_is_refused() {
    let kept = duality::gpu::shader::declared_overrides("override HAS_LIGHTS: bool = true;", &[("HAS_LIGHTS", 1.0)]);
    assert_eq!(kept, [("HAS_LIGHTS", 1.0)]);
    duality::gpu::shader::declared_overrides("override HAS_LIGHTS: bool = true;", &[("HAS_LIGHTS", 1.0), ("HAS_LIGTHS", 0.0)]);
}
