//! The renderer builds its shaders without naga's runtime checks (index clamping, loop
//! counters: src/gpu/shader.rs argues why every index is in range by construction). The checked
//! build must give bitwise the same image for every integrator on scenes that exercise every
//! kind of index (textures, environment map, glass, deep traversal stacks): an out-of-range index
//! that clamping would have hidden shows up here as a difference.

mod common;

use duality::render::{Integrator, RenderSettings};

fn bits(f: &duality::film::Film) -> Vec<u32> {
    f.sum.iter().flat_map(|v| v.to_array()).map(f32::to_bits).collect()
}

#[test]
fn checked_and_trusted_shaders_render_the_same_bits() {
    let gpu = common::gpu();
    for scene in ["scenes/cornell-spheres/cornell-spheres.gltf", "scenes/textured-box/textured-box.gltf", "scenes/sky-courtyard/sky-courtyard.gltf"] {
        let scene = common::load(scene);
        for integrator in [Integrator::Pt, Integrator::Lt, Integrator::Bdpt] {
            let s = RenderSettings { width: 40, height: 32, integrator, max_depth: 8, seed: 3, ..Default::default() };
            gpu.set_shader_checks(true);
            let (checked, cs) = common::render(&gpu, &scene, s.clone(), 2);
            gpu.set_shader_checks(false);
            let (trusted, ts) = common::render(&gpu, &scene, s, 2);
            common::assert_finite(&checked, &cs);
            assert!(checked.mean().iter().any(|p| p.max_element() > 0.0), "{integrator}: black image");
            assert!(bits(&checked) == bits(&trusted), "{}: {integrator}: checked and trusted shaders differ", scene.path.display());
            assert_eq!(cs.rays, ts.rays);
        }
    }
}
