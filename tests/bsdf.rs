//! Shader-level tests of every BSDF (shaders/bsdf.wgsl through the bsdf_probe kernel):
//! χ² goodness of fit of sampling against pdf (pbrt's 80×160 bins, sparse cells merged,
//! α = 0.01 Bonferroni-corrected over all cases, histograms written on failure), sample/pdf/eval
//! consistency, pdfs integrating to the sampled mass, white-furnace albedo ≤ 1, reciprocity,
//! the η² rule in both transport modes, and finiteness in the hard cases.

mod common;

use duality::gpu::layout::{self, BsdfQuery, BsdfResult};
use duality::render::scene_gpu_material as gpu_material;
use duality::render::trace::bsdf_queries;
use duality::scene::Material;
use glam::Vec3;
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;

use common::chi2::{bin_of, PHI_BINS, THETA_BINS};
const SAMPLES: usize = 1 << 20;

fn dir(theta_deg: f64) -> Vec3 {
    let t = theta_deg.to_radians();
    Vec3::new(t.sin() as f32, 0.0, t.cos() as f32)
}

fn query(wo: Vec3, n: Vec3, u: [f32; 3], wi: Vec3, mode: u32, importance: bool) -> BsdfQuery {
    BsdfQuery { wo: wo.into(), mode, wi: wi.into(), importance: importance as u32, u, ng: n.into(), ns: n.into(), ..Default::default() }
}

struct Case {
    name: String,
    material: layout::Material,
    wo: Vec3,
    n: Vec3,
}

fn cases() -> Vec<Case> {
    let mut mats: Vec<(String, Material, Vec3)> = vec![
        ("lambertian".into(), Material::lambertian("l", Vec3::splat(0.8)), Vec3::Z),
        ("plastic r0".into(), Material::plastic("p", Vec3::splat(0.5), 0.0), Vec3::Z),
    ];
    for r in [0.3f32, 0.6, 1.0] {
        mats.push((format!("metal r{r}"), Material::metal("m", Vec3::ONE, r), Vec3::Z));
        mats.push((format!("plastic r{r}"), Material::plastic("p", Vec3::new(0.5, 0.3, 0.2), r), Vec3::Z));
    }
    for r in [0.3f32, 0.7] {
        mats.push((format!("glass r{r} outside"), Material::glass("g", 1.5, r, false), Vec3::Z));
        mats.push((format!("glass r{r} inside"), Material::glass("g", 1.5, r, false), -Vec3::Z));
        mats.push((format!("thin r{r}"), Material::glass("t", 1.5, r, true), Vec3::Z));
        // glTF's transmission mix: glass with weight t (1 − metallic), metal/dielectric else.
        let mix = Material { transmission: 0.5, base_color: Vec3::new(0.8, 0.6, 0.4), ..Material::glass("mix", 1.5, r, false) };
        mats.push((format!("transmission 0.5 r{r}"), mix.clone(), Vec3::Z));
        mats.push((format!("transmission 0.5 r{r} inside"), mix, -Vec3::Z));
        mats.push((format!("thin transmission 0.7 metallic 0.4 r{r}"), Material { transmission: 0.7, metallic: 0.4, ..Material::glass("mix", 1.5, r, true) }, Vec3::Z));
    }
    // (Base 0.5 as "plastic r0": with a smooth specular layer glTF's fresnel_mix weighs the
    // diffuse base by 1 − F(v·h), not 1 − F(v·n), so a bright base exceeds albedo 1 at grazing
    // angles, mix or not: 0.8 gives 1.18 at 80°.)
    mats.push(("smooth transmission 0.5".into(), Material { transmission: 0.5, base_color: Vec3::splat(0.5), ..Material::glass("mix", 1.5, 0.0, false) }, Vec3::Z));
    let mut out = Vec::new();
    for (name, m, n) in mats {
        for theta in [10.0, 45.0, 80.0] {
            // Inside a solid the ray arrives on the back side of the normal.
            let wo = if n.z < 0.0 { dir(theta) } else { dir(theta) };
            out.push(Case { name: format!("{name}, θo {theta}°"), material: gpu_material(&m), wo, n });
        }
    }
    out
}

fn sample_all(gpu: &duality::gpu::Gpu, c: &Case, importance: bool, seed: u64) -> Vec<BsdfResult> {
    let mut rng = Pcg64::seed_from_u64(seed);
    let q: Vec<BsdfQuery> =
        (0..SAMPLES).map(|_| query(c.wo, c.n, [rng.random(), rng.random(), rng.random()], Vec3::ZERO, 0, importance)).collect();
    bsdf_queries(gpu, &c.material, &q).unwrap()
}

/// ∫ pdf over each bin (4×4 midpoints per bin, sin θ dθ dφ), through the GPU's pdf().
fn expected_mass(gpu: &duality::gpu::Gpu, c: &Case) -> Vec<f64> {
    let cells = common::chi2::subcells();
    let q: Vec<BsdfQuery> = cells.iter().map(|(w, _, _)| query(c.wo, c.n, [0.0; 3], Vec3::from(*w), 1, false)).collect();
    let r = bsdf_queries(gpu, &c.material, &q).unwrap();
    let mut mass = vec![0.0; THETA_BINS * PHI_BINS];
    for ((_, dw, bin), res) in cells.iter().zip(&r) {
        mass[*bin] += res.pdf_eval as f64 * dw;
    }
    mass
}

#[test]
fn sampling_matches_pdf_chi_square() {
    let gpu = common::gpu();
    let cases = cases();
    let alpha = 0.01 / cases.len() as f64;
    let mut failures = Vec::new();
    for (k, c) in cases.iter().enumerate() {
        let res = sample_all(&gpu, c, false, 100 + k as u64);
        let mut observed = vec![0.0; THETA_BINS * PHI_BINS];
        let mut other = 0.0f64;
        let mut inconsistent = 0usize;
        for r in &res {
            if r.flags & 1 == 1 && r.flags & 2 == 0 {
                observed[bin_of(r.wi)] += 1.0;
                // The pdf sample() reports is pdf() at its wi, and weight = f / pdf.
                let rel = (r.pdf - r.pdf_eval).abs() / r.pdf.max(1e-12f32);
                let w = Vec3::from(r.weight);
                let fw = Vec3::from(r.f) / r.pdf_eval.max(1e-30);
                if rel > 1e-3 || (w - fw).abs().max_element() > 1e-3 * w.max_element().max(1e-3f32) {
                    inconsistent += 1;
                }
            } else {
                other += 1.0;
            }
        }
        assert!(inconsistent <= SAMPLES / 1000, "{}: {inconsistent} samples whose pdf or weight disagree with pdf()/eval()", c.name);
        let mass = expected_mass(&gpu, c);
        let total: f64 = mass.iter().sum();
        assert!(total <= 1.0 + 2e-2, "{}: pdf integrates to {total}", c.name);
        let expected: Vec<f64> = mass.iter().map(|m| m * SAMPLES as f64).collect();
        // Sparse cells (expected < 5) pooled; the delta/failed samples are one more cell.
        let (chi2, cells, p) = common::chi2::test(&observed, &expected, other, (SAMPLES as f64 - total * SAMPLES as f64).max(0.0f64));
        if p < alpha {
            let file = common::chi2::dump(&c.name, &observed, &expected);
            failures.push(format!("{}: χ² = {chi2:.1} on {cells} cells, p = {p:.2e} < {alpha:.1e} (histograms: {file})", c.name));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn albedo_at_most_one_in_both_modes() {
    let gpu = common::gpu();
    for (k, c) in cases().iter().enumerate() {
        for importance in [false, true] {
            let res = sample_all(&gpu, c, importance, 7000 + k as u64);
            let n = res.len() as f64;
            let mut sum = [0.0f64; 3];
            let mut sq = [0.0f64; 3];
            for r in res.iter().filter(|r| r.flags & 1 == 1) {
                for ch in 0..3 {
                    sum[ch] += r.weight[ch] as f64;
                    sq[ch] += (r.weight[ch] as f64).powi(2);
                }
            }
            for ch in 0..3 {
                let mean = sum[ch] / n;
                let se = ((sq[ch] / n - mean * mean) / n).max(0.0).sqrt();
                // Radiance through a refraction is scaled by 1/η² (≤ 1 entering, ≥ 1 leaving):
                // energy, not radiance, is conserved there, so those cases are held to η².
                let bound = if !importance && c.name.contains("inside") { 1.5f64 * 1.5 } else { 1.0 };
                assert!(mean <= bound + 4.0 * se + 1e-3, "{} ({}): albedo {mean:.4} > {bound}", c.name, if importance { "importance" } else { "radiance" });
                assert!(mean.is_finite());
            }
        }
    }
}

#[test]
fn reflection_is_reciprocal() {
    let gpu = common::gpu();
    let mut rng = Pcg64::seed_from_u64(5);
    let mats = [
        Material::metal("m", Vec3::new(0.9, 0.6, 0.3), 0.4),
        Material::plastic("p", Vec3::new(0.5, 0.3, 0.2), 0.5),
        Material::glass("g", 1.5, 0.5, false),
        Material::glass("t", 1.33, 0.5, true),
        Material::lambertian("l", Vec3::splat(0.7)),
    ];
    for m in &mats {
        let gm = gpu_material(m);
        let mut q = Vec::new();
        for _ in 0..2000 {
            let a = Vec3::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0), rng.random_range(0.05..1.0)).normalize();
            let b = Vec3::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0), rng.random_range(0.05..1.0)).normalize();
            q.push(query(a, Vec3::Z, [0.0; 3], b, 1, false));
            q.push(query(b, Vec3::Z, [0.0; 3], a, 1, false));
        }
        let r = bsdf_queries(&gpu, &gm, &q).unwrap();
        for pair in r.chunks(2).zip(q.chunks(2)) {
            let (res, qs) = pair;
            // eval returns f·cos_i: f(a→b) = eval/cos_b, f(b→a) = eval/cos_a.
            let fab = Vec3::from(res[0].f) / qs[0].wi[2];
            let fba = Vec3::from(res[1].f) / qs[1].wi[2];
            let tol = 1e-3 * fab.max_element().max(1e-4f32);
            assert!((fab - fba).abs().max_element() <= tol, "{}: f(a→b) {fab} ≠ f(b→a) {fba}", m.name);
        }
    }
}

#[test]
fn refraction_scales_radiance_by_eta_squared_and_importance_not() {
    let gpu = common::gpu();
    let m = gpu_material(&Material { base_color: Vec3::new(0.9, 0.8, 0.7), ..Material::glass("g", 1.5, 0.0, false) });
    let wo = dir(30.0);
    for (n, eta) in [(Vec3::Z, 1.5f32), (-Vec3::Z, 1.0 / 1.5)] {
        // u.x = 0.999 picks refraction (F < 0.1 at 30°).
        let q = [query(wo, n, [0.999, 0.5, 0.5], Vec3::ZERO, 0, false), query(wo, n, [0.999, 0.5, 0.5], Vec3::ZERO, 0, true)];
        let r = bsdf_queries(&gpu, &m, &q).unwrap();
        assert!(r.iter().all(|r| r.flags == 3), "refraction not sampled as a delta: {r:?}");
        assert!(Vec3::from(r[0].wi).z < 0.0, "refracted direction on the wrong side");
        let rad = Vec3::from(r[0].weight);
        let imp = Vec3::from(r[1].weight);
        assert!((imp - Vec3::new(0.9, 0.8, 0.7)).abs().max_element() < 1e-5, "importance weight {imp}");
        assert!((rad - imp / (eta * eta)).abs().max_element() < 1e-5, "radiance weight {rad}, η = {eta}");
        // Snell: sin θt = sin θi / η.
        let st = Vec3::from(r[0].wi).truncate().length();
        assert!((st - 0.5 / eta).abs() < 1e-5, "sin θt {st} vs {}", 0.5 / eta);
    }
}

#[test]
fn hard_cases_stay_finite() {
    let gpu = common::gpu();
    let mut rng = Pcg64::seed_from_u64(9);
    let mats = [
        Material::glass("index matched", 1.0, 0.0, false),
        Material::glass("index matched rough", 1.0, 0.5, false),
        Material::glass("smooth", 1.5, 0.0, false),
        Material::glass("rough 1", 1.5, 1.0, false),
        Material::glass("thin smooth", 1.5, 0.0, true),
        Material::glass("thin rough", 1.5, 1.0, true),
        Material::metal("mirror", Vec3::ONE, 0.0),
        Material::metal("rough 1", Vec3::ONE, 1.0),
        Material::plastic("plastic 0", Vec3::splat(0.5), 0.0),
        Material::plastic("plastic 1", Vec3::splat(0.5), 1.0),
    ];
    let tilted = Vec3::new(0.8, 0.0, 0.6).normalize(); // shading normal 53° from the geometric one
    for m in &mats {
        let gm = gpu_material(m);
        let mut q = Vec::new();
        for &z in &[1e-7f32, 1e-3, 0.2, 1.0] {
            let wo = Vec3::new((1.0 - z * z).sqrt(), 0.0, z);
            for n in [Vec3::Z, -Vec3::Z] {
                for ns in [n, if n.z > 0.0 { tilted } else { -tilted }] {
                    for importance in [false, true] {
                        for _ in 0..64 {
                            let u = [rng.random(), rng.random(), rng.random()];
                            let mut s = query(wo, n, u, Vec3::ZERO, 0, importance);
                            s.ns = ns.into();
                            q.push(s);
                            let wi = Vec3::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0)).normalize();
                            let mut e = query(wo, n, u, wi, 1, importance);
                            e.ns = ns.into();
                            q.push(e);
                        }
                    }
                }
            }
        }
        for r in bsdf_queries(&gpu, &gm, &q).unwrap() {
            let all = [r.wi.as_slice(), r.weight.as_slice(), r.f.as_slice(), &[r.pdf, r.pdf_eval]].concat();
            assert!(all.iter().all(|x| x.is_finite()), "{}: non-finite BSDF output {r:?}", m.name);
            assert!(r.pdf >= 0.0 && r.pdf_eval >= 0.0 && r.weight.iter().all(|w| *w >= 0.0), "{}: negative {r:?}", m.name);
        }
    }
}
