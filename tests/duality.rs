//! Duality: path tracing (radiance), light tracing (importance) and BDPT (both, MIS-combined)
//! estimate the same measurement. Per-block z-tests from the sample variance, Bonferroni-corrected.

mod common;

use duality::render::{Integrator, MisHeuristic, RenderSettings};

const SCENES: [&str; 4] = [
    "scenes/cornell-box/cornell-box.gltf",
    "scenes/point-box/point-box.gltf",
    "scenes/door-ajar/door-ajar.gltf",
    "scenes/light-on-wall/light-on-wall.gltf",
];

fn settings(integrator: Integrator, seed: u32) -> RenderSettings {
    RenderSettings { width: 24, height: 24, integrator, max_depth: 6, seed, ..Default::default() }
}

fn check_scene(path: &str, spp: [u32; 3]) {
    let gpu = common::gpu();
    let scene = common::load(path);
    let films: Vec<_> = [Integrator::Pt, Integrator::Lt, Integrator::Bdpt]
        .iter()
        .zip(spp)
        .enumerate()
        .map(|(i, (&int, n))| {
            let (f, s) = common::render(&gpu, &scene, settings(int, 17 + i as u32), n);
            common::assert_finite(&f, &s);
            assert_eq!(s.overflows, 0);
            f
        })
        .collect();
    // 3 pairs × 3 channels × (36 blocks + the whole image).
    let tests = 3.0 * 3.0 * 37.0;
    common::assert_same_measurement(&films[0], &films[1], 4, tests, &format!("{path}: PT vs LT"));
    common::assert_same_measurement(&films[0], &films[2], 4, tests, &format!("{path}: PT vs BDPT"));
    common::assert_same_measurement(&films[1], &films[2], 4, tests, &format!("{path}: LT vs BDPT"));
}

#[test]
fn cornell_box_pt_lt_bdpt_agree() {
    check_scene(SCENES[0], [512, 512, 256]);
}

#[test]
fn point_lit_box_pt_lt_bdpt_agree() {
    check_scene(SCENES[1], [512, 512, 256]);
}

#[test]
fn door_ajar_pt_lt_bdpt_agree() {
    check_scene(SCENES[2], [1024, 512, 128]);
}

#[test]
fn light_touching_wall_pt_lt_bdpt_agree() {
    check_scene(SCENES[3], [512, 512, 256]);
}

#[test]
fn power_heuristic_gives_the_same_image() {
    let gpu = common::gpu();
    let scene = common::load(SCENES[0]);
    let (a, _) = common::render(&gpu, &scene, settings(Integrator::Bdpt, 1), 256);
    let (b, s) = common::render(&gpu, &scene, RenderSettings { mis: MisHeuristic::Power, ..settings(Integrator::Bdpt, 2) }, 256);
    common::assert_finite(&b, &s);
    common::assert_same_measurement(&a, &b, 4, 3.0 * 37.0, "BDPT balance vs power");
}
