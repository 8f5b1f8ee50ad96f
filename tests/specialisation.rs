//! Pipelines built for a scene's features record leave out the code its materials, lights and
//! textures cannot reach (shaders/bsdf.wgsl's smooth-only lobes among them: a scene whose metals
//! and glass are all mirrors drops the microfacet code). What is left out must be exactly what no
//! path reaches: every integrator renders the same bits with the general pipelines (every switch
//! on, every module composed in).

mod common;

use duality::render::{Integrator, RenderSettings};

fn bits(f: &duality::film::Film) -> Vec<u32> {
    f.sum.iter().chain(&f.sum_sq).flat_map(|v| v.to_array()).map(f32::to_bits).collect()
}

#[test]
fn specialised_pipelines_render_the_general_pipelines_bits() {
    let gpu = common::gpu();
    // Smooth metal and glass (no rough lobe, no diffuse base under the metal, no transmission
    // mix), textures (one loop over a material's textures), a rough plastic.
    for (path, switched_off) in [
        ("scenes/mirror-caustic/mirror-caustic.gltf", ["material:rough-ggx", "material:diffuse-base", "material:rough-glass", "material:transmission-mix"].as_slice()),
        ("scenes/cornell-spheres/cornell-spheres.gltf", ["material:rough-ggx", "material:rough-glass", "material:transmission-mix"].as_slice()),
        ("scenes/textured-box/textured-box.gltf", ["material:rough-glass"].as_slice()),
    ] {
        let scene = common::load(path);
        let features = scene.features().to_string();
        for f in switched_off {
            assert!(!features.split(' ').any(|s| s == *f), "{path}: {f} is on ({features}), so the test checks nothing");
        }
        for integrator in [Integrator::Pt, Integrator::Lt, Integrator::Bdpt] {
            let s = RenderSettings { width: 32, height: 24, integrator, max_depth: 8, seed: 5, ..Default::default() };
            let (special, ss) = common::render(&gpu, &scene, s.clone(), 2);
            let (general, gs) = common::render(&gpu, &scene, RenderSettings { general_pipelines: true, ..s }, 2);
            common::assert_finite(&special, &ss);
            assert!(special.mean().iter().any(|p| p.max_element() > 0.0), "{path}: {integrator}: black image");
            assert!(bits(&special) == bits(&general), "{path}: {integrator}: specialised and general pipelines differ");
            assert_eq!((ss.rays, ss.shadow_rays), (gs.rays, gs.shadow_rays), "{path}: {integrator}: not the same rays");
        }
    }
}

#[test]
fn delta_alpha_is_the_shaders() {
    // The features record decides from DELTA_ALPHA which lobes the shaders may leave out: a
    // smaller host value would call rough lobes smooth and drop code a path needs.
    let src = duality::gpu::shader::module("bsdf");
    let line = src.lines().find(|l| l.starts_with("const DELTA_ALPHA: f32 = ")).expect("bsdf.wgsl declares DELTA_ALPHA");
    let wgsl: f32 = line.trim_start_matches("const DELTA_ALPHA: f32 = ").trim_end_matches(';').parse().unwrap();
    assert_eq!(wgsl, duality::scene::DELTA_ALPHA);
}

#[test]
fn features_record_sees_rough_and_diffuse_lobes() {
    use duality::scene::{mesh, Material};
    use glam::Vec3;
    let has = |materials: Vec<Material>, f: &str| {
        let tris = mesh::quad(Vec3::ZERO, Vec3::X, Vec3::new(1.0, 1.0, 0.0), Vec3::Y, 0).to_vec();
        let s = mesh::scene("features", tris, materials, vec![], None);
        s.features().to_string().split(' ').any(|x| x == f)
    };
    assert!(has(vec![Material::metal("m", Vec3::ONE, 0.3)], "material:rough-ggx"));
    assert!(!has(vec![Material::metal("m", Vec3::ONE, 0.0)], "material:rough-ggx"));
    assert!(!has(vec![Material::metal("m", Vec3::ONE, 0.3)], "material:diffuse-base"));
    assert!(has(vec![Material::plastic("p", Vec3::ONE, 0.0)], "material:diffuse-base"));
    assert!(has(vec![Material::glass("g", 1.5, 0.2, false)], "material:rough-glass"));
    assert!(has(vec![Material::glass("g", 1.5, 0.2, true)], "material:rough-glass"));
    assert!(!has(vec![Material::glass("g", 1.5, 0.0, false)], "material:rough-glass"));
    // A metallic-roughness texture scales the factors down, never up: a rough factor stays
    // rough, metallic 1 may become a dielectric base.
    let mut textured = Material::metal("t", Vec3::ONE, 0.3);
    textured.metallic_roughness_texture = Some(duality::scene::TexRef::plain(0));
    assert!(has(vec![textured.clone()], "material:rough-ggx") && has(vec![textured], "material:diffuse-base"));
    // glTF's transmission mix: the metal/dielectric part's diffuse base and roughness.
    let mut mix = Material::glass("x", 1.5, 0.3, false);
    mix.transmission = 0.5;
    assert!(has(vec![mix.clone()], "material:rough-ggx") && has(vec![mix.clone()], "material:diffuse-base"));
    assert!(has(vec![mix], "material:transmission-mix") && !has(vec![Material::glass("g", 1.5, 0.0, false)], "material:transmission-mix"));
}
