//! Ray queries through the renderer's own WGSL traversal, for tests and tools
//! (shaders/tests/trace_rays.wgsl: a test entry point over the library function).

use super::scene_gpu::{bind_all, storage_buffer, SceneGpu};
use crate::gpu::layout::{self, BsdfQuery, BsdfResult, Globals, Hit, LightQuery, LightResult, StratifiedQuery, TestRay, WORKGROUP};
use crate::gpu::{readback, shader, Gpu};
use anyhow::Result;

/// A storage layout for a test kernel's own buffers: `read_only[i]` for binding i.
fn probe_layout(device: &wgpu::Device, label: &str, read_only: &[bool]) -> wgpu::BindGroupLayout {
    let entries: Vec<_> = read_only
        .iter()
        .enumerate()
        .map(|(b, &ro)| wgpu::BindGroupLayoutEntry {
            binding: b as u32,
            visibility: wgpu::ShaderStages::COMPUTE,
            ty: wgpu::BindingType::Buffer { ty: wgpu::BufferBindingType::Storage { read_only: ro }, has_dynamic_offset: false, min_binding_size: None },
            count: None,
        })
        .collect();
    device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor { label: Some(label), entries: &entries })
}

/// A test kernel's pipeline, built inside an error scope.
fn probe_pipeline(gpu: &Gpu, entry: &str, src: &str, layouts: &[Option<&wgpu::BindGroupLayout>], constants: &[(&str, f64)]) -> Result<wgpu::ComputePipeline> {
    let device = &gpu.device;
    gpu.checked(&format!("building {entry}"), || {
        let module = shader::create_module(device, entry, src, gpu.shader_checks());
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor { label: None, bind_group_layouts: layouts, immediate_size: 0 });
        device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
            label: Some(entry),
            layout: Some(&layout),
            module: &module,
            entry_point: Some(entry),
            compilation_options: wgpu::PipelineCompilationOptions { constants, zero_initialize_workgroup_memory: false },
            cache: None,
        })
    })
}

/// One dispatch of a test kernel over `invocations` invocations with `groups` bound in order,
/// submitted (results are read back by the caller).
fn dispatch_probe(gpu: &Gpu, pipeline: &wgpu::ComputePipeline, groups: &[&wgpu::BindGroup], invocations: u32) {
    let mut enc = gpu.device.create_command_encoder(&Default::default());
    {
        let mut pass = enc.begin_compute_pass(&Default::default());
        pass.set_pipeline(pipeline);
        for (i, g) in groups.iter().enumerate() {
            pass.set_bind_group(i as u32, *g, &[]);
        }
        pass.dispatch_workgroups(invocations.div_ceil(WORKGROUP).max(1), 1, 1);
    }
    gpu.queue.submit([enc.finish()]);
}

pub fn trace_rays(gpu: &Gpu, scene: &SceneGpu, rays: &[TestRay]) -> Result<Vec<Hit>> {
    trace_rays_with(gpu, scene, rays, &[])
}

/// `trace_rays` with some of the scene's override constants replaced (`force`), to test a code
/// path the scene would not choose (e.g. `WHILE_WHILE` on a shallow tree).
pub fn trace_rays_with(gpu: &Gpu, scene: &SceneGpu, rays: &[TestRay], force: &[(&str, f64)]) -> Result<Vec<Hit>> {
    let device = &gpu.device;
    let globals = Globals { tri_count: scene.tri_count, ..Default::default() };
    gpu.queue.write_buffer(&scene.globals, 0, bytemuck::bytes_of(&globals));
    let mut mods = vec!["types", "bindings_scene"];
    mods.extend(scene.feature_modules());
    mods.extend(["math", "bvh", "traversal_count_none", "tests/trace_rays"]);
    let src = shader::compose(&mods);
    let io_layout = probe_layout(device, "test rays", &[true, false]);
    let mut overrides = scene.overrides();
    for (name, v) in force {
        // A name the scene does not set would be dropped silently and the test would check nothing.
        let slot = overrides.iter_mut().find(|(n, _)| n == name).ok_or_else(|| anyhow::anyhow!("no override constant '{name}' to force"))?;
        slot.1 = *v;
    }
    let constants = shader::declared_overrides(&src, &overrides);
    let pipeline = probe_pipeline(gpu, "trace_rays", &src, &[Some(&scene.layout), Some(&io_layout)], &constants)?;
    let ray_buf = storage_buffer(device, "test rays", rays, wgpu::BufferUsages::empty());
    let hit_buf = storage_buffer(device, "test hits", &vec![Hit::default(); rays.len()], wgpu::BufferUsages::empty());
    let group = bind_all(device, "test rays", &io_layout, &[&ray_buf, &hit_buf]);
    let groups = (rays.len() as u32).div_ceil(WORKGROUP);
    anyhow::ensure!(groups <= gpu.limits.max_compute_workgroups_per_dimension, "{} rays exceed one dispatch", rays.len());
    dispatch_probe(gpu, &pipeline, &[&scene.bind_group, &group], rays.len() as u32);
    readback::read(device, &gpu.queue, &hit_buf, rays.len())
}

/// Runs BSDF queries for one material through the renderer's WGSL BSDF (shaders/bsdf.wgsl), in
/// dispatches of at most 4M queries.
pub fn bsdf_queries(gpu: &Gpu, material: &layout::Material, queries: &[BsdfQuery]) -> Result<Vec<BsdfResult>> {
    let device = &gpu.device;
    let src = shader::compose(&["types", "math", "sampling", "microfacet", "bsdf", "tests/bsdf_probe"]);
    let layout = probe_layout(device, "bsdf probe", &[true, true, false]);
    let pipeline = probe_pipeline(gpu, "bsdf_probe", &src, &[Some(&layout)], &[])?;
    let mat = storage_buffer(device, "probe material", std::slice::from_ref(material), wgpu::BufferUsages::empty());
    let mut out = Vec::with_capacity(queries.len());
    for chunk in queries.chunks(1 << 22) {
        let q = storage_buffer(device, "bsdf queries", chunk, wgpu::BufferUsages::empty());
        let r = storage_buffer(device, "bsdf results", &vec![BsdfResult::default(); chunk.len()], wgpu::BufferUsages::empty());
        let group = bind_all(device, "bsdf probe", &layout, &[&mat, &q, &r]);
        dispatch_probe(gpu, &pipeline, &[&group], chunk.len() as u32);
        out.extend(readback::read::<BsdfResult>(device, &gpu.queue, &r, chunk.len())?);
    }
    Ok(out)
}

/// Runs the light subpaths' stratified pairs (shaders/sampling.wgsl `stratified_2d`) at many
/// queries, in one dispatch.
pub fn stratified_queries(gpu: &Gpu, queries: &[StratifiedQuery]) -> Result<Vec<[f32; 2]>> {
    let device = &gpu.device;
    let src = shader::compose(&["types", "math", "sampling", "tests/sampling_probe"]);
    let layout = probe_layout(device, "sampling probe", &[true, false]);
    let pipeline = probe_pipeline(gpu, "sampling_probe", &src, &[Some(&layout)], &[])?;
    let groups = (queries.len() as u32).div_ceil(WORKGROUP);
    anyhow::ensure!(groups <= gpu.limits.max_compute_workgroups_per_dimension, "{} queries exceed one dispatch", queries.len());
    let q = storage_buffer(device, "stratified queries", queries, wgpu::BufferUsages::empty());
    let r = storage_buffer(device, "stratified samples", &vec![[0f32; 2]; queries.len()], wgpu::BufferUsages::empty());
    let group = bind_all(device, "sampling probe", &layout, &[&q, &r]);
    dispatch_probe(gpu, &pipeline, &[&group], queries.len() as u32);
    readback::read(device, &gpu.queue, &r, queries.len())
}

/// Runs math.wgsl `div_mod` at many (a, b), in one dispatch: (a / b, a % b) each.
pub fn div_mod_queries(gpu: &Gpu, queries: &[[u32; 2]]) -> Result<Vec<[u32; 2]>> {
    let device = &gpu.device;
    let src = shader::compose(&["types", "math", "tests/div_mod_probe"]);
    let layout = probe_layout(device, "div_mod probe", &[true, false]);
    let pipeline = probe_pipeline(gpu, "div_mod_probe", &src, &[Some(&layout)], &[])?;
    let groups = (queries.len() as u32).div_ceil(WORKGROUP);
    anyhow::ensure!(groups <= gpu.limits.max_compute_workgroups_per_dimension, "{} queries exceed one dispatch", queries.len());
    let q = storage_buffer(device, "div_mod queries", queries, wgpu::BufferUsages::empty());
    let r = storage_buffer(device, "div_mod results", &vec![[0u32; 2]; queries.len()], wgpu::BufferUsages::empty());
    let group = bind_all(device, "div_mod probe", &layout, &[&q, &r]);
    dispatch_probe(gpu, &pipeline, &[&group], queries.len() as u32);
    readback::read(device, &gpu.queue, &r, queries.len())
}

/// Runs light-sampling queries against a GPU scene (its lights, alias table and environment),
/// through the renderer's own sample_li / env_pdf (shaders/tests/light_probe.wgsl).
pub fn light_queries(gpu: &Gpu, scene: &SceneGpu, queries: &[LightQuery]) -> Result<Vec<LightResult>> {
    let device = &gpu.device;
    let globals = Globals {
        tri_count: scene.tri_count,
        light_count: scene.lights.len() as u32,
        env_light: scene.env_light,
        env_width: scene.env_size.0,
        env_height: scene.env_size.1,
        ..Default::default()
    };
    gpu.queue.write_buffer(&scene.globals, 0, bytemuck::bytes_of(&globals));
    let mut mods = vec!["types", "bindings_scene"];
    mods.extend(scene.feature_modules());
    mods.extend(["math", "sampling", "bvh", "traversal_count_none", "lights", "tests/light_probe"]);
    let src = shader::compose(&mods);
    let constants = shader::declared_overrides(&src, &scene.overrides());
    let io_layout = probe_layout(device, "light probe", &[true, false]);
    let pipeline = probe_pipeline(gpu, "light_probe", &src, &[Some(&scene.layout), Some(&io_layout)], &constants)?;
    let mut out = Vec::with_capacity(queries.len());
    for chunk in queries.chunks(1 << 22) {
        let q = storage_buffer(device, "light queries", chunk, wgpu::BufferUsages::empty());
        let r = storage_buffer(device, "light results", &vec![LightResult::default(); chunk.len()], wgpu::BufferUsages::empty());
        let group = bind_all(device, "light probe", &io_layout, &[&q, &r]);
        dispatch_probe(gpu, &pipeline, &[&scene.bind_group, &group], chunk.len() as u32);
        out.extend(readback::read::<LightResult>(device, &gpu.queue, &r, chunk.len())?);
    }
    Ok(out)
}

/// What `splat_queries` leaves: every fixed-point counter (6 per slot: lo, hi per channel) and
/// the stats counters.
pub struct SplatResult {
    pub accum: Vec<u32>,
    pub stats: Vec<u32>,
}

/// Splats contributions through the renderer's own `splat_rgb` (shaders/splat.wgsl) into `slots`
/// zeroed slots at fixed-point scale `splat_scale`, one query per invocation
/// (shaders/tests/splat_probe.wgsl): query i adds `c` to slot `slot`.
pub fn splat_queries(gpu: &Gpu, width: u32, height: u32, splat_scale: f32, slots: u32, queries: &[([f32; 3], u32)]) -> Result<SplatResult> {
    let device = &gpu.device;
    let globals = Globals { width, height, splat_scale, ..Default::default() };
    let src = shader::compose(&["types", "math", "rng", "splat", "tests/splat_probe"]);
    let layout = probe_layout(device, "splat probe", &[true, true, false, false, false]);
    let pipeline = probe_pipeline(gpu, "splat_probe", &src, &[Some(&layout)], &[])?;
    let q: Vec<[f32; 4]> = queries.iter().map(|(c, slot)| [c[0], c[1], c[2], f32::from_bits(*slot)]).collect();
    let g = storage_buffer(device, "probe globals", std::slice::from_ref(&globals), wgpu::BufferUsages::empty());
    let q = storage_buffer(device, "splat queries", &q, wgpu::BufferUsages::empty());
    let accum = storage_buffer(device, "probe splats", &vec![0u32; 6 * slots as usize], wgpu::BufferUsages::empty());
    let strategy = storage_buffer(device, "probe strategy splats", &[0u32; 6], wgpu::BufferUsages::empty());
    let stats = storage_buffer(device, "probe stats", &[0u32; layout::S_COUNT], wgpu::BufferUsages::empty());
    let group = bind_all(device, "splat probe", &layout, &[&g, &q, &accum, &strategy, &stats]);
    dispatch_probe(gpu, &pipeline, &[&group], queries.len() as u32);
    Ok(SplatResult {
        accum: readback::read(device, &gpu.queue, &accum, 6 * slots as usize)?,
        stats: readback::read(device, &gpu.queue, &stats, layout::S_COUNT)?,
    })
}
