#![allow(dead_code)]
//! Shared helpers: the adapter (lavapipe in CI), small renders, statistics.

use duality::film::Film;
use duality::gpu::Gpu;
use duality::render::{RenderSettings, Renderer, Stats};
use duality::scene::Scene;
use std::path::PathBuf;

pub fn gpu() -> Gpu {
    Gpu::new().expect("these tests need a Vulkan adapter (lavapipe: apt-get install -y mesa-vulkan-drivers)")
}

pub fn repo_path(rel: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(rel)
}

pub fn cornell_box() -> Scene {
    duality::scene::load_gltf(&repo_path("scenes/cornell-box/cornell-box.gltf")).expect("Cornell box loads")
}

pub fn render(gpu: &Gpu, scene: &Scene, settings: RenderSettings, spp: u32) -> (Film, Stats) {
    let mut r = Renderer::new(gpu, scene, settings).expect("renderer");
    r.render_samples(spp);
    r.wait().unwrap();
    (r.film().unwrap(), r.stats().unwrap())
}

/// No NaN or Inf anywhere on the film, and none dropped on the way.
pub fn assert_finite(film: &Film, stats: &Stats) {
    assert_eq!(film.count_nonfinite(), 0, "non-finite values on the film");
    assert_eq!(stats.nonfinite_samples, 0, "non-finite samples reached accumulate");
}

/// Two-sided normal quantile for tail probability p (Acklam's rational approximation, |err| < 1e-9).
pub fn normal_quantile(p: f64) -> f64 {
    // Returns z with P(|Z| > z) = p.
    let q = 1.0 - p / 2.0;
    let a = [-3.969683028665376e+01, 2.209460984245205e+02, -2.759285104469687e+02, 1.383577518672690e+02, -3.066479806614716e+01, 2.506628277459239e+00];
    let b = [-5.447609879822406e+01, 1.615858368580409e+02, -1.556989798598866e+02, 6.680131188771972e+01, -1.328068155288572e+01];
    let c = [-7.784894002430293e-03, -3.223964580411365e-01, -2.400758277161838e+00, -2.549732539343734e+00, 4.374664141464968e+00, 2.938163982698783e+00];
    let d = [7.784695709041462e-03, 3.224671290700398e-01, 2.445134137142996e+00, 3.754408661907416e+00];
    let pl = 0.02425;
    if q > 1.0 - pl {
        let r = (-2.0 * (1.0 - q).ln()).sqrt();
        -(((((c[0] * r + c[1]) * r + c[2]) * r + c[3]) * r + c[4]) * r + c[5]) / ((((d[0] * r + d[1]) * r + d[2]) * r + d[3]) * r + 1.0)
    } else {
        let r = q - 0.5;
        let s = r * r;
        (((((a[0] * s + a[1]) * s + a[2]) * s + a[3]) * s + a[4]) * s + a[5]) * r
            / (((((b[0] * s + b[1]) * s + b[2]) * s + b[3]) * s + b[4]) * s + 1.0)
    }
}

/// Mean of channel c's samples over the pixels `select` picks, and the standard error of that
/// mean from the sample variance.
pub fn mean_and_sigma(film: &Film, c: usize, select: impl Fn(u32, u32) -> bool) -> (f64, f64) {
    let (mut sum, mut sum_sq, mut count) = (0.0f64, 0.0f64, 0.0f64);
    for y in 0..film.height {
        for x in 0..film.width {
            if select(x, y) {
                let i = (y * film.width + x) as usize;
                sum += film.sum[i][c] as f64;
                sum_sq += film.sum_sq[i][c] as f64;
                count += film.spp as f64;
            }
        }
    }
    let mean = sum / count;
    let var = ((sum_sq / count - mean * mean) * count / (count - 1.0)).max(0.0);
    (mean, (var / count).sqrt())
}

pub fn load(rel: &str) -> Scene {
    duality::scene::load_gltf(&repo_path(rel)).unwrap_or_else(|e| panic!("{rel}: {e}"))
}

/// A per-pixel estimate and the variance of that estimate.
pub struct Estimate {
    pub width: u32,
    pub height: u32,
    pub mean: Vec<glam::Vec3>,
    pub var: Vec<glam::Vec3>,
}

impl Estimate {
    pub fn of(f: &Film) -> Estimate {
        let n = f.spp.max(1) as f32;
        Estimate { width: f.width, height: f.height, mean: f.mean(), var: f.sample_variance().iter().map(|v| *v / n).collect() }
    }

    /// The sum of several estimates from the same samples: the variance of a sum of correlated
    /// terms is at most (Σ σᵢ)² (Cauchy–Schwarz), a conservative bound.
    pub fn sum_correlated(parts: &[Estimate]) -> Estimate {
        let (w, h) = (parts[0].width, parts[0].height);
        let n = parts[0].mean.len();
        let mean = (0..n).map(|i| parts.iter().map(|p| p.mean[i]).sum()).collect();
        let var = (0..n)
            .map(|i| {
                let sd: glam::Vec3 = parts.iter().map(|p| p.var[i].max(glam::Vec3::ZERO).powf(0.5)).sum();
                sd * sd
            })
            .collect();
        Estimate { width: w, height: h, mean, var }
    }
}

/// Per-block two-sample z-tests between two independent renders of the same measurement, each
/// block's variance from the per-pixel sample variances; plus a whole-image test per channel.
/// Bonferroni: `tests` is how many comparisons the caller makes in all, at family-wise α = 1e-3.
pub fn assert_same_measurement(a: &Film, b: &Film, block: u32, tests: f64, what: &str) {
    assert_same_estimate(&Estimate::of(a), &Estimate::of(b), block, tests, what)
}

pub fn assert_same_estimate(a: &Estimate, b: &Estimate, block: u32, tests: f64, what: &str) {
    let z_crit = normal_quantile(1e-3 / tests);
    let stats = |f: &Estimate, x0: u32, y0: u32, w: u32, h: u32, c: usize| -> (f64, f64) {
        let (mut m, mut v, mut n) = (0.0, 0.0, 0.0);
        for y in y0..(y0 + h).min(f.height) {
            for x in x0..(x0 + w).min(f.width) {
                let i = (y * f.width + x) as usize;
                m += f.mean[i][c] as f64;
                v += f.var[i][c] as f64;
                n += 1.0;
            }
        }
        (m / n, v / (n * n))
    };
    let level = a.mean.iter().map(|m| m.max_element() as f64).sum::<f64>() / a.mean.len().max(1) as f64;
    let mut worst = (0.0f64, String::new());
    for c in 0..3 {
        let mut cells = vec![(0, 0, a.width, a.height)];
        for by in (0..a.height).step_by(block as usize) {
            for bx in (0..a.width).step_by(block as usize) {
                cells.push((bx, by, block, block));
            }
        }
        for (x, y, w, h) in cells {
            let (ma, va) = stats(a, x, y, w, h, c);
            let (mb, vb) = stats(b, x, y, w, h, c);
            // Arithmetic floor: a block without variance (sky seen directly) is summed in f32 by
            // one integrator and in fixed point (units of 2⁻²⁴ of the scene's radiance scale,
            // about the image's level) by another: they may differ by a few units.
            let sd = (va + vb).sqrt().max(1e-6 * ma.abs().max(mb.abs()).max(level));
            let z = if sd > 0.0 { (ma - mb) / sd } else if ma == mb { 0.0 } else { f64::INFINITY };
            if z.abs() > worst.0 {
                worst = (z.abs(), format!("channel {c}, block at ({x}, {y}) {w}×{h}: {ma:.5} vs {mb:.5}, z = {z:.2}"));
            }
        }
    }
    assert!(worst.0 < z_crit, "{what}: {} (bound {z_crit:.2})", worst.1);
}

/// χ² machinery over directions on the sphere (pbrt's 80 × 160 (θ, φ) bins).
pub mod chi2 {
    use std::f64::consts::PI;

    pub const THETA_BINS: usize = 80;
    pub const PHI_BINS: usize = 160;

    pub fn bin_of(w: [f32; 3]) -> usize {
        let z = (w[2] as f64).clamp(-1.0, 1.0);
        let theta = z.acos();
        let mut phi = (w[1] as f64).atan2(w[0] as f64);
        if phi < 0.0 {
            phi += 2.0 * PI;
        }
        let t = ((theta / PI * THETA_BINS as f64) as usize).min(THETA_BINS - 1);
        let p = ((phi / (2.0 * PI) * PHI_BINS as f64) as usize).min(PHI_BINS - 1);
        t * PHI_BINS + p
    }

    /// Upper tail of χ²_k (Wilson–Hilferty; k here is in the hundreds to thousands).
    pub fn chi2_sf(x: f64, k: f64) -> f64 {
        let z = ((x / k).powf(1.0 / 3.0) - (1.0 - 2.0 / (9.0 * k))) / (2.0 / (9.0 * k)).sqrt();
        0.5 * erfc(z / std::f64::consts::SQRT_2)
    }

    pub fn erfc(x: f64) -> f64 {
        // Numerical Recipes' erfcc, |error| < 1.2e-7.
        let z = x.abs();
        let t = 1.0 / (1.0 + 0.5 * z);
        let r = t * (-z * z - 1.26551223
            + t * (1.00002368 + t * (0.37409196 + t * (0.09678418 + t * (-0.18628806 + t * (0.27886807 + t * (-1.13520398 + t * (1.48851587 + t * (-0.82215223 + t * 0.17087277)))))))))
            .exp();
        if x >= 0.0 {
            r
        } else {
            2.0 - r
        }
    }


    /// Centre directions of the 4 × 4 sub-cells of every bin, with their solid angles.
    pub fn subcells() -> Vec<([f32; 3], f64, usize)> {
        let sub = 4;
        let (dt, dp) = (PI / THETA_BINS as f64, 2.0 * PI / PHI_BINS as f64);
        let mut out = Vec::with_capacity(THETA_BINS * PHI_BINS * sub * sub);
        for t in 0..THETA_BINS {
            for p in 0..PHI_BINS {
                for i in 0..sub {
                    for j in 0..sub {
                        let theta = (t as f64 + (i as f64 + 0.5) / sub as f64) * dt;
                        let phi = (p as f64 + (j as f64 + 0.5) / sub as f64) * dp;
                        let w = [(theta.sin() * phi.cos()) as f32, (theta.sin() * phi.sin()) as f32, theta.cos() as f32];
                        out.push((w, theta.sin() * dt * dp / (sub * sub) as f64, t * PHI_BINS + p));
                    }
                }
            }
        }
        out
    }

    /// ∫ pdf over every bin: 4 × 4 midpoints find where the pdf lives; there (and next to it,
    /// where an edge of its support may cross unseen) 32 × 32, so edges cost no accuracy.
    pub fn integrate_bins(pdf: impl Fn([f32; 3]) -> f64) -> Vec<f64> {
        let (dt, dp) = (PI / THETA_BINS as f64, 2.0 * PI / PHI_BINS as f64);
        let mut out = vec![0.0; THETA_BINS * PHI_BINS];
        let cell = |t: usize, p: usize, sub: usize| -> (f64, usize) {
            let (mut sum, mut zeros) = (0.0, 0);
            for i in 0..sub {
                for j in 0..sub {
                    let theta = (t as f64 + (i as f64 + 0.5) / sub as f64) * dt;
                    let phi = (p as f64 + (j as f64 + 0.5) / sub as f64) * dp;
                    let w = [(theta.sin() * phi.cos()) as f32, (theta.sin() * phi.sin()) as f32, theta.cos() as f32];
                    let v = pdf(w);
                    zeros += (v == 0.0) as usize;
                    sum += v * theta.sin() * dt * dp / (sub * sub) as f64;
                }
            }
            (sum, zeros)
        };
        let mut live = vec![false; THETA_BINS * PHI_BINS];
        for t in 0..THETA_BINS {
            for p in 0..PHI_BINS {
                live[t * PHI_BINS + p] = cell(t, p, 4).1 < 16;
            }
        }
        for t in 0..THETA_BINS {
            for p in 0..PHI_BINS {
                let near = (t.saturating_sub(1)..=(t + 1).min(THETA_BINS - 1))
                    .any(|a| [p + PHI_BINS - 1, p, p + 1].iter().any(|b| live[a * PHI_BINS + b % PHI_BINS]));
                if near {
                    out[t * PHI_BINS + p] = cell(t, p, 32).0;
                }
            }
        }
        out
    }

    /// Writes observed and expected histograms (CSV) for a failed test; returns the file.
    pub fn dump(name: &str, observed: &[f64], expected: &[f64]) -> String {
        let dir = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("chi2");
        std::fs::create_dir_all(&dir).unwrap();
        let file = dir.join(format!("{}.csv", name.replace([' ', ',', '°', '/'], "_")));
        let mut s = String::from("bin,observed,expected\n");
        for (k, (o, e)) in observed.iter().zip(expected).enumerate() {
            s += &format!("{k},{o},{e}\n");
        }
        std::fs::write(&file, s).unwrap();
        file.display().to_string()
    }

    /// χ² test of observed bin counts (plus `other`, samples outside the binned density: delta or
    /// failed) against expected ones (plus `other_expected`); sparse cells (< 5) are pooled.
    /// Returns (χ², cells, p-value).
    pub fn test(observed: &[f64], expected: &[f64], other: f64, other_expected: f64) -> (f64, f64, f64) {
        let (mut chi2, mut cells) = (0.0f64, 0.0f64);
        let (mut po, mut pe) = (other, other_expected);
        for (o, e) in observed.iter().zip(expected) {
            if *e < 5.0 {
                po += o;
                pe += e;
            } else {
                chi2 += (o - e) * (o - e) / e;
                cells += 1.0;
            }
        }
        if pe >= 5.0 {
            chi2 += (po - pe) * (po - pe) / pe;
            cells += 1.0;
        } else if po > 20.0 {
            return (f64::INFINITY, cells, 0.0);
        }
        (chi2, cells, chi2_sf(chi2, (cells - 1.0).max(1.0)))
    }
}

/// Every compute stage's WGSL as the renderer composes it, for both feature variants (every
/// feature module, and every `_none` stand-in): (label, source).
pub fn stage_sources() -> Vec<(String, String)> {
    use duality::gpu::shader;
    use duality::render::{aov_modules, stage_modules};
    let pt = ["generate", "intersect", "shade", "advance", "shadow", "accumulate", "megakernel"];
    let bidir = [
        "generate_light", "intersect", "shade_light", "advance", "connect", "cache_light_vertices", "index_light_vertices", "grid_count", "grid_scan", "grid_scatter", "grid_sort", "generate_camera", "shade_camera", "intersect_shade_camera", "splat",
        "megakernel_light", "megakernel_camera",
    ];
    let mut out = Vec::new();
    for (normals, environment, textures, normal_map, alpha, merges) in [
        ("normals", "environment", "textures", "normal_map", "alpha", true),
        ("normals_none", "environment_none", "textures_none", "normal_map_none", "alpha_none", false),
    ] {
        let features = [normals, environment, textures, normal_map, alpha];
        for (bidirectional, stages) in [(false, &pt[..]), (true, &bidir[..])] {
            for stage in stages {
                if stage.starts_with("grid_") && !merges {
                    continue; // the merge grid's stages exist only with merging
                }
                // With the control bindings, whether the stage uses them or not: a superset.
                let mut mods = stage_modules(bidirectional, merges, true, &features);
                let path = format!("stages/{stage}");
                mods.push(&path);
                out.push((format!("{stage} (bidirectional {bidirectional}, {normals})"), shader::compose(&mods)));
            }
        }
        out.push((format!("aov ({normals})"), shader::compose(&aov_modules(&features))));
    }
    out
}
