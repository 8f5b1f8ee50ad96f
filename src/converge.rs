//! Convergence measurement: a render made progressively, its error measured at log-spaced
//! checkpoints against a reference (or, without one, by the two-half-buffer estimate), and the
//! time it took. The clock runs only while the GPU renders, not while errors are computed.

use crate::gpu::Gpu;
use crate::metrics::{self, Errors};
use crate::render::{RenderSettings, Renderer};
use crate::scene::Scene;
use anyhow::{bail, Result};
use glam::Vec3;
use std::time::Instant;

#[derive(Clone, Debug)]
pub struct Checkpoint {
    pub seconds: f64,
    pub spp: u32,
    pub errors: Errors,
}

#[derive(Clone, Debug)]
pub struct Series {
    pub label: String,
    pub checkpoints: Vec<Checkpoint>,
    /// The image at the last checkpoint.
    pub image: Vec<Vec3>,
}

pub struct Budget {
    pub seconds: f64,
    pub max_spp: u32,
}

/// Log-spaced sample counts: 1, 2, 3, 4, 6, 8, 11, 16, 23, 32, … (steps of √2).
pub fn checkpoints(max_spp: u32) -> Vec<u32> {
    let mut v = Vec::new();
    let mut x = 1.0f64;
    while (x.round() as u32) <= max_spp {
        let n = x.round() as u32;
        if v.last() != Some(&n) {
            v.push(n);
        }
        x *= std::f64::consts::SQRT_2;
    }
    v
}

/// Renders `settings` progressively until the budget is spent. With a reference, errors are
/// measured against it; without, two independent halves (seeds s and s + 1) give the
/// reference-free relMSE estimate (RMSE likewise, MAE not available: NaN).
pub fn converge(gpu: &Gpu, scene: &Scene, settings: &RenderSettings, reference: Option<&[Vec3]>, budget: &Budget, label: &str) -> Result<Series> {
    let pixels = (settings.width * settings.height) as usize;
    if let Some(r) = reference {
        if r.len() != pixels {
            bail!("the reference has {} pixels, the render {}×{} has {pixels}", r.len(), settings.width, settings.height);
        }
    }
    let halves = reference.is_none();
    let mut a = Renderer::new(gpu, scene, settings.clone())?;
    let mut b = if halves { Some(Renderer::new(gpu, scene, RenderSettings { seed: settings.seed.wrapping_add(1), ..settings.clone() })?) } else { None };
    // Warm-up: the driver may compile pipelines at their first dispatch; that is not rendering time.
    for r in std::iter::once(&mut a).chain(b.as_mut()) {
        r.render_samples(1);
        r.wait()?;
        r.clear();
    }
    let mut seconds = 0.0;
    let mut out = Vec::new();
    let mut image = Vec::new();
    for target in checkpoints(budget.max_spp) {
        let (ta, tb) = if halves { (target.div_ceil(2), target / 2) } else { (target, 0) };
        let t0 = Instant::now();
        if ta > a.samples {
            a.render_samples(ta - a.samples);
        }
        if let Some(b) = &mut b {
            if tb > b.samples {
                b.render_samples(tb - b.samples);
            }
            b.wait()?;
        }
        a.wait()?;
        seconds += t0.elapsed().as_secs_f64();
        let fa = a.film()?;
        let errors = match (&b, reference) {
            (_, Some(r)) => {
                image = fa.mean();
                metrics::errors(&image, r)
            }
            (Some(b), None) => {
                let fb = b.film()?;
                let (ma, mb) = (fa.mean(), fb.mean());
                if fb.spp == 0 {
                    image = ma;
                    out.push(Checkpoint { seconds, spp: target, errors: Errors { rel_mse: f64::NAN, rmse: f64::NAN, mae: f64::NAN, mean_ratio: [f64::NAN; 3] } });
                    continue;
                }
                let rel = metrics::two_half_rel_mse(&ma, &mb);
                let diff: Vec<Vec3> = ma.iter().zip(&mb).map(|(x, y)| 0.5 * (*x - *y)).collect();
                let rmse = metrics::rmse(&diff, &vec![Vec3::ZERO; diff.len()]);
                let ratio = metrics::mean_ratio(&ma, &mb);
                let (wa, wb) = (fa.spp as f32, fb.spp as f32);
                image = ma.iter().zip(&mb).map(|(x, y)| (*x * wa + *y * wb) / (wa + wb)).collect();
                Errors { rel_mse: rel, rmse, mae: f64::NAN, mean_ratio: ratio }
            }
            (None, None) => unreachable!(),
        };
        out.push(Checkpoint { seconds, spp: target, errors });
        if seconds >= budget.seconds {
            break;
        }
    }
    Ok(Series { label: label.to_string(), checkpoints: out, image })
}

/// Seconds at which relMSE first reaches `threshold` (log-log interpolation between checkpoints).
pub fn time_to_reach(series: &Series, threshold: f64) -> Option<f64> {
    let c = &series.checkpoints;
    for i in 0..c.len() {
        let e = c[i].errors.rel_mse;
        if e.is_finite() && e <= threshold {
            if i == 0 || !c[i - 1].errors.rel_mse.is_finite() {
                return Some(c[i].seconds);
            }
            let (t0, t1) = (c[i - 1].seconds.max(1e-9).ln(), c[i].seconds.max(1e-9).ln());
            let (e0, e1) = (c[i - 1].errors.rel_mse.ln(), e.ln());
            let f = if e1 != e0 { (threshold.ln() - e0) / (e1 - e0) } else { 1.0 };
            return Some((t0 + f.clamp(0.0, 1.0) * (t1 - t0)).exp());
        }
    }
    None
}

/// relMSE at time t, interpolated in log-log between checkpoints (the last value past the end).
pub fn error_at(series: &Series, t: f64) -> f64 {
    let c: Vec<&Checkpoint> = series.checkpoints.iter().filter(|c| c.errors.rel_mse.is_finite() && c.seconds > 0.0).collect();
    let Some(last) = c.last() else { return f64::NAN };
    if t >= last.seconds {
        return last.errors.rel_mse;
    }
    for w in c.windows(2) {
        if t <= w[1].seconds {
            let (t0, t1) = (w[0].seconds.ln(), w[1].seconds.ln());
            let f = if t1 > t0 { ((t.max(w[0].seconds)).ln() - t0) / (t1 - t0) } else { 1.0 };
            return (w[0].errors.rel_mse.ln() + f * (w[1].errors.rel_mse.ln() - w[0].errors.rel_mse.ln())).exp();
        }
    }
    c[0].errors.rel_mse
}
