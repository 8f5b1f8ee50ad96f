//! `#[repr(C)]` twins of the structs in shaders/types.wgsl (checked by tests/layout.rs).

use bytemuck::{Pod, Zeroable};

pub use crate::bvh::wide::Bvh4Node;

#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
pub struct Material {
    pub base_color: [f32; 3],
    pub kind: u32,
    pub emission: [f32; 3],
    pub double_sided: u32,
    pub spec_f0: [f32; 3],
    pub metallic: f32,
    pub sigma: [f32; 3],
    pub alpha: f32,
    pub ior: f32,
    pub spec_f90: f32,
    /// Indices into the texture references (`TexRef`), NO_TEXTURE for none.
    pub base_tex: u32,
    pub mr_tex: u32,
    pub emissive_tex: u32,
    pub normal_tex: u32,
    pub normal_scale: f32,
    /// ALPHA_OPAQUE, ALPHA_MASK or ALPHA_BLEND; MASK's cutoff; baseColorFactor.a.
    pub alpha_mode: u32,
    pub alpha_cutoff: f32,
    pub base_alpha: f32,
    /// Glass weight W_g = t (1 − metallic) of glTF's transmission mix (1: all glass).
    pub transmission: f32,
    /// `transmissionTexture`'s reference (its R channel scales the glass weight), NO_TEXTURE for none.
    pub transmission_tex: u32,
}

pub const ALPHA_OPAQUE: u32 = 0;
pub const ALPHA_MASK: u32 = 1;
pub const ALPHA_BLEND: u32 = 2;

/// A material's use of a texture: uv' = (row0 · (u, v, 1), row1 · (u, v, 1)) on TEXCOORD_uv_set
/// (KHR_texture_transform), then texture `tex`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
pub struct TexRef {
    pub row0: [f32; 3],
    pub tex: u32,
    pub row1: [f32; 3],
    pub uv_set: u32,
}

pub const NO_TEXTURE: u32 = u32::MAX;
pub const TEX_NEAREST: u32 = 16;
pub const TEX_SRGB: u32 = 32;

#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
pub struct TexInfo {
    pub offset: u32,
    pub width: u32,
    pub height: u32,
    pub flags: u32,
}

pub const LIGHT_AREA: u32 = 0;
pub const LIGHT_POINT: u32 = 1;
pub const LIGHT_DIRECTIONAL: u32 = 2;
pub const LIGHT_SPOT: u32 = 3;
pub const LIGHT_ENV: u32 = 4;

#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
pub struct Light {
    pub position: [f32; 3],
    pub kind: u32,
    pub emission: [f32; 3],
    pub tri: u32,
    pub direction: [f32; 3],
    pub radius: f32,
    pub pmf: f32,
    pub area: f32,
    pub double_sided: u32,
    pub pad: u32,
    pub cos_outer: f32,
    pub spot_scale: f32,
    pub pad1: u32,
    pub pad2: u32,
}

#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable, PartialEq)]
pub struct AliasEntry {
    pub q: f32,
    pub alias_index: u32,
}

#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
pub struct Globals {
    pub cam_pos: [f32; 3],
    pub tan_half_x: f32,
    pub cam_right: [f32; 3],
    pub tan_half_y: f32,
    pub cam_up: [f32; 3],
    pub lens_radius: f32,
    pub cam_forward: [f32; 3],
    pub focus_distance: f32,
    pub env_light: u32,
    pub env_width: u32,
    pub env_height: u32,
    pub light_count: u32,
    pub width: u32,
    pub height: u32,
    pub max_depth: u32,
    pub rr_depth: u32,
    pub seed: u32,
    pub tri_count: u32,
    pub light_paths: f32,
    pub pixel_area: f32,
    pub max_light_vertices: u32,
    pub strategy_depth: u32,
    pub max_passes: u32,
    pub splat_scale: f32,
    pub merge_cells: u32,
    pub connection_density: f32,
    pub pad1: u32,
    pub pad2: u32,
}

#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
pub struct BatchParams {
    pub batch_start: u32,
    pub batch_size: u32,
    pub sample_index: u32,
    pub passes: u32,
    pub merge_radius: f32,
    pub vm_weight: f32,
    pub vc_weight: f32,
    pub vm_norm: f32,
}

#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
pub struct PathState {
    pub origin: [f32; 3],
    pub pixel: u32,
    pub dir: [f32; 3],
    pub depth: u32,
    pub throughput: [f32; 3],
    pub pdf_dir: f32,
    pub radiance: [f32; 3],
    pub rng: u32,
}

#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
pub struct SubpathState {
    pub origin: [f32; 3],
    pub pixel: u32,
    pub dir: [f32; 3],
    pub length: u32,
    pub beta: [f32; 3],
    pub dvcm: f32,
    pub dvc: f32,
    pub rng: u32,
    pub flags: u32,
    pub rr_norm: f32,
    pub dvm: f32,
    pub pad0: u32,
    pub pad1: u32,
    pub pad2: u32,
}

#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
pub struct LightVertex {
    pub p: [f32; 3],
    pub material: u32,
    pub ng: [f32; 3],
    pub length: u32,
    pub ns: [f32; 3],
    pub dvcm: f32,
    pub wo: [f32; 3],
    pub dvc: f32,
    pub beta: [f32; 3],
    pub p_err: f32,
    pub tri: u32,
    pub b1: f32,
    pub b2: f32,
    pub dvm: f32,
}

#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
pub struct ConnectionRay {
    pub origin: [f32; 3],
    pub pad0: u32,
    pub dir: [f32; 3],
    pub pixel: u32,
    pub contrib: [f32; 3],
    pub strategy: u32,
    pub mis_weight: f32,
    pub pad1: u32,
    pub pad2: u32,
    pub pad3: u32,
}

#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable, PartialEq)]
pub struct Hit {
    pub t: f32,
    pub tri: u32,
    pub b1: f32,
    pub b2: f32,
}

#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
pub struct ShadowRay {
    pub origin: [f32; 3],
    pub t_max: f32,
    pub dir: [f32; 3],
    pub path: u32,
    pub contrib: [f32; 3],
    pub pad: u32,
}

/// Test-kernel ray (shaders/tests/trace_rays.wgsl).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
pub struct TestRay {
    pub o: [f32; 3],
    pub t_max: f32,
    pub d: [f32; 3],
    pub any_hit: u32,
}

/// BSDF test-kernel query and result (shaders/tests/bsdf_probe.wgsl).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
pub struct BsdfQuery {
    pub wo: [f32; 3],
    pub mode: u32,
    pub wi: [f32; 3],
    pub importance: u32,
    pub u: [f32; 3],
    pub pad0: u32,
    pub ng: [f32; 3],
    pub pad1: u32,
    pub ns: [f32; 3],
    pub pad2: u32,
}

#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
pub struct BsdfResult {
    pub wi: [f32; 3],
    pub pdf: f32,
    pub weight: [f32; 3],
    pub flags: u32,
    pub f: [f32; 3],
    pub pdf_eval: f32,
}

/// A query of the stratified-pair test kernel (shaders/tests/sampling_probe.wgsl): sample l of
/// n, its place u in its run, jitter j and shift.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
pub struct StratifiedQuery {
    pub l: u32,
    pub n: u32,
    pub u: f32,
    pub pad: u32,
    pub j: [f32; 2],
    pub shift: [f32; 2],
}

/// Light-sampling test-kernel query and result (shaders/tests/light_probe.wgsl).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
pub struct LightQuery {
    pub p: [f32; 3],
    pub mode: u32,
    pub u: [f32; 3],
    pub u_sel: f32,
    pub dir: [f32; 3],
    pub pad: u32,
}

#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
pub struct LightResult {
    pub dir: [f32; 3],
    pub pdf: f32,
    pub li: [f32; 3],
    pub delta: u32,
}

/// The viewer's tonemap parameters (shaders/display.wgsl).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
pub struct DisplayParams {
    pub width: u32,
    pub height: u32,
    pub offset: u32,
    pub scale: f32,
}

#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
pub struct FilmPixel {
    pub sum: [f32; 4],
    pub sum_sq: [f32; 4],
}

pub const MISS: u32 = u32::MAX;
pub const NO_LIGHT: u32 = u32::MAX;
pub const WORKGROUP: u32 = 64;
pub const Q_COUNT: usize = 5;
/// The megakernels' slot counter (shaders/types.wgsl `Q_SLOTS`), cleared before each of them.
pub const Q_SLOTS: usize = 4;
/// Slots in one megakernel invocation's run (shaders/types.wgsl `MEGAKERNEL_PATHS`), claimed from
/// the slot counter (shaders/slots.wgsl `claim_slots`).
pub const MEGAKERNEL_PATHS: u32 = 32;
/// Megakernel runs are interleaved across this many neighbouring invocations (shaders/types.wgsl
/// `RUN_LANES`, slots.wgsl `claim_slots`): a CPU adapter's SIMD width, lavapipe's 8 lanes of 32
/// bits in 256-bit vectors, so that one SIMD group traces neighbouring pixels.
pub const RUN_LANES: u32 = 8;
pub const S_COUNT: usize = 12;
pub const S_TRAVERSALS: usize = 8;
pub const S_NODE_VISITS: usize = 9;
pub const S_TRI_TESTS: usize = 10;
pub const S_MAX_SAMPLE: usize = 11;
pub const S_RAYS: usize = 0;
pub const S_SHADOW: usize = 2;
pub const S_NONFINITE: usize = 4;
pub const S_OVERFLOW: usize = 6;

/// (WGSL name, size, [(field, offset)]) of every shared struct, for the layout test. Rust pads
/// that the WGSL struct leaves implicit (its size rounds up to its alignment) are not listed.
pub type LayoutEntry = (&'static str, usize, Vec<(&'static str, usize)>);

macro_rules! layout_of {
    ($t:ty, $name:literal, [$($f:ident),*]) => {
        ($name, std::mem::size_of::<$t>(), vec![$((stringify!($f), std::mem::offset_of!($t, $f))),*])
    };
}

pub fn shared_layouts() -> Vec<LayoutEntry> {
    vec![
        layout_of!(Bvh4Node, "Bvh4Node", [lo_x, hi_x, lo_y, hi_y, lo_z, hi_z, child, count]),
        layout_of!(Material, "Material", [
                base_color, kind, emission, double_sided, spec_f0, metallic, sigma, alpha, ior, spec_f90, base_tex, mr_tex, emissive_tex,
                normal_tex, normal_scale, alpha_mode, alpha_cutoff, base_alpha, transmission, transmission_tex
            ]),
        layout_of!(TexRef, "TexRef", [row0, tex, row1, uv_set]),
        layout_of!(Light, "Light", [position, kind, emission, tri, direction, radius, pmf, area, double_sided, pad, cos_outer, spot_scale, pad1, pad2]),
        layout_of!(AliasEntry, "AliasEntry", [q, alias_index]),
        layout_of!(TexInfo, "TexInfo", [offset, width, height, flags]),
        layout_of!(
            Globals,
            "Globals",
            [
                cam_pos, tan_half_x, cam_right, tan_half_y, cam_up, lens_radius, cam_forward, focus_distance, env_light,
                env_width, env_height, light_count, width, height, max_depth, rr_depth, seed, tri_count, light_paths, pixel_area,
                max_light_vertices, strategy_depth, max_passes, splat_scale, merge_cells, connection_density, pad1, pad2
            ]
        ),
        layout_of!(BatchParams, "BatchParams", [batch_start, batch_size, sample_index, passes, merge_radius, vm_weight, vc_weight, vm_norm]),
        layout_of!(PathState, "PathState", [origin, pixel, dir, depth, throughput, pdf_dir, radiance, rng]),
        layout_of!(Hit, "Hit", [t, tri, b1, b2]),
        layout_of!(SubpathState, "SubpathState", [origin, pixel, dir, length, beta, dvcm, dvc, rng, flags, rr_norm, dvm]),
        layout_of!(LightVertex, "LightVertex", [p, material, ng, length, ns, dvcm, wo, dvc, beta, p_err, tri, b1, b2, dvm]),
        layout_of!(
            ConnectionRay,
            "ConnectionRay",
            [origin, dir, pixel, contrib, strategy, mis_weight]
        ),
        layout_of!(ShadowRay, "ShadowRay", [origin, t_max, dir, path, contrib, pad]),
        layout_of!(FilmPixel, "FilmPixel", [sum, sum_sq]),
        layout_of!(TestRay, "TestRay", [o, t_max, d, any_hit]),
        layout_of!(BsdfQuery, "BsdfQuery", [wo, mode, wi, importance, u, pad0, ng, pad1, ns, pad2]),
        layout_of!(BsdfResult, "BsdfResult", [wi, pdf, weight, flags, f, pdf_eval]),
        layout_of!(LightQuery, "LightQuery", [p, mode, u, u_sel, dir, pad]),
        layout_of!(LightResult, "LightResult", [dir, pdf, li, delta]),
        layout_of!(StratifiedQuery, "StratifiedQuery", [l, n, u, pad, j, shift]),
        layout_of!(DisplayParams, "DisplayParams", [width, height, offset, scale]),
    ]
}
