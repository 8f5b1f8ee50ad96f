//! Hard cases stay finite in all three integrators: a light touching a wall, point lights on a
//! surface and in a corner (r → 0, G → ∞), connections grazing a surface, a camera in a corner.

mod common;

use duality::render::{Integrator, RenderSettings};
use duality::scene::{Camera, PointLight, Scene};
use glam::Vec3;

fn all_integrators_finite(scene: &Scene, what: &str) {
    let gpu = common::gpu();
    for integrator in [Integrator::Pt, Integrator::Lt, Integrator::Bdpt] {
        let s = RenderSettings { width: 20, height: 16, integrator, max_depth: 5, seed: 9, ..Default::default() };
        let (film, stats) = common::render(&gpu, scene, s, 32);
        assert_eq!(film.count_nonfinite(), 0, "{what}, {integrator}: NaN/Inf on the film");
        assert_eq!(stats.nonfinite_samples, 0, "{what}, {integrator}: non-finite samples");
        assert_eq!(stats.overflows, 0, "{what}, {integrator}: overflow");
        assert!(film.mean().iter().any(|p| p.max_element() > 0.0), "{what}, {integrator}: black image");
    }
}

#[test]
fn light_touching_a_wall() {
    all_integrators_finite(&common::load("scenes/light-on-wall/light-on-wall.gltf"), "light on wall");
}

#[test]
fn point_light_on_the_floor_and_in_a_corner() {
    let mut scene = common::cornell_box();
    scene.point_lights.push(PointLight { position: Vec3::new(0.05, 0.0, 0.1), intensity: Vec3::splat(0.2) });
    scene.point_lights.push(PointLight { position: Vec3::new(-0.275, 0.0, -0.275), intensity: Vec3::splat(0.2) });
    scene.point_lights.push(PointLight { position: Vec3::new(0.275, 0.55, -0.275), intensity: Vec3::splat(0.2) });
    all_integrators_finite(&scene, "point lights on surfaces");
}

#[test]
fn grazing_camera_on_the_floor() {
    let mut scene = common::cornell_box();
    // The camera a hair above the floor, looking along it: every primary hit grazes.
    scene.cameras = vec![Camera::look_at(Vec3::new(0.0, 1e-4, 0.27), Vec3::new(0.0, 1e-4, -0.27), Vec3::Y, 60f32.to_radians())];
    all_integrators_finite(&scene, "grazing camera");
}

#[test]
fn camera_in_a_corner() {
    let mut scene = common::cornell_box();
    let corner = Vec3::new(-0.2749, 0.0001, -0.2749);
    scene.cameras = vec![Camera::look_at(corner, Vec3::new(0.2, 0.3, 0.2), Vec3::Y, 80f32.to_radians())];
    all_integrators_finite(&scene, "camera in a corner");
}
