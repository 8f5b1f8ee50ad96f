//! BDPT's strategy images: the MIS-weighted images of all (s, t) sum to the combined image; at
//! each depth the weighted images together and every unweighted strategy estimate the same
//! measurement (so the weights of the strategies that can make a path sum to 1, in expectation
//! over sampled paths); the power heuristic too.

mod common;

use common::Estimate;
use duality::render::{Connections, Integrator, MisHeuristic, RenderSettings, Renderer};

fn strategy_render(mis: MisHeuristic, connections: Connections, seed: u32) -> (duality::film::Film, Vec<((u32, u32), duality::film::Film, duality::film::Film)>) {
    let gpu = common::gpu();
    let scene = common::cornell_box();
    let settings = RenderSettings {
        width: 16,
        height: 16,
        integrator: Integrator::Bdpt,
        max_depth: 3,
        strategy_depth: Some(3),
        mis,
        connections,
        seed,
        ..Default::default()
    };
    let mut r = Renderer::new(&gpu, &scene, settings).unwrap();
    r.render_samples(1024);
    r.wait().unwrap();
    let stats = r.stats().unwrap();
    let film = r.film().unwrap();
    common::assert_finite(&film, &stats);
    assert_eq!(stats.overflows, 0);
    (film, r.strategy_images().unwrap().into_iter().map(|(st, w, u)| ((st.s, st.t), w, u)).collect())
}

fn check(mis: MisHeuristic, connections: Connections) {
    let (film, strategies) = strategy_render(mis, connections, 8);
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
            common::assert_same_estimate(&Estimate::of(unweighted), &total, block, tests, &format!("{mis}, {connections}: depth {d}, unweighted ({s}, {t}) vs Σ weighted"));
        }
    }
}

#[test]
fn balance_weights_partition_every_depth() {
    check(MisHeuristic::Balance, Connections::Paired);
}

#[test]
fn power_weights_partition_every_depth() {
    check(MisHeuristic::Power, Connections::Paired);
}

/// Through the light vertex cache the weights are BDPT's own (one connection per light subpath in
/// expectation), so they must partition every depth just the same.
#[test]
fn light_vertex_cache_weights_partition_every_depth() {
    check(MisHeuristic::Balance, Connections::Cache);
}
