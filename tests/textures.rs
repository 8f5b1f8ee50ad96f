//! Texture lookup as scene-semantics.md defines it, through the renderer: an emissive 2×2
//! texture on a quad filling the view. NEAREST: each quadrant shows one texel, uv (0, 0) at the
//! image's top-left, sRGB decoded; bilinear + CLAMP: the centre is the mean of the decoded texels.

mod common;

use duality::render::RenderSettings;
use duality::scene::texture::{srgb_to_linear, Texture, Wrap};
use duality::scene::{mesh, Camera, Material, Triangle};
use glam::{Vec2, Vec3};

const TEXELS: [[u32; 3]; 4] = [[255, 0, 0], [0, 128, 0], [0, 0, 64], [200, 200, 200]]; // row-major, top row first

fn scene(nearest: bool) -> duality::scene::Scene {
    let texels = TEXELS.iter().map(|c| c[0] | c[1] << 8 | c[2] << 16 | 255 << 24).collect();
    let tex = Texture { width: 2, height: 2, texels, wrap_s: Wrap::Clamp, wrap_t: Wrap::Clamp, nearest, srgb: true };
    let mut m = Material::lambertian("screen", Vec3::ZERO).emissive(Vec3::ONE, false);
    m.emissive_texture = Some(duality::scene::TexRef::plain(0));
    // The quad at z = 0 facing +z; uv (0,0) at the top-left (x −1, y +1) as the camera sees it.
    let (tl, tr, br, bl) = (Vec3::new(-1.0, 1.0, 0.0), Vec3::new(1.0, 1.0, 0.0), Vec3::new(1.0, -1.0, 0.0), Vec3::new(-1.0, -1.0, 0.0));
    let uv = |p: Vec3| Vec2::new((p.x + 1.0) / 2.0, (1.0 - p.y) / 2.0);
    let tris = vec![
        Triangle { p: [bl, br, tr], uv: Some([uv(bl), uv(br), uv(tr)]), ..Default::default() },
        Triangle { p: [bl, tr, tl], uv: Some([uv(bl), uv(tr), uv(tl)]), ..Default::default() },
    ];
    // yfov such that the quad exactly fills a square image from z = 2.
    let cam = Camera::look_at(Vec3::new(0.0, 0.0, 2.0), Vec3::ZERO, Vec3::Y, 2.0 * (0.5f32).atan());
    let mut s = mesh::scene("texture test", tris, vec![m], vec![], Some(cam));
    s.textures = vec![tex];
    s
}

fn decoded(i: usize) -> Vec3 {
    Vec3::from(TEXELS[i].map(|c| srgb_to_linear(c as f32 / 255.0)))
}

#[test]
fn nearest_srgb_and_orientation() {
    let gpu = common::gpu();
    let s = RenderSettings { width: 16, height: 16, max_depth: 1, ..Default::default() };
    let (film, stats) = common::render(&gpu, &scene(true), s, 4);
    common::assert_finite(&film, &stats);
    let m = film.mean();
    // Pixel (4, 4) is in the top-left quadrant → texel 0, and so on.
    for (k, (x, y)) in [(4, 4), (11, 4), (4, 11), (11, 11)].into_iter().enumerate() {
        let got = m[y * 16 + x];
        assert!((got - decoded(k)).abs().max_element() < 1e-4, "quadrant {k}: {got} vs texel {}", decoded(k));
    }
}

#[test]
fn bilinear_centre_is_the_mean_of_decoded_texels() {
    let gpu = common::gpu();
    // An odd image size puts a pixel centre on the quad's centre; many samples average the
    // pixel footprint, which is symmetric about it: the bilinear mean there is the texel mean.
    let s = RenderSettings { width: 17, height: 17, max_depth: 1, ..Default::default() };
    let (film, _) = common::render(&gpu, &scene(false), s, 256);
    let centre = film.mean()[8 * 17 + 8];
    let want = (decoded(0) + decoded(1) + decoded(2) + decoded(3)) / 4.0;
    assert!((centre - want).abs().max_element() < 2e-3, "centre {centre} vs mean of decoded texels {want}");
    // Decoding after filtering would give a visibly different value.
    let wrong = Vec3::from([0, 1, 2].map(|c| srgb_to_linear(TEXELS.iter().map(|t| t[c] as f32 / 255.0).sum::<f32>() / 4.0)));
    assert!((wrong - want).abs().max_element() > 1e-2);
}

#[test]
fn textures_over_the_binding_limit_are_downsampled() {
    // A 4 × 2 sRGB texture halves to 2 × 1, each texel the linear-light mean of its 2 × 2 block;
    // fit_within halves the largest texture until the total fits, and says so.
    let px = |r: u8, a: u8| r as u32 | (r as u32) << 8 | (r as u32) << 16 | (a as u32) << 24;
    let t = Texture { width: 4, height: 2, texels: vec![px(0, 255), px(255, 255), px(10, 0), px(10, 0), px(255, 255), px(0, 255), px(10, 0), px(10, 0)], wrap_s: Wrap::Repeat, wrap_t: Wrap::Repeat, nearest: false, srgb: true };
    let d = t.downsampled();
    assert_eq!((d.width, d.height), (2, 1));
    // Mean of two black and two white texels in linear light is 0.5, sRGB-encoded 188.
    assert_eq!(d.texels[0] & 255, 188, "{:x}", d.texels[0]);
    assert_eq!(d.texels[0] >> 24, 255);
    assert_eq!(d.texels[1] & 255, 10);
    assert_eq!(d.texels[1] >> 24, 0);
    let small = Texture { width: 1, height: 1, texels: vec![px(7, 255)], ..t.clone() };
    let both = [small.clone(), t.clone()];
    let (fit, warnings) = duality::scene::texture::fit_within(&both, 4 * (1 + 2));
    assert_eq!(fit.iter().map(|t| (t.width, t.height)).collect::<Vec<_>>(), vec![(1, 1), (2, 1)]);
    assert_eq!(warnings.len(), 1, "{warnings:?}");
    assert!(warnings[0].contains("4×2") && warnings[0].contains("2×1"), "{}", warnings[0]);
    let (same, none) = duality::scene::texture::fit_within(&both, 1 << 20);
    assert!(none.is_empty() && same[1].width == 4);
}

#[test]
fn wrap_modes_tile_mirror_and_clamp_outside_the_unit_square() {
    // Three texels in a row (red, green, blue), NEAREST, uv from u = −1 to 2 across the image:
    // nine texel columns c = −3 … 5, four pixels each. Repeat shows c mod 3, mirrored repeat the
    // period 0 1 2 2 1 0, clamp the edge texels beyond [0, 1]. The shader wraps in floats
    // (shaders/textures.wgsl `wrap_texels`): negative columns and the period's ends are where
    // that can go wrong.
    let gpu = common::gpu();
    let colour = |i: usize| Vec3::from([0, 1, 2].map(|c| if c == i { 1.0 } else { 0.0 }));
    for (wrap, want) in [
        (Wrap::Repeat, [0, 1, 2, 0, 1, 2, 0, 1, 2]),
        (Wrap::Mirror, [2, 1, 0, 0, 1, 2, 2, 1, 0]),
        (Wrap::Clamp, [0, 0, 0, 0, 1, 2, 2, 2, 2]),
    ] {
        let texels = [0xff, 0xff << 8, 0xff << 16].iter().map(|c| c | 255 << 24).collect();
        let tex = Texture { width: 3, height: 1, texels, wrap_s: wrap, wrap_t: Wrap::Clamp, nearest: true, srgb: true };
        let mut s = scene(true);
        s.textures = vec![tex];
        for t in &mut s.triangles {
            for uv in t.uv.as_mut().unwrap() {
                uv.x = 3.0 * uv.x - 1.0;
            }
        }
        let rs = RenderSettings { width: 36, height: 36, max_depth: 1, ..Default::default() };
        let (film, stats) = common::render(&gpu, &s, rs, 4);
        common::assert_finite(&film, &stats);
        let m = film.mean();
        for (j, &k) in want.iter().enumerate() {
            // The two pixels inside each column's four (clear of its edges).
            for x in [4 * j + 1, 4 * j + 2] {
                let got = m[18 * 36 + x];
                assert!((got - colour(k)).abs().max_element() < 1e-4, "{wrap:?}: column {} (pixel {x}): {got}, want texel {k}", j as i32 - 3);
            }
        }
    }
}
