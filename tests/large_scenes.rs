//! Geometry over one storage binding: the per-triangle tables are data textures (8× lavapipe's
//! 128 MiB binding limit), so a scene of 3 M triangles (144 MiB of vertices) loads and renders
//! instead of being refused, and renders what its geometry says: a tessellated floor in the left
//! wall's colour over the white one gives the image of the box with that floor colour.
//! Tables past one layer of a data texture are split across the layers of a 2D array texture.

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

/// Tables larger than one layer of a data texture are split across the layers of a 2D array
/// texture, up to the device's layer limit, instead of refused. Layers of one row (4096 texels)
/// split these scenes' tables (triangles, nodes, shading normals, tangents, texels); the images
/// must be bitwise those of one layer per table, for all three integrators.
#[test]
fn tables_split_across_layers_render_bitwise_the_same() {
    use duality::render::SceneGpu;
    let gpu = common::gpu();
    let bits = |f: &duality::film::Film| f.sum.iter().flat_map(|v| v.to_array()).map(f32::to_bits).collect::<Vec<_>>();
    // The textured box with its textures enlarged to 128² (nearest): 4 layers of texels.
    let mut textured = common::load("scenes/textured-box/textured-box.gltf");
    for t in textured.textures.iter_mut() {
        let (w, h) = (t.width as usize, t.height as usize);
        t.texels = (0..128 * 128).map(|i| t.texels[(i / 128) * h / 128 * w + (i % 128) * w / 128]).collect();
        (t.width, t.height) = (128, 128);
    }
    for (path, scene, integrator) in [
        ("cornell-spheres", common::load("scenes/cornell-spheres/cornell-spheres.gltf"), Integrator::Bdpt),
        ("glass-sphere-area", common::load("scenes/glass-sphere-area/glass-sphere-area.gltf"), Integrator::Lt),
        ("textured-box (128² textures)", textured, Integrator::Pt),
    ] {
        let split = SceneGpu::build(&gpu, &scene, false, Some(1)).unwrap();
        assert!(split.data_layers > 1, "{path}: one-row layers must split some table (got {} layer)", split.data_layers);
        assert_eq!(SceneGpu::build(&gpu, &scene, false, None).unwrap().data_layers, 1, "{path}: its tables fit one layer of the device's size");
        let s = RenderSettings { width: 24, height: 16, integrator, max_depth: 5, seed: 3, ..Default::default() };
        let (a, sa) = common::render(&gpu, &scene, s.clone(), 4);
        let (b, sb) = common::render(&gpu, &scene, RenderSettings { data_layer_rows: Some(1), ..s }, 4);
        common::assert_finite(&a, &sa);
        common::assert_finite(&b, &sb);
        assert!(a.sum.iter().any(|v| v.max_element() > 0.0), "{path}: the image is black");
        assert!(bits(&a) == bits(&b), "{path} ({integrator:?}): the image changed when its tables were split across layers");
    }
}

#[test]
fn data_layer_rows_must_be_a_power_of_two_within_the_device() {
    use duality::render::SceneGpu;
    let gpu = common::gpu();
    let scene = common::cornell_box();
    for bad in [0, 3, 1 << 30] {
        let err = SceneGpu::build(&gpu, &scene, false, Some(bad)).err().map(|e| format!("{e:#}"));
        assert!(err.as_deref().is_some_and(|e| e.contains("power of two")), "--data-layer-rows {bad}: {err:?}");
    }
}
