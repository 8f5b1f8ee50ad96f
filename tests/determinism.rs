//! Same scene, seed and settings → bitwise-identical images; no NaN/Inf on any test render.

mod common;

use duality::render::RenderSettings;

fn settings(seed: u32, batch: Option<u32>) -> RenderSettings {
    RenderSettings { width: 48, height: 40, seed, batch_size: batch, ..Default::default() }
}

#[test]
fn same_seed_renders_bitwise_identical_images() {
    let gpu = common::gpu();
    let scene = common::cornell_box();
    let (a, sa) = common::render(&gpu, &scene, settings(5, None), 8);
    let (b, sb) = common::render(&gpu, &scene, settings(5, None), 8);
    common::assert_finite(&a, &sa);
    common::assert_finite(&b, &sb);
    let bits = |f: &duality::film::Film| f.sum.iter().flat_map(|v| v.to_array()).map(f32::to_bits).collect::<Vec<_>>();
    assert!(bits(&a) == bits(&b), "two renders with the same seed differ");
    assert_eq!(sa.rays, sb.rays);
    // Batch size changes scheduling, not the samples.
    let (c, _) = common::render(&gpu, &scene, settings(5, Some(333)), 8);
    assert!(bits(&a) == bits(&c), "batch size changed the image");
    // And the seed does matter.
    let (d, _) = common::render(&gpu, &scene, settings(6, None), 8);
    assert!(bits(&a) != bits(&d), "a different seed gave the same image");
}

#[test]
fn light_traced_and_bidirectional_splats_are_deterministic() {
    // Fixed-point splats are integer sums: no dependence on the order atomics land in.
    let gpu = common::gpu();
    let scene = common::load("scenes/door-ajar/door-ajar.gltf");
    let bits = |f: &duality::film::Film| f.sum.iter().flat_map(|v| v.to_array()).map(f32::to_bits).collect::<Vec<_>>();
    for integrator in [duality::render::Integrator::Lt, duality::render::Integrator::Bdpt] {
        let s = |batch| RenderSettings { integrator, max_depth: 6, ..settings(8, batch) };
        let (a, sa) = common::render(&gpu, &scene, s(None), 4);
        let (b, _) = common::render(&gpu, &scene, s(None), 4);
        let (c, _) = common::render(&gpu, &scene, s(Some(500)), 4);
        common::assert_finite(&a, &sa);
        assert!(a.mean().iter().any(|p| p.max_element() > 0.0));
        assert!(bits(&a) == bits(&b), "{integrator}: two renders with the same seed differ");
        assert!(bits(&a) == bits(&c), "{integrator}: batch size changed the image");
    }
    // Through the light vertex cache: each camera vertex connects to vertices of its cache
    // group (blocks of CACHE_GROUP pixels of one pass), and batches are cut at group
    // boundaries, so the batch size changes scheduling, not the samples, here too. 96 × 64
    // pixels are two groups a pass: batches of whole passes, of one group, or asked for 5000
    // paths (cut to one group) give the same image.
    assert!(96 * 64 > duality::render::CACHE_GROUP, "the image must span two cache groups");
    let s = |batch| RenderSettings {
        integrator: duality::render::Integrator::Bdpt,
        connections: Some(duality::render::Connections::Cache),
        max_depth: 6,
        width: 96,
        height: 64,
        ..settings(8, batch)
    };
    let (a, sa) = common::render(&gpu, &scene, s(None), 2);
    let (b, _) = common::render(&gpu, &scene, s(None), 2);
    let (c, _) = common::render(&gpu, &scene, s(Some(duality::render::CACHE_GROUP)), 2);
    let (d, _) = common::render(&gpu, &scene, s(Some(5000)), 2);
    common::assert_finite(&a, &sa);
    assert!(bits(&a) == bits(&b), "bdpt (cache): two renders with the same seed differ");
    assert!(bits(&a) == bits(&c), "bdpt (cache): batches of one cache group changed the image");
    assert!(bits(&a) == bits(&d), "bdpt (cache): a batch of 5000 paths changed the image");
}

#[test]
fn cornell_box_converges_and_is_finite() {
    // relMSE against a 256-spp reference falls as 1/N: expected ratio between 4 and 16 spp is
    // (1/4 + 1/256) / (1/16 + 1/256) = 3.8; demand 2. (relMSE, not MSE: the light's edge pixels
    // would dominate a plain sum of squares.)
    let gpu = common::gpu();
    let scene = common::cornell_box();
    let rel_mse = |a: &[glam::Vec3], r: &[glam::Vec3]| {
        a.iter().zip(r).map(|(x, y)| ((*x - *y) * (*x - *y) / (*y * *y + glam::Vec3::splat(0.01))).element_sum() as f64).sum::<f64>()
            / (3 * a.len()) as f64
    };
    let (reference, s) = common::render(&gpu, &scene, settings(100, None), 256);
    common::assert_finite(&reference, &s);
    let r = reference.mean();
    let (f4, _) = common::render(&gpu, &scene, settings(1, None), 4);
    let (f16, _) = common::render(&gpu, &scene, settings(2, None), 16);
    let (e4, e16) = (rel_mse(&f4.mean(), &r), rel_mse(&f16.mean(), &r));
    assert!(e4 > 2.0 * e16, "error did not fall: relMSE 4 spp {e4:.4}, 16 spp {e16:.4}");
}

/// The viewer's partial passes (render_paths with a small budget) give bitwise the same image as
/// whole passes, for path tracing and BDPT alike.
#[test]
fn partial_passes_equal_whole_passes() {
    use duality::render::{Integrator, Renderer};
    let gpu = common::gpu();
    let scene = common::cornell_box();
    for integrator in [Integrator::Pt, Integrator::Bdpt] {
        let s = RenderSettings { integrator, max_depth: 6, ..settings(3, Some(700)) };
        let mut whole = Renderer::new(&gpu, &scene, s.clone()).unwrap();
        whole.render_samples(3);
        whole.wait().unwrap();
        let mut parts = Renderer::new(&gpu, &scene, s).unwrap();
        while parts.samples < 3 {
            parts.render_paths(1000);
            parts.wait().unwrap();
        }
        let bits = |f: &duality::film::Film| f.sum.iter().flat_map(|v| v.to_array()).map(f32::to_bits).collect::<Vec<_>>();
        assert!(bits(&whole.film().unwrap()) == bits(&parts.film().unwrap()), "{integrator}: partial passes changed the image");
    }
}

/// Vertex merging's iteration is its batch (the batch's light vertices, radius and grid), and
/// `render` sizes its calls by elapsed time: so VCM and PPM batches hold one pass at most, and
/// 8 samples asked for at once or as 1 + 3 + 4 give the same bits (they once batched up to 256
/// passes, and the image depended on the machine's speed).
#[test]
fn merging_does_not_depend_on_how_samples_are_asked_for() {
    use duality::render::{Integrator, Renderer};
    let gpu = common::gpu();
    let scene = common::cornell_box();
    let bits = |f: &duality::film::Film| f.sum.iter().flat_map(|v| v.to_array()).map(f32::to_bits).collect::<Vec<_>>();
    for integrator in [Integrator::Vcm, Integrator::Ppm] {
        let s = RenderSettings { integrator, max_depth: 6, ..settings(4, None) };
        let mut at_once = Renderer::new(&gpu, &scene, s.clone()).unwrap();
        at_once.render_samples(8);
        at_once.wait().unwrap();
        let mut in_chunks = Renderer::new(&gpu, &scene, s).unwrap();
        for n in [1, 3, 4] {
            in_chunks.render_samples(n);
            in_chunks.wait().unwrap();
        }
        let (a, b) = (at_once.film().unwrap(), in_chunks.film().unwrap());
        common::assert_finite(&a, &at_once.stats().unwrap());
        assert!(a.mean().iter().any(|p| p.max_element() > 0.0), "{integrator}: a black image");
        assert!(bits(&a) == bits(&b), "{integrator}: the image depends on how its samples were asked for");
    }
}
