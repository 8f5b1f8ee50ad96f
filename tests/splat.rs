//! The fixed-point splat (shaders/splat.wgsl `splat_rgb`) through the renderer's own WGSL: exact
//! sums, the carry into the high word, unbiased dithering of values below the resolution, and
//! the counting of non-finite contributions and of channels beyond the range (the host refuses an
//! image with any: `Stats::overflows`), which no render can be made to hit.

mod common;

use duality::gpu::layout::{S_NONFINITE, S_OVERFLOW};
use duality::render::trace::splat_queries;

/// Slot `s`, channel `c` as one 64-bit count of units.
fn units(accum: &[u32], s: usize, c: usize) -> u64 {
    accum[6 * s + 2 * c] as u64 | (accum[6 * s + 2 * c + 1] as u64) << 32
}

#[test]
fn splats_add_exactly_dither_without_bias_and_count_what_they_refuse() {
    let gpu = common::gpu();
    let scale = (24f32).exp2(); // the splat scale of a scene whose radiance scale is 1
    let unit = 1.0 / scale;
    let mut q = vec![
        ([1.0, 0.25, 0.0], 0),          // 2^24 and 2^22 units, nothing for a zero channel
        ([f32::NAN, 1.0, 1.0], 1),      // non-finite: counted, nothing added
        ([1e30, 1.0, 2.0], 2),          // one channel beyond the range: counted, the others added
        ([3e30, f32::MAX, 1e25], 3),    // three channels beyond: three counted
        ([1024.0, 0.0, 0.0], 4),        // 2^34 units: the high word alone
        ([384.0, 0.0, 0.0], 6),         // 3 · 2^31 units, twice: the low word wraps, the carry
        ([384.0, 0.0, 0.0], 6),         //   goes into the high word
        ([1024.0, 2048.0, 4096.0], 7),  // three high words in one splat
        ([384.0, 384.0, 1e30], 8),      // two carries and one channel beyond the range, twice
        ([384.0, 384.0, 1e30], 8),
    ];
    // 1000 values of 0.2–0.4 units into one counter: each rounds to 0 or 1 with E = its value
    // (distinct values: the dither hashes the value, so equal ones round alike).
    let small = 1000;
    let x: Vec<f32> = (0..small).map(|k| (0.2 + 0.2 * k as f32 / small as f32) * unit).collect();
    q.extend(x.iter().map(|&v| ([v, 0.0, 0.0], 5)));
    let r = splat_queries(&gpu, 16, 1, scale, 9, &q).unwrap();
    let a = &r.accum;
    assert_eq!((units(a, 0, 0), units(a, 0, 1), units(a, 0, 2)), (1 << 24, 1 << 22, 0));
    assert!((0..3).all(|c| units(a, 1, c) == 0), "a non-finite splat added something");
    assert_eq!((units(a, 2, 0), units(a, 2, 1), units(a, 2, 2)), (0, 1 << 24, 1 << 25));
    assert!((0..3).all(|c| units(a, 3, c) == 0), "an overflowing channel added something");
    assert_eq!(units(a, 4, 0), 1 << 34);
    assert_eq!(units(a, 6, 0), 6 << 31);
    assert_eq!((units(a, 7, 0), units(a, 7, 1), units(a, 7, 2)), (1 << 34, 1 << 35, 1 << 36));
    assert_eq!((units(a, 8, 0), units(a, 8, 1), units(a, 8, 2)), (6 << 31, 6 << 31, 0));
    // A sum of Bernoulli(p_k), p_k the values in units: mean Σ p_k ≈ 300, standard deviation
    // √Σ p_k (1 − p_k) ≈ 14.4; 5 σ.
    let sum = units(a, 5, 0) as f64;
    let p: Vec<f64> = x.iter().map(|&v| (v * scale) as f64).collect();
    let (mean, sd) = (p.iter().sum::<f64>(), p.iter().map(|p| p * (1.0 - p)).sum::<f64>().sqrt());
    assert!((sum - mean).abs() < 5.0 * sd, "dithered sum {sum}, expected {mean} ± {sd:.1}");
    assert_eq!(r.stats[S_NONFINITE], 1, "non-finite splats counted");
    assert_eq!(r.stats[S_OVERFLOW], 6, "channels beyond the range counted");
}
