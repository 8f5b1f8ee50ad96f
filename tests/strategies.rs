//! BDPT's strategy images: the MIS-weighted images of all (s, t) sum to the combined image; at
//! each depth the weighted images together and every unweighted strategy estimate the same
//! measurement (so the weights of the strategies that can make a path sum to 1, in expectation
//! over sampled paths); the power heuristic too.

mod common;

use common::Estimate;
use duality::render::{Connections, Integrator, MisHeuristic, RenderSettings, Renderer};
use duality::scene::Scene;

fn strategy_render(scene: &Scene, mis: MisHeuristic, connections: Connections, connection_density: f32, spp: u32, seed: u32) -> (duality::film::Film, Vec<((u32, u32), duality::film::Film, duality::film::Film)>) {
    let gpu = common::gpu();
    let settings = RenderSettings {
        width: 16,
        height: 16,
        integrator: Integrator::Bdpt,
        max_depth: 3,
        strategy_depth: Some(3),
        mis,
        connections: Some(connections),
        connection_density: Some(connection_density),
        seed,
        ..Default::default()
    };
    let mut r = Renderer::new(&gpu, scene, settings).unwrap();
    r.render_samples(spp);
    r.wait().unwrap();
    let stats = r.stats().unwrap();
    let film = r.film().unwrap();
    common::assert_finite(&film, &stats);
    assert_eq!(stats.overflows, 0);
    (film, r.strategy_images().unwrap().into_iter().map(|(st, w, u)| ((st.s, st.t), w, u)).collect())
}

/// The Cornell box with its light 3 × as wide and deep: s = 0 then carries weight near the light.
fn big_light_box() -> Scene {
    let mut scene = common::cornell_box();
    let emissive: Vec<bool> = scene.materials.iter().map(|m| m.is_emissive()).collect();
    let lit: Vec<_> = scene.triangles.iter_mut().filter(|t| emissive[t.material as usize]).collect();
    let c = lit.iter().flat_map(|t| t.p).sum::<glam::Vec3>() / (3 * lit.len()) as f32;
    for t in lit {
        for p in &mut t.p {
            *p = glam::Vec3::new(c.x + 3.0 * (p.x - c.x), p.y, c.z + 3.0 * (p.z - c.z));
        }
    }
    scene
}

fn check(name: &str, scene: &Scene, mis: MisHeuristic, connections: Connections, density: f32) {
    check_with(name, scene, mis, connections, density, 1024)
}

fn check_with(name: &str, scene: &Scene, mis: MisHeuristic, connections: Connections, density: f32, spp: u32) {
    let (film, strategies) = strategy_render(scene, mis, connections, density, spp, 8);
    assert_eq!(strategies.len(), 2 + 3 + 4 + 5);
    // Σ weighted = combined (max depth 3 = strategy depth: every contribution is in some image).
    let combined = film.mean();
    for (i, c) in combined.iter().enumerate() {
        let sum: glam::Vec3 = strategies.iter().map(|(_, w, _)| w.mean()[i]).sum();
        let err = (sum - *c).abs().max_element();
        assert!(err <= 1e-4 * c.max_element() + 1e-6, "pixel {i}: Σ weighted {sum} vs combined {c}");
    }
    // Depth by depth: every unweighted strategy against the weighted sum. BDPT leaves out
    // s = 1, t = 1 (its s = 0, t = 2 sees emitters directly with weight 1), so depth 0 is skipped.
    let tests = (3 + 4 + 5) as f64 * 3.0 * 17.0;
    for d in 1..=3u32 {
        let at: Vec<_> = strategies.iter().filter(|((s, t), _, _)| s + t - 2 == d).collect();
        let weighted: Vec<Estimate> = at.iter().map(|(_, w, _)| Estimate::of(w)).collect();
        let total = Estimate::sum_correlated(&weighted);
        assert!(total.mean.iter().any(|v| v.max_element() > 0.0), "depth {d} carries no light");
        for ((s, t), _, unweighted) in &at {
            // Unweighted s = 0 is plain BSDF sampling hitting a small light: rare, heavy-tailed
            // hits make its per-block sample variance unreliable at this sample count, so it is
            // held to the whole-image test (262k samples) only.
            let block = if *s == 0 { 16 } else { 4 };
            common::assert_same_estimate(&Estimate::of(unweighted), &total, block, tests, &format!("{name}, {mis}, {connections}, density {density}: depth {d}, unweighted ({s}, {t}) vs Σ weighted"));
        }
    }
}

#[test]
fn balance_weights_partition_every_depth() {
    check("cornell-box", &common::cornell_box(), MisHeuristic::Balance, Connections::Paired, 1.0);
}

#[test]
fn power_weights_partition_every_depth() {
    check("cornell-box", &common::cornell_box(), MisHeuristic::Power, Connections::Paired, 1.0);
}

/// Through the light vertex cache the weights are BDPT's own (one connection per light subpath in
/// expectation), so they must partition every depth just the same.
#[test]
fn light_vertex_cache_weights_partition_every_depth() {
    check("cornell-box", &common::cornell_box(), MisHeuristic::Balance, Connections::Cache, 1.0);
}

/// With a connection density n_c ≠ 1 the s ≥ 2, t ≥ 2 strategies take n_c samples per path and
/// s = 0, s = 1 and t = 1 one (mis.wgsl connection_density): the weights must still partition
/// every depth, with both heuristics. A count left out of any one strategy's weight breaks it
/// (each was tried: z = 7 to 34); s = 0's only where it carries weight, hence the large light
/// and the sky.
#[test]
fn light_vertex_cache_density_weights_partition_every_depth() {
    check("cornell-box", &common::cornell_box(), MisHeuristic::Balance, Connections::Cache, 0.0625);
    check("cornell-box", &common::cornell_box(), MisHeuristic::Power, Connections::Cache, 4.0);
    // Connections next to the large light are heavy-tailed when made rarely: at 1024 spp the
    // unweighted (3, 2) falls short by z ≈ 5 for every seed tried, at 4096 it agrees.
    check_with("cornell-box, light 3 × as large", &big_light_box(), MisHeuristic::Balance, Connections::Cache, 0.25, 4096);
    // The sky at the default density 1/4 (1/16 is the Cornell box's above). At 1/16 its rare
    // unweighted connections are heavy-tailed as well: with session 31's sample set the (2, 2)
    // fell short by z ≈ 7 at 1024 spp and the (2, 3) by z ≈ 5.4 at 4096, where the (2, 2)'s 4×4
    // block means at (8, 8) over three seeds at 16 384 spp ran 0.061–0.093 with the old sample
    // set and 0.078–0.232 with the new, against 0.086 from the other strategies.
    check("sky-courtyard", &common::load("scenes/sky-courtyard/sky-courtyard.gltf"), MisHeuristic::Balance, Connections::Cache, 0.25);
}
