//! The glTF corpus (assets/corpus): each file loads and renders at a tiny size with no NaN/Inf,
//! and shows one property per feature that would fail if the loader or renderer ignored it
//! (scene-semantics.md, "What real-world assets carry"). Most files are lit by the no-light
//! rule's white background of radiance 1, under which a Lambertian quad of albedo ρ facing the
//! camera has radiance ρ exactly.

mod common;

use duality::film::Film;
use duality::render::{Integrator, RenderSettings};
use duality::scene::texture::{srgb_to_linear, Texture, Wrap};
use duality::scene::{mesh, AlphaMode, Camera, Material, Scene, TexRef, Triangle};
use glam::{Vec2, Vec3};

const SIZE: u32 = 16;

fn corpus(name: &str) -> Scene {
    common::load(&format!("assets/corpus/{name}"))
}

fn render(scene: &Scene, integrator: Integrator, spp: u32) -> Film {
    let gpu = common::gpu();
    let s = RenderSettings { width: SIZE, height: SIZE, integrator, max_depth: 4, seed: 3, ..Default::default() };
    let (f, st) = common::render(&gpu, scene, s, spp);
    common::assert_finite(&f, &st);
    assert_eq!(st.overflows, 0);
    f
}

/// Mean of the pixels in [x0, x1) × [y0, y1) (raster, y down).
fn region(f: &Film, x0: u32, x1: u32, y0: u32, y1: u32) -> Vec3 {
    let m = f.mean();
    let mut s = Vec3::ZERO;
    for y in y0..y1 {
        for x in x0..x1 {
            s += m[(y * f.width + x) as usize];
        }
    }
    s / ((x1 - x0) * (y1 - y0)) as f32
}

/// Within `rel` of the expected value (per channel, relative to the brightest channel):
/// the renders are noisy, the wrong answers these tests guard against are far off.
fn close(a: Vec3, b: Vec3, rel: f32, what: &str) {
    let tol = rel * b.max_element();
    assert!((a - b).abs().max_element() <= tol, "{what}: {a:?}, expected {b:?} (±{tol})");
}

fn srgb(c: [u8; 3]) -> Vec3 {
    Vec3::from(c.map(|v| srgb_to_linear(v as f32 / 255.0)))
}

const RED: [u8; 3] = [230, 25, 25];
const GREEN: [u8; 3] = [25, 230, 25];
const BLUE: [u8; 3] = [25, 25, 230];
const YELLOW: [u8; 3] = [230, 230, 25];

#[test]
fn sparse_accessor_is_applied() {
    // Khronos' SimpleSparseAccessor: sparse values lift vertices 8, 10, 12 to y = 2, 3, 4.
    let s = corpus("SimpleSparseAccessor.gltf");
    let top = s.triangles.iter().flat_map(|t| t.p).fold(f32::MIN, |m, p| m.max(p.y));
    assert_eq!(top, 4.0, "the sparse substitution lifts the top vertex to y = 4 (dense data: 1)");
    assert!(s.triangles.iter().any(|t| t.p.contains(&Vec3::new(3.0, 3.0, 0.0))));
    render(&s, Integrator::Pt, 4);
}

#[test]
fn quantized_attributes_are_decoded() {
    // KHR_mesh_quantization (required): normalized i16 positions, u16 uvs, i8 normals.
    let s = corpus("quantized.gltf");
    let ext = s.triangles.iter().flat_map(|t| t.p).fold(0.0f32, |m, p| m.max(p.x.abs()).max(p.y.abs()));
    assert!((ext - 1.0).abs() < 1e-4, "decoded positions span ±1, got ±{ext}");
    assert!(s.triangles.iter().all(|t| t.n.unwrap().iter().all(|n| (*n - Vec3::Z).length() < 1e-6)));
    let f = render(&s, Integrator::Pt, 32);
    let h = SIZE / 2;
    for (x, y, c, what) in [(0, 0, RED, "top left"), (h, 0, GREEN, "top right"), (0, h, BLUE, "bottom left"), (h, h, YELLOW, "bottom right")] {
        close(region(&f, x + 2, x + h - 2, y + 2, y + h - 2), srgb(c), 0.03, what);
    }
}

#[test]
fn texture_transform_moves_the_texture() {
    // Offset (0.5, 0) with CLAMP: both halves read the right column (green over yellow);
    // ignored, the left half would be red over blue.
    let f = render(&corpus("texture-transform.gltf"), Integrator::Pt, 32);
    let h = SIZE / 2;
    close(region(&f, 2, h - 2, 2, h - 2), srgb(GREEN), 0.03, "top left");
    close(region(&f, 2, h - 2, h + 2, SIZE - 2), srgb(YELLOW), 0.03, "bottom left");
    // The transform itself, on the host: rotation by π/2 maps (1, 0) to (0, −1) (the
    // extension's matrix [[cos, sin], [−sin, cos]]), then the offset.
    let r = TexRef::transformed(0, 0, [0.25, 0.5], std::f32::consts::FRAC_PI_2, [2.0, 1.0]);
    assert!((r.apply(Vec2::new(1.0, 0.0)) - Vec2::new(0.25, -1.5)).length() < 1e-6, "{:?}", r.apply(Vec2::new(1.0, 0.0)));
}

#[test]
fn second_uv_set_is_read() {
    // baseColorTexture.texCoord = 1, and TEXCOORD_1 points at the yellow texel everywhere.
    let s = corpus("multi-uv.gltf");
    assert!(s.features().uv1);
    let f = render(&s, Integrator::Pt, 32);
    close(region(&f, 0, SIZE, 0, SIZE), srgb(YELLOW), 0.03, "whole quad");
}

#[test]
fn alpha_mask_cuts_out() {
    // Right half alpha 0 under MASK: camera rays pass to the background (1); left half red.
    let s = corpus("alpha-mask.gltf");
    assert!(s.features().alpha);
    let f = render(&s, Integrator::Pt, 16);
    let h = SIZE / 2;
    close(region(&f, 1, h - 1, 1, SIZE - 1), Vec3::new(0.8, 0.1, 0.1), 0.03, "opaque half");
    close(region(&f, h + 1, SIZE - 1, 1, SIZE - 1), Vec3::ONE, 0.03, "cut-out half");
}

#[test]
fn alpha_blend_is_stochastic_coverage() {
    // alpha 0.25, BLEND: 0.25 · (0.8, 0.1, 0.1) + 0.75 · 1, by a z-test on the whole image.
    let f = render(&corpus("alpha-blend.gltf"), Integrator::Pt, 64);
    let expected = Vec3::new(0.8, 0.1, 0.1) * 0.25 + Vec3::splat(0.75);
    for c in 0..3 {
        let (m, s) = common::mean_and_sigma(&f, c, |_, _| true);
        assert!((m - expected[c] as f64).abs() < 4.0 * s + 1e-6, "channel {c}: {m:.4} ± {s:.4}, expected {}", expected[c]);
        assert!(s > 0.0, "coverage is stochastic");
    }
}

#[test]
fn normal_maps_tilt_the_shading_normal() {
    // A 30° tilt toward image-up under a sun 60° from the normal toward +Y: radiance
    // ρ/π · E · cos 30° (flat: cos 60°; the bitangent's sign wrong: cos 90°). The file's TANGENT,
    // MikkTSpace's, and the GLB with its image in the binary chunk give the same image.
    let expected = 0.5 / std::f32::consts::PI * 2.0 * 30f32.to_radians().cos();
    let mut films = Vec::new();
    for name in ["normal-map.gltf", "normal-map-mikktspace.gltf", "normal-map.glb"] {
        let s = corpus(name);
        assert!(s.features().normal_maps, "{name}");
        let f = render(&s, Integrator::Pt, 4);
        close(region(&f, 0, SIZE, 0, SIZE), Vec3::splat(expected), 2e-3, name);
        films.push(f);
    }
    // MikkTSpace's tangent on this quad is the file's (+X, w = +1).
    let s = corpus("normal-map-mikktspace.gltf");
    for t in &s.triangles {
        for v in t.tangent.unwrap() {
            assert!((v - glam::Vec4::new(1.0, 0.0, 0.0, 1.0)).length() < 1e-5, "MikkTSpace tangent {v:?}");
        }
    }
    // PT = LT = BDPT on the normal-mapped quad (the adjoint correction applies to the map).
    let s = corpus("normal-map.gltf");
    let gpu = common::gpu();
    let run = |i, spp| {
        let st = RenderSettings { width: SIZE, height: SIZE, integrator: i, max_depth: 3, seed: 5, ..Default::default() };
        common::render(&gpu, &s, st, spp).0
    };
    let pt = run(Integrator::Pt, 16);
    for (i, spp) in [(Integrator::Lt, 256), (Integrator::Bdpt, 64)] {
        common::assert_same_measurement(&pt, &run(i, spp), 4, 2.0 * 3.0 * 17.0, &format!("normal map: {i} against pt"));
    }
}

#[test]
fn mikktspace_matches_known_tangents() {
    // A quad in the xy plane, u along +x and glTF's v down the image (−y): tangent +x, and the
    // bitangent w·(n × t) up the image (+y), so w = +1. Mirrored in u: tangent −x, w = −1.
    let p = [Vec3::new(-1.0, 1.0, 0.0), Vec3::new(1.0, 1.0, 0.0), Vec3::new(1.0, -1.0, 0.0), Vec3::new(-1.0, -1.0, 0.0)];
    let n = [Vec3::Z; 4];
    let idx = [0, 3, 2, 0, 2, 1];
    let uv = [Vec2::new(0.0, 0.0), Vec2::new(1.0, 0.0), Vec2::new(1.0, 1.0), Vec2::new(0.0, 1.0)];
    for t in duality::scene::tangents::mikktspace(&p, &n, &uv, &idx) {
        assert!((t - glam::Vec4::new(1.0, 0.0, 0.0, 1.0)).length() < 1e-6, "{t:?}");
    }
    let mirrored = uv.map(|v| Vec2::new(1.0 - v.x, v.y));
    for t in duality::scene::tangents::mikktspace(&p, &n, &mirrored, &idx) {
        assert!((t - glam::Vec4::new(-1.0, 0.0, 0.0, -1.0)).length() < 1e-6, "{t:?}");
    }
    // A rotated uv layout: u along −y (down), v along −x: tangent −y; b = w · (z × −y) = w · x
    // must point up the image, which is +x here (v decreasing = +x), so w = +1.
    let rotated = [Vec2::new(0.0, 1.0), Vec2::new(0.0, 0.0), Vec2::new(1.0, 0.0), Vec2::new(1.0, 1.0)];
    for t in duality::scene::tangents::mikktspace(&p, &n, &rotated, &idx) {
        assert!((t - glam::Vec4::new(0.0, -1.0, 0.0, 1.0)).length() < 1e-6, "{t:?}");
    }
}

/// A floor lit by a small area light 0.5 m above, through a masked occluder quad halfway (or
/// none). `cut`: alpha of the occluder's texels (a 2 × 1 texture: left, right).
fn occluded_floor(cut: Option<[u8; 2]>, emitter_mask: bool) -> Scene {
    let floor = Material::lambertian("floor", Vec3::splat(0.7));
    let mut light = Material::lambertian("light", Vec3::ZERO).emissive(Vec3::splat(20.0), false);
    let mut tris: Vec<Triangle> = mesh::quad(Vec3::new(-1.0, 0.0, 1.0), Vec3::new(1.0, 0.0, 1.0), Vec3::new(1.0, 0.0, -1.0), Vec3::new(-1.0, 0.0, -1.0), 0).to_vec();
    let uv = [Vec2::new(0.0, 0.0), Vec2::new(1.0, 0.0), Vec2::new(1.0, 1.0), Vec2::new(0.0, 1.0)];
    let quad_uv = |y: f32, h: f32, m: u32, down: bool| -> Vec<Triangle> {
        let c = [Vec3::new(-h, y, -h), Vec3::new(h, y, -h), Vec3::new(h, y, h), Vec3::new(-h, y, h)];
        let (a, b) = if down { ([0, 1, 2], [0, 2, 3]) } else { ([0, 2, 1], [0, 3, 2]) };
        [a, b].iter().map(|k| Triangle { p: k.map(|i| c[i]), uv: Some(k.map(|i| uv[i])), material: m, ..Default::default() }).collect()
    };
    tris.extend(quad_uv(0.8, 0.15, 1, true));
    let mut textures = Vec::new();
    let mask = |a: [u8; 2]| Texture {
        width: 2,
        height: 1,
        texels: a.iter().map(|&a| 0x00ffffff | (a as u32) << 24).collect(),
        wrap_s: Wrap::Clamp,
        wrap_t: Wrap::Clamp,
        nearest: true,
        srgb: false,
    };
    if emitter_mask {
        textures.push(mask([255, 0]));
        light.base_color_texture = Some(TexRef::plain(0));
        light.alpha_mode = AlphaMode::Mask(0.5);
    }
    let mut materials = vec![floor, light];
    if let Some(a) = cut {
        textures.push(mask(a));
        let mut occ = Material::lambertian("occluder", Vec3::splat(0.5));
        occ.base_color_texture = Some(TexRef::plain(textures.len() as u32 - 1));
        occ.alpha_mode = AlphaMode::Mask(0.5);
        occ.double_sided = true;
        materials.push(occ);
        tris.extend(quad_uv(0.4, 0.5, 2, true));
    }
    let cam = Camera::look_at(Vec3::new(0.0, 1.6, 1.2), Vec3::new(0.0, 0.0, 0.0), Vec3::Y, 45f32.to_radians());
    let mut s = mesh::scene("occluded floor", tris, materials, vec![], Some(cam));
    s.textures = textures;
    s
}

#[test]
fn cut_outs_are_absent_for_every_ray() {
    // A fully cut-out occluder changes nothing: camera, shadow, light and connection rays
    // all pass it (PT, LT, BDPT each against the scene without it).
    let bare = occluded_floor(None, false);
    let gone = occluded_floor(Some([0, 0]), false);
    let gpu = common::gpu();
    let run = |s: &Scene, i, spp, seed| {
        let st = RenderSettings { width: SIZE, height: SIZE, integrator: i, max_depth: 4, seed, ..Default::default() };
        let (f, stats) = common::render(&gpu, s, st, spp);
        common::assert_finite(&f, &stats);
        f
    };
    let tests = 3.0 * 3.0 * 17.0 + 2.0 * 3.0 * 17.0 * 2.0;
    for (i, spp) in [(Integrator::Pt, 128), (Integrator::Lt, 256), (Integrator::Bdpt, 64)] {
        common::assert_same_measurement(&run(&bare, i, spp, 1), &run(&gone, i, spp, 2), 4, tests, &format!("{i}: cut-out occluder against none"));
    }
    // Half cut out, and an emitter cut in half: all three integrators agree (light sampling
    // counts a cut-out point as a miss, as a BSDF-sampled ray finds it).
    for (s, what) in [(occluded_floor(Some([255, 0]), false), "half cut-out occluder"), (occluded_floor(None, true), "half cut-out emitter")] {
        let pt = run(&s, Integrator::Pt, 256, 3);
        for (i, spp) in [(Integrator::Lt, 256), (Integrator::Bdpt, 64)] {
            common::assert_same_measurement(&pt, &run(&s, i, spp, 4), 4, tests, &format!("{what}: {i} against pt"));
        }
    }
    // The half emitter gives half the light of the whole one.
    let whole = run(&bare, Integrator::Bdpt, 128, 5);
    let half = run(&occluded_floor(None, true), Integrator::Bdpt, 128, 6);
    let (a, _) = common::mean_and_sigma(&whole, 1, |_, _| true);
    let (b, _) = common::mean_and_sigma(&half, 1, |_, _| true);
    assert!((b / a - 0.5).abs() < 0.05, "half the emitter: {b:.4} of {a:.4}");
}

#[test]
fn transmission_factor_below_one_is_gltfs_mix() {
    // A rough cube of transmissionFactor 0.5 (and one with metallic 0.3) in the Cornell box:
    // PT = LT = BDPT (the mix is non-delta, so light tracing sees it).
    let mut s = common::cornell_box();
    let k = s.materials.len() as u32;
    s.materials.push(Material { transmission: 0.5, roughness: 0.4, base_color: Vec3::new(0.9, 0.8, 0.6), ..Material::glass("mix", 1.5, 0.4, false) });
    s.materials.push(Material { transmission: 0.8, metallic: 0.3, roughness: 0.5, ..Material::glass("thin mix", 1.5, 0.5, true) });
    s.triangles.extend(mesh::cuboid(Vec3::new(-0.2, 0.0, -0.1), Vec3::new(0.0, 0.2, 0.1), k));
    s.triangles.extend(mesh::cuboid(Vec3::new(0.05, 0.0, 0.0), Vec3::new(0.2, 0.3, 0.15), k + 1));
    assert!(s.features().pbr, "the mix needs the metal/dielectric code");
    let gpu = common::gpu();
    let run = |i, spp| {
        let st = RenderSettings { width: 24, height: 24, integrator: i, max_depth: 6, seed: 8, ..Default::default() };
        let (f, stats) = common::render(&gpu, &s, st, spp);
        common::assert_finite(&f, &stats);
        f
    };
    let pt = run(Integrator::Pt, 512);
    for (i, spp) in [(Integrator::Lt, 512), (Integrator::Bdpt, 256)] {
        common::assert_same_measurement(&pt, &run(i, spp), 4, 2.0 * 3.0 * 37.0, &format!("transmission mix: {i} against pt"));
    }
}

#[test]
fn transmission_texture_scales_the_glass() {
    // A thin glass quad (factor 1) whose transmissionTexture is 1 in its left half and 0 in its
    // right, in front of an emitter: the left half shows the emitter through the glass (T ≈ 0.92,
    // tinted by the base colour 0.5: ≈ 0.46), the right half is the opaque base, lit by nothing
    // (≈ 0). Ignored, both halves would show the emitter.
    let uv = [Vec2::new(0.0, 0.0), Vec2::new(1.0, 0.0), Vec2::new(1.0, 1.0), Vec2::new(0.0, 1.0)];
    let quad = |z: f32, r: f32, m: u32| -> Vec<Triangle> {
        let p = [Vec3::new(-r, r, z), Vec3::new(r, r, z), Vec3::new(r, -r, z), Vec3::new(-r, -r, z)];
        [[0, 3, 2], [0, 2, 1]].iter().map(|k| Triangle { p: k.map(|i| p[i]), uv: Some(k.map(|i| uv[i])), material: m, ..Default::default() }).collect()
    };
    let mut glass = Material::glass("pane", 1.5, 0.0, true);
    glass.base_color = Vec3::splat(0.5);
    glass.transmission_texture = Some(TexRef::plain(0));
    let light = Material::lambertian("light", Vec3::ZERO).emissive(Vec3::ONE, false);
    let mut tris = quad(0.0, 1.0, 0);
    tris.extend(quad(-1.0, 2.0, 1));
    let cam = Camera::look_at(Vec3::new(0.0, 0.0, 3.0), Vec3::ZERO, Vec3::Y, 2.0 * (0.8f32 / 3.0).atan());
    let mut s = mesh::scene("transmission texture", tris, vec![glass, light], vec![], Some(cam));
    s.textures = vec![Texture { width: 2, height: 1, texels: vec![0xffffffff, 0xff000000], wrap_s: Wrap::Clamp, wrap_t: Wrap::Clamp, nearest: true, srgb: false }];
    let f = render(&s, Integrator::Pt, 16);
    let h = SIZE / 2;
    let left = region(&f, 1, h - 1, 1, SIZE - 1);
    let right = region(&f, h + 1, SIZE - 1, 1, SIZE - 1);
    assert!(left.min_element() > 0.35 && left.max_element() < 0.55, "glass half: {left:?}");
    assert!(right.max_element() < 0.1, "opaque half: {right:?}");
}
