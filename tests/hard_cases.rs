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
    render_with_fireflies(scene, integrator, spp, seed).0
}

/// A render and its firefly statistic (largest pixel sample / image mean).
fn render_with_fireflies(scene: &Scene, integrator: Integrator, spp: u32, seed: u32) -> (duality::film::Film, f64) {
    let gpu = common::gpu();
    let s = RenderSettings { width: 24, height: 24, integrator, max_depth: 6, seed, ..Default::default() };
    let (f, st) = common::render(&gpu, scene, s, spp);
    common::assert_finite(&f, &st);
    assert_eq!(st.overflows, 0, "splat overflow");
    let ratio = f.firefly_ratio(st.max_sample);
    (f, ratio)
}

/// The image's relative variance: Σ per-pixel sample variance / Σ mean² (all channels), the
/// relMSE one sample per pixel would have.
fn relative_variance(f: &duality::film::Film) -> f64 {
    let v: f64 = f.sample_variance().iter().map(|v| v.element_sum() as f64).sum();
    let m: f64 = f.mean().iter().map(|m| m.length_squared() as f64).sum();
    v / m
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
        let (reference, base_ratio) = render_with_fireflies(&base, integrator, spp[k], 100);
        let base_var = relative_variance(&reference);
        eprintln!("firefly | {base_path} | {integrator} | {} spp | largest sample / mean = {base_ratio:.1}, relative variance {base_var:.3}", spp[k]);
        for (i, (what, scene, undo)) in variants.iter().enumerate() {
            let (f, ratio) = render_with_fireflies(scene, integrator, spp[k], 200 + i as u32);
            let f = scaled_film(&f, *undo);
            let what = format!("{base_path}, {integrator}: {what}");
            common::assert_same_measurement(&reference, &f, 4, tests, &what);
            // The variance must not change either (a 10⁻³ point-lit box once had 100× the
            // relMSE): the relative variance sums 576 pixels' estimates, within 1.5× here; the
            // largest sample is one draw of a heavy tail, within 4×.
            let var = relative_variance(&f);
            eprintln!("firefly | {what} | {} spp | largest sample / mean = {ratio:.1}, relative variance {var:.3}", spp[k]);
            assert!(var < 1.5 * base_var && var > base_var / 1.5, "{what}: relative variance {var:.3} against {base_var:.3} unscaled");
            assert!(ratio < 4.0 * base_ratio, "{what}: largest sample {ratio:.1}× the mean against {base_ratio:.1}× unscaled");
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

// ---- The cases public BDPT bug reports name. Each is rendered by the integrators that can see
// it; every one must be finite, agree with the others (and with its analytic value or its benign
// twin) by the same Bonferroni-corrected per-block z-tests, and keep its firefly statistic
// (largest pixel sample / image mean) under a bound: a variance regression fails too.

use duality::scene::{mesh, Camera, DirectionalLight, Environment, Material, PointLight, Triangle};
use glam::Vec3;

const SIZE: u32 = 24;

/// One render of a hard case: finite, no overflow; prints the firefly statistic (the README's
/// table is made from these lines) and holds it under `firefly_bound`.
fn render_case(what: &str, scene: &Scene, integrator: Integrator, spp: u32, max_depth: u32, firefly_bound: f64) -> duality::film::Film {
    let gpu = common::gpu();
    let s = RenderSettings { width: SIZE, height: SIZE, integrator, max_depth, seed: 7, ..Default::default() };
    let (f, st) = common::render(&gpu, scene, s, spp);
    assert_eq!(f.count_nonfinite(), 0, "{what}, {integrator}: NaN/Inf on the film");
    assert_eq!(st.nonfinite_samples, 0, "{what}, {integrator}: non-finite samples");
    assert_eq!(st.overflows, 0, "{what}, {integrator}: splat overflow");
    let ratio = f.firefly_ratio(st.max_sample);
    eprintln!("firefly | {what} | {integrator} | {spp} spp | largest sample / mean = {ratio:.1}");
    assert!(ratio > 0.0, "{what}, {integrator}: black image");
    assert!(ratio < firefly_bound, "{what}, {integrator}: largest sample {ratio:.1}× the mean, over the bound {firefly_bound}");
    f
}

/// Bonferroni count for `n` image comparisons (3 channels × (36 blocks + whole image) each).
fn family(n: usize) -> f64 {
    n as f64 * 3.0 * 37.0
}

/// Renders `scene` with each (integrator, spp) and requires every image to match the first.
fn agree(what: &str, scene: &Scene, runs: &[(Integrator, u32)], max_depth: u32, firefly_bound: f64) -> Vec<duality::film::Film> {
    let films: Vec<_> = runs.iter().map(|&(i, spp)| render_case(what, scene, i, spp, max_depth, firefly_bound)).collect();
    for (k, f) in films.iter().enumerate().skip(1) {
        common::assert_same_measurement(&films[0], f, 4, family(runs.len() - 1), &format!("{what}: {} against {}", runs[k].0, runs[0].0));
    }
    films
}

const ALL: [Integrator; 3] = [Integrator::Pt, Integrator::Lt, Integrator::Bdpt];

fn runs(integrators: &[Integrator], spp: u32) -> Vec<(Integrator, u32)> {
    integrators.iter().map(|&i| (i, if i == Integrator::Bdpt { spp / 2 } else { spp })).collect()
}

/// The Cornell box with its ceiling light replaced by a square one of side `a` at the same place
/// and of the same power (radiance × original area / a²).
fn cornell_with_light_side(a: f32) -> Scene {
    let mut sc = common::cornell_box();
    let light = sc.materials.iter().position(|m| m.is_emissive()).unwrap() as u32;
    let area: f32 = sc.triangles.iter().filter(|t| t.material == light).map(|t| t.area()).sum();
    let y = sc.triangles.iter().find(|t| t.material == light).unwrap().p[0].y;
    sc.triangles.retain(|t| t.material != light);
    let h = 0.5 * a;
    // Counter-clockwise seen from below: faces down, as the original.
    sc.triangles.extend(mesh::quad(Vec3::new(-h, y, -h), Vec3::new(h, y, -h), Vec3::new(h, y, h), Vec3::new(-h, y, h), light));
    sc.materials[light as usize].emission *= area / (a * a);
    // A view below the ceiling: path tracing cannot see a 10⁻⁸ m² emitter directly (one camera
    // sample in ~10⁵ would hit it), while light tracing connects it to the camera every path.
    sc.cameras = vec![Camera::look_at(Vec3::new(0.0, 0.25, 0.9), Vec3::new(0.0, 0.12, 0.0), Vec3::Y, 30f32.to_radians())];
    sc
}

#[test]
fn tiny_light_of_1e_8_square_metres() {
    // The same power from 10⁻⁸ m² (radiance ~10⁸) as from 1 cm²: the images differ by the
    // light's size only, (1 cm / 0.5 m)² ≈ 4·10⁻⁴, far below the noise. With the splat unit taken
    // from the brightest radiance (10⁸ here: a unit of 8, the walls' splats ≈ 1) and rounding to
    // nearest, LT's largest sample is 333× the mean instead of 42× (and its mean is off).
    let tiny = cornell_with_light_side(1e-4);
    let small = cornell_with_light_side(1e-2);
    let a = agree("light of 1e-8 m²", &tiny, &runs(&ALL, 256), 5, 200.0);
    let b = agree("light of 1e-4 m²", &small, &runs(&ALL, 256), 5, 200.0);
    for k in 0..3 {
        common::assert_same_measurement(&a[k], &b[k], 4, family(3), &format!("{}: 1e-8 m² against 1e-4 m² light", ALL[k]));
    }
}

/// The inward power of a 1 km dome is that of the 10⁻⁸ m² light: Φ = π L · 4πR², so
/// L = Φ / (4π² R²) ≈ 2·10⁻⁸ W·m⁻²·sr⁻¹ (Φ = π · (17, 12, 4) · 0.13 · 0.105 m²).
fn dome_radiance() -> Vec3 {
    let phi = std::f32::consts::PI * Vec3::new(17.0, 12.0, 4.0) * 0.13 * 0.105;
    phi / (4.0 * std::f32::consts::PI.powi(2) * 1e6)
}

/// A white floor with a red box on it under a uniform sky: either the environment at infinity,
/// or a 1 km emissive dome (both faces) of the same radiance, as powerful as the tiny light.
/// Seen from above.
fn sky_scene(dome: bool) -> Scene {
    let white = Material::lambertian("floor", Vec3::splat(0.6));
    let red = Material::lambertian("box", Vec3::new(0.6, 0.1, 0.1));
    // The floor fills the view: light tracing does not render an environment seen directly.
    let f = 1.25;
    let mut tris: Vec<Triangle> = mesh::quad(Vec3::new(-f, 0.0, f), Vec3::new(f, 0.0, f), Vec3::new(f, 0.0, -f), Vec3::new(-f, 0.0, -f), 0).to_vec();
    tris.extend(mesh::cuboid(Vec3::new(-0.15, 0.0, -0.15), Vec3::new(0.15, 0.3, 0.15), 1));
    let mut materials = vec![white, red];
    if dome {
        materials.push(Material::lambertian("dome", Vec3::ZERO).emissive(dome_radiance(), true));
        tris.extend(mesh::icosphere(Vec3::ZERO, 1e3, 2, 2).into_iter().map(|t| Triangle { n: None, ..t }));
    }
    let cam = Camera::look_at(Vec3::new(0.0, 1.5, 0.3), Vec3::new(0.0, 0.0, 0.0), Vec3::Y, 50f32.to_radians());
    let mut sc = mesh::scene("sky", tris, materials, vec![], Some(cam));
    sc.background = Vec3::ZERO;
    sc.environment = (!dome).then(|| Environment::constant(dome_radiance()));
    sc
}

#[test]
fn huge_light_a_1_km_sky_dome() {
    // Light tracing from a 1 km dome almost never reaches a 2 m scene (≈ 1 path in 10⁶), so LT
    // renders the environment version only; PT and BDPT render both and all must agree (a 2 m
    // scene under a sky, 2.5 m of floor filling the view).
    let env = sky_scene(false);
    let dome = sky_scene(true);
    let films = agree("uniform sky at infinity", &env, &[(Integrator::Pt, 128), (Integrator::Lt, 1024), (Integrator::Bdpt, 64)], 4, 500.0);
    let d = agree("1 km sky dome", &dome, &runs(&[Integrator::Pt, Integrator::Bdpt], 128), 4, 20.0);
    common::assert_same_measurement(&films[0], &d[0], 4, family(1), "PT: 1 km dome against the environment");
}

/// A white floor of 8 × 8 quads under a sun `elevation` radians above it, axis-aligned or tilted
/// (then its vertices round off the plane, and each triangle's normal is its own to ~10⁻⁷ rad).
/// A 2° camera sees the inside of one triangle only; returns the scene and that triangle.
fn grazing_sun(elevation: f32, tilted: bool) -> (Scene, Triangle) {
    let rot = if tilted { glam::Quat::from_euler(glam::EulerRot::XYZ, 0.37, 0.21, 0.13) } else { glam::Quat::IDENTITY };
    let n = 8;
    let mut tris = Vec::new();
    let p = |i: usize, j: usize| rot * Vec3::new(-1.0 + 2.0 * i as f32 / n as f32, 0.0, -1.0 + 2.0 * j as f32 / n as f32);
    for i in 0..n {
        for j in 0..n {
            tris.extend(mesh::quad(p(i, j), p(i, j + 1), p(i + 1, j + 1), p(i + 1, j), 0));
        }
    }
    // Quad (4, 4) spans local x, z ∈ [0, 0.25]; its second triangle is x > z.
    let seen = tris[2 * (4 * n + 4) + 1].clone();
    let target = rot * Vec3::new(0.15, 0.0, 0.05);
    let (up, along) = (rot * Vec3::Y, rot * Vec3::X);
    let cam = Camera::look_at(target + up * 0.6, target, rot * Vec3::Z, 2f32.to_radians());
    let mut sc = mesh::scene("grazing sun", tris, vec![Material::lambertian("floor", Vec3::splat(0.8))], vec![], Some(cam));
    sc.background = Vec3::ZERO;
    // Travels along the floor, descending by `elevation`.
    sc.directional_lights.push(DirectionalLight { direction: (along * elevation.cos() - up * elevation.sin()).normalize(), irradiance: Vec3::splat(3.0) });
    (sc, seen)
}

#[test]
fn sun_grazing_the_floor_at_1e_6_rad() {
    // Shadow rays leave the floor at 10⁻⁶ rad and run over the neighbouring triangles, whose
    // rounded vertices (tilted floor) lie up to ~10⁻⁷ m off its plane. The floor's radiance is
    // 10⁻⁶ of the sun's scale: splats rounded to nearest fixed-point units make BDPT 0.5 % dark
    // (the reason splats round stochastically). The camera sees one triangle, whose radiance
    // ρ/π · E · cos θ is the same for every path tracing sample (direct light only, to f32
    // round-off of ~0.5 %): a self-shadowed sample shows as variance. Axis-aligned, f32 holds the angle exactly; tilted,
    // the triangle's own normal is known to ~10⁻⁷ rad (its f32 vertices), ±15 % of cos θ.
    // Light tracing would need ~10⁶ paths per hit (the floor's projected area is 10⁻⁶ of the
    // sun's disk), so PT and BDPT only.
    for (elevation, tilted) in [(1e-6f32, false), (1e-6, true), (0.3, true)] {
        let (sc, seen) = grazing_sun(elevation, tilted);
        let [a, b, c] = seen.p.map(|p| p.as_dvec3());
        let cos = -(b - a).cross(c - a).normalize().dot(sc.directional_lights[0].direction.as_dvec3());
        let expected = 0.8 / std::f64::consts::PI * 3.0 * cos;
        let what = format!("sun {elevation} rad above a{} floor", if tilted { " tilted" } else { "n axis-aligned" });
        for (integrator, spp) in [(Integrator::Pt, 16), (Integrator::Bdpt, 16)] {
            let f = render_case(&what, &sc, integrator, spp, 1, 2.0);
            for c in 0..3 {
                let (m, sigma) = common::mean_and_sigma(&f, c, |_, _| true);
                let tol = 4.0 * sigma + expected * if tilted && elevation < 1e-3 { 0.15 } else { 1e-4 };
                assert!((m - expected).abs() < tol, "{integrator}, {what}: floor radiance {m:.6e}, expected {expected:.6e} (σ {sigma:.2e})");
                if integrator == Integrator::Pt {
                    // One self-shadowed sample (0) of a pixel's 16 makes its variance m²/16.
                    let worst = f.mean().iter().zip(f.sample_variance()).map(|(m, v)| v[c] as f64 / (m[c] as f64).powi(2)).fold(0.0, f64::max);
                    assert!(worst < 1e-2, "{what}: a shadow ray was blocked by the floor (a pixel's relative variance {worst:.2e})");
                }
            }
        }
    }
}

/// The Cornell box with a glass slab `thickness` thick (IOR 1.5) under its light: all of the
/// box's direct light passes two surfaces `thickness` apart.
fn pane_under_light(thickness: f32) -> Scene {
    let mut sc = common::cornell_box();
    let glass = sc.materials.len() as u32;
    sc.materials.push(Material::glass("pane", 1.5, 0.0, false));
    sc.triangles.extend(mesh::cuboid(Vec3::new(-0.2, 0.45, -0.2), Vec3::new(0.2, 0.45 + thickness, 0.2), glass));
    sc
}

#[test]
fn glass_pane_with_faces_1e_6_apart() {
    // Rays must meet the second face 10⁻⁶ m after the first: a fixed t_min or offset of 10⁻⁴
    // skips it and leaves the ray inside the glass. The 1e-6 pane must match a 1 mm one (the
    // slab's lateral shift, < 1 mm, is 1/25 pixel). Light tracing cannot see a specular pane
    // (its connections to the camera would pass through it), so PT and BDPT.
    let thin = pane_under_light(1e-6);
    let thick = pane_under_light(1e-3);
    // Path tracing finds the light through the pane only by BSDF sampling: its samples are
    // skewed (a caustic), so it gets 4× BDPT's samples for the z-tests' normal approximation
    // (at 256 spp its sample variance misses the tail: z ≈ 5.7 in one block).
    let r = [(Integrator::Pt, 1024), (Integrator::Bdpt, 256)];
    let a = agree("glass pane 1e-6 thick", &thin, &r, 8, 2500.0);
    let b = agree("glass pane 1e-3 thick", &thick, &r, 8, 2500.0);
    for k in 0..2 {
        common::assert_same_measurement(&a[k], &b[k], 4, family(2), &format!("{}: pane 1e-6 against 1e-3 thick", r[k].0));
    }
}

#[test]
fn total_internal_reflection_trap() {
    // A glass cube on the floor: light entering through its top is trapped by total internal
    // reflection (critical angle 41.8° at IOR 1.5) and bounces until the depth cap.
    let mut sc = common::cornell_box();
    let glass = sc.materials.len() as u32;
    sc.materials.push(Material::glass("cube", 1.5, 0.0, false));
    sc.triangles.extend(mesh::cuboid(Vec3::new(-0.12, 0.0, -0.05), Vec3::new(0.08, 0.2, 0.15), glass));
    agree("TIR trap (glass cube)", &sc, &[(Integrator::Pt, 2048), (Integrator::Bdpt, 512)], 12, 2000.0);
}

#[test]
fn light_touching_and_1e_6_from_a_wall() {
    let touching = common::load("scenes/light-on-wall/light-on-wall.gltf");
    agree("light touching a wall", &touching, &runs(&ALL, 256), 5, 700.0);
    let mut gap = touching.clone();
    let light = gap.materials.iter().position(|m| m.is_emissive()).unwrap() as u32;
    for t in gap.triangles.iter_mut().filter(|t| t.material == light) {
        t.p.iter_mut().for_each(|p| p.x += 1e-6);
    }
    agree("light 1e-6 m from a wall", &gap, &runs(&ALL, 256), 5, 700.0);
}

#[test]
fn point_lights_on_surfaces_and_camera_in_a_corner() {
    // Point lights exactly on the floor and in a corner: r → 0 and cos → 0 where they sit.
    let mut sc = common::load("scenes/point-box/point-box.gltf");
    sc.point_lights.push(PointLight { position: Vec3::new(0.05, 0.0, 0.1), intensity: Vec3::splat(0.2) });
    sc.point_lights.push(PointLight { position: Vec3::new(-0.275, 0.0, -0.275), intensity: Vec3::splat(0.2) });
    agree("point lights on the floor and in a corner", &sc, &runs(&ALL, 256), 5, 200.0);
    let mut corner = common::cornell_box();
    corner.cameras = vec![Camera::look_at(Vec3::new(-0.2749, 0.0001, -0.2749), Vec3::new(0.2, 0.3, 0.2), Vec3::Y, 80f32.to_radians())];
    // Light tracing is finite here but cannot agree at these sample counts: the floor 10⁻⁴ m
    // under the lens fills the bottom of the view, and a light subpath lands there (We ∝ 1/r²)
    // about once in 10⁶, so its firefly statistic is reported and bounded, not z-tested. At 256
    // spp that is about one run in three: 1079 without a landing (the sample set before session
    // 31), 8.4·10⁴ with one (since), so the bound admits one and catches what lies beyond.
    agree("camera in a corner", &corner, &runs(&[Integrator::Pt, Integrator::Bdpt], 256), 5, 300.0);
    render_case("camera in a corner", &corner, Integrator::Lt, 256, 5, 1e6);
}

/// The Cornell box file plus a copy of it scaled to `size` metres and moved `distance` metres
/// away, under one root: a small object far from the rest of the scene.
fn with_far_copy(size: f64, distance: f64) -> Result<Scene, duality::scene::SceneError> {
    let src = common::repo_path("scenes/cornell-box/cornell-box.gltf");
    let dir = std::env::temp_dir().join(format!("duality-far-{}-{}", std::process::id(), distance as i64));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::copy(src.with_extension("bin"), dir.join("cornell-box.bin")).unwrap();
    let mut g: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&src).unwrap()).unwrap();
    let roots = g["scenes"][0]["nodes"].clone();
    let meshes: Vec<serde_json::Value> = g["nodes"].as_array().unwrap().iter().filter(|n| n.get("mesh").is_some()).cloned().collect();
    let first = g["nodes"].as_array().unwrap().len();
    for m in &meshes {
        g["nodes"].as_array_mut().unwrap().push(serde_json::json!({"name": "far copy", "mesh": m["mesh"]}));
    }
    let children: Vec<usize> = (first..first + meshes.len()).collect();
    let s = size / 0.55;
    g["nodes"].as_array_mut().unwrap().push(serde_json::json!({"name": "far", "scale": [s, s, s], "translation": [distance, 0.0, 0.0], "children": children}));
    let mut r = roots.as_array().unwrap().clone();
    r.push(serde_json::json!(first + meshes.len()));
    g["scenes"][0]["nodes"] = serde_json::json!(r);
    let out = dir.join("cornell-box.gltf");
    std::fs::write(&out, serde_json::to_string(&g).unwrap()).unwrap();
    duality::scene::load_gltf(&out)
}

#[test]
fn float32_running_out_is_detected() {
    // A 1 mm box 10 km from the rest of the scene: f32 positions there are 1 mm apart, so its
    // shape cannot exist in the image. Refused, naming the file and the mesh.
    let e = with_far_copy(1e-3, 1e4).err().expect("a 1 mm box 10 km away must be refused").to_string();
    assert!(e.contains("cornell-box.gltf") && e.contains("float32") && e.contains("m across"), "{e}");
    // The same box 10 m away is 10⁴ steps across: accepted.
    assert!(with_far_copy(1e-3, 10.0).is_ok());
    // A 1 mm box alone 10 km from the origin is re-centred on load, and renders as the 55 cm one.
    let alone = transformed("scenes/cornell-box/cornell-box.gltf", 1e-3 / 0.55, [1e4, 0.0, 0.0]);
    let base = common::cornell_box();
    let a = render(&base, Integrator::Pt, 256, 100);
    let b = render(&alone, Integrator::Pt, 256, 101);
    common::assert_same_measurement(&a, &b, 4, family(1), "1 mm Cornell box 10 km from the origin");
}
