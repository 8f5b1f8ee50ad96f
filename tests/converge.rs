//! Convergence measurement on a tiny scene: an unbiased integrator's relMSE falls as 1/N
//! (log-log slope near −1 against samples; time is proportional, and never asserted), and a
//! biased setting (max depth 1 against a full-depth reference) levels off.

mod common;

use duality::converge::{converge, Budget};
use duality::metrics;
use duality::render::{Integrator, RenderSettings};

fn settings(integrator: Integrator, max_depth: u32, seed: u32) -> RenderSettings {
    RenderSettings { width: 16, height: 16, integrator, max_depth, seed, ..Default::default() }
}

#[test]
fn unbiased_error_falls_as_one_over_n_and_truncation_levels_off() {
    let gpu = common::gpu();
    let scene = common::cornell_box();
    let (reference, _) = common::render(&gpu, &scene, settings(Integrator::Pt, 16, 999), 2048);
    let r = reference.mean();
    let budget = Budget { seconds: f64::INFINITY, max_spp: 256 };
    for integrator in [Integrator::Pt, Integrator::Bdpt] {
        // The slope of the mean relMSE of four independent runs (seeds 1–4): E[relMSE] ∝ 1/N,
        // and one run's slope scatters by about ±0.15 on this 16×16 image (eight seeds, session
        // 31), too close to the bound for a fixed seed; four runs halve that.
        let mut mean_rel_mse: Vec<(f64, f64)> = Vec::new();
        for seed in 1..=4 {
            let s = converge(&gpu, &scene, &settings(integrator, 16, seed), Some(&r), &budget, "unbiased").unwrap();
            assert_eq!(s.checkpoints.last().unwrap().spp, 256);
            assert!(s.checkpoints.windows(2).all(|w| w[1].seconds >= w[0].seconds));
            let pts: Vec<(f64, f64)> = s.checkpoints.iter().filter(|c| c.spp >= 4).map(|c| (c.spp as f64, c.errors.rel_mse / 4.0)).collect();
            if mean_rel_mse.is_empty() {
                mean_rel_mse = pts;
            } else {
                assert!(pts.iter().map(|p| p.0).eq(mean_rel_mse.iter().map(|p| p.0)), "{integrator}: checkpoints differ by seed");
                mean_rel_mse.iter_mut().zip(&pts).for_each(|(m, p)| m.1 += p.1);
            }
            // Bias check: the image sum matches the reference's (loosely: the light's edge
            // pixels, radiance 17, make the sum noisy at 256 spp).
            let ratio = s.checkpoints.last().unwrap().errors.mean_ratio;
            assert!(ratio.iter().all(|m| (m - 1.0).abs() < 0.08), "{integrator}, seed {seed}: mean ratio {ratio:?}");
        }
        let slope = metrics::log_log_slope(&mean_rel_mse);
        assert!((-1.25..=-0.75).contains(&slope), "{integrator}: relMSE slope {slope:.3}, expected about −1");
    }
    let biased = converge(&gpu, &scene, &settings(Integrator::Pt, 1, 1), Some(&r), &budget, "max depth 1").unwrap();
    let at = |spp: u32| biased.checkpoints.iter().find(|c| c.spp == spp).unwrap().errors.rel_mse;
    // Unbiased: 256 spp has 1/8 the error of 32 spp. Biased: the bias floor dominates.
    assert!(at(256) > 0.5 * at(32), "max depth 1 kept converging: {} → {}", at(32), at(256));
    assert!(biased.checkpoints.last().unwrap().errors.mean_ratio[0] < 0.9, "direct lighting alone should be darker");
}

#[test]
fn reference_free_estimate_tracks_the_true_error() {
    // Two-half estimate against the error measured with a reference, at 64 spp: same order.
    let gpu = common::gpu();
    let scene = common::cornell_box();
    let (reference, _) = common::render(&gpu, &scene, settings(Integrator::Pt, 16, 999), 2048);
    let budget = Budget { seconds: f64::INFINITY, max_spp: 64 };
    let with = converge(&gpu, &scene, &settings(Integrator::Pt, 16, 5), Some(&reference.mean()), &budget, "ref").unwrap();
    let without = converge(&gpu, &scene, &settings(Integrator::Pt, 16, 5), None, &budget, "free").unwrap();
    let (a, b) = (with.checkpoints.last().unwrap().errors.rel_mse, without.checkpoints.last().unwrap().errors.rel_mse);
    assert!(b > a / 3.0 && b < a * 3.0, "two-half estimate {b:.3e} vs true relMSE {a:.3e}");
}
