//! The megakernels of path and light tracing (one loop per invocation, the path in registers:
//! the default on CPU adapters) run the wavefront's arithmetic (shaders/path.wgsl,
//! shaders/light_path.wgsl) in another order of dispatches: they must give bitwise the same
//! image and trace the same rays, on scenes with glass, textures and an environment map, for
//! whole-image batches and for batches that split a pass (the invocations' strides then cross
//! the batch's end).

mod common;

use duality::render::{Integrator, Kernel, RenderSettings};

fn bits(f: &duality::film::Film) -> Vec<u32> {
    f.sum.iter().chain(&f.sum_sq).flat_map(|v| v.to_array()).map(f32::to_bits).collect()
}

#[test]
fn megakernel_and_wavefront_render_the_same_bits() {
    let gpu = common::gpu();
    for scene in [
        "scenes/cornell-box/cornell-box.gltf",
        "scenes/cornell-spheres/cornell-spheres.gltf",
        "scenes/textured-box/textured-box.gltf",
        "scenes/sky-courtyard/sky-courtyard.gltf",
    ] {
        let scene = common::load(scene);
        for (integrator, batch_size) in [(Integrator::Pt, None), (Integrator::Pt, Some(333)), (Integrator::Lt, None), (Integrator::Lt, Some(333))] {
            let s = RenderSettings { width: 40, height: 32, integrator, max_depth: 8, seed: 3, batch_size, ..Default::default() };
            let (wave, ws) = common::render(&gpu, &scene, RenderSettings { kernel: Kernel::Wavefront, ..s.clone() }, 3);
            let (mega, ms) = common::render(&gpu, &scene, RenderSettings { kernel: Kernel::Megakernel, ..s }, 3);
            common::assert_finite(&mega, &ms);
            assert!(mega.mean().iter().any(|p| p.max_element() > 0.0), "black image");
            assert!(bits(&wave) == bits(&mega), "{}: {integrator}, batch {batch_size:?}: megakernel and wavefront differ", scene.path.display());
            assert_eq!((ws.rays, ws.shadow_rays), (ms.rays, ms.shadow_rays), "{}: {integrator}: not the same rays", scene.path.display());
        }
    }
}

#[test]
fn megakernel_is_for_path_and_light_tracing_only() {
    let gpu = common::gpu();
    let scene = common::load("scenes/cornell-box/cornell-box.gltf");
    let s = RenderSettings { width: 8, height: 8, integrator: Integrator::Bdpt, kernel: Kernel::Megakernel, ..Default::default() };
    let e = match duality::render::Renderer::new(&gpu, &scene, s) {
        Ok(_) => panic!("bdpt accepted --kernel megakernel"),
        Err(e) => e.to_string(),
    };
    assert!(e.contains("megakernel") && e.contains("pt or lt"), "{e}");
}
