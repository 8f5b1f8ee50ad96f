//! Error metrics, shared by `converge`, `reference` and the tests. relMSE follows Rousselle et
//! al. (and pbrt's `imgtool diff`): mean over pixels and channels of (x − r)² / (r² + ε).

use glam::Vec3;

/// ε of relMSE: keeps black reference pixels from dominating.
pub const REL_MSE_EPSILON: f64 = 1e-2;

#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Errors {
    pub rel_mse: f64,
    pub rmse: f64,
    pub mae: f64,
    /// Σ image / Σ reference per channel: 1 when unbiased (a bias check, not a noise measure).
    pub mean_ratio: [f64; 3],
}

pub fn rel_mse(image: &[Vec3], reference: &[Vec3]) -> f64 {
    mean_over(image, reference, |x, r| (x - r) * (x - r) / (r * r + REL_MSE_EPSILON))
}

pub fn rmse(image: &[Vec3], reference: &[Vec3]) -> f64 {
    mean_over(image, reference, |x, r| (x - r) * (x - r)).sqrt()
}

pub fn mae(image: &[Vec3], reference: &[Vec3]) -> f64 {
    mean_over(image, reference, |x, r| (x - r).abs())
}

pub fn mean_ratio(image: &[Vec3], reference: &[Vec3]) -> [f64; 3] {
    let mut out = [0.0; 3];
    for (c, o) in out.iter_mut().enumerate() {
        let a: f64 = image.iter().map(|p| p[c] as f64).sum();
        let b: f64 = reference.iter().map(|p| p[c] as f64).sum();
        *o = if b > 0.0 { a / b } else if a == 0.0 { 1.0 } else { f64::INFINITY };
    }
    out
}

pub fn errors(image: &[Vec3], reference: &[Vec3]) -> Errors {
    Errors { rel_mse: rel_mse(image, reference), rmse: rmse(image, reference), mae: mae(image, reference), mean_ratio: mean_ratio(image, reference) }
}

/// Reference-free estimate of the relMSE of the average of two independent half renders a, b:
/// E[(a − b)²] = 4 Var[(a + b)/2], so each pixel's variance is (a − b)²/4, relative to ((a+b)/2)².
pub fn two_half_rel_mse(a: &[Vec3], b: &[Vec3]) -> f64 {
    mean_over(a, b, |x, y| {
        let m = 0.5 * (x + y);
        0.25 * (x - y) * (x - y) / (m * m + REL_MSE_EPSILON)
    })
}

fn mean_over(a: &[Vec3], b: &[Vec3], f: impl Fn(f64, f64) -> f64) -> f64 {
    assert_eq!(a.len(), b.len(), "images of different sizes");
    if a.is_empty() {
        return 0.0;
    }
    let mut sum = 0.0;
    for (x, y) in a.iter().zip(b) {
        for c in 0..3 {
            sum += f(x[c] as f64, y[c] as f64);
        }
    }
    sum / (3 * a.len()) as f64
}

/// Least-squares slope of log(y) against log(x) (points with x, y > 0).
pub fn log_log_slope(points: &[(f64, f64)]) -> f64 {
    let p: Vec<(f64, f64)> = points.iter().filter(|(x, y)| *x > 0.0 && *y > 0.0).map(|(x, y)| (x.ln(), y.ln())).collect();
    let n = p.len() as f64;
    let (mx, my) = (p.iter().map(|v| v.0).sum::<f64>() / n, p.iter().map(|v| v.1).sum::<f64>() / n);
    let sxy: f64 = p.iter().map(|(x, y)| (x - mx) * (y - my)).sum();
    let sxx: f64 = p.iter().map(|(x, _)| (x - mx) * (x - mx)).sum();
    if sxx > 0.0 {
        sxy / sxx
    } else {
        f64::NAN
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn known_answers() {
        let r = vec![Vec3::new(1.0, 2.0, 0.0), Vec3::new(0.5, 0.5, 0.5)];
        let x = vec![Vec3::new(1.5, 2.0, 0.1), Vec3::new(0.5, 0.0, 0.5)];
        // Per channel errors: 0.5, 0, 0.1, 0, −0.5, 0.
        assert!((mae(&x, &r) - 1.1 / 6.0).abs() < 1e-9);
        assert!((rmse(&x, &r) - (0.51f64 / 6.0).sqrt()).abs() < 1e-7);
        let want = (0.25 / 1.01 + 0.0 + 0.01 / 0.01 + 0.0 + 0.25 / 0.26 + 0.0) / 6.0;
        assert!((rel_mse(&x, &r) - want).abs() < 1e-6, "{} vs {want}", rel_mse(&x, &r));
        let ratio = mean_ratio(&x, &r);
        assert!((ratio[0] - 2.0 / 1.5).abs() < 1e-6 && (ratio[1] - 2.0 / 2.5).abs() < 1e-6);
        assert_eq!(errors(&r, &r).rel_mse, 0.0);
    }

    #[test]
    fn two_halves_estimate_the_error_of_their_mean() {
        // Halves at ±d around a constant c: their mean is exact, estimate = d² / (c² + ε).
        let a = vec![Vec3::splat(1.2); 4];
        let b = vec![Vec3::splat(0.8); 4];
        assert!((two_half_rel_mse(&a, &b) - 0.04 / 1.01).abs() < 1e-6);
    }

    #[test]
    fn slopes() {
        let pts: Vec<(f64, f64)> = (1..10).map(|i| (i as f64, 3.0 / i as f64)).collect();
        assert!((log_log_slope(&pts) + 1.0).abs() < 1e-9);
    }
}
