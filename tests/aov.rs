//! First-hit buffers (`--aov`): the albedo, normal and depth of the camera rays' first hits,
//! box-filtered like the image; the same for every integrator (they follow the camera samples,
//! not the integrator); written as layers of the render's EXR.

mod common;

use duality::bvh::Ray;
use duality::film::exr_io::read_exr_file;
use duality::render::{Integrator, RenderSettings, Renderer};
use glam::Vec3;

fn aovs(integrator: Integrator) -> [Vec<Vec3>; 3] {
    let gpu = common::gpu();
    let scene = common::cornell_box();
    let s = RenderSettings { width: 33, height: 33, integrator, max_depth: 4, aovs: true, seed: 2, ..Default::default() };
    let mut r = Renderer::new(&gpu, &scene, s).unwrap();
    r.render_samples(16);
    r.wait().unwrap();
    r.aov_images().unwrap().expect("aovs on")
}

#[test]
fn first_hit_buffers_hold_albedo_normal_and_depth() {
    let [albedo, normal, depth] = aovs(Integrator::Pt);
    let scene = common::cornell_box();
    // The centre pixel's samples all land on one flat white face (of the tall box): its albedo,
    // its normal turned to the camera, its distance (the CPU BVH's along the central ray).
    let c = 16 * 33 + 16;
    assert!((albedo[c] - Vec3::new(0.725, 0.71, 0.68)).abs().max_element() < 1e-5, "centre albedo {}", albedo[c]);
    let cam = scene.camera(None).unwrap();
    let tris: Vec<_> = scene.triangles.iter().map(|t| t.p).collect();
    let bvh = duality::bvh::build(&tris);
    let hit = bvh.closest_hit(&tris, &Ray { o: cam.position, d: cam.forward, t_max: f32::MAX }).unwrap();
    let [p0, p1, p2] = tris[bvh.order[hit.tri as usize] as usize];
    let mut ng = (p1 - p0).cross(p2 - p0).normalize();
    if ng.dot(cam.forward) > 0.0 {
        ng = -ng;
    }
    assert!(normal[c].dot(ng) > 0.9999, "centre normal {} vs the face's {ng}", normal[c]);
    // Samples spread over the pixel (1/33 of the view): depth within a few per mille.
    assert!((depth[c].x - hit.t).abs() < 5e-3 * hit.t, "centre depth {} vs {}", depth[c].x, hit.t);
    // Somewhere the red and green walls show their own albedo.
    let near = |a: Vec3, b: Vec3| (a - b).abs().max_element() < 1e-5;
    assert!(albedo.iter().any(|a| near(*a, Vec3::new(0.63, 0.065, 0.05))), "no pixel sees the red wall");
    assert!(albedo.iter().any(|a| near(*a, Vec3::new(0.14, 0.45, 0.091))), "no pixel sees the green wall");
    assert!(normal.iter().all(|n| n.is_finite() && n.length() <= 1.0 + 1e-4));
}

#[test]
fn first_hit_buffers_do_not_depend_on_the_integrator() {
    let bits = |v: &[Vec3]| v.iter().flat_map(|p| p.to_array()).map(f32::to_bits).collect::<Vec<_>>();
    let pt = aovs(Integrator::Pt);
    let bdpt = aovs(Integrator::Bdpt);
    for k in 0..3 {
        assert!(bits(&pt[k]) == bits(&bdpt[k]), "aov {k} differs between PT and BDPT");
    }
}

#[test]
fn aov_layers_are_written_to_the_exr() {
    let dir = std::env::temp_dir().join(format!("duality-aov-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("aov.exr");
    let r = std::process::Command::new(env!("CARGO_BIN_EXE_duality"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args(["render", "scenes/cornell-box/cornell-box.gltf", "-o", out.to_str().unwrap(), "--width", "16", "--height", "16", "--spp", "2"])
        .args(["--aov", "albedo,normal,depth"])
        .output()
        .unwrap();
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let f = read_exr_file(&out).unwrap();
    let names: Vec<&str> = f.channels.keys().map(String::as_str).collect();
    assert_eq!(names, ["B", "G", "R", "albedo.B", "albedo.G", "albedo.R", "depth.Z", "normal.X", "normal.Y", "normal.Z"]);
    // A PNG cannot hold them: refused before rendering.
    let r = std::process::Command::new(env!("CARGO_BIN_EXE_duality"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args(["render", "scenes/cornell-box/cornell-box.gltf", "-o", dir.join("x.png").to_str().unwrap(), "--aov", "depth"])
        .output()
        .unwrap();
    assert_eq!(r.status.code(), Some(1));
}

#[test]
fn strategy_images_can_go_to_one_multi_layer_exr() {
    let dir = std::env::temp_dir().join(format!("duality-strategies-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("img.exr");
    let layers = dir.join("strategies.exr");
    let r = std::process::Command::new(env!("CARGO_BIN_EXE_duality"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args(["render", "scenes/cornell-box/cornell-box.gltf", "-o", out.to_str().unwrap(), "--width", "12", "--height", "12", "--spp", "4"])
        .args(["--integrator", "bdpt", "--max-depth", "2", "--strategies", layers.to_str().unwrap(), "--strategies-depth", "2"])
        .output()
        .unwrap();
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let f = read_exr_file(&layers).unwrap();
    // 2 + 3 + 4 strategies up to depth 2, weighted and unweighted, RGB, plus the image.
    assert_eq!(f.channels.len(), 3 + 9 * 2 * 3);
    assert!(f.channels.contains_key("s2_t1_weighted.R") && f.channels.contains_key("s0_t3_unweighted.B"));
    // The weighted layers sum to the image (max depth = strategy depth).
    let img = f.rgb(&layers).unwrap();
    for (i, p) in img.iter().enumerate() {
        let sum: f32 = f.channels.iter().filter(|(k, _)| k.ends_with("_weighted.R")).map(|(_, v)| v[i]).sum();
        assert!((sum - p.x).abs() <= 1e-4 * p.x.abs() + 1e-6, "pixel {i}: Σ weighted {sum} vs {}", p.x);
    }
}
