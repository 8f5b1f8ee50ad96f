//! The wavefront integrators: a batch of paths in a state buffer, advanced bounce by bounce
//! through stages that each run only on the paths queued for them (indirect dispatch).
//!
//!   pt:   generate → { intersect → shade → advance → shadow } × (D + 1) → accumulate
//!   lt:   generate_light → { intersect → shade_light → advance → connect } × (D + 1) → splat
//!   bdpt: generate_light → { intersect → shade_light → advance → connect } × (D + 1)
//!         → [cache_light_vertices → index_light_vertices] → generate_camera → { intersect → shade_camera → advance → connect } × (D + 1) → splat
//!         (the mixed kernel: megakernel_light, and intersect_shade_camera for intersect → shade_camera)
//!   vcm, ppm: as bdpt, with vertex merging's grid built after the light subpaths:
//!         … → [cache_light_vertices → index_light_vertices] → grid_count → grid_scan → grid_scatter → grid_sort → generate_camera → …
//!
//! (`splat` runs once per pass, after all batches.) Each stage is one Rust call and one WGSL
//! entry point of the same name.

use super::profiler::{Profiler, StageTimes};
use super::scene_gpu::{bind_all, storage_layout, SceneGpu};
use super::{merge_strategy_count, strategy_count, strategy_of, Connections, Integrator, Kernel, MisHeuristic, RenderSettings, Stats, Strategy};
use crate::film::Film;
use crate::gpu::layout::{self, BatchParams, ConnectionRay, FilmPixel, Globals, Hit, LightVertex, PathState, ShadowRay, SubpathState, WORKGROUP};
use crate::gpu::{readback, shader, Gpu};
use crate::scene::{Camera, Scene};
use anyhow::{bail, Context, Result};
use std::collections::HashMap;

const PARAM_SLOTS: u32 = 64;
/// Vertex merging's default initial radius, relative to the scene's bounding sphere (SmallVCM).
pub const DEFAULT_RADIUS_FACTOR: f32 = 0.003;
/// Paths a batch should hold at least, if the device allows (small images: several passes).
const PATHS_IN_FLIGHT: u64 = 1 << 16;
const MAX_PASSES_PER_BATCH: u64 = 256;
/// Pixels of one light vertex cache group (shade_camera.wgsl CACHE_GROUP): each camera vertex
/// connects to vertices of its group's light subpaths, so batches are cut at group boundaries
/// and the image does not depend on the batch size.
pub const CACHE_GROUP: u32 = 4096;
/// Bounces encoded before the host checks whether any path is still alive: paths rarely live
/// long under Russian roulette, and every encoded bounce costs four dispatches even when empty.
const BOUNCES_PER_CHECK: usize = 8;

/// A subpath pass's stages: its megakernel, or the wavefront's generate, then per bounce
/// intersect, shade, advance and the shade's shadow or connection rays; `intersect_shade`, where
/// the pass has one, is intersect and shade in one dispatch.
struct SubpathPass {
    megakernel: &'static str,
    generate: &'static str,
    shade: &'static str,
    intersect_shade: Option<&'static str>,
    shadow: &'static str,
}

/// How a subpath pass runs.
#[derive(Clone, Copy, PartialEq)]
enum PassKernel {
    Megakernel,
    Wavefront,
    /// The wavefront with intersect and shade fused (`SubpathPass::intersect_shade`).
    FusedWavefront,
}

impl SubpathPass {
    /// Its stages, and whether each writes indirect dispatch sizes.
    fn stages(&self, kernel: PassKernel) -> Vec<(&'static str, bool)> {
        if kernel == PassKernel::Megakernel {
            return vec![(self.megakernel, false)];
        }
        let mut list = vec![(self.generate, true)];
        list.extend(self.bounce(kernel).into_iter().map(|name| (name, false)));
        list.extend([("advance", true), (self.shadow, false)]);
        list
    }

    /// The stages that trace and shade one bounce, in order.
    fn bounce(&self, kernel: PassKernel) -> Vec<&'static str> {
        match (kernel, self.intersect_shade) {
            (PassKernel::FusedWavefront, Some(fused)) => vec![fused],
            _ => vec!["intersect", self.shade],
        }
    }
}

/// Path tracing's paths.
const PT_PATHS: SubpathPass = SubpathPass { megakernel: "megakernel", generate: "generate", shade: "shade", intersect_shade: None, shadow: "shadow" };
/// Light subpaths (light tracing, and the first pass of BDPT, VCM, PPM).
const LIGHT_SUBPATHS: SubpathPass = SubpathPass { megakernel: "megakernel_light", generate: "generate_light", shade: "shade_light", intersect_shade: None, shadow: "connect" };
/// BDPT's (VCM's, PPM's) camera subpaths.
const CAMERA_SUBPATHS: SubpathPass =
    SubpathPass { megakernel: "megakernel_camera", generate: "generate_camera", shade: "shade_camera", intersect_shade: Some("intersect_shade_camera"), shadow: "connect" };

/// The smallest image `Kernel::Auto` traces with the megakernel.
const MEGAKERNEL_MIN_PIXELS: u64 = 64 * 64;


/// The stages each integrator runs, and whether a stage writes indirect dispatch sizes: each
/// subpath pass as its megakernel or as the wavefront's stages, as `kernel` (resolved) says.
fn stage_list(integrator: Integrator, kernel: Kernel) -> Vec<(&'static str, bool)> {
    // VCM and PPM: the light vertices sorted into the hash grid before the camera subpaths start.
    const GRID: [(&str, bool); 4] = [("grid_count", false), ("grid_scan", false), ("grid_scatter", false), ("grid_sort", false)];
    let light = LIGHT_SUBPATHS.stages(light_kernel(kernel));
    let camera = CAMERA_SUBPATHS.stages(camera_kernel(kernel));
    let mut list = match integrator {
        Integrator::Pt => [PT_PATHS.stages(camera_kernel(kernel)), vec![("accumulate", false)]].concat(),
        Integrator::Lt => [light, vec![("splat", false)]].concat(),
        Integrator::Bdpt => [light, cache_stages(), camera, vec![("splat", false)]].concat(),
        Integrator::Vcm | Integrator::Ppm => [light, cache_stages(), GRID.to_vec(), camera, vec![("splat", false)]].concat(),
    };
    let mut seen = std::collections::HashSet::new();
    list.retain(|(name, _)| seen.insert(*name));
    list
}

/// The light vertex cache's index, built between the light and camera passes; only with
/// `--connections cache` (the renderer builds them for that alone).
const CACHE_STAGES: [&str; 2] = ["cache_light_vertices", "index_light_vertices"];

/// The modules a wavefront or megakernel stage is composed of, in order, before its own
/// (`stages/NAME`): path tracing's or the bidirectional integrators' (`merges`: VCM's and PPM's
/// grid), with the control bindings where the stage writes dispatch sizes, and the feature
/// modules the scene chose (`SceneGpu::feature_modules`). Also what tests/layout.rs validates.
pub fn stage_modules(bidirectional: bool, merges: bool, control: bool, feature_modules: &[&'static str]) -> Vec<&'static str> {
    let mut mods = vec!["types", "bindings_scene", if bidirectional { "bindings_bdpt" } else { "bindings_wavefront" }];
    if control {
        mods.push("bindings_control");
    }
    mods.extend(feature_modules);
    mods.extend(["passes", "slots", "largest_sample", "rng", "math", "sampling", "bvh", "traversal_count", "camera", "interaction", "lights", "microfacet", "bsdf"]);
    if bidirectional {
        mods.extend(["mis", "splat", "connection", "light_path", "camera_path", "subpaths", "scan", if merges { "merging" } else { "merging_none" }]);
    } else {
        mods.push("path");
    }
    mods
}

/// The AOV stage's modules, its own included.
pub fn aov_modules(feature_modules: &[&'static str]) -> Vec<&'static str> {
    let mut mods = vec!["types", "bindings_scene", "bindings_aov"];
    mods.extend(feature_modules);
    mods.extend(["passes", "rng", "math", "sampling", "bvh", "traversal_count_none", "camera", "interaction", "stages/aov"]);
    mods
}

fn cache_stages() -> Vec<(&'static str, bool)> {
    CACHE_STAGES.iter().map(|&name| (name, false)).collect()
}

/// How light subpaths run (`kernel` resolved: never `Auto`).
fn light_kernel(kernel: Kernel) -> PassKernel {
    match kernel {
        Kernel::Megakernel | Kernel::Mixed => PassKernel::Megakernel,
        _ => PassKernel::Wavefront,
    }
}

/// How camera subpaths (path tracing's paths) run: the mixed kernel's camera wavefront fuses
/// intersect and shade where the pass has such a stage (BDPT's, VCM's, PPM's camera subpaths).
fn camera_kernel(kernel: Kernel) -> PassKernel {
    match kernel {
        Kernel::Megakernel => PassKernel::Megakernel,
        Kernel::Mixed => PassKernel::FusedWavefront,
        _ => PassKernel::Wavefront,
    }
}

/// Buckets of vertex merging's hash grid for a batch of `b` light subpaths: a power of two near
/// the batch size (SmallVCM sizes its table to the photon count), so a bucket holds few cells.
fn merge_cells(b: u64) -> u32 {
    b.next_power_of_two().clamp(1 << 12, 1 << 22) as u32
}

pub struct Renderer {
    errors: std::sync::Arc<std::sync::Mutex<Vec<String>>>,
    device: wgpu::Device,
    queue: wgpu::Queue,
    pub scene: SceneGpu,
    pub settings: RenderSettings,
    /// How the subpath passes are dispatched: the settings' `Kernel`, resolved for this adapter,
    /// image and integrator (never `Auto`).
    pub kernel: Kernel,
    pub camera: Camera,
    pub batch_size: u32,
    pipelines: HashMap<&'static str, (wgpu::ComputePipeline, bool)>,
    wave_groups: [wgpu::BindGroup; 2],
    batch_group: wgpu::BindGroup,
    control_group: wgpu::BindGroup,
    params: wgpu::Buffer,
    params_stride: u64,
    film: wgpu::Buffer,
    stats: wgpu::Buffer,
    args: wgpu::Buffer,
    counters: wgpu::Buffer,
    strategy_film: wgpu::Buffer,
    strategy_images: u32,
    /// Samples per pixel accumulated so far.
    pub samples: u32,
    /// First pixel of the pass in progress (0 between passes): see `render_paths`.
    pub cursor: u32,
    splats: [wgpu::Buffer; 2],
    /// First-hit buffers (`aov` stage): pipeline, its group 1, the per-pixel sums.
    aov: Option<(wgpu::ComputePipeline, wgpu::BindGroup, wgpu::Buffer)>,
    globals: Globals,
    /// Vertex merging's first radius r₀ (scene units).
    merge_r0: f32,
    profiler: Option<Profiler>,
}

fn rw_buffer(device: &wgpu::Device, label: &str, size: u64, extra: wgpu::BufferUsages) -> wgpu::Buffer {
    device.create_buffer(&wgpu::BufferDescriptor {
        label: Some(label),
        size: size.max(256), // never smaller than one element of any struct bound
        usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC | wgpu::BufferUsages::COPY_DST | extra,
        mapped_at_creation: false,
    })
}

impl Renderer {
    pub fn new(gpu: &Gpu, scene: &Scene, settings: RenderSettings) -> Result<Renderer> {
        let camera = scene.camera(settings.camera.as_deref())?;
        let scene_gpu = SceneGpu::build(gpu, scene, settings.general_pipelines, settings.data_layer_rows)?;
        Self::with_scene(gpu, scene_gpu, camera, settings)
    }

    pub fn with_scene(gpu: &Gpu, scene: SceneGpu, camera: Camera, settings: RenderSettings) -> Result<Renderer> {
        let device = gpu.device.clone();
        let (w, h) = (settings.width, settings.height);
        if w == 0 || h == 0 {
            bail!("image size {w}×{h}: width and height must be at least 1");
        }
        let pixels = w as u64 * h as u64;
        let max_binding = gpu.limits.max_storage_buffer_binding_size as u64;
        let film_bytes = pixels * std::mem::size_of::<FilmPixel>() as u64;
        // 2³⁰ pixels at most: the shaders divide by the pixel count with math.wgsl `div_mod`.
        if film_bytes > max_binding || pixels > 1 << 30 {
            bail!(
                "image {w}×{h} needs a {} MiB film, over this device's storage binding limit of {} MiB",
                film_bytes >> 20,
                max_binding >> 20
            );
        }
        let integrator = settings.integrator;
        let bidirectional = integrator != Integrator::Pt;
        // Where each measured faster (docs/performance.md, sessions 9, 13 and 24): on a CPU
        // adapter, images of 64² pixels and up, the megakernels for path tracing, light tracing
        // and BDPT (since its camera megakernel traces each light sample with the next extension
        // ray), the wavefront for VCM and PPM (no gain measured). Below 64² a batch is many
        // passes of few pixels and the wavefront was faster (1.3–2.2× at 24×18). On GPUs queues
        // keep the SIMD lanes coherent and a megakernel's registers cost occupancy.
        let cpu_auto = gpu.info.device_type == wgpu::DeviceType::Cpu && pixels >= MEGAKERNEL_MIN_PIXELS;
        let kernel = match settings.kernel {
            Kernel::Auto if !cpu_auto || integrator.merges() => Kernel::Wavefront,
            Kernel::Auto => Kernel::Megakernel,
            k => k,
        };
        // Light vertices kept per light subpath (BDPT): vertex k is connected to camera vertices
        // m ≥ 1 with k + m ≤ D; merged (VCM, PPM) with those with k + m ≤ D + 1.
        let max_lv = match integrator {
            _ if integrator.merges() => settings.max_depth.max(1),
            Integrator::Bdpt => settings.max_depth.saturating_sub(1).max(1),
            _ => 1,
        };
        // Connection rays per path in one queue: one (t = 1, or NEE) plus one per light vertex;
        // light tracing's first queue also holds generate_light's s = 1, t = 1 rays. Through the
        // cache a camera vertex makes at most ⌈n_c · |C| / N_L⌉ ≤ ⌈n_c · max_lv⌉ connections.
        let n_c = settings.connection_density();
        let cache = matches!(integrator, Integrator::Bdpt | Integrator::Vcm) && settings.connections() == Connections::Cache;
        if let Some(e) = settings.connection_density_error() {
            bail!(e);
        }
        let density = n_c.max(1.0) as f64;
        let rays_per_path = match integrator {
            Integrator::Pt => 1,
            Integrator::Lt => 2,
            Integrator::Bdpt | Integrator::Vcm | Integrator::Ppm => 1 + (density * max_lv as f64).ceil() as u64,
        };
        let shadow_size = if bidirectional { std::mem::size_of::<ConnectionRay>() } else { std::mem::size_of::<ShadowRay>() } as u64;
        // Batch: the whole image if it fits the device, else chunks of it.
        let per_path = if bidirectional { std::mem::size_of::<SubpathState>() } else { std::mem::size_of::<PathState>() } as u64;
        let lv_size = std::mem::size_of::<LightVertex>() as u64;
        let mut device_cap = (max_binding / per_path)
            .min(max_binding / (shadow_size * rays_per_path))
            .min(gpu.limits.max_compute_workgroups_per_dimension as u64 * WORKGROUP as u64)
            .min(1 << 21);
        if integrator.bidirectional_camera() {
            device_cap = device_cap.min(max_binding / (lv_size * max_lv as u64));
        }
        if integrator.merges() {
            // The merge grid: 2H + 1 cell words and one index per light vertex.
            device_cap = device_cap.min((max_binding / 4 - 2 * merge_cells(device_cap) as u64 - 1) / max_lv as u64);
        }
        // Small images carry several whole passes per batch (enough paths to keep the device
        // busy); large ones split a pass into batches.
        let wanted = settings.batch_size.map(|b| b as u64).unwrap_or(pixels.max(PATHS_IN_FLIGHT)).max(1).min(device_cap);
        // Vertex merging's iteration is the batch (its light vertices, radius and grid), so VCM and
        // PPM batches hold one pass at most: the batches then follow from the image and the
        // device alone, never from how many samples a call asks for (`render` sizes its calls by
        // elapsed time, which made the image depend on the machine's speed).
        let max_passes = if wanted >= 2 * pixels && !integrator.merges() { (wanted / pixels).min(MAX_PASSES_PER_BATCH) } else { 1 };
        let mut batch_size = if max_passes > 1 { max_passes * pixels } else { wanted.min(pixels) };
        if cache && batch_size < pixels {
            // Whole cache groups: rounded down, or up to one group (within the device's cap).
            let g = CACHE_GROUP as u64;
            if device_cap < g {
                bail!("the light vertex cache needs batches of {g} paths; this device holds {device_cap} (use --connections paired)");
            }
            batch_size = if batch_size >= g { batch_size / g * g } else { g.min(pixels) };
        }
        let batch_size = batch_size as u32;
        let b = batch_size as u64;
        let none = wgpu::BufferUsages::empty();
        let paths = rw_buffer(&device, "paths", b * per_path, none);
        let hits = rw_buffer(&device, "hits", b * std::mem::size_of::<Hit>() as u64, none);
        let queue_a = rw_buffer(&device, "ray queue A", b * 4, none);
        let queue_b = rw_buffer(&device, "ray queue B", b * 4, none);
        let shadow = rw_buffer(&device, "shadow rays", b * rays_per_path * shadow_size, none);
        let counters = rw_buffer(&device, "queue counters", layout::Q_COUNT as u64 * 4, none);
        let film = rw_buffer(&device, "film", film_bytes, none);
        let stats = rw_buffer(&device, "stats", layout::S_COUNT as u64 * 4, none);
        let args = rw_buffer(&device, "dispatch args", 8 * 4, wgpu::BufferUsages::INDIRECT);
        let lv_count = if integrator.bidirectional_camera() { b * max_lv as u64 } else { 1 };
        let cells = merge_cells(b);
        let grid_words = if integrator.merges() { 2 * cells as u64 + 1 + lv_count } else { 1 };
        let merge_grid = rw_buffer(&device, "merge grid", grid_words * 4, none);
        let light_vertices = rw_buffer(&device, "light vertices", lv_count * lv_size, none);
        let vertex_count = rw_buffer(&device, "light vertex counts", b * 4, none);
        // Offsets and total (b + 1 words), then with the cache one index per cache vertex.
        let index_words = if cache { b + 1 + lv_count } else { b + 1 };
        let vertex_offsets = rw_buffer(&device, "light vertex cache index", index_words * 4, none);
        let splat_buf = rw_buffer(&device, "splat", if bidirectional { max_passes * pixels * 24 } else { 16 }, none);
        let strategy_depth = settings.strategy_depth.filter(|_| bidirectional);
        let strategy_images = strategy_depth.map(|d| strategy_count(d) + if integrator.merges() { merge_strategy_count(d) } else { 0 }).unwrap_or(0);
        let strategy_bytes = strategy_images as u64 * 2 * max_passes * pixels * 24;
        if strategy_bytes > max_binding {
            bail!(
                "strategy images up to depth {} need {} MiB, over this device's storage binding limit of {} MiB: lower the depth or the resolution",
                strategy_depth.unwrap_or(0),
                strategy_bytes >> 20,
                max_binding >> 20
            );
        }
        let strategies = rw_buffer(&device, "strategy splats", strategy_bytes, none);
        let strategy_film = rw_buffer(&device, "strategy images", strategy_images as u64 * 2 * film_bytes, none);
        if strategy_images as u64 * 2 * film_bytes > max_binding {
            bail!("strategy images up to depth {} need more than this device's storage binding limit of {} MiB", strategy_depth.unwrap_or(0), max_binding >> 20);
        }
        for (what, bytes) in [("light vertices", lv_count * lv_size), ("connection rays", b * rays_per_path * shadow_size), ("the merge grid", grid_words * 4)] {
            if bytes > max_binding {
                bail!("{what} need {} MiB per batch, over this device's storage binding limit of {} MiB", bytes >> 20, max_binding >> 20);
            }
        }

        let wave_layout = storage_layout(&device, "wavefront", if bidirectional { 15 } else { 8 }, false);
        let control_layout = storage_layout(&device, "control", 1, false);
        let batch_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("batch"),
            entries: &[wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::COMPUTE,
                ty: wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Uniform,
                    has_dynamic_offset: true,
                    min_binding_size: wgpu::BufferSize::new(std::mem::size_of::<BatchParams>() as u64),
                },
                count: None,
            }],
        });
        let wave = |qa: &wgpu::Buffer, qb: &wgpu::Buffer| {
            let mut all = vec![&paths, &hits, qa, qb, &shadow, &counters, &film, &stats];
            if bidirectional {
                all.extend([&light_vertices, &vertex_count, &splat_buf, &strategies, &strategy_film, &vertex_offsets, &merge_grid]);
            }
            bind_all(&device, "wavefront", &wave_layout, &all)
        };
        // Ping-pong: bounce k reads the queue bounce k−1 wrote.
        let wave_groups = [wave(&queue_a, &queue_b), wave(&queue_b, &queue_a)];
        let control_group = bind_all(&device, "control", &control_layout, &[&args]);
        let params_stride = (std::mem::size_of::<BatchParams>() as u64).next_multiple_of(gpu.limits.min_uniform_buffer_offset_alignment as u64);
        let params = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("batch params"),
            size: params_stride * PARAM_SLOTS as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let batch_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("batch"),
            layout: &batch_layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: wgpu::BindingResource::Buffer(wgpu::BufferBinding {
                    buffer: &params,
                    offset: 0,
                    size: wgpu::BufferSize::new(std::mem::size_of::<BatchParams>() as u64),
                }),
            }],
        });

        let with_control = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("stage + control"),
            bind_group_layouts: &[Some(&scene.layout), Some(&wave_layout), Some(&batch_layout), Some(&control_layout)],
            immediate_size: 0,
        });
        let plain = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("stage"),
            bind_group_layouts: &[Some(&scene.layout), Some(&wave_layout), Some(&batch_layout)],
            immediate_size: 0,
        });
        let mut overrides = scene.overrides();
        overrides.push(("MIS_POWER", if settings.mis == MisHeuristic::Power { 1.0 } else { 0.0 }));
        overrides.push(("BDPT", if integrator.bidirectional_camera() { 1.0 } else { 0.0 }));
        overrides.push(("VERTEX_MERGING", if integrator.merges() { 1.0 } else { 0.0 }));
        overrides.push(("VERTEX_CONNECTION", if integrator == Integrator::Ppm { 0.0 } else { 1.0 }));
        overrides.push(("LIGHT_VERTEX_CACHE", if cache { 1.0 } else { 0.0 }));
        overrides.push(("STRATEGY_IMAGES", if strategy_images > 0 { 1.0 } else { 0.0 }));
        overrides.push(("COUNT_TRAVERSAL", if settings.count_traversal { 1.0 } else { 0.0 }));
        overrides.push(("FILM_VARIANCE", if settings.variance { 1.0 } else { 0.0 }));
        let feature_modules = scene.feature_modules();
        let stage = |name: &'static str, layout: &wgpu::PipelineLayout, control: bool| -> Result<wgpu::ComputePipeline> {
            let mut mods = stage_modules(bidirectional, integrator.merges(), control, &feature_modules);
            let path = format!("stages/{name}");
            mods.push(&path);
            let src = shader::compose(&mods);
            let mut constants = shader::declared_overrides(&src, &overrides);
            if bidirectional {
                // Light and camera megakernels trace their connections where they are made.
                constants.push(("INLINE_CONNECTIONS", if name.starts_with("megakernel") { 1.0 } else { 0.0 }));
            }
            gpu.checked(&format!("building stage '{name}'"), || {
                let module = shader::create_module(&device, name, &src, gpu.shader_checks());
                device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
                    label: Some(name),
                    layout: Some(layout),
                    module: &module,
                    entry_point: Some(name),
                    compilation_options: wgpu::PipelineCompilationOptions { constants: &constants, zero_initialize_workgroup_memory: false },
                    cache: None,
                })
            })
        };
        let aov = if settings.aovs {
            let aov_film = rw_buffer(&device, "aov film", pixels * 48, none);
            let aov_layout = storage_layout(&device, "aov", 1, false);
            let group = bind_all(&device, "aov", &aov_layout, &[&aov_film]);
            let pl = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                label: Some("aov"),
                bind_group_layouts: &[Some(&scene.layout), Some(&aov_layout), Some(&batch_layout)],
                immediate_size: 0,
            });
            let src = shader::compose(&aov_modules(&feature_modules));
            let constants = shader::declared_overrides(&src, &overrides);
            let pipeline = gpu.checked("building stage 'aov'", || {
                let module = shader::create_module(&device, "aov", &src, gpu.shader_checks());
                device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
                    label: Some("aov"),
                    layout: Some(&pl),
                    module: &module,
                    entry_point: Some("aov"),
                    compilation_options: wgpu::PipelineCompilationOptions { constants: &constants, zero_initialize_workgroup_memory: false },
                    cache: None,
                })
            })?;
            Some((pipeline, group, aov_film))
        } else {
            None
        };
        let mut pipelines = HashMap::new();
        for (name, control) in stage_list(integrator, kernel) {
            if CACHE_STAGES.contains(&name) && !cache {
                continue; // only the stages the settings need
            }
            let p = stage(name, if control { &with_control } else { &plain }, control)?;
            pipelines.insert(name, (p, control));
        }

        let fov_t = (0.5 * camera.yfov).tan();
        let globals = Globals {
            cam_pos: camera.position.into(),
            tan_half_x: fov_t * w as f32 / h as f32,
            cam_right: camera.right.into(),
            tan_half_y: fov_t,
            cam_up: camera.up.into(),
            lens_radius: camera.aperture_radius,
            cam_forward: camera.forward.into(),
            focus_distance: camera.focus_distance,
            env_light: scene.env_light,
            env_width: scene.env_size.0,
            env_height: scene.env_size.1,
            light_count: scene.lights.len() as u32,
            width: w,
            height: h,
            max_depth: settings.max_depth,
            rr_depth: settings.rr_depth,
            seed: settings.seed,
            tri_count: scene.tri_count,
            light_paths: pixels as f32,
            pixel_area: 4.0 * fov_t * fov_t * (w as f32 / h as f32) / pixels as f32,
            max_light_vertices: max_lv,
            max_passes: max_passes as u32,
            strategy_depth: strategy_depth.unwrap_or(u32::MAX),
            splat_scale: splat_scale(scene.radiance_scale),
            merge_cells: cells,
            connection_density: n_c,
            ..Default::default()
        };
        let mut r = Renderer {
            errors: gpu.errors.clone(),
            queue: gpu.queue.clone(),
            device,
            merge_r0: settings.radius.unwrap_or(DEFAULT_RADIUS_FACTOR * scene.scene_radius),
            scene,
            settings,
            kernel,
            camera,
            batch_size,
            pipelines,
            wave_groups,
            batch_group,
            control_group,
            params,
            params_stride,
            film,
            stats,
            args,
            counters,
            splats: [splat_buf.clone(), strategies.clone()],
            aov,
            cursor: 0,
            strategy_film,
            strategy_images,
            samples: 0,
            globals,
            profiler: None,
        };
        r.write_globals(globals);
        Ok(r)
    }

    /// How this renderer dispatches its subpath passes, for reports.
    pub fn kernel_name(&self) -> &'static str {
        let name = |k: PassKernel| if k == PassKernel::Megakernel { "megakernel" } else { "wavefront" };
        match (self.settings.integrator, self.kernel) {
            (Integrator::Pt, k) => name(camera_kernel(k)),
            (Integrator::Lt, k) => name(light_kernel(k)),
            (_, Kernel::Mixed) => "mixed: light megakernel, camera wavefront (intersect and shade fused)",
            (_, k) => name(camera_kernel(k)),
        }
    }

    fn write_globals(&mut self, g: Globals) {
        self.globals = g;
        self.queue.write_buffer(&self.scene.globals, 0, bytemuck::bytes_of(&g));
    }

    /// Timestamps for every stage pass from now on (needs TIMESTAMP_QUERY).
    pub fn enable_profiling(&mut self, gpu: &Gpu) -> Result<()> {
        if !gpu.timestamps {
            bail!("adapter '{}' has no timestamp queries: per-stage GPU time is unavailable", gpu.info.name);
        }
        self.profiler = Some(Profiler::new(&self.device));
        Ok(())
    }

    fn pixels(&self) -> u32 {
        self.settings.width * self.settings.height
    }

    /// One stage = one compute pass (so each can carry its own timestamps).
    fn stage(
        &mut self,
        enc: &mut wgpu::CommandEncoder,
        name: &'static str,
        parity: usize,
        params_offset: u32,
        dispatch: Dispatch,
    ) {
        let ts_index = self.profiler.as_mut().and_then(|p| p.next(name));
        let timestamp_writes = match (&self.profiler, ts_index) {
            (Some(p), Some(i)) => Some(wgpu::ComputePassTimestampWrites {
                query_set: &p.query_set,
                beginning_of_pass_write_index: Some(i),
                end_of_pass_write_index: Some(i + 1),
            }),
            _ => None,
        };
        let (pipeline, control) = self.pipelines.get(name).unwrap_or_else(|| panic!("stage {name} is not built for this integrator"));
        let mut pass = enc.begin_compute_pass(&wgpu::ComputePassDescriptor { label: Some(name), timestamp_writes });
        pass.set_pipeline(pipeline);
        pass.set_bind_group(0, &self.scene.bind_group, &[]);
        pass.set_bind_group(1, &self.wave_groups[parity], &[]);
        pass.set_bind_group(2, &self.batch_group, &[params_offset]);
        if *control {
            pass.set_bind_group(3, &self.control_group, &[]);
        }
        match dispatch {
            Dispatch::Direct(n) => pass.dispatch_workgroups(n, 1, 1),
            Dispatch::Indirect(offset) => pass.dispatch_workgroups_indirect(&self.args, offset),
        }
    }

    /// Encodes one batch: a sample for pixels batch_start .. batch_start + batch_size.
    fn encode_batch(&mut self, enc: &mut wgpu::CommandEncoder, pending: &mut Vec<(u32, BatchParams)>, params_offset: u32, size: u32) {
        let groups = size.div_ceil(WORKGROUP);
        match self.settings.integrator {
            Integrator::Pt => {
                self.subpaths(enc, pending, params_offset, size, &PT_PATHS, camera_kernel(self.kernel));
                self.stage(enc, "accumulate", 0, params_offset, Dispatch::Direct(groups));
            }
            Integrator::Lt => self.subpaths(enc, pending, params_offset, size, &LIGHT_SUBPATHS, light_kernel(self.kernel)),
            Integrator::Bdpt | Integrator::Vcm | Integrator::Ppm => {
                self.subpaths(enc, pending, params_offset, size, &LIGHT_SUBPATHS, light_kernel(self.kernel));
                if self.pipelines.contains_key("cache_light_vertices") {
                    self.stage(enc, "cache_light_vertices", 0, params_offset, Dispatch::Direct(1));
                    self.stage(enc, "index_light_vertices", 0, params_offset, Dispatch::Direct(groups));
                }
                if self.settings.integrator.merges() {
                    self.stage(enc, "grid_count", 0, params_offset, Dispatch::Direct(groups));
                    self.stage(enc, "grid_scan", 0, params_offset, Dispatch::Direct(1));
                    self.stage(enc, "grid_scatter", 0, params_offset, Dispatch::Direct(groups));
                    self.stage(enc, "grid_sort", 0, params_offset, Dispatch::Direct(self.globals.merge_cells.div_ceil(WORKGROUP)));
                }
                self.subpaths(enc, pending, params_offset, size, &CAMERA_SUBPATHS, camera_kernel(self.kernel));
            }
        }
    }

    /// One subpath per slot of the batch's `size`: with megakernels the `megakernel` stage traces
    /// them all; else they are traced bounce by bounce: generate, then (intersect, shade,
    /// advance, trace the shade's shadow/connection rays) until the depth bound. Past
    /// BOUNCES_PER_CHECK bounces the work so far is submitted and the host reads the ray queue's
    /// length: once no path is alive, the remaining (empty) bounces are not encoded at all.
    fn subpaths(
        &mut self,
        enc: &mut wgpu::CommandEncoder,
        pending: &mut Vec<(u32, BatchParams)>,
        params_offset: u32,
        size: u32,
        pass: &SubpathPass,
        kernel: PassKernel,
    ) {
        if kernel == PassKernel::Megakernel {
            // The slot counter starts at 0 for each megakernel.
            enc.clear_buffer(&self.counters, (layout::Q_SLOTS * 4) as u64, Some(4));
            // Twice the runs a batch needs, so that either of a CPU adapter's threads can take
            // them all: whole blocks of RUN_LANES interleaved runs (slots.wgsl `claim_slots`).
            let invocations = 2 * layout::RUN_LANES * size.div_ceil(layout::RUN_LANES * layout::MEGAKERNEL_PATHS);
            self.stage(enc, pass.megakernel, 0, params_offset, Dispatch::Direct(invocations.div_ceil(WORKGROUP)));
            return;
        }
        self.stage(enc, pass.generate, 0, params_offset, Dispatch::Direct(size.div_ceil(WORKGROUP)));
        for bounce in 0..=self.settings.max_depth as usize {
            if bounce > 0 && bounce % BOUNCES_PER_CHECK == 0 {
                let done = std::mem::replace(enc, self.device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("samples") }));
                self.submit(done, pending);
                if self.rays_queued() == Some(0) {
                    return;
                }
            }
            let parity = bounce % 2;
            for name in pass.bounce(kernel) {
                self.stage(enc, name, parity, params_offset, Dispatch::Indirect(0));
            }
            self.stage(enc, "advance", parity, params_offset, Dispatch::Direct(1));
            self.stage(enc, pass.shadow, parity, params_offset, Dispatch::Indirect(12));
        }
    }

    /// The splat stage for the `passes` whole passes just encoded (their parameters at
    /// `params_offset`), then the fill that clears their counters for the next ones (the stage
    /// reads them with plain loads, stages/splat.wgsl). Light tracing, BDPT and VCM only.
    fn encode_splat(&mut self, enc: &mut wgpu::CommandEncoder, params_offset: u32, passes: u32) {
        if self.settings.integrator == Integrator::Pt {
            return;
        }
        let pixels = self.pixels();
        self.stage(enc, "splat", 0, params_offset, Dispatch::Direct(pixels.div_ceil(WORKGROUP)));
        // Pass layers 0 .. passes of the splat counters, 24 bytes a pixel; strategy counters
        // interleave images and layers (splat.wgsl `strategy_slot`): all of them, when kept.
        enc.clear_buffer(&self.splats[0], 0, Some(passes as u64 * pixels as u64 * 24));
        if self.strategy_images > 0 {
            enc.clear_buffer(&self.splats[1], 0, None);
        }
    }

    /// The first-hit buffers of the passes of the batch whose parameters are at `params_offset`.
    fn encode_aov(&mut self, enc: &mut wgpu::CommandEncoder, params_offset: u32) {
        let Some((pipeline, group, _)) = &self.aov else { return };
        let ts_index = self.profiler.as_mut().and_then(|p| p.next("aov"));
        let timestamp_writes = match (&self.profiler, ts_index) {
            (Some(p), Some(i)) => Some(wgpu::ComputePassTimestampWrites { query_set: &p.query_set, beginning_of_pass_write_index: Some(i), end_of_pass_write_index: Some(i + 1) }),
            _ => None,
        };
        let mut pass = enc.begin_compute_pass(&wgpu::ComputePassDescriptor { label: Some("aov"), timestamp_writes });
        pass.set_pipeline(pipeline);
        pass.set_bind_group(0, &self.scene.bind_group, &[]);
        pass.set_bind_group(1, group, &[]);
        pass.set_bind_group(2, &self.batch_group, &[params_offset]);
        pass.dispatch_workgroups((self.settings.width * self.settings.height).div_ceil(WORKGROUP), 1, 1);
    }

    /// Mean first-hit albedo, normal and depth per pixel (`aovs` on), over the samples so far.
    pub fn aov_images(&self) -> Result<Option<[Vec<glam::Vec3>; 3]>> {
        let Some((_, _, buf)) = &self.aov else { return Ok(None) };
        let n = self.pixels() as usize;
        let v: Vec<[f32; 4]> = readback::read(&self.device, &self.queue, buf, 3 * n)?;
        let k = 1.0 / self.samples.max(1) as f32;
        let img = |j: usize| (0..n).map(|i| glam::Vec3::new(v[3 * i + j][0], v[3 * i + j][1], v[3 * i + j][2]) * k).collect();
        Ok(Some([img(0), img(1), img(2)]))
    }

    /// Paths waiting for the next bounce (after the submitted work completes); None if the
    /// readback failed (then every bounce is encoded, as if some were alive).
    fn rays_queued(&self) -> Option<u32> {
        readback::read::<u32>(&self.device, &self.queue, &self.counters, 1).ok().map(|v| v[0])
    }

    /// Renders about `budget` more paths (slots) and submits them (does not wait): whole passes
    /// when the budget holds one, else part of the pass in progress, which later calls continue
    /// (`cursor`); a pass counts in `samples` once complete. The viewer's frame budget uses this.
    pub fn render_paths(&mut self, budget: u32) {
        let pixels = self.pixels();
        if self.cursor == 0 && budget >= pixels {
            self.render_samples(budget / pixels);
            return;
        }
        let mut left = budget.max(1);
        let mut pending: Vec<(u32, BatchParams)> = Vec::new();
        let mut enc = self.device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("paths") });
        let mut slot = 0;
        // Through the light vertex cache, batches end at cache group boundaries (or the image's end).
        let groups = self.pipelines.contains_key("cache_light_vertices");
        while left > 0 && slot < PARAM_SLOTS {
            let want = if groups { left.div_ceil(CACHE_GROUP) * CACHE_GROUP } else { left };
            let size = self.batch_size.min(pixels - self.cursor).min(want);
            pending.push((slot, self.batch_params(self.cursor, size, 1)));
            let offset = slot * self.params_stride as u32;
            self.encode_batch(&mut enc, &mut pending, offset, size);
            slot += 1;
            self.cursor += size;
            left = left.saturating_sub(size);
            if self.cursor == pixels {
                self.encode_splat(&mut enc, offset, 1);
                self.samples += 1;
                self.cursor = 0;
                break;
            }
        }
        self.submit(enc, &mut pending);
    }

    /// Renders `count` more samples per pixel and submits them (does not wait); a pass in
    /// progress is completed first.
    pub fn render_samples(&mut self, count: u32) {
        let pixels = self.pixels();
        if self.cursor != 0 {
            self.render_paths(pixels - self.cursor);
        }
        let max_passes = (self.batch_size / pixels).max(1);
        let mut pending: Vec<(u32, BatchParams)> = Vec::new();
        let mut next_slot = 0u32;
        let mut enc = self.device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("samples") });
        let mut left = count;
        while left > 0 {
            // Either k whole passes in one batch, or one pass in batches of the image.
            let passes = left.min(max_passes);
            let mut start = 0;
            let end = if passes > 1 { passes * pixels } else { pixels };
            let mut offset = 0;
            while start < end {
                let size = self.batch_size.min(end - start);
                let slot = next_slot;
                next_slot += 1;
                offset = slot * self.params_stride as u32;
                pending.push((slot, self.batch_params(start, size, passes)));
                self.encode_batch(&mut enc, &mut pending, offset, size);
                start += size;
                if next_slot == PARAM_SLOTS && start < end {
                    let done = std::mem::replace(&mut enc, self.device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("samples") }));
                    self.submit(done, &mut pending);
                    next_slot = 0;
                }
            }
            self.encode_splat(&mut enc, offset, passes);
            self.encode_aov(&mut enc, offset);
            if next_slot == PARAM_SLOTS {
                let done = std::mem::replace(&mut enc, self.device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("samples") }));
                self.submit(done, &mut pending);
                next_slot = 0;
            }
            self.samples += passes;
            left -= passes;
        }
        self.submit(enc, &mut pending);
    }

    /// Writes the pending batch parameters (ordered before this submission's commands) and
    /// submits. A slot is reused only after a submission, so no submitted command sees it change.
    fn submit(&mut self, mut enc: wgpu::CommandEncoder, pending: &mut Vec<(u32, BatchParams)>) {
        for (slot, p) in pending.iter() {
            self.queue.write_buffer(&self.params, *slot as u64 * self.params_stride, bytemuck::bytes_of(p));
        }
        pending.clear();
        if let Some(p) = &self.profiler {
            p.resolve(&mut enc);
        }
        self.queue.submit([enc.finish()]);
    }

    /// Blocks until the submitted work is done.
    pub fn wait(&self) -> Result<()> {
        self.device.poll(wgpu::PollType::wait_indefinitely()).context("waiting for the GPU")?;
        Gpu::take_error(&self.errors)
    }

    /// GPU time per stage since the last call (profiling must be on).
    pub fn stage_times(&mut self) -> Result<StageTimes> {
        match &mut self.profiler {
            Some(p) => p.collect(&self.device, &self.queue),
            None => Ok(StageTimes::default()),
        }
    }

    pub fn film(&self) -> Result<Film> {
        let px: Vec<FilmPixel> = readback::read(&self.device, &self.queue, &self.film, self.pixels() as usize)?;
        Ok(Film::from_sums(self.settings.width, self.settings.height, self.samples, &px))
    }

    pub fn stats(&self) -> Result<Stats> {
        let s: Vec<u32> = readback::read(&self.device, &self.queue, &self.stats, layout::S_COUNT)?;
        let wide = |i: usize| s[i] as u64 | (s[i + 1] as u64) << 32;
        Ok(Stats {
            rays: wide(layout::S_RAYS),
            shadow_rays: wide(layout::S_SHADOW),
            nonfinite_samples: s[layout::S_NONFINITE] as u64,
            overflows: s[layout::S_OVERFLOW] as u64,
            traversals: s[layout::S_TRAVERSALS] as u64,
            node_visits: s[layout::S_NODE_VISITS] as u64,
            tri_tests: s[layout::S_TRI_TESTS] as u64,
            max_sample: f32::from_bits(s[layout::S_MAX_SAMPLE]),
        })
    }

    /// The image of every strategy kept (`strategy_depth`): (strategy, MIS-weighted,
    /// unweighted), each a film of the strategy's estimate of the pixel measurement.
    pub fn strategy_images(&self) -> Result<Vec<(Strategy, Film, Film)>> {
        if self.strategy_images == 0 {
            return Ok(Vec::new());
        }
        let n = self.pixels() as usize;
        let px: Vec<FilmPixel> = readback::read(&self.device, &self.queue, &self.strategy_film, self.strategy_images as usize * 2 * n)?;
        let (w, h, spp) = (self.settings.width, self.settings.height, self.samples);
        let film = |k: usize| Film::from_sums(w, h, spp, &px[k * n..(k + 1) * n]);
        let depth = self.globals.strategy_depth;
        Ok((0..self.strategy_images).map(|k| (strategy_of(k, depth), film(2 * k as usize), film(2 * k as usize + 1))).collect())
    }

    /// The parameters of the next batch: its paths, and vertex merging's constants for its
    /// iteration i = sample index + 1 (every batch is one iteration with its own grid) [Georgiev
    /// et al. 2012, tech. rep. §4.2]: r_i = r₀ · i^((α − 1)/2) (Knaus & Zwicker 2011),
    /// η_VCM = π r² N_VM / N_VC with N_VM = the batch's light subpaths (all are in its grid) and
    /// N_VC = 1 (paired or cached connections both connect each light subpath once in
    /// expectation); MIS factors mis(η) and, with connections, mis(1/η); the density estimate's
    /// 1/η. A radius that makes η 0 or infinite turns merging off.
    fn batch_params(&self, batch_start: u32, batch_size: u32, passes: u32) -> BatchParams {
        let sample_index = self.settings.sample_offset + self.samples;
        let mut p = BatchParams { batch_start, batch_size, sample_index, passes, ..Default::default() };
        if let Some((_, r)) = self.merge_radius() {
            let eta = std::f64::consts::PI * (r as f64).powi(2) * batch_size as f64;
            let mis = |x: f64| if self.settings.mis == MisHeuristic::Power { x * x } else { x };
            let factors = [mis(eta), mis(1.0 / eta), 1.0 / eta].map(|x| x as f32);
            if eta > 0.0 && factors.iter().all(|x| x.is_finite()) {
                p.merge_radius = r;
                p.vm_weight = factors[0];
                p.vc_weight = if self.settings.integrator == Integrator::Ppm { 0.0 } else { factors[1] };
                p.vm_norm = factors[2];
            }
        }
        p
    }

    /// Vertex merging's (iteration, radius) for the next batch (VCM, PPM): r₀ · i^((α − 1)/2).
    pub fn merge_radius(&self) -> Option<(u32, f32)> {
        if !self.settings.integrator.merges() {
            return None;
        }
        let i = self.settings.sample_offset + self.samples + 1;
        let exponent = 0.5 * (self.settings.radius_alpha as f64 - 1.0);
        Some((i, (self.merge_r0 as f64 * (i as f64).powf(exponent)) as f32))
    }

    /// Moves the camera (same pipelines) and restarts accumulation.
    pub fn set_camera(&mut self, camera: Camera) {
        let fov_t = (0.5 * camera.yfov).tan();
        let (w, h) = (self.settings.width, self.settings.height);
        let mut g = self.globals;
        g.cam_pos = camera.position.into();
        g.cam_right = camera.right.into();
        g.cam_up = camera.up.into();
        g.cam_forward = camera.forward.into();
        g.tan_half_x = fov_t * w as f32 / h as f32;
        g.tan_half_y = fov_t;
        g.lens_radius = camera.aperture_radius;
        g.focus_distance = camera.focus_distance;
        g.pixel_area = 4.0 * fov_t * fov_t * (w as f32 / h as f32) / (w * h) as f32;
        self.camera = camera;
        self.write_globals(g);
        self.clear();
    }

    /// The film (sums per pixel, FilmPixel) and the strategy images (k-th at k · W·H pixels).
    pub fn film_buffer(&self) -> &wgpu::Buffer {
        &self.film
    }

    pub fn strategy_film_buffer(&self) -> &wgpu::Buffer {
        &self.strategy_film
    }

    /// Strategy images kept: (s, t) and weighted/unweighted for image 2k / 2k + 1.
    pub fn strategy_count(&self) -> u32 {
        self.strategy_images
    }

    /// Restarts accumulation (film and counters cleared).
    pub fn clear(&mut self) {
        let mut enc = self.device.create_command_encoder(&Default::default());
        enc.clear_buffer(&self.film, 0, None);
        enc.clear_buffer(&self.stats, 0, None);
        enc.clear_buffer(&self.strategy_film, 0, None);
        for b in &self.splats {
            enc.clear_buffer(b, 0, None); // a pass in progress is dropped
        }
        if let Some((_, _, b)) = &self.aov {
            enc.clear_buffer(b, 0, None);
        }
        self.cursor = 0;
        self.queue.submit([enc.finish()]);
        self.samples = 0;
    }
}

/// Fixed-point splat units per unit of radiance: 2^24 / L with L the scene's radiance scale
/// rounded to a power of two (exact scaling: a scene k times as bright splats the same integers
/// when k is a power of two). Clamped where 2^(24 − e) stays a normal f32.
pub fn splat_scale(radiance_scale: f32) -> f32 {
    let e = radiance_scale.log2().round().clamp(-90.0, 90.0);
    (24.0 - e).exp2()
}

#[derive(Clone, Copy)]
enum Dispatch {
    Direct(u32),
    Indirect(u64),
}
