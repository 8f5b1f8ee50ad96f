//! The renderer builds its shaders without naga's runtime checks (index clamping, loop
//! counters: src/gpu/shader.rs argues why every index is in range by construction). The checked
//! build must give bitwise the same image for every integrator on scenes that exercise every
//! kind of index (textures, environment map, glass, deep traversal stacks): an out-of-range index
//! that clamping would have hidden shows up here as a difference. Also: the shaders' division
//! by a uniform without a u32 `/` (math.wgsl `div_mod`) gives the exact quotient and remainder.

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

/// math.wgsl `div_mod` on the GPU against Rust's `/` and `%`: the extremes of its range (a up to
/// 2³² − 1, b from 1 to 2³⁰ − 1), multiples of b and their neighbours (where a quotient off by one
/// would show), and random pairs, 2¹⁸ of them in all (fixed seed).
#[test]
fn div_mod_gives_the_exact_quotient_and_remainder() {
    use rand::{Rng, SeedableRng};
    let gpu = common::gpu();
    let mut rng = rand_pcg::Pcg64::seed_from_u64(11);
    let mut q: Vec<[u32; 2]> = vec![[0, 1], [u32::MAX, 1], [u32::MAX, 2], [u32::MAX, 3], [u32::MAX, (1 << 30) - 1], [1 << 31, 3], [u32::MAX - 1, (1 << 29) + 1], [(1 << 30) - 2, (1 << 30) - 1]];
    while q.len() < 1 << 18 {
        let b = match q.len() % 4 {
            0 => rng.random_range(1..1u32 << 30),
            1 => rng.random_range(1..1u32 << 16),
            2 => 1 << rng.random_range(0..30),
            _ => rng.random_range(1..1u32 << 24),
        };
        let a = if q.len() % 2 == 0 {
            rng.random::<u32>()
        } else {
            // Near a multiple of b: k·b − 2 … k·b + 2.
            let k = rng.random_range(0..=u32::MAX / b) as u64;
            (k * b as u64 + rng.random_range(0..5u64)).saturating_sub(2).min(u32::MAX as u64) as u32
        };
        q.push([a, b]);
    }
    let r = duality::render::trace::div_mod_queries(&gpu, &q).unwrap();
    for ([a, b], [d, m]) in q.iter().zip(&r) {
        assert_eq!((*d, *m), (a / b, a % b), "div_mod({a}, {b})");
    }
}
