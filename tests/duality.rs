//! Duality: path tracing (radiance), light tracing (importance) and BDPT (both, MIS-combined)
//! estimate the same measurement. Per-block z-tests from the sample variance, Bonferroni-corrected.

mod common;

use duality::render::{Integrator, MisHeuristic, RenderSettings};

const SCENES: [&str; 5] = [
    "scenes/cornell-box/cornell-box.gltf",
    "scenes/point-box/point-box.gltf",
    "scenes/door-ajar/door-ajar.gltf",
    "scenes/light-on-wall/light-on-wall.gltf",
    "scenes/sun-courtyard/sun-courtyard.gltf",
];

fn settings(integrator: Integrator, seed: u32) -> RenderSettings {
    RenderSettings { width: 24, height: 24, integrator, max_depth: 6, seed, ..Default::default() }
}

fn check_scene(path: &str, spp: [u32; 3]) {
    check(common::load(path), path, spp)
}

fn check(scene: duality::scene::Scene, path: &str, spp: [u32; 3]) {
    let gpu = common::gpu();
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
fn directional_light_pt_lt_bdpt_agree() {
    check_scene(SCENES[4], [512, 512, 256]);
}

/// Shading normals: a smooth-shaded sphere (interpolated NORMALs far from the facets' normals at
/// this coarse tessellation). Importance transport needs Veach's adjoint correction to agree.
#[test]
fn shading_normals_pt_lt_bdpt_agree() {
    let mut scene = common::cornell_box();
    let white = scene.materials.iter().position(|m| m.name == "white").unwrap() as u32;
    scene.triangles.extend(duality::scene::mesh::icosphere(glam::Vec3::new(-0.15, 0.11, 0.17), 0.1, 0, white));
    assert!(scene.features().shading_normals);
    check(scene, "cornell box + smooth sphere", [512, 512, 256]);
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
