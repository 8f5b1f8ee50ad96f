//! Geometry over one storage binding: the per-triangle tables are data textures (8× lavapipe's
//! 128 MiB binding limit), so a scene of 3 M triangles (144 MiB of vertices) loads and renders
//! instead of being refused, and renders what its geometry says: a tessellated floor in the left
//! wall's colour over the white one gives the image of the box with that floor colour.

mod common;

use duality::render::{Integrator, RenderSettings};
use duality::scene::Triangle;
use glam::Vec3;

#[test]
fn three_million_triangles_render_past_the_storage_binding_limit() {
    let gpu = common::gpu();
    let box_scene = common::cornell_box();
    let is_floor = |t: &Triangle| t.p.iter().all(|p| p.y == 0.0);
    let (lo, hi) = box_scene.triangles.iter().filter(|t| is_floor(t)).flat_map(|t| t.p).fold((Vec3::INFINITY, Vec3::NEG_INFINITY), |(lo, hi), p| (lo.min(p), hi.max(p)));
    let wall = box_scene.triangles.iter().find(|t| t.p.iter().all(|p| p.x == lo.x)).expect("the Cornell box has a left wall").material;
    // Reference: the box with the left wall's material on its floor.
    let mut plain = box_scene.clone();
    for t in plain.triangles.iter_mut().filter(|t| is_floor(t)) {
        t.material = wall;
    }
    // The white floor kept, and 1e-4 above it the coloured one as 1225² quads = 3.0 M triangles.
    let floor = Triangle { material: wall, ..box_scene.triangles.iter().find(|t| is_floor(t)).unwrap().clone() };
    let n = 1225;
    let mut big = box_scene.clone();
    let at = |i: usize, j: usize| Vec3::new(lo.x + (hi.x - lo.x) * i as f32 / n as f32, 1e-4, lo.z + (hi.z - lo.z) * j as f32 / n as f32);
    for i in 0..n {
        for j in 0..n {
            let (a, b, c, d) = (at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1));
            // Counter-clockwise seen from above (+y), as the floor faces.
            big.triangles.push(Triangle { p: [a, d, c], ..floor.clone() });
            big.triangles.push(Triangle { p: [a, c, b], ..floor.clone() });
        }
    }
    assert!(big.triangles.len() * 48 > gpu.limits.max_storage_buffer_binding_size as usize, "the test scene must exceed one storage binding");
    let s = RenderSettings { width: 16, height: 16, integrator: Integrator::Pt, max_depth: 5, ..Default::default() };
    let (a, sa) = common::render(&gpu, &plain, s.clone(), 256);
    let (b, sb) = common::render(&gpu, &big, RenderSettings { seed: 1, ..s }, 256);
    common::assert_finite(&a, &sa);
    common::assert_finite(&b, &sb);
    for c in 0..3 {
        // The bottom rows, where the camera sees the floor.
        let (ma, ea) = common::mean_and_sigma(&a, c, |_, y| y >= 12);
        let (mb, eb) = common::mean_and_sigma(&b, c, |_, y| y >= 12);
        let z = (mb - ma) / (ea * ea + eb * eb).sqrt();
        assert!(z.abs() < 4.0, "channel {c}: floor rows {mb:.5} with the tessellated floor, {ma:.5} with the floor recoloured (z = {z:.2})");
    }
}
