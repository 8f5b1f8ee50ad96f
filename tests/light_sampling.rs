//! χ² goodness of fit of light sampling (next-event estimation's sample_li) against its pdf,
//! through the renderer's own WGSL: area lights of different power plus a point light (its
//! delta mass one cell), and an importance-sampled environment map with a small sun.

mod common;

use common::chi2::{self, bin_of, PHI_BINS, THETA_BINS};
use duality::bvh::triangle;
use duality::gpu::layout::{LightQuery, StratifiedQuery, LIGHT_AREA, LIGHT_POINT};
use duality::render::{trace::{light_queries, stratified_queries}, SceneGpu};
use duality::scene::{mesh, Material, PointLight};
use glam::Vec3;
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;

const SAMPLES: usize = 1 << 20;
const ALPHA: f64 = 0.01 / 2.0; // two χ² tests in this file

fn sample(gpu: &duality::gpu::Gpu, sg: &SceneGpu, p: Vec3, seed: u64) -> Vec<duality::gpu::layout::LightResult> {
    let mut rng = Pcg64::seed_from_u64(seed);
    let q: Vec<LightQuery> = (0..SAMPLES)
        .map(|_| LightQuery { p: p.into(), mode: 0, u: [rng.random(), rng.random(), rng.random()], u_sel: rng.random(), ..Default::default() })
        .collect();
    light_queries(gpu, sg, &q).unwrap()
}

#[test]
fn area_and_point_light_sampling_matches_pdf() {
    let gpu = common::gpu();
    // Two emissive quads of different size and radiance, one point light; the reference point
    // sees them in disjoint directions.
    let mut tris = Vec::new();
    tris.extend(mesh::quad(Vec3::new(-0.5, 1.0, -0.2), Vec3::new(-0.5, 1.0, 0.3), Vec3::new(0.1, 1.0, 0.3), Vec3::new(0.1, 1.0, -0.2), 0));
    tris.extend(mesh::quad(Vec3::new(1.0, 0.2, -0.1), Vec3::new(1.0, 0.6, -0.1), Vec3::new(1.0, 0.6, 0.2), Vec3::new(1.0, 0.2, 0.2), 1));
    let mats = vec![
        Material::lambertian("a", Vec3::ZERO).emissive(Vec3::splat(4.0), true),
        Material::lambertian("b", Vec3::ZERO).emissive(Vec3::new(9.0, 3.0, 1.0), true),
    ];
    let scene = mesh::scene("lights", tris, mats, vec![PointLight { position: Vec3::new(-0.3, 0.4, 0.8), intensity: Vec3::splat(0.3) }], None);
    let sg = SceneGpu::new(&gpu, &scene).unwrap();
    let p = Vec3::new(0.05, 0.0, 0.02);
    let res = sample(&gpu, &sg, p, 3);
    let mut observed = vec![0.0; THETA_BINS * PHI_BINS];
    let mut delta = 0.0;
    for r in &res {
        if r.delta == 1 {
            delta += 1.0;
        } else if r.pdf > 0.0 {
            observed[bin_of(r.dir)] += 1.0;
        }
    }
    // The solid-angle pdf toward ω: Σ over light triangles the ray crosses of pmf · t² / (|cos| A).
    let point_pmf: f64 = sg.lights.iter().filter(|l| l.kind == LIGHT_POINT).map(|l| l.pmf as f64).sum();
    let pdf = |w: [f32; 3]| -> f64 {
        let d = Vec3::from(w);
        let mut pdf = 0.0;
        for l in sg.lights.iter().filter(|l| l.kind == LIGHT_AREA) {
            let [a, b, c] = scene.triangles[sg.bvh.order[l.tri as usize] as usize].p;
            if let Some((t, _, _)) = triangle::intersect(p, d, f32::INFINITY, a, b, c) {
                let n = (b - a).cross(c - a).normalize();
                pdf += l.pmf as f64 * (t * t) as f64 / (n.dot(d).abs() as f64 * l.area as f64);
            }
        }
        pdf
    };
    let expected: Vec<f64> = chi2::integrate_bins(pdf).iter().map(|m| m * SAMPLES as f64).collect();
    let (x2, cells, pv) = chi2::test(&observed, &expected, delta, point_pmf * SAMPLES as f64);
    assert!(cells > 20.0, "too few cells ({cells})");
    if pv < ALPHA {
        let file = chi2::dump("area and point lights", &observed, &expected);
        panic!("area/point light sampling: χ² = {x2:.1} on {cells} cells, p = {pv:.2e} (histograms: {file})");
    }
}

/// Binned in the map's own (u, v) (scene-semantics.md's mapping), 2 × 2 bins per texel: the
/// pdf there is piecewise constant, p_uv = pdf_ω · 2π² sin θ, so the expected counts are exact.
#[test]
fn environment_sampling_matches_pdf() {
    let gpu = common::gpu();
    let scene = common::load("scenes/sky-courtyard/sky-courtyard.gltf");
    let sg = SceneGpu::new(&gpu, &scene).unwrap();
    assert_eq!(sg.lights.len(), 1, "the sky is the only light");
    let (w, h) = (2 * sg.env_size.0 as usize, 2 * sg.env_size.1 as usize);
    let uv_of = |d: [f32; 3]| -> (f64, f64) {
        let u = 0.5 + (d[0] as f64).atan2(-(d[2] as f64)) / (2.0 * std::f64::consts::PI);
        (u.rem_euclid(1.0), (d[1] as f64).clamp(-1.0, 1.0).acos() / std::f64::consts::PI)
    };
    let bin = |(u, v): (f64, f64)| ((v * h as f64) as usize).min(h - 1) * w + ((u * w as f64) as usize).min(w - 1);
    let res = sample(&gpu, &sg, Vec3::new(0.0, 0.5, 0.0), 4);
    let mut observed = vec![0.0; w * h];
    let mut other = 0.0;
    for r in &res {
        if r.pdf > 0.0 {
            observed[bin(uv_of(r.dir))] += 1.0;
        } else {
            other += 1.0;
        }
    }
    // One pdf query at each bin's centre direction (constant over the bin in (u, v)).
    let pi = std::f64::consts::PI;
    let centres: Vec<(f64, f64)> = (0..h).flat_map(|y| (0..w).map(move |x| ((x as f64 + 0.5) / w as f64, (y as f64 + 0.5) / h as f64))).collect();
    let q: Vec<LightQuery> = centres
        .iter()
        .map(|&(u, v)| {
            let (theta, phi) = (v * pi, (u - 0.5) * 2.0 * pi);
            let d = [(theta.sin() * phi.sin()) as f32, theta.cos() as f32, -(theta.sin() * phi.cos()) as f32];
            LightQuery { mode: 1, dir: d, ..Default::default() }
        })
        .collect();
    let pdfs = light_queries(&gpu, &sg, &q).unwrap();
    let mut expected = vec![0.0; w * h];
    let mut total = 0.0;
    for (k, (r, &(_, v))) in pdfs.iter().zip(&centres).enumerate() {
        let mass = r.pdf as f64 * 2.0 * pi * pi * (v * pi).sin() / (w * h) as f64;
        expected[k] = mass * SAMPLES as f64;
        total += mass;
    }
    assert!((total - 1.0).abs() < 1e-3, "the environment pdf integrates to {total}");
    let (x2, n, pv) = chi2::test(&observed, &expected, other, (1.0 - total).max(0.0) * SAMPLES as f64);
    assert!(n > 1000.0, "too few cells ({n})");
    if pv < ALPHA {
        let file = chi2::dump("environment", &observed, &expected);
        panic!("environment sampling: χ² = {x2:.1} on {n} cells, p = {pv:.2e} (histograms: {file})");
    }
}

/// Z-order index of cell (x, y): x in the even bits, y in the odd ones (sampling.wgsl `morton2_axis`).
fn morton2(x: u32, y: u32) -> u32 {
    (0..16).map(|b| (((x >> b) & 1) << (2 * b)) | (((y >> b) & 1) << (2 * b + 1))).sum()
}

/// The light subpaths' stratified pairs (sampling.wgsl `stratified_2d`, start_light_path). Where a
/// sample's cell is read back, u and the jitters stay below 0.999: in f32, (l + u) / n · 2²⁰
/// and (cell + j) / 1024 may round up to the next cell for u or j within 2⁻¹² of 1 (in the
/// renderer too: a point moved by a cell, which the random shift keeps from biasing anything).
#[test]
fn stratified_pairs_are_stratified_and_uniform() {
    let gpu = common::gpu();
    let mut rng = Pcg64::seed_from_u64(31);
    let j = |rng: &mut Pcg64| [rng.random::<f32>() * 0.999, rng.random::<f32>() * 0.999];
    // A full cache group, unshifted: a jittered 64×64 grid, sample l in the l-th cell in Z-order.
    let n = 4096;
    let q: Vec<StratifiedQuery> = (0..n).map(|l| StratifiedQuery { l, n, u: rng.random::<f32>() * 0.999, j: j(&mut rng), ..Default::default() }).collect();
    let s = stratified_queries(&gpu, &q).unwrap();
    let mut seen = vec![false; n as usize];
    for (q, p) in q.iter().zip(&s) {
        assert!(p.iter().all(|&x| (0.0..1.0).contains(&x)), "sample {} of {n}: {p:?} outside [0,1)²", q.l);
        let (cx, cy) = ((p[0] * 64.0) as u32, (p[1] * 64.0) as u32);
        assert_eq!(morton2(cx, cy), q.l, "sample {}: {p:?} in the wrong cell", q.l);
        assert!(!std::mem::replace(&mut seen[q.l as usize], true));
    }
    // Groups of any size (the image's last one), unshifted: sample l's cell of the 1024² lies in
    // run l of the 2²⁰ cells' n runs of equal length (to within f32's rounding: one cell at
    // most), offset j inside it.
    for n in [1u32, 3, 1000, 4095] {
        let q: Vec<StratifiedQuery> =
            (0..4 * n).map(|k| StratifiedQuery { l: k % n, n, u: rng.random::<f32>() * 0.999, j: j(&mut rng), ..Default::default() }).collect();
        for (q, p) in q.iter().zip(&stratified_queries(&gpu, &q).unwrap()) {
            let (fx, fy) = (p[0] * 1024.0, p[1] * 1024.0);
            let m = morton2(fx as u32, fy as u32) as u64;
            let (lo, hi) = ((q.l as u64) << 20, ((q.l as u64 + 1) << 20) - 1);
            assert!((lo / n as u64).saturating_sub(1) <= m && m <= hi / n as u64 + 1, "sample {} of {n}: cell {m} outside its run", q.l);
            assert!((fx.fract() - q.j[0]).abs() < 1e-3 && (fy.fract() - q.j[1]).abs() < 1e-3, "sample {} of {n}: jitter lost", q.l);
        }
    }
    // Shifted at random (per block and pass in the renderer), any one sample is uniform on
    // [0,1)²: χ² over 16×16 bins, 2¹⁸ draws, p > 10⁻⁴.
    let (bins, draws) = (16usize, 1usize << 18);
    for l in [0u32, 7, 4095] {
        let q: Vec<StratifiedQuery> = (0..draws)
            .map(|_| StratifiedQuery { l, n: 4096, u: rng.random(), j: [rng.random(), rng.random()], shift: [rng.random(), rng.random()], ..Default::default() })
            .collect();
        let mut count = vec![0f64; bins * bins];
        for p in stratified_queries(&gpu, &q).unwrap() {
            assert!(p.iter().all(|&x| (0.0..1.0).contains(&x)), "shifted sample {l}: {p:?} outside [0,1)²");
            count[(p[1] * bins as f32) as usize * bins + (p[0] * bins as f32) as usize] += 1.0;
        }
        let e = draws as f64 / (bins * bins) as f64;
        let x2: f64 = count.iter().map(|c| (c - e) * (c - e) / e).sum();
        let p = chi2::chi2_sf(x2, (bins * bins - 1) as f64);
        assert!(p > 1e-4, "shifted sample {l}: χ² = {x2:.1}, p = {p:.2e}");
    }
}
