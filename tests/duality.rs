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
    RenderSettings { width: 24, height: 24, integrator, max_depth: 6, seed, camera: CAMERA.with(|c| c.borrow().clone()), ..Default::default() }
}

thread_local! {
    /// The camera the next renders of this thread use (None: the scene's first).
    static CAMERA: std::cell::RefCell<Option<String>> = const { std::cell::RefCell::new(None) };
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

#[test]
fn spot_light_pt_lt_bdpt_agree() {
    let scene = common::load("scenes/spot-box/spot-box.gltf");
    assert!(scene.features().spot_lights);
    check(scene, "spot-box", [512, 512, 256]);
}

/// Many lights: Veach's four spheres, 2112 emissive triangles of four sizes. Above 16 lights a
/// light subpath's selection is stratified instead of its first direction (light_path.wgsl
/// `STRATIFY_SELECTION`), a code path no other scene here takes. The plates are roughened to
/// 0.6: light tracing sees the small spheres in the sharp ones (roughness 0.05, 0.15) only
/// through rare huge samples (at 24², 32 768 spp, two seeds gave that band 0.101 and 0.070 of
/// PT's 0.089, largest samples 4·10⁵ and 2·10⁴ × the mean), too heavy-tailed for a z-test.
#[test]
fn many_lights_pt_lt_bdpt_agree() {
    let mut scene = common::load("scenes/veach-mis/veach-mis.gltf");
    scene.materials.iter_mut().filter(|m| m.name.starts_with("plate")).for_each(|m| m.roughness = m.roughness.max(0.6));
    assert!(scene.emissive_triangle_count() > duality::render::STRATIFY_SELECTION_LIGHTS);
    check(scene, "veach-mis", [512, 512, 256]);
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

fn compare(scene: &duality::scene::Scene, what: &str, block: u32, pairs: &[(Integrator, u32)]) {
    let gpu = common::gpu();
    let films: Vec<_> = pairs
        .iter()
        .enumerate()
        .map(|(i, &(int, n))| {
            let (f, s) = common::render(&gpu, scene, settings(int, 40 + i as u32), n);
            common::assert_finite(&f, &s);
            assert_eq!(s.overflows, 0);
            f
        })
        .collect();
    let blocks = (24 / block) * (24 / block) + 1;
    let tests = 3.0 * blocks as f64 * (pairs.len() * (pairs.len() - 1) / 2) as f64;
    for i in 0..films.len() {
        for j in i + 1..films.len() {
            common::assert_same_measurement(&films[i], &films[j], block, tests, &format!("{what}: {} vs {}", pairs[i].0, pairs[j].0));
        }
    }
}

/// Glossy and rough-transmissive materials (no delta lobe, so light tracing sees them too):
/// a rough metal, a rough glass and a glossy plastic sphere in the Cornell box.
#[test]
fn glossy_materials_pt_lt_bdpt_agree() {
    use duality::scene::{mesh, Material};
    use glam::Vec3;
    let mut scene = common::cornell_box();
    let base = scene.materials.len() as u32;
    scene.materials.push(Material::metal("rough gold", Vec3::new(1.0, 0.78, 0.34), 0.4));
    scene.materials.push(Material::glass("rough glass", 1.5, 0.4, false));
    scene.materials.push(Material::plastic("plastic", Vec3::new(0.2, 0.3, 0.7), 0.3));
    scene.triangles.extend(mesh::icosphere(Vec3::new(-0.15, 0.09, 0.17), 0.09, 2, base));
    scene.triangles.extend(mesh::icosphere(Vec3::new(0.13, 0.25, 0.12), 0.08, 2, base + 1));
    scene.triangles.extend(mesh::icosphere(Vec3::new(0.0, 0.42, -0.1), 0.07, 2, base + 2));
    assert!(scene.features().pbr && scene.features().dielectric);
    compare(&scene, "glossy spheres", 4, &[(Integrator::Pt, 512), (Integrator::Lt, 512), (Integrator::Bdpt, 256)]);
}

/// Smooth glass and a mirror (delta lobes): light tracing cannot see them, so PT against BDPT;
/// once clear and once absorbing (Beer–Lambert inside the glass). 8×8 blocks: path tracing
/// finds the caustic under the glass only by rare BSDF samples, whose heavy tail makes small
/// blocks' sample variances unreliable.
#[test]
fn specular_materials_pt_bdpt_agree() {
    let mut scene = common::load("scenes/cornell-spheres/cornell-spheres.gltf");
    assert!(scene.features().dielectric);
    compare(&scene, "glass and mirror", 8, &[(Integrator::Pt, 4096), (Integrator::Bdpt, 512)]);
    let glass = scene.materials.iter_mut().find(|m| m.name == "glass").unwrap();
    glass.sigma = glam::Vec3::new(2.0, 8.0, 20.0);
    compare(&scene, "absorbing glass and mirror", 8, &[(Integrator::Pt, 4096), (Integrator::Bdpt, 512)]);
}

/// An environment map with a small bright sun, importance-sampled: PT = BDPT where the sky is
/// seen; and with a camera that sees only the ground (light tracing cannot see the environment
/// itself, as no strategy with t = 1 ends at infinity), PT = LT = BDPT.
#[test]
fn environment_map_agrees() {
    let scene = common::load("scenes/sky-courtyard/sky-courtyard.gltf");
    assert!(scene.features().environment);
    compare(&scene, "sky (seen)", 4, &[(Integrator::Pt, 512), (Integrator::Bdpt, 256)]);
    CAMERA.with(|c| *c.borrow_mut() = Some("ground".into()));
    compare(&scene, "sky (ground only)", 4, &[(Integrator::Pt, 512), (Integrator::Lt, 512), (Integrator::Bdpt, 256)]);
}

/// A constant background (scenes[i].extras.background) is an environment too.
#[test]
fn constant_background_agrees() {
    let mut scene = common::load("scenes/sky-courtyard/sky-courtyard.gltf");
    scene.environment = None;
    scene.background = glam::Vec3::new(0.4, 0.6, 0.9);
    CAMERA.with(|c| *c.borrow_mut() = Some("ground".into()));
    compare(&scene, "constant background", 4, &[(Integrator::Pt, 512), (Integrator::Lt, 512), (Integrator::Bdpt, 256)]);
}

/// Textures: an sRGB checker (NEAREST, REPEAT), a bilinear gradient (CLAMP), a metallicRoughness
/// map and an emissive texture on the light (also in light selection and emission sampling).
#[test]
fn textured_scene_pt_lt_bdpt_agree() {
    let scene = common::load("scenes/textured-box/textured-box.gltf");
    assert!(scene.features().textures);
    // LT at 1024 spp: at 512 its estimate of one 4×4 block was low against BDPT through the
    // cache (z = −4.9, bound 4.7) whatever BDPT's density (1/4 or 1) or samples (256 or 512); with
    // 1024 LT samples it agrees.
    compare(&scene, "textured box", 4, &[(Integrator::Pt, 512), (Integrator::Lt, 1024), (Integrator::Bdpt, 256)]);
}

/// A thin-lens camera (aperture 15 cm, focused in front of the boxes: everything blurred): light tracing and BDPT sample
/// a point on the lens for t = 1 (pbrt-v4's SampleWi).
#[test]
fn thin_lens_pt_lt_bdpt_agree() {
    let mut scene = common::cornell_box();
    scene.cameras[0].aperture_radius = 0.15;
    scene.cameras[0].focus_distance = 0.9;
    assert!(scene.features().thin_lens);
    compare(&scene, "thin lens", 4, &[(Integrator::Pt, 512), (Integrator::Lt, 512), (Integrator::Bdpt, 256)]);
}

/// BDPT through the light vertex cache (`--connections cache`) estimates the same measurement:
/// against PT and LT on the Cornell box, and against PT and paired BDPT where light subpaths
/// start with delta vertices (glass and mirror spheres), over several batches (`batch_size`), so
/// a vertex left over from an earlier batch would show up as extra light; with each light
/// subpath connected once per camera vertex in expectation, and a quarter as often
/// (`--connection-density 0.25`).
#[test]
fn light_vertex_cache_agrees() {
    use duality::render::Connections;
    let gpu = common::gpu();
    let run = |scene: &duality::scene::Scene, int: Integrator, connections: Connections, connection_density: f32, spp: u32, seed: u32| {
        let s = RenderSettings { connections: Some(connections), connection_density: Some(connection_density), batch_size: Some(24 * 24 * 16), ..settings(int, seed) };
        let (f, st) = common::render(&gpu, scene, s, spp);
        common::assert_finite(&f, &st);
        assert_eq!(st.overflows, 0);
        f
    };
    let cornell = common::cornell_box();
    let pt = run(&cornell, Integrator::Pt, Connections::Paired, 1.0, 512, 61);
    let lt = run(&cornell, Integrator::Lt, Connections::Paired, 1.0, 512, 62);
    let cache = run(&cornell, Integrator::Bdpt, Connections::Cache, 1.0, 256, 63);
    let sparse = run(&cornell, Integrator::Bdpt, Connections::Cache, 0.25, 256, 67);
    let tests = 4.0 * 3.0 * 37.0;
    common::assert_same_measurement(&pt, &cache, 4, tests, "cornell: PT vs BDPT (cache)");
    common::assert_same_measurement(&lt, &cache, 4, tests, "cornell: LT vs BDPT (cache)");
    common::assert_same_measurement(&pt, &sparse, 4, tests, "cornell: PT vs BDPT (cache, density 0.25)");
    common::assert_same_measurement(&lt, &sparse, 4, tests, "cornell: LT vs BDPT (cache, density 0.25)");
    let spheres = common::load("scenes/cornell-spheres/cornell-spheres.gltf");
    let pt = run(&spheres, Integrator::Pt, Connections::Paired, 1.0, 4096, 64);
    let paired = run(&spheres, Integrator::Bdpt, Connections::Paired, 1.0, 512, 65);
    let cache = run(&spheres, Integrator::Bdpt, Connections::Cache, 1.0, 512, 66);
    let sparse = run(&spheres, Integrator::Bdpt, Connections::Cache, 0.25, 512, 68);
    let tests = 5.0 * 3.0 * 10.0;
    common::assert_same_measurement(&pt, &paired, 8, tests, "glass and mirror: PT vs BDPT (paired)");
    common::assert_same_measurement(&pt, &cache, 8, tests, "glass and mirror: PT vs BDPT (cache)");
    common::assert_same_measurement(&paired, &cache, 8, tests, "glass and mirror: paired vs cache");
    common::assert_same_measurement(&pt, &sparse, 8, tests, "glass and mirror: PT vs BDPT (cache, density 0.25)");
    common::assert_same_measurement(&paired, &sparse, 8, tests, "glass and mirror: paired vs cache (density 0.25)");
}
