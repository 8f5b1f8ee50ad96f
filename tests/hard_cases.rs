//! Hard cases stay stable: the same image (within noise) at every scale, far from the origin and
//! at every brightness, for PT, LT and BDPT, by the per-block z-tests of the duality tests
//! (Bonferroni-corrected). Each transformed scene is compared with the base scene rendered by the
//! same integrator and seed count; fails for Russian roulette on absolute light-subpath
//! throughput (LT 6 %, BDPT 2 % too dark at 10⁻⁴ m).

mod common;

use duality::render::{Integrator, RenderSettings};
use duality::scene::Scene;

/// The scene file under a new root node x → s·x + t (punctual intensities × s², so irradiance
/// stays), written beside a copy of its buffer: what a user's scaled or geo-referenced export is.
fn transformed(base_path: &str, s: f64, t: [f64; 3]) -> Scene {
    let src = common::repo_path(base_path);
    let dir = std::env::temp_dir().join(format!("duality-hard-{}-{}", std::process::id(), s.log10() as i32 * 100 + t[0].log10().max(0.0) as i32));
    std::fs::create_dir_all(&dir).unwrap();
    let mut g: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&src).unwrap()).unwrap();
    for b in g["buffers"].as_array().unwrap() {
        let uri = b["uri"].as_str().unwrap();
        std::fs::copy(src.parent().unwrap().join(uri), dir.join(uri)).unwrap();
    }
    let n = g["nodes"].as_array().unwrap().len();
    let roots = g["scenes"][0]["nodes"].clone();
    g["nodes"].as_array_mut().unwrap().push(serde_json::json!({"name": "root", "scale": [s, s, s], "translation": t, "children": roots}));
    g["scenes"][0]["nodes"] = serde_json::json!([n]);
    if let Some(lights) = g.pointer_mut("/extensions/KHR_lights_punctual/lights").and_then(|l| l.as_array_mut()) {
        for l in lights {
            let i = l["intensity"].as_f64().unwrap_or(1.0);
            l["intensity"] = serde_json::json!(i * s * s);
        }
    }
    let out = dir.join(src.file_name().unwrap());
    std::fs::write(&out, serde_json::to_string(&g).unwrap()).unwrap();
    duality::scene::load_gltf(&out).unwrap()
}

fn brighter(base: &Scene, k: f32) -> Scene {
    let mut sc = base.clone();
    for m in &mut sc.materials {
        m.emission *= k;
    }
    for l in &mut sc.point_lights {
        l.intensity *= k;
    }
    sc
}

fn render(scene: &Scene, integrator: Integrator, spp: u32, seed: u32) -> duality::film::Film {
    let gpu = common::gpu();
    let s = RenderSettings { width: 24, height: 24, integrator, max_depth: 6, seed, ..Default::default() };
    let (f, st) = common::render(&gpu, scene, s, spp);
    common::assert_finite(&f, &st);
    assert_eq!(st.overflows, 0, "splat overflow");
    f
}

fn scaled_film(f: &duality::film::Film, k: f32) -> duality::film::Film {
    let mut g = f.clone();
    g.sum.iter_mut().for_each(|v| *v *= k);
    g.sum_sq.iter_mut().for_each(|v| *v *= k * k);
    g
}

fn check(base_path: &str, spp: [u32; 3]) {
    let base = common::load(base_path);
    let variants: Vec<(String, Scene, f32)> = vec![
        ("scaled by 1e-4".into(), transformed(base_path, 1e-4, [0.0; 3]), 1.0),
        ("scaled by 1e4".into(), transformed(base_path, 1e4, [0.0; 3]), 1.0),
        ("moved 1e4 m".into(), transformed(base_path, 1.0, [1e4, -3e3, 1e4]), 1.0),
        ("emission × 1e-6".into(), brighter(&base, 1e-6), 1e6),
        ("emission × 1e6".into(), brighter(&base, 1e6), 1e-6),
    ];
    let tests = 3.0 * 5.0 * 3.0 * 37.0;
    for (k, integrator) in [Integrator::Pt, Integrator::Lt, Integrator::Bdpt].into_iter().enumerate() {
        let reference = render(&base, integrator, spp[k], 100);
        for (i, (what, scene, undo)) in variants.iter().enumerate() {
            let f = scaled_film(&render(scene, integrator, spp[k], 200 + i as u32), *undo);
            common::assert_same_measurement(&reference, &f, 4, tests, &format!("{base_path}, {integrator}: {what}"));
        }
    }
}

#[test]
fn cornell_box_is_invariant_under_scale_translation_and_brightness() {
    check("scenes/cornell-box/cornell-box.gltf", [256, 256, 128]);
}

#[test]
fn point_lit_box_is_invariant_under_scale_translation_and_brightness() {
    check("scenes/point-box/point-box.gltf", [256, 256, 128]);
}
