//! Vertex connection and merging (VCM) and progressive photon mapping (PPM): with merging off
//! VCM is BDPT bit for bit; on a scene BDPT renders fully both agree with BDPT (t-tests over
//! independent renders: merges correlate the pixels and passes of one batch, so per-pixel sample
//! variances would understate the error); on the mirror-reflected caustic (L S S D S E), which
//! no (s, t) connection samples under a point light, VCM finds what BDPT misses and agrees with a
//! path-traced reference under a small area light; VCM's strategy images (merges included) sum
//! to the image; both are deterministic.

mod common;

use duality::film::Film;
use duality::render::{Integrator, RenderSettings, Renderer};
use duality::scene::Scene;

fn settings(integrator: Integrator, w: u32, h: u32, depth: u32, seed: u32) -> RenderSettings {
    // One pass per batch: every iteration has its own light subpaths, radius and grid.
    RenderSettings { width: w, height: h, integrator, max_depth: depth, seed, batch_size: Some(w * h), ..Default::default() }
}

fn render(scene: &Scene, s: RenderSettings, spp: u32) -> Film {
    // One device for the file's many small renders (never dropped: a static).
    static GPU: std::sync::OnceLock<duality::gpu::Gpu> = std::sync::OnceLock::new();
    let (f, stats) = common::render(GPU.get_or_init(common::gpu), scene, s, spp);
    common::assert_finite(&f, &stats);
    assert_eq!(stats.overflows, 0);
    f
}

/// Mean of channel c over the pixels `inside` picks.
fn region_mean(f: &Film, c: usize, inside: &dyn Fn(u32, u32) -> bool) -> f64 {
    common::mean_and_sigma(f, c, inside).0
}

/// Two-sided Student t critical value for `dof` degrees of freedom at tail probability p
/// (Cornish–Fisher expansion about the normal quantile; within 1 % for dof ≥ 10).
fn t_quantile(p: f64, dof: f64) -> f64 {
    let z = common::normal_quantile(p);
    let (z3, z5, z7) = (z.powi(3), z.powi(5), z.powi(7));
    z + (z3 + z) / (4.0 * dof) + (5.0 * z5 + 16.0 * z3 + 3.0 * z) / (96.0 * dof * dof) + (3.0 * z7 + 19.0 * z5 + 17.0 * z3 - 15.0 * z) / (384.0 * dof.powi(3))
}

/// Independent renders (seeds) of `integrator` against a reference mean per region and channel:
/// a one-sample t-test on the per-render means, the reference's own standard error added.
fn assert_agrees(what: &str, runs: &[Film], reference: &Film, regions: &[(&str, &dyn Fn(u32, u32) -> bool)], tests: f64) {
    let k = runs.len() as f64;
    let t_crit = t_quantile(1e-3 / tests, k - 1.0);
    for (name, inside) in regions {
        for c in 0..3 {
            let means: Vec<f64> = runs.iter().map(|f| region_mean(f, c, inside)).collect();
            let m = means.iter().sum::<f64>() / k;
            let var = means.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (k - 1.0);
            let (r, r_sigma) = common::mean_and_sigma(reference, c, inside);
            let sd = (var / k + r_sigma * r_sigma).sqrt().max(1e-6 * r.abs());
            let t = (m - r) / sd;
            assert!(t.abs() < t_crit, "{what}, {name}, channel {c}: {m:.5} vs reference {r:.5}, t = {t:.2} (bound {t_crit:.2})");
        }
    }
}

#[test]
fn merging_off_is_bdpt_bit_for_bit() {
    // Radius 0: no merges and η_VCM = 0, so every MIS weight is BDPT's own, with paired
    // connections (BDPT's default is the cache). (Through the light vertex cache the images differ: VCM also stores the vertices at depth D, which only merges
    // use, and the cache draws among all stored vertices.)
    let scene = common::cornell_box();
    let s = RenderSettings { width: 16, height: 16, max_depth: 5, connections: Some(duality::render::Connections::Paired), ..Default::default() };
    let bdpt = render(&scene, RenderSettings { integrator: Integrator::Bdpt, ..s.clone() }, 64);
    let vcm = render(&scene, RenderSettings { integrator: Integrator::Vcm, radius: Some(0.0), ..s }, 64);
    assert_eq!(bdpt.sum, vcm.sum, "VCM with merging off differs from BDPT");
    assert_eq!(bdpt.sum_sq, vcm.sum_sq);
}

#[test]
fn vcm_and_ppm_are_deterministic() {
    let scene = common::cornell_box();
    for integrator in [Integrator::Vcm, Integrator::Ppm] {
        let s = RenderSettings { width: 16, height: 16, integrator, max_depth: 5, radius: Some(0.02), ..Default::default() };
        let a = render(&scene, s.clone(), 32);
        let b = render(&scene, s, 32);
        assert_eq!(a.sum, b.sum, "{integrator}: two renders differ");
        assert_eq!(a.sum_sq, b.sum_sq);
    }
}

#[test]
fn vcm_strategy_images_with_merges_sum_to_the_image() {
    let gpu = common::gpu();
    let scene = common::cornell_box();
    let s = RenderSettings { width: 16, height: 16, integrator: Integrator::Vcm, max_depth: 3, strategy_depth: Some(3), radius: Some(0.02), ..Default::default() };
    let mut r = Renderer::new(&gpu, &scene, s).unwrap();
    r.render_samples(64);
    r.wait().unwrap();
    let film = r.film().unwrap();
    let images = r.strategy_images().unwrap();
    // 2 + 3 + 4 + 5 connections, 1 + 2 + 3 merges.
    assert_eq!(images.len(), 14 + 6);
    let merges: Vec<_> = images.iter().filter(|(st, _, _)| st.merge).collect();
    assert_eq!(merges.iter().map(|(st, _, _)| (st.s, st.t)).collect::<Vec<_>>(), vec![(1, 2), (1, 3), (2, 2), (1, 4), (2, 3), (3, 2)]);
    for (st, w, _) in &merges {
        assert!(w.mean().iter().any(|v| v.max_element() > 0.0), "merge {} carries no light", st.name());
    }
    for (i, c) in film.mean().iter().enumerate() {
        let sum: glam::Vec3 = images.iter().map(|(_, w, _)| w.mean()[i]).sum();
        let err = (sum - *c).abs().max_element();
        assert!(err <= 1e-4 * c.max_element() + 1e-6, "pixel {i}: Σ weighted {sum} vs combined {c}");
    }
}

#[test]
fn vcm_and_ppm_agree_with_bdpt_on_the_cornell_box() {
    let scene = common::cornell_box();
    let (w, h) = (24, 24);
    let reference = render(&scene, settings(Integrator::Bdpt, w, h, 5, 1), 1024);
    let regions: [(&str, &dyn Fn(u32, u32) -> bool); 5] = [
        ("whole image", &|_, _| true),
        ("top left", &|x, y| x < 12 && y < 12),
        ("top right", &|x, y| x >= 12 && y < 12),
        ("bottom left", &|x, y| x < 12 && y >= 12),
        ("bottom right", &|x, y| x >= 12 && y >= 12),
    ];
    for integrator in [Integrator::Vcm, Integrator::Ppm] {
        let runs: Vec<Film> = (0..10).map(|k| render(&scene, RenderSettings { radius: Some(0.01), ..settings(integrator, w, h, 5, 100 + k) }, 32)).collect();
        assert_agrees(&format!("{integrator} vs BDPT"), &runs, &reference, &regions, 2.0 * 5.0 * 3.0);
    }
}


/// Pixels of the mirror-caustic scenes' view where the mirror shows the caustic.
fn reflected_caustic(w: u32, h: u32) -> impl Fn(u32, u32) -> bool {
    move |x, y| {
        let (u, v) = ((x as f64 + 0.5) / w as f64, (y as f64 + 0.5) / h as f64);
        (0.12..0.28).contains(&u) && (0.46..0.60).contains(&v)
    }
}

#[test]
fn the_mirror_reflected_caustic_needs_merging() {
    let (w, h) = (24, 18);
    let region = reflected_caustic(w, h);
    let vcm_runs = |scene: &Scene, seed0: u32, spp: u32| -> Vec<Film> {
        (0..8u32).map(|k| render(scene, RenderSettings { radius: Some(0.05), ..settings(Integrator::Vcm, w, h, 5, seed0 + k) }, spp)).collect()
    };
    // Under a point light no (s, t) connection reaches L S S D S E: BDPT's mirror shows no
    // caustic, VCM's does.
    let point = common::load("scenes/mirror-caustic/mirror-caustic.gltf");
    let bdpt = render(&point, settings(Integrator::Bdpt, w, h, 5, 1), 256);
    let vcm = vcm_runs(&point, 10, 64);
    for c in 0..3 {
        let v: Vec<f64> = vcm.iter().map(|f| region_mean(f, c, &region)).collect();
        let m = v.iter().sum::<f64>() / v.len() as f64;
        let sd = (v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (v.len() as f64 - 1.0) / v.len() as f64).sqrt();
        let (b, b_sigma) = common::mean_and_sigma(&bdpt, c, &region);
        assert!(m - b > 6.0 * (sd * sd + b_sigma * b_sigma).sqrt(), "channel {c}: the mirror shows {m:.5} with VCM, {b:.5} with BDPT: no reflected caustic");
    }
    // Under a small area light path tracing reaches it (slowly): VCM converges to its reference.
    let area = common::load("scenes/mirror-caustic-area/mirror-caustic-area.gltf");
    let reference = render(&area, settings(Integrator::Pt, w, h, 5, 2), 4096);
    let vcm = vcm_runs(&area, 30, 64);
    let regions: [(&str, &dyn Fn(u32, u32) -> bool); 1] = [("reflected caustic", &region)];
    assert_agrees("VCM vs PT (area light)", &vcm, &reference, &regions, 3.0);
}

/// relMSE of `f` against the reference `r` with the reference's own expected contribution
/// removed: E[(x − R)²] = E[(x − μ)²] + Var R, Var R from R's per-pixel sample variance (a path
/// traced reference: its samples are independent per pixel).
fn rel_mse_unbiased(f: &Film, r: &Film) -> f64 {
    let (rm, rv) = (r.mean(), r.sample_variance());
    let ref_var = rm.iter().zip(&rv).map(|(m, v)| (0..3).map(|c| v[c] as f64 / r.spp as f64 / ((m[c] as f64).powi(2) + duality::metrics::REL_MSE_EPSILON)).sum::<f64>()).sum::<f64>();
    duality::metrics::rel_mse(&f.mean(), &rm) - ref_var / (3.0 * rm.len() as f64)
}

#[test]
fn vcm_is_consistent_its_error_falls_at_the_theorys_rate() {
    // MSE(N) = Var/N + bias², and with r_i = r₀ · i^((α − 1)/2) a bias ∝ r² averages to
    // ∝ N^(α − 1) over N iterations: the relMSE falls with a log-log slope between −1 (variance
    // limited) and 2(α − 1) = −0.5 (bias limited). r₀ is large enough here (η ≈ 2 merges per
    // pixel's worth of photons) that the bias shows: with the radius fixed (α = 1, measured
    // −0.17 and −0.27 on two seeds) the error stalls at the bias, which the slope bound rejects.
    let scene = common::cornell_box();
    let (w, h) = (16, 16);
    let reference = render(&scene, settings(Integrator::Pt, w, h, 5, 7), 4096);
    let iterations = [16u32, 64, 256, 1024];
    let errors = |alpha: f32, seed: u32| -> Vec<f64> {
        static GPU: std::sync::OnceLock<duality::gpu::Gpu> = std::sync::OnceLock::new();
        let s = RenderSettings { radius: Some(0.05), radius_alpha: alpha, ..settings(Integrator::Vcm, w, h, 5, seed) };
        let mut r = Renderer::new(GPU.get_or_init(common::gpu), &scene, s).unwrap();
        let mut done = 0;
        iterations
            .iter()
            .map(|&n| {
                r.render_samples(n - done);
                done = n;
                r.wait().unwrap();
                let f = r.film().unwrap();
                common::assert_finite(&f, &r.stats().unwrap());
                rel_mse_unbiased(&f, &reference)
            })
            .collect()
    };
    let (a, b) = (errors(0.75, 101), errors(0.75, 102));
    let shrinking: Vec<(f64, f64)> = iterations.iter().zip(a.iter().zip(&b)).map(|(&n, (x, y))| (n as f64, 0.5 * (x + y))).collect();
    let slope = duality::metrics::log_log_slope(&shrinking);
    assert!((-1.1..=-0.5).contains(&slope), "relMSE against iterations {shrinking:?}: slope {slope:.3}, theory [−1, −0.5]");
    // Consistency is what the shrinking buys: at 1024 iterations the fixed radius's error is
    // its bias (measured 11× the shrinking radius's).
    let fixed = errors(1.0, 101);
    let last = shrinking.last().unwrap().1;
    eprintln!("relMSE against iterations: shrinking {shrinking:?} (slope {slope:.3}), fixed radius {fixed:?}");
    assert!(last < 0.25 * fixed[3], "1024 iterations: relMSE {last:.3e} shrinking, {:.3e} with the radius fixed", fixed[3]);
}
