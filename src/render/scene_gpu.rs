//! The scene on the GPU: BVH, triangles in BVH order, materials, lights and their alias table.

use crate::bvh::{self, Bvh};
use crate::gpu::layout::{self, AliasEntry, Globals, Light, LIGHT_AREA, LIGHT_DIRECTIONAL, LIGHT_ENV, LIGHT_POINT, LIGHT_SPOT, NO_LIGHT};
use crate::gpu::Gpu;
use crate::sampling::alias_table;
use crate::scene::{AlphaMode, Features, MaterialKind, Scene};
use anyhow::{bail, Result};
use glam::Vec3;
use wgpu::util::DeviceExt;

pub struct SceneGpu {
    pub bvh: Bvh,
    pub features: Features,
    pub lights: Vec<Light>,
    pub alias: Vec<AliasEntry>,
    pub tri_count: u32,
    /// The GPU's 4-wide BVH: node count, depth, traversal stack need.
    pub wide_nodes: u32,
    pub wide_depth: u32,
    pub wide_stack: u32,
    /// The radiance the scene's emitted power gives a white wall (see `splat_scale`).
    pub radiance_scale: f32,
    /// Radius of the scene's bounding sphere (vertex merging's default radius is relative to it).
    pub scene_radius: f32,
    /// Index of the environment light, and its map's size (0 × 0 without one).
    pub env_light: u32,
    pub env_size: (u32, u32),
    pub layout: wgpu::BindGroupLayout,
    pub bind_group: wgpu::BindGroup,
    pub globals: wgpu::Buffer,
    /// How the data textures are split into rows and layers (the shaders' DATA_LAYER_SHIFT).
    pub data_layout: DataLayout,
    /// Layers of the most-split table (1 when every table fits one layer).
    pub data_layers: u32,
}

fn storage_entry(binding: u32, read_only: bool) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::COMPUTE,
        ty: wgpu::BindingType::Buffer {
            ty: wgpu::BufferBindingType::Storage { read_only },
            has_dynamic_offset: false,
            min_binding_size: None,
        },
        count: None,
    }
}

pub(crate) fn storage_layout(device: &wgpu::Device, label: &str, n: u32, read_only: bool) -> wgpu::BindGroupLayout {
    let entries: Vec<_> = (0..n).map(|b| storage_entry(b, read_only)).collect();
    device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor { label: Some(label), entries: &entries })
}

pub(crate) fn bind_all(device: &wgpu::Device, label: &str, layout: &wgpu::BindGroupLayout, buffers: &[&wgpu::Buffer]) -> wgpu::BindGroup {
    let entries: Vec<_> = buffers
        .iter()
        .enumerate()
        .map(|(i, b)| wgpu::BindGroupEntry { binding: i as u32, resource: b.as_entire_binding() })
        .collect();
    device.create_bind_group(&wgpu::BindGroupDescriptor { label: Some(label), layout, entries: &entries })
}

/// Texels per row of a data texture (`shaders/bindings_scene.wgsl` DATA_ROW_SHIFT).
pub const DATA_ROW: usize = 1 << 12;

/// Words of a table the shaders can address (their word indices are u32): 16 GiB.
const ADDRESSABLE_BYTES: u64 = 4 << 32;

/// How the data textures are laid out on this device: DATA_ROW texels a row, `1 << layer_shift`
/// rows a layer (the largest power of two the device's 2D textures allow), up to `max_layers`
/// layers of a 2D array texture. A table that fits one layer is one layer of just its rows; a
/// larger one is split across layers (`shaders/bindings_scene.wgsl` `data_texel`).
#[derive(Clone, Copy, Debug)]
pub struct DataLayout {
    pub layer_shift: u32,
    pub max_layers: u32,
}

impl DataLayout {
    /// `layer_rows`: rows a layer, a power of two within the device's limit (`None`: that limit).
    /// Smaller layers split small scenes' tables too, which is how the tests exercise the split.
    pub fn new(gpu: &Gpu, layer_rows: Option<u32>) -> Result<DataLayout> {
        let max_dim = gpu.limits.max_texture_dimension_2d;
        if (DATA_ROW as u32) > max_dim {
            bail!("this device's 2D textures are at most {max_dim} texels wide, under the {DATA_ROW} a data texture row needs");
        }
        let device_shift = 31 - max_dim.leading_zeros();
        let layer_shift = match layer_rows {
            None => device_shift,
            Some(r) if r.is_power_of_two() && r <= 1 << device_shift => r.trailing_zeros(),
            Some(r) => bail!("--data-layer-rows {r}: must be a power of two from 1 to {}", 1u32 << device_shift),
        };
        Ok(DataLayout { layer_shift, max_layers: gpu.limits.max_texture_array_layers.max(1) })
    }

    /// Bytes one table may hold: all layers, or what the shaders' u32 word indices reach (16 GiB),
    /// whichever is less. On lavapipe (16384 rows, 2048 layers) the word indices bound it.
    pub fn capacity(&self) -> u64 {
        let device = DATA_ROW as u64 * (1u64 << self.layer_shift) * self.max_layers as u64 * 16;
        device.min(ADDRESSABLE_BYTES)
    }
}

/// Above this many lights a light subpath's light selection is stratified, not its first
/// direction (shaders/light_path.wgsl start_light_path): neighbouring lanes then start on
/// neighbouring lights; with one or two lights the direction's strata save more (glass-sphere-area
/// LT: 19 % fewer instructions; docs/performance.md, session 32).
pub const STRATIFY_SELECTION_LIGHTS: usize = 16;

/// A read-only table of the scene (BVH nodes, triangles, materials, lights, alias tables,
/// normals, uvs, texels, ...) as a read-only Rgba32Uint 2D array storage texture, DATA_ROW texels
/// a row, texel i at row r = i / DATA_ROW of layer r >> layer_shift. On lavapipe an image load is
/// one vector gather where a storage-buffer load runs lane by lane, with a bounds check per
/// component (docs/performance.md: 2.8 → 1.0 ns per vec4 load); on GPUs it goes through the
/// texture path, as Aila & Laine (2009) fetched BVH nodes. A table's size is bounded by the
/// device's texture dimensions and layers, not by its storage binding limit.
fn data_texture<T: bytemuck::Pod>(gpu: &Gpu, dl: &DataLayout, label: &str, data: &[T], scene: &Scene) -> Result<wgpu::Texture> {
    // Any 4-byte-aligned records, packed four words a texel (the shaders' data_word, data_pair).
    let words: &[u32] = bytemuck::cast_slice(data);
    if words.len() as u64 * 4 > dl.capacity() {
        bail!("{}: the {label} need {} MiB, over this device's data texture capacity of {} MiB", scene.path.display(), (words.len() as u64 * 4) >> 20, dl.capacity() >> 20);
    }
    let texel = |i: usize| -> [u32; 4] { std::array::from_fn(|k| words.get(4 * i + k).copied().unwrap_or(0)) };
    let rows = words.len().div_ceil(4 * DATA_ROW).max(1);
    let layer_rows = 1usize << dl.layer_shift;
    let (height, layers) = if rows <= layer_rows { (rows, 1) } else { (layer_rows, rows.div_ceil(layer_rows)) };
    let desc = wgpu::TextureDescriptor {
        label: Some(label),
        size: wgpu::Extent3d { width: DATA_ROW as u32, height: height as u32, depth_or_array_layers: layers as u32 },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: wgpu::TextureFormat::Rgba32Uint,
        usage: wgpu::TextureUsages::STORAGE_BINDING | wgpu::TextureUsages::COPY_DST,
        view_formats: &[],
    };
    let texture = gpu.device.create_texture(&desc);
    // One layer at a time: the staging copy stays one layer's size (at most 1 GiB on lavapipe).
    let per_layer = height * DATA_ROW;
    for layer in 0..layers {
        let layer_texels: Vec<[u32; 4]> = (layer * per_layer..(layer + 1) * per_layer).map(texel).collect();
        gpu.queue.write_texture(
            wgpu::TexelCopyTextureInfo { texture: &texture, mip_level: 0, origin: wgpu::Origin3d { x: 0, y: 0, z: layer as u32 }, aspect: wgpu::TextureAspect::All },
            bytemuck::cast_slice(&layer_texels),
            wgpu::TexelCopyBufferLayout { offset: 0, bytes_per_row: Some(DATA_ROW as u32 * 16), rows_per_image: Some(height as u32) },
            wgpu::Extent3d { width: DATA_ROW as u32, height: height as u32, depth_or_array_layers: 1 },
        );
    }
    Ok(texture)
}

/// A storage buffer from `data`, never empty (wgpu refuses zero-sized bindings).
pub(crate) fn storage_buffer<T: bytemuck::Pod + Default>(device: &wgpu::Device, label: &str, data: &[T], extra: wgpu::BufferUsages) -> wgpu::Buffer {
    let one = [T::default()];
    let contents: &[T] = if data.is_empty() { &one } else { data };
    device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some(label),
        contents: bytemuck::cast_slice(contents),
        usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC | extra,
    })
}

/// The GPU record of a material: glTF's parameters turned into what the BSDFs use.
pub fn gpu_material(m: &crate::scene::Material) -> layout::Material {
    let r0 = ((m.ior - 1.0) / (m.ior + 1.0)).powi(2);
    // glTF's transmission mix (shaders/bsdf.wgsl): glass weight W_g = t (1 − metallic), the
    // metal/dielectric part's metallic m / (1 − W_g).
    let glass = matches!(m.kind, MaterialKind::Dielectric | MaterialKind::ThinDielectric);
    let w_glass = m.glass_weight();
    let metallic = match (glass, w_glass < 1.0) {
        (true, true) => (m.metallic / (1.0 - w_glass)).min(1.0),
        (true, false) => 0.0,
        (false, _) => m.metallic,
    };
    layout::Material {
        base_color: m.base_color.into(),
        kind: m.kind as u32,
        emission: m.emission.into(),
        double_sided: m.double_sided as u32,
        spec_f0: ((r0 * m.specular_color).min(Vec3::ONE) * m.specular).into(),
        metallic,
        transmission: w_glass,
        sigma: m.sigma.into(),
        alpha: m.roughness * m.roughness,
        ior: m.ior,
        spec_f90: m.specular,
        base_tex: layout::NO_TEXTURE,
        mr_tex: layout::NO_TEXTURE,
        emissive_tex: layout::NO_TEXTURE,
        normal_tex: layout::NO_TEXTURE,
        transmission_tex: layout::NO_TEXTURE,
        normal_scale: m.normal_scale,
        alpha_mode: match m.alpha_mode {
            AlphaMode::Opaque => layout::ALPHA_OPAQUE,
            AlphaMode::Mask(_) => layout::ALPHA_MASK,
            AlphaMode::Blend => layout::ALPHA_BLEND,
        },
        alpha_cutoff: if let AlphaMode::Mask(c) = m.alpha_mode { c } else { 0.0 },
        base_alpha: m.base_alpha,
        ..Default::default()
    }
}

/// Every material's GPU record with its texture references appended to `refs` (a scene
/// without textures keeps NO_TEXTURE everywhere).
pub fn gpu_materials(scene: &Scene, textured: bool) -> (Vec<layout::Material>, Vec<layout::TexRef>) {
    let mut refs = Vec::new();
    let mut slot = |r: Option<crate::scene::TexRef>| -> u32 {
        match r {
            Some(r) if textured => {
                refs.push(layout::TexRef { row0: r.transform[0], tex: r.texture, row1: r.transform[1], uv_set: r.uv_set });
                refs.len() as u32 - 1
            }
            _ => layout::NO_TEXTURE,
        }
    };
    let materials = scene
        .materials
        .iter()
        .map(|m| layout::Material {
            base_tex: slot(m.base_color_texture),
            mr_tex: slot(m.metallic_roughness_texture),
            emissive_tex: slot(m.emissive_texture),
            normal_tex: slot(m.normal_texture),
            transmission_tex: slot(m.transmission_texture),
            ..gpu_material(m)
        })
        .collect();
    (materials, refs)
}

impl SceneGpu {
    pub fn new(gpu: &Gpu, scene: &Scene) -> Result<SceneGpu> {
        Self::build(gpu, scene, false, None)
    }

    /// `general`: pipelines built for every feature (all switches on but the camera's lens and
    /// shading normals, every module composed in), whatever the scene has: the baseline that
    /// scene specialisation is measured against.
    /// `layer_rows`: rows per layer of the data textures (`DataLayout::new`).
    pub fn build(gpu: &Gpu, scene: &Scene, general: bool, layer_rows: Option<u32>) -> Result<SceneGpu> {
        let device = &gpu.device;
        let data_layout = DataLayout::new(gpu, layer_rows)?;
        let mut features = scene.features();
        if general {
            features = Features {
                lambertian: true,
                pbr: true,
                pbr_rough: true,
                pbr_diffuse: true,
                dielectric: true,
                thin_dielectric: true,
                glass_rough: true,
                transmission_mix: true,
                absorption: true,
                area_lights: true,
                point_lights: true,
                spot_lights: true,
                directional_lights: true,
                // Flat triangles through the normals module would interpolate three copies of
                // ng, which rounds differently from ng itself: kept the scene's, as the lens.
                shading_normals: features.shading_normals,
                environment: true,
                textures: true,
                // A thin lens draws a lens sample per camera connection, a pinhole none: it is
                // the camera's, not a code path, and stays the scene's so that both build the same
                // random streams (tests/specialisation.rs).
                thin_lens: features.thin_lens,
                normal_maps: true,
                alpha: true,
                uv1: true,
            };
        }
        let bvh = bvh::build_owned(bvh::Triangles::new(scene.triangles.iter().map(|t| t.p)));
        let wide = bvh.wide();
        if wide.stack_need > bvh::wide::STACK_SIZE {
            bail!(
                "{}: the BVH needs a traversal stack of {} entries, over the shaders' {} (a pathologically deep tree)",
                scene.path.display(),
                wide.stack_need,
                bvh::wide::STACK_SIZE
            );
        }
        // Per-triangle tables (vertices, normals, tangents: 48 bytes a triangle) are data textures.
        let capacity = data_layout.capacity();
        let need = (bvh.order.len() * 48) as u64;
        if need > capacity {
            bail!(
                "{}: {} triangles need {} MiB of vertex data, over this device's data texture capacity of {} MiB",
                scene.path.display(),
                bvh.order.len(),
                need >> 20,
                capacity >> 20
            );
        }

        // Lights in BVH order, chosen ∝ power Φ: area Φ = π·A·avg(Le) per emitting face; point Φ = 4π·avg(I).
        let mut lights = Vec::new();
        let mut power = Vec::new();
        let mut light_of_tri = vec![NO_LIGHT; bvh.order.len()];
        for (i, &src) in bvh.order.iter().enumerate() {
            let t = &scene.triangles[src as usize];
            let m = &scene.materials[t.material as usize];
            if !m.is_emissive() {
                continue;
            }
            let area = t.area();
            light_of_tri[i] = lights.len() as u32;
            let faces = if m.double_sided { 2.0 } else { 1.0 };
            // An emissive texture enters the selection power by its mean (selection only).
            let tex = m.emissive_texture.map(|k| scene.textures[k.texture as usize].mean_rgb()).unwrap_or(Vec3::ONE);
            power.push(std::f64::consts::PI * area as f64 * faces * (m.emission * tex).element_sum() as f64 / 3.0);
            lights.push(Light {
                kind: LIGHT_AREA,
                emission: m.emission.into(),
                tri: i as u32,
                area,
                double_sided: m.double_sided as u32,
                ..Default::default()
            });
        }
        for l in &scene.point_lights {
            power.push(4.0 * std::f64::consts::PI * l.intensity.element_sum() as f64 / 3.0);
            lights.push(Light { kind: LIGHT_POINT, position: l.position.into(), emission: l.intensity.into(), ..Default::default() });
        }
        for l in &scene.spot_lights {
            let (ci, co) = (l.inner_cone.cos(), l.outer_cone.cos());
            // Φ ≈ I · 2π (1 − (cos inner + cos outer)/2) (pbrt-v4 SpotLight::Phi); only the
            // selection probability depends on it, never the estimate.
            power.push(2.0 * std::f64::consts::PI * (1.0 - 0.5 * (ci + co) as f64) * l.intensity.element_sum() as f64 / 3.0);
            lights.push(Light {
                kind: LIGHT_SPOT,
                position: l.position.into(),
                emission: l.intensity.into(),
                direction: l.direction.into(),
                cos_outer: co,
                spot_scale: 1.0 / (ci - co).max(0.001),
                ..Default::default()
            });
        }
        let (centre, radius) = scene.bounding_sphere();
        for l in &scene.directional_lights {
            // Φ = E · π R²: all the light that crosses the scene's bounding disk.
            power.push(std::f64::consts::PI * (radius as f64).powi(2) * l.irradiance.element_sum() as f64 / 3.0);
            lights.push(Light {
                kind: LIGHT_DIRECTIONAL,
                position: centre.into(),
                emission: l.irradiance.into(),
                direction: l.direction.into(),
                radius,
                ..Default::default()
            });
        }
        // General pipelines compose the environment in: a black one keeps its bindings valid. It
        // is no light (env_light stays NO_LIGHT), so that light selection, and with it every
        // random stream, is the specialised pipelines' (tests/specialisation.rs).
        let scene_environment = scene.environment_map();
        let is_light = scene_environment.is_some();
        let environment = scene_environment.or_else(|| general.then(|| crate::scene::Environment::constant(Vec3::ZERO)));
        let mut env_light = NO_LIGHT;
        let mut env_data: Option<(Vec<[f32; 4]>, Vec<AliasEntry>, Vec<f32>)> = None;
        if let Some(env) = &environment {
            let (w, h) = (env.width as usize, env.height as usize);
            let texel_bytes = (w * h * 16) as u64;
            if texel_bytes > capacity {
                bail!("{}: the environment map ({w}×{h}) needs {} MiB, over this device's data texture capacity of {} MiB", scene.path.display(), texel_bytes >> 20, capacity >> 20);
            }
            // Texel weights ∝ average radiance × sin θ (the solid angle a texel covers).
            let weights: Vec<f64> = (0..w * h)
                .map(|i| {
                    let theta = std::f64::consts::PI * ((i / w) as f64 + 0.5) / h as f64;
                    env.texels[i].element_sum() as f64 / 3.0 * theta.sin()
                })
                .collect();
            // ∫ L dω ≈ Σ L_i sin θ_i (2π/W)(π/H); Φ = π R² ∫ L dω.
            let integral: f64 = weights.iter().sum::<f64>() * 2.0 * std::f64::consts::PI * std::f64::consts::PI / (w * h) as f64;
            let (ea, epmf) = alias_table(&weights);
            env_data = Some((env.texels.iter().map(|t| [t.x, t.y, t.z, 0.0]).collect(), ea, epmf));
            if is_light {
                env_light = lights.len() as u32;
                power.push(std::f64::consts::PI * (radius as f64).powi(2) * integral);
                lights.push(Light { kind: LIGHT_ENV, position: centre.into(), radius, ..Default::default() });
            }
        }
        // The radiance scale the image will have (the fixed-point splats' unit): all emitted
        // power spread over the bounding sphere, reflected by a white Lambertian surface,
        // L = Φ / (π · 4πR²). From power, not the brightest emitter: a 10⁻⁸ m² light 10⁸ times
        // as bright as a 1 m² one lights the scene alike and must splat at the same resolution.
        // Uniform scale leaves it unchanged (Φ and R² both go as s²).
        let total_power: f64 = power.iter().filter(|p| p.is_finite()).sum();
        let radiance_scale = (total_power / (4.0 * std::f64::consts::PI * std::f64::consts::PI * (radius as f64).powi(2))) as f32;
        let radiance_scale = if radiance_scale > 0.0 && radiance_scale.is_finite() { radiance_scale } else { 1.0 };
        let (alias, pmf) = alias_table(&power);
        for (l, p) in lights.iter_mut().zip(&pmf) {
            l.pmf = *p;
        }

        // In BVH order, gathered from the scene's triangles here (the build keeps only `order`).
        let mut verts: Vec<[f32; 4]> = Vec::with_capacity(bvh.order.len() * 3);
        for (i, &src) in bvh.order.iter().enumerate() {
            let t = &scene.triangles[src as usize];
            let w = [f32::from_bits(t.material), f32::from_bits(light_of_tri[i]), 0.0];
            for k in 0..3 {
                verts.push([t.p[k].x, t.p[k].y, t.p[k].z, w[k]]);
            }
        }
        // The nodes in the GPU's form (link words), a copy dropped once uploaded.
        let nodes_texture = {
            use rayon::prelude::*;
            let gpu_nodes: Vec<bvh::wide::Bvh4Node> =
                wide.nodes.par_iter().map(|n| n.gpu()).collect::<Result<_, String>>().map_err(|e| anyhow::anyhow!("{}: {e}", scene.path.display()))?;
            data_texture(gpu, &data_layout, "bvh nodes", &gpu_nodes, scene)?
        };
        let (materials, tex_refs) = gpu_materials(scene, features.textures);
        let globals = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("globals"),
            size: std::mem::size_of::<Globals>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        // (binding, data texture): 6 (normals), 7–9 (environment) and 10–14 (textures, normal
        // maps) exist only with the feature.
        let mut data_textures = vec![
            (1, nodes_texture),
            (2, data_texture(gpu, &data_layout, "triangle vertices", &verts, scene)?),
            (3, data_texture(gpu, &data_layout, "materials", &materials, scene)?),
            (4, data_texture(gpu, &data_layout, "lights", &lights, scene)?),
            (5, data_texture(gpu, &data_layout, "light alias table", &alias, scene)?),
        ];
        if features.shading_normals {
            let normals: Vec<[f32; 4]> = bvh
                .order
                .iter()
                .flat_map(|&src| {
                    let t = &scene.triangles[src as usize];
                    let n = t.n.unwrap_or([t.geometric_normal(); 3]);
                    n.map(|v| [v.x, v.y, v.z, 0.0])
                })
                .collect();
            data_textures.push((6, data_texture(gpu, &data_layout, "shading normals", &normals, scene)?));
        }
        let env_size = environment.as_ref().map(|e| (e.width, e.height)).unwrap_or((0, 0));
        if features.textures {
            let mut info = Vec::new();
            let mut texels: Vec<u32> = Vec::new();
            // Over the data texture's capacity, the largest textures are halved (with a warning) first.
            let (textures, reduced) = crate::scene::texture::fit_within(&scene.textures, capacity);
            for w in &reduced {
                eprintln!("warning: {}: {w}", scene.path.display());
            }
            for t in textures.iter() {
                let flags = t.wrap_s as u32 | (t.wrap_t as u32) << 2 | if t.nearest { layout::TEX_NEAREST } else { 0 } | if t.srgb { layout::TEX_SRGB } else { 0 };
                info.push(layout::TexInfo { offset: texels.len() as u32, width: t.width, height: t.height, flags });
                texels.extend(&t.texels);
            }
            if texels.len() as u64 * 4 > capacity {
                bail!(
                    "{}: the scene's textures need {} MiB, over this device's data texture capacity of {} MiB",
                    scene.path.display(),
                    (texels.len() as u64 * 4) >> 20,
                    capacity >> 20
                );
            }
            // Set 0 for every triangle, then (only if a texture reads it) set 1.
            let set = |k: usize| {
                bvh.order.iter().flat_map(move |&src| {
                    let t = &scene.triangles[src as usize];
                    let uv = if k == 0 { t.uv } else { t.uv1 }.unwrap_or([glam::Vec2::ZERO; 3]);
                    [[uv[0].x, uv[0].y, uv[1].x, uv[1].y], [uv[2].x, uv[2].y, 0.0, 0.0]]
                })
            };
            let mut uvs: Vec<[f32; 4]> = set(0).collect();
            if features.uv1 {
                uvs.extend(set(1));
            }
            data_textures.push((10, data_texture(gpu, &data_layout, "texture info", &info, scene)?));
            data_textures.push((11, data_texture(gpu, &data_layout, "texels", &texels, scene)?));
            data_textures.push((12, data_texture(gpu, &data_layout, "texture coordinates", &uvs, scene)?));
            data_textures.push((13, data_texture(gpu, &data_layout, "texture references", &tex_refs, scene)?));
            if features.normal_maps {
                let tangents: Vec<[f32; 4]> = bvh
                    .order
                    .iter()
                    .flat_map(|&src| scene.triangles[src as usize].tangent.unwrap_or([glam::Vec4::new(1.0, 0.0, 0.0, 1.0); 3]).map(|t| t.to_array()))
                    .collect();
                data_textures.push((14, data_texture(gpu, &data_layout, "tangents", &tangents, scene)?));
            }
        }
        if let Some((texels, ea, epmf)) = &env_data {
            data_textures.push((7, data_texture(gpu, &data_layout, "environment texels", texels, scene)?));
            data_textures.push((8, data_texture(gpu, &data_layout, "environment alias table", ea, scene)?));
            data_textures.push((9, data_texture(gpu, &data_layout, "environment texel pmf", epmf, scene)?));
        }
        let data_layers = data_textures.iter().map(|(_, t)| t.depth_or_array_layers()).max().unwrap_or(1);
        let mut entries = vec![wgpu::BindGroupLayoutEntry {
            binding: 0,
            visibility: wgpu::ShaderStages::COMPUTE,
            ty: wgpu::BindingType::Buffer { ty: wgpu::BufferBindingType::Uniform, has_dynamic_offset: false, min_binding_size: None },
            count: None,
        }];
        entries.extend(data_textures.iter().map(|(b, _)| wgpu::BindGroupLayoutEntry {
            binding: *b,
            visibility: wgpu::ShaderStages::COMPUTE,
            ty: wgpu::BindingType::StorageTexture { access: wgpu::StorageTextureAccess::ReadOnly, format: wgpu::TextureFormat::Rgba32Uint, view_dimension: wgpu::TextureViewDimension::D2Array },
            count: None,
        }));
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor { label: Some("scene"), entries: &entries });
        let mut group_entries = vec![wgpu::BindGroupEntry { binding: 0, resource: globals.as_entire_binding() }];
        let views: Vec<_> = data_textures.iter().map(|(i, t)| (*i, t.create_view(&wgpu::TextureViewDescriptor { dimension: Some(wgpu::TextureViewDimension::D2Array), ..Default::default() }))).collect();
        group_entries.extend(views.iter().map(|(i, v)| wgpu::BindGroupEntry { binding: *i, resource: wgpu::BindingResource::TextureView(v) }));
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor { label: Some("scene"), layout: &layout, entries: &group_entries });
        drop(group_entries);
        Ok(SceneGpu {
            tri_count: bvh.order.len() as u32,
            wide_nodes: wide.nodes.len() as u32,
            wide_depth: wide.depth,
            wide_stack: wide.stack_need,
            radiance_scale,
            scene_radius: scene.bounding_sphere().1,
            env_light, env_size, bvh, features, lights, alias, layout, bind_group, globals, data_layout, data_layers })
    }

    /// Modules that depend on the scene's features (composition; see gpu/shader.rs).
    pub fn feature_modules(&self) -> Vec<&'static str> {
        vec![
            if self.features.shading_normals { "normals" } else { "normals_none" },
            if self.features.environment { "environment" } else { "environment_none" },
            if self.features.textures { "textures" } else { "textures_none" },
            if self.features.normal_maps { "normal_map" } else { "normal_map_none" },
            if self.features.alpha { "alpha" } else { "alpha_none" },
        ]
    }

    /// `override` constants from the features record.
    pub fn overrides(&self) -> Vec<(&'static str, f64)> {
        let b = |x: bool| if x { 1.0 } else { 0.0 };
        vec![
            ("HAS_AREA_LIGHTS", b(self.features.area_lights)),
            ("HAS_POINT_LIGHTS", b(self.features.point_lights || self.features.spot_lights)),
            ("HAS_DIRECTIONAL_LIGHTS", b(self.features.directional_lights)),
            ("THIN_LENS", b(self.features.thin_lens)),
            ("HAS_PBR", b(self.features.pbr)),
            ("HAS_DIELECTRIC", b(self.features.dielectric)),
            ("HAS_THIN", b(self.features.thin_dielectric)),
            ("HAS_ROUGH_PBR", b(self.features.pbr_rough)),
            ("HAS_PBR_DIFFUSE", b(self.features.pbr_diffuse)),
            ("HAS_ROUGH_GLASS", b(self.features.glass_rough)),
            ("HAS_TRANSMISSION_MIX", b(self.features.transmission_mix)),
            ("HAS_ABSORPTION", b(self.features.absorption)),
            // Facts the shaders once branched on through uniforms (Globals tri_count,
            // light_count, env_light): as constants, so that lavapipe has no uniform-only branch
            // to inline and rebuild the shader for at every bind (shaders/bvh.wgsl HAS_TRIANGLES).
            ("HAS_TRIANGLES", b(self.tri_count > 0)),
            ("HAS_LIGHTS", b(!self.lights.is_empty())),
            ("HAS_ENV_LIGHT", b(self.env_light != crate::gpu::layout::NO_LIGHT)),
            ("STRATIFY_SELECTION", b(self.lights.len() > STRATIFY_SELECTION_LIGHTS)),
            ("DATA_LAYER_SHIFT", self.data_layout.layer_shift as f64),
            ("STACK_SPILL", b(self.wide_stack > crate::bvh::wide::STACK_REGS)),
            ("WHILE_WHILE", b(crate::bvh::wide::while_while(self.wide_depth))),
        ]
    }
}
