//! The megakernels (one loop per invocation over its subpaths' bounces, the subpath in
//! registers, connections traced where they are made or with the next extension ray: on CPU
//! adapters the default for path tracing, light tracing and BDPT; `Kernel::Mixed` traces BDPT's
//! camera subpaths by the wavefront) run the
//! wavefront's arithmetic (shaders/path.wgsl, light_path.wgsl, camera_path.wgsl) in another
//! order of dispatches: every integrator must give bitwise the same image and trace the same rays,
//! on scenes with glass, textures and an environment map, for whole-image batches and for
//! batches that split a pass (the invocations' strides then cross the batch's end).

mod common;

use duality::render::{Connections, Integrator, Kernel, RenderSettings};

fn bits(f: &duality::film::Film) -> Vec<u32> {
    f.sum.iter().chain(&f.sum_sq).flat_map(|v| v.to_array()).map(f32::to_bits).collect()
}

fn assert_same(scene: &str, runs: &[(Integrator, Connections, Option<u32>)]) {
    let gpu = common::gpu();
    let scene = common::load(scene);
    for &(integrator, connections, batch_size) in runs {
        let s = RenderSettings { width: 40, height: 32, integrator, connections: Some(connections), max_depth: 8, seed: 3, batch_size, ..Default::default() };
        let (wave, ws) = common::render(&gpu, &scene, RenderSettings { kernel: Kernel::Wavefront, ..s.clone() }, 3);
        let (mega, ms) = common::render(&gpu, &scene, RenderSettings { kernel: Kernel::Megakernel, ..s.clone() }, 3);
        let what = format!("{}: {integrator} ({connections}), batch {batch_size:?}", scene.path.display());
        common::assert_finite(&mega, &ms);
        assert!(mega.mean().iter().any(|p| p.max_element() > 0.0), "{what}: black image");
        assert!(bits(&wave) == bits(&mega), "{what}: megakernel and wavefront differ");
        assert_eq!((ws.rays, ws.shadow_rays), (ms.rays, ms.shadow_rays), "{what}: not the same rays");
        if integrator.bidirectional_camera() {
            // Light subpaths by the megakernel, camera subpaths by the wavefront (`mixed`): the
            // light vertices the camera pass reads are the same.
            let (mixed, xs) = common::render(&gpu, &scene, RenderSettings { kernel: Kernel::Mixed, ..s }, 3);
            assert!(bits(&wave) == bits(&mixed), "{what}: mixed kernels and wavefront differ");
            assert_eq!((ws.rays, ws.shadow_rays), (xs.rays, xs.shadow_rays), "{what}: mixed kernels: not the same rays");
        }
    }
}

const PAIRED: Connections = Connections::Paired;

#[test]
fn path_and_light_tracing_megakernels_render_the_wavefronts_bits() {
    // Batches of 333 and 40 paths end inside a block of interleaved runs (slots.wgsl
    // `claim_slots`); 40 is less than one block.
    let runs = [
        (Integrator::Pt, PAIRED, None),
        (Integrator::Pt, PAIRED, Some(333)),
        (Integrator::Pt, PAIRED, Some(40)),
        (Integrator::Lt, PAIRED, None),
        (Integrator::Lt, PAIRED, Some(333)),
        (Integrator::Lt, PAIRED, Some(40)),
    ];
    for scene in [
        "scenes/cornell-box/cornell-box.gltf",
        "scenes/cornell-spheres/cornell-spheres.gltf",
        "scenes/textured-box/textured-box.gltf",
        "scenes/sky-courtyard/sky-courtyard.gltf",
    ] {
        assert_same(scene, &runs);
    }
}

#[test]
fn bidirectional_megakernels_render_the_wavefronts_bits() {
    let runs = [
        (Integrator::Bdpt, PAIRED, None),
        (Integrator::Bdpt, PAIRED, Some(333)),
        (Integrator::Bdpt, Connections::Cache, None),
        (Integrator::Vcm, PAIRED, None),
        (Integrator::Ppm, PAIRED, None),
    ];
    for scene in ["scenes/cornell-spheres/cornell-spheres.gltf", "scenes/sky-courtyard/sky-courtyard.gltf"] {
        assert_same(scene, &runs);
    }
}
