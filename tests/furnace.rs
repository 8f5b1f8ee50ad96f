//! Furnace: a camera inside a closed diffuse sphere of albedo a that emits Le everywhere sees
//! L = Le + a·L, i.e. Le / (1 − a), in every pixel (with a depth cap D and no Russian roulette,
//! Le·(1 − a^(D+1)) / (1 − a)). z-tests against the variance estimated from the samples.

mod common;

use duality::render::{Integrator, RenderSettings};
use duality::scene::{mesh, Camera, Material, Triangle};
use glam::Vec3;

fn furnace_scene(albedo: f32, le: f32) -> duality::scene::Scene {
    // Flat facets (no shading normals): the furnace identity holds for any closed Lambertian shape.
    let tris: Vec<Triangle> = mesh::icosphere(Vec3::ZERO, 1.0, 2, 0).into_iter().map(|t| Triangle { n: None, ..t }).collect();
    let m = Material::lambertian("furnace", Vec3::splat(albedo)).emissive(Vec3::splat(le), true);
    let cam = Camera::look_at(Vec3::new(0.1, -0.05, 0.2), Vec3::new(0.0, 0.0, -1.0), Vec3::Y, 60f32.to_radians());
    mesh::scene("furnace", tris, vec![m], vec![], Some(cam))
}

fn run(rr: bool, max_depth: u32, expected: f64) {
    run_with(Integrator::Pt, 0.5, rr, max_depth, 32, 64, expected)
}

fn run_with(integrator: Integrator, a: f32, rr: bool, max_depth: u32, size: u32, spp: u32, expected: f64) {
    let gpu = common::gpu();
    let le = 1.0 - a;
    let scene = furnace_scene(a, le);
    let settings = RenderSettings {
        width: size,
        height: size,
        integrator,
        max_depth,
        rr_depth: if rr { 2 } else { u32::MAX },
        seed: 11,
        ..Default::default()
    };
    let (film, stats) = common::render(&gpu, &scene, settings, spp);
    common::assert_finite(&film, &stats);
    // Per channel: a global z over all samples, then 8×8-pixel blocks with a Bonferroni-corrected
    // bound. Blocks, not single pixels: with roulette the samples are skewed, and 64 of them are
    // too few for a per-pixel normal approximation; 4096 per block are plenty.
    let blocks = (film.width / 8) * (film.height / 8);
    let z_block = common::normal_quantile(1e-3 / (3.0 * blocks as f64));
    for c in 0..3 {
        let (mean, sigma) = common::mean_and_sigma(&film, c, |_, _| true);
        let z = (mean - expected) / sigma;
        assert!(z.abs() < 4.0, "{integrator}, channel {c}: mean {mean:.5}, expected {expected:.5}, z = {z:.2} (σ {sigma:.2e})");
        for by in 0..film.height / 8 {
            for bx in 0..film.width / 8 {
                let (m, s) = common::mean_and_sigma(&film, c, |x, y| x / 8 == bx && y / 8 == by);
                let z = (m - expected) / s;
                assert!(z.abs() < z_block, "{integrator}, channel {c}, block ({bx}, {by}): mean {m:.5}, z = {z:.2} (bound {z_block:.2})");
            }
        }
    }
}

#[test]
fn furnace_with_russian_roulette() {
    run(true, 64, 0.5 / (1.0 - 0.5));
}

#[test]
fn furnace_without_russian_roulette() {
    let d = 12;
    run(false, d, 0.5 * (1.0 - 0.5f64.powi(d as i32 + 1)) / (1.0 - 0.5));
}

/// The test can fail: a depth cap of 2 without roulette is biased (expected 0.875, not 1).
#[test]
fn furnace_detects_truncation_bias() {
    let gpu = common::gpu();
    let scene = furnace_scene(0.5, 0.5);
    let s = RenderSettings { width: 16, height: 16, max_depth: 2, rr_depth: u32::MAX, seed: 3, ..Default::default() };
    let (film, _) = common::render(&gpu, &scene, s, 32);
    let mean: f64 = film.mean().iter().map(|p| p.x as f64).sum::<f64>() / film.sum.len() as f64;
    assert!((mean - 0.875).abs() < 0.01, "depth-2 furnace mean {mean}, expected 0.875");
}

/// A thousand bounces: albedo 0.99 without roulette (0.99¹⁰⁰⁰ ≈ 4·10⁻⁵ of the throughput is
/// left at the cap) for PT and LT, and with roulette at a cap of 1000 for BDPT (every strategy
/// of a path up to 1000 vertices): L = Le (1 − a^(D+1)) / (1 − a), no NaN/Inf, no bias.
#[test]
fn furnace_a_thousand_bounces_deep() {
    let a = 0.99f64;
    let capped = (1.0 - a) * (1.0 - a.powi(1001)) / (1.0 - a);
    run_with(Integrator::Pt, a as f32, false, 1000, 16, 8, capped);
    run_with(Integrator::Lt, a as f32, false, 1000, 16, 8, capped);
    run_with(Integrator::Bdpt, 0.9, true, 1000, 16, 16, 1.0);
}
