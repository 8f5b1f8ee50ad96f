//! `RenderSettings::variance`: without it the film stages (accumulate, splat) leave the squared
//! sums at 0 and skip their loads and stores (shaders/types.wgsl `FILM_VARIANCE`); the sums, and
//! so the image, must be bitwise those of a render that keeps them, for every integrator, for a
//! batch of several passes and for batches that split a pass. The same stages keep the firefly
//! statistic (the largest pixel sample), checked here against the film.

mod common;

use duality::render::{Integrator, RenderSettings};

fn bits(v: &[glam::Vec3]) -> Vec<u32> {
    v.iter().flat_map(|p| p.to_array()).map(f32::to_bits).collect()
}

#[test]
fn the_squared_sums_change_nothing_else() {
    let gpu = common::gpu();
    let scene = common::cornell_box();
    for integrator in [Integrator::Pt, Integrator::Lt, Integrator::Bdpt] {
        for batch_size in [None, Some(40 * 32 / 2 + 7)] {
            let s = RenderSettings { width: 40, height: 32, integrator, max_depth: 6, seed: 5, batch_size, strategy_depth: Some(1), ..Default::default() };
            let (with, ws) = common::render(&gpu, &scene, RenderSettings { variance: true, ..s.clone() }, 3);
            let (without, ns) = common::render(&gpu, &scene, RenderSettings { variance: false, ..s }, 3);
            let what = format!("{integrator}, batch {batch_size:?}");
            common::assert_finite(&with, &ws);
            common::assert_finite(&without, &ns);
            assert!(with.sum_sq.iter().any(|q| q.max_element() > 0.0), "{what}: no squared sums kept");
            assert!(bits(&with.sum) == bits(&without.sum), "{what}: the sums differ without the squared sums");
            assert!(without.sum_sq.iter().all(|q| *q == glam::Vec3::ZERO), "{what}: squared sums written without variance");
            assert_eq!(ws.max_sample.to_bits(), ns.max_sample.to_bits(), "{what}: the largest sample differs");
        }
    }
}

/// The firefly statistic (`Stats::max_sample`, shaders/largest_sample.wgsl) is the largest
/// channel of any pixel sample: at 1 spp each pixel's sum is its one sample, so the statistic
/// must be the largest channel on the film, bit for bit, for every integrator and with the
/// batch split over several dispatches. Fails if a lane's sample is dropped or compared the
/// wrong way (a statistic that only rises past the first workgroup's largest would be low).
#[test]
fn the_largest_sample_is_the_largest_pixel_sample() {
    let gpu = common::gpu();
    let scene = common::cornell_box();
    for integrator in [Integrator::Pt, Integrator::Lt, Integrator::Bdpt] {
        for batch_size in [None, Some(333)] {
            let s = RenderSettings { width: 40, height: 32, integrator, max_depth: 6, seed: 9, batch_size, ..Default::default() };
            let (film, stats) = common::render(&gpu, &scene, s, 1);
            common::assert_finite(&film, &stats);
            let largest = film.sum.iter().map(|p| p.max_element()).fold(0.0f32, f32::max);
            assert!(largest > 0.0, "{integrator}: a black film");
            assert_eq!(stats.max_sample.to_bits(), largest.to_bits(), "{integrator}, batch {batch_size:?}: largest sample {} against the film's {largest}", stats.max_sample);
        }
    }
}
