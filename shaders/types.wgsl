// Structs shared with Rust (src/gpu/layout.rs, src/bvh/mod.rs); tests/layout.rs checks that
// naga's layout of each matches the #[repr(C)] twin.

// Four child boxes, SoA by axis (src/bvh/wide.rs), as load_node decodes them: child k is
// interior node child[k] when count[k] = 0, a leaf of triangles child[k] ..+ count[k], or
// nothing when count[k] = EMPTY_SLOT (bvh.wgsl).
struct Bvh4Node {
    lo_x: vec4f,
    hi_x: vec4f,
    lo_y: vec4f,
    hi_y: vec4f,
    lo_z: vec4f,
    hi_z: vec4f,
    child: vec4u,
    count: vec4u,
}

struct Material {
    base_color: vec3f,
    kind: u32,
    emission: vec3f,
    double_sided: u32,
    // KHR_materials_specular's dielectric f0 (min(((ior−1)/(ior+1))² · specularColor, 1) · specular).
    spec_f0: vec3f,
    metallic: f32,
    // Beer–Lambert σ = −ln(attenuationColor) / attenuationDistance inside a solid dielectric.
    sigma: vec3f,
    // GGX α = roughness².
    alpha: f32,
    ior: f32,
    // dielectric f90 = specularFactor.
    spec_f90: f32,
    // Texture reference indices (NO_TEXTURE for none): baseColor, metallicRoughness, emissive,
    // normal (with its scale).
    base_tex: u32,
    mr_tex: u32,
    emissive_tex: u32,
    normal_tex: u32,
    normal_scale: f32,
    // ALPHA_OPAQUE, ALPHA_MASK (with alpha_cutoff) or ALPHA_BLEND; base_alpha = baseColorFactor.a.
    alpha_mode: u32,
    alpha_cutoff: f32,
    base_alpha: f32,
    // Weight of the glass in glTF's transmission mix (1: all glass; see bsdf.wgsl).
    transmission: f32,
    // transmissionTexture (R scales the glass weight), NO_TEXTURE for none.
    transmission_tex: u32,
}

const ALPHA_OPAQUE: u32 = 0u;
const ALPHA_MASK: u32 = 1u;
const ALPHA_BLEND: u32 = 2u;

// A material's use of a texture: uv' = (dot(row0, (u, v, 1)), dot(row1, (u, v, 1))) on
// TEXCOORD_uv_set (KHR_texture_transform), then texture `tex`.
struct TexRef {
    row0: vec3f,
    tex: u32,
    row1: vec3f,
    uv_set: u32,
}

const NO_TEXTURE: u32 = 0xffffffffu;
const TEX_NEAREST: u32 = 16u;
const TEX_SRGB: u32 = 32u;

// A texture in the texel buffer: RGBA8 texels from `offset`, row 0 at the top; flags: wrap_s
// (bits 0-1), wrap_t (bits 2-3: 0 repeat, 1 clamp, 2 mirror), TEX_NEAREST, TEX_SRGB.
struct TexInfo {
    offset: u32,
    width: u32,
    height: u32,
    flags: u32,
}

const LIGHT_AREA: u32 = 0u;
const LIGHT_POINT: u32 = 1u;
const LIGHT_DIRECTIONAL: u32 = 2u;
const LIGHT_SPOT: u32 = 3u;
const LIGHT_ENV: u32 = 4u;

struct Light {
    // Point, spot: position; directional, environment: the scene's bounding-sphere centre.
    position: vec3f,
    kind: u32,
    // Point: radiant intensity I; directional: irradiance E; area: radiance Le.
    emission: vec3f,
    tri: u32,
    // Directional: the direction light travels; spot: its axis.
    direction: vec3f,
    // Directional, environment: the bounding-sphere radius (their emission disk).
    radius: f32,
    // Probability of choosing this light (∝ power), the same everywhere it is used.
    pmf: f32,
    area: f32,
    double_sided: u32,
    pad: u32,
    // Spot: glTF's falloff t = clamp((cos θ − cos_outer) · spot_scale, 0, 1), factor t².
    cos_outer: f32,
    spot_scale: f32,
    pad1: u32,
    pad2: u32,
}

struct AliasEntry {
    q: f32,
    alias_index: u32,
}

// Per-scene constants (uniform).
struct Globals {
    cam_pos: vec3f,
    tan_half_x: f32,
    cam_right: vec3f,
    tan_half_y: f32,
    cam_up: vec3f,
    lens_radius: f32,
    cam_forward: vec3f,
    focus_distance: f32,
    // The environment: its light's index and its map's size.
    env_light: u32,
    env_width: u32,
    env_height: u32,
    light_count: u32,
    width: u32,
    height: u32,
    max_depth: u32,
    rr_depth: u32,
    seed: u32,
    tri_count: u32,
    // Light subpaths per pass (one per pixel): N_L of SmallVCM's camera dVCM and t = 1 splats.
    light_paths: f32,
    // Pixel area on the image plane at distance 1: the camera pdf is 1 / (pixel_area · cos³θ).
    pixel_area: f32,
    // Light vertices stored per light subpath (BDPT).
    max_light_vertices: u32,
    // Strategy images are kept for s + t − 2 ≤ this depth (0xffffffff: none).
    strategy_depth: u32,
    // Layers the splat counters hold: the most passes one batch can carry.
    max_passes: u32,
    // Fixed-point splat units per unit of radiance: 2^24 / (the scene's radiance scale, rounded
    // to a power of two), so the splats' resolution and range are relative to the scene's
    // brightness (src/render/wavefront.rs `splat_scale`).
    splat_scale: f32,
    // Vertex merging (VCM, PPM): the hash grid's bucket count (a power of two); the radius is
    // the batch's (BatchParams).
    merge_cells: u32,
    // The light vertex cache's connection density n_c (mis.wgsl connection_density).
    connection_density: f32,
    pad1: u32,
    pad2: u32,
}

// Per-batch parameters (uniform, dynamic offset: many batches in one submission).
struct BatchParams {
    batch_start: u32,
    batch_size: u32,
    sample_index: u32,
    // Whole passes in this batch (1 when the batch is part of one pass).
    passes: u32,
    // Vertex merging's constants for this batch's iteration (MergeParams in mis.wgsl), computed
    // once on the host (`Renderer::batch_params`); 0 without merging.
    merge_radius: f32,
    vm_weight: f32,
    vc_weight: f32,
    vm_norm: f32,
}

// One camera path of the wavefront (pbrt-v4's PixelSampleState + RayWorkItem).
struct PathState {
    origin: vec3f,
    pixel: u32,
    dir: vec3f,
    depth: u32,
    throughput: vec3f,
    // Solid-angle pdf of the sampled direction; 0 after a camera ray (emission counted fully).
    pdf_dir: f32,
    radiance: vec3f,
    rng: u32,
}

// One subpath of light tracing / BDPT, with SmallVCM's MIS quantities (Georgiev 2012, §4-5).
struct SubpathState {
    origin: vec3f,
    pixel: u32,
    dir: vec3f,
    // Number of segments so far (SmallVCM's mPathLength).
    length: u32,
    beta: vec3f,
    dvcm: f32,
    dvc: f32,
    rng: u32,
    // SUBPATH_* bits.
    flags: u32,
    // 1 / max component of the throughput the subpath started with: Russian roulette compares
    // the throughput relative to its start, so survival does not depend on the scene's scale or
    // its lights' brightness (a light subpath starts at Le · A · π / pmf, not at 1).
    rr_norm: f32,
    // SmallVCM's dVM (vertex merging; 0 when merging is off).
    dvm: f32,
}

// The subpath starts at an infinitely distant light: no 1/r² at its first segment (SmallVCM).
const SUBPATH_INFINITE: u32 = 1u;
// Every vertex so far is specular (PPM counts emitters only on such camera paths, SmallVCM).
const SUBPATH_SPECULAR: u32 = 2u;

// A stored light subpath vertex (not the light point itself).
struct LightVertex {
    p: vec3f,
    material: u32,
    ng: vec3f,
    length: u32,
    ns: vec3f,
    dvcm: f32,
    // Direction toward the previous vertex of the light subpath.
    wo: vec3f,
    dvc: f32,
    beta: vec3f,
    // Largest component of the position's rounding error bound (for offsetting rays to it).
    p_err: f32,
    // Where on which triangle (for textured materials).
    tri: u32,
    b1: f32,
    b2: f32,
    dvm: f32,
}

// A connection (shadow) ray whose unoccluded contribution is splatted into a pixel: the segment
// from origin to origin + dir, tested for t in (0, CONNECTION_T_MAX). No explicit padding (the
// size rounds up to 64 bytes): lavapipe stores every member written, pads included.
struct ConnectionRay {
    origin: vec3f,
    dir: vec3f,
    pixel: u32,
    contrib: vec3f,
    // s | t << 16, and the MIS weight: read for the strategy images only.
    strategy: u32,
    mis_weight: f32,
}

// Where a connection segment's test ends, as a fraction of its length: short of the far vertex,
// whose own surface the offset origin (connection_between) keeps behind it.
const CONNECTION_T_MAX: f32 = 1.0 - 1e-4;

struct Hit {
    t: f32,
    tri: u32,
    b1: f32,
    b2: f32,
}

struct ShadowRay {
    origin: vec3f,
    t_max: f32,
    dir: vec3f,
    path: u32,
    contrib: vec3f,
    pad: u32,
}

struct FilmPixel {
    sum: vec4f,
    sum_sq: vec4f,
}

// Whether the film also sums each pixel's squared samples (sum_sq, for its sample variance:
// RenderSettings::variance). Without, sum_sq stays 0 and accumulate and splat load and store half
// the film's words: each access is a loop over the SIMD lanes on a CPU adapter.
override FILM_VARIANCE: bool = true;

// Queue counters (atomic<u32> in shaders).
const Q_RAYS: u32 = 0u;        // rays to intersect and shade this bounce
const Q_RAYS_NEXT: u32 = 1u;   // continuation rays pushed by shade
const Q_SHADOW_NEXT: u32 = 2u; // shadow rays pushed by shade
const Q_SHADOW: u32 = 3u;      // shadow rays to trace this bounce
const Q_SLOTS: u32 = 4u;       // the megakernels' next batch slot (slots.wgsl `claim_slots`)
// Slots in one megakernel invocation's run (src/gpu/layout.rs MEGAKERNEL_PATHS).
const MEGAKERNEL_PATHS: u32 = 32u;
// Runs interleaved across this many neighbouring invocations (slots.wgsl `claim_slots`; src/gpu/layout.rs RUN_LANES).
const RUN_LANES: u32 = 8u;
const Q_COUNT: u32 = 5u;
// Pixels of one light vertex cache group (src/render/wavefront.rs CACHE_GROUP; shade_camera).
const CACHE_GROUP: u32 = 4096u;

// Stats (u32 pairs, lo/hi): rays traced, shadow rays traced, non-finite samples dropped.
const S_RAYS: u32 = 0u;
const S_SHADOW: u32 = 2u;
const S_NONFINITE: u32 = 4u;
const S_OVERFLOW: u32 = 6u;
// Traversal statistics (only with COUNT_TRAVERSAL): rays traced, node visits, triangle tests.
const S_TRAVERSALS: u32 = 8u;
const S_NODE_VISITS: u32 = 9u;
const S_TRI_TESTS: u32 = 10u;
// The largest pixel sample (one path's, or one pass's splats), as f32 bits: for ≥ 0 floats the
// u32 order is the float order, so atomicMax finds it. Fireflies show here before in the mean.
const S_MAX_SAMPLE: u32 = 11u;
const S_COUNT: u32 = 12u;

const MISS: u32 = 0xffffffffu;
const NO_LIGHT: u32 = 0xffffffffu;
const WORKGROUP: u32 = 64u;
