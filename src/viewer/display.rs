//! The viewer's GPU tonemap (shaders/display.wgsl): films → an RGBA8 texture egui draws.

use crate::gpu::{shader, Gpu};
use crate::render::Renderer;
use anyhow::{anyhow, Context, Result};
use crate::gpu::layout::DisplayParams;
use std::path::Path;

pub struct Display {
    pub texture: wgpu::Texture,
    pub view: wgpu::TextureView,
    layout: wgpu::BindGroupLayout,
    pipeline: wgpu::ComputePipeline,
    params: wgpu::Buffer,
    width: u32,
    height: u32,
}

impl Display {
    pub fn new(gpu: &Gpu, a: &Renderer) -> Result<Display> {
        let device = &gpu.device;
        let (width, height) = (a.settings.width, a.settings.height);
        let texture = device.create_texture(&wgpu::TextureDescriptor {
            label: Some("display"),
            size: wgpu::Extent3d { width, height, depth_or_array_layers: 1 },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: wgpu::TextureFormat::Rgba8Unorm,
            usage: wgpu::TextureUsages::STORAGE_BINDING | wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_SRC,
            view_formats: &[],
        });
        let view = texture.create_view(&Default::default());
        let buffer = |binding, ty| wgpu::BindGroupLayoutEntry { binding, visibility: wgpu::ShaderStages::COMPUTE, ty, count: None };
        let storage = wgpu::BindingType::Buffer { ty: wgpu::BufferBindingType::Storage { read_only: true }, has_dynamic_offset: false, min_binding_size: None };
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("display"),
            entries: &[
                buffer(0, wgpu::BindingType::Buffer { ty: wgpu::BufferBindingType::Uniform, has_dynamic_offset: false, min_binding_size: None }),
                buffer(1, storage),
                buffer(2, storage),
                buffer(
                    3,
                    wgpu::BindingType::StorageTexture {
                        access: wgpu::StorageTextureAccess::WriteOnly,
                        format: wgpu::TextureFormat::Rgba8Unorm,
                        view_dimension: wgpu::TextureViewDimension::D2,
                    },
                ),
            ],
        });
        let src = shader::compose(&["types", "display"]);
        let pipeline = gpu.checked("building the display stage", || {
            let module = shader::create_module(device, "display", &src, gpu.shader_checks());
            let pl = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor { label: None, bind_group_layouts: &[Some(&layout)], immediate_size: 0 });
            device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
                label: Some("display"),
                layout: Some(&pl),
                module: &module,
                entry_point: Some("display"),
                compilation_options: Default::default(),
                cache: None,
            })
        })?;
        let params = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("display params"),
            size: std::mem::size_of::<DisplayParams>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        Ok(Display { texture, view, layout, pipeline, params, width, height })
    }

    /// Tonemaps the mean of the two half-buffers (or strategy image `image`) into the texture.
    pub fn update(&self, gpu: &Gpu, halves: &[Renderer; 2], strategy: Option<(usize, bool)>, exposure: f32) -> Result<()> {
        let n = self.width * self.height;
        let (a, b, offset) = match strategy {
            Some((image, _)) => (halves[0].strategy_film_buffer(), halves[1].strategy_film_buffer(), image as u32 * n),
            None => (halves[0].film_buffer(), halves[1].film_buffer(), 0),
        };
        let p = DisplayParams { width: self.width, height: self.height, offset, scale: 2f32.powf(exposure) };
        gpu.queue.write_buffer(&self.params, 0, bytemuck::bytes_of(&p));
        let group = gpu.device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("display"),
            layout: &self.layout,
            entries: &[
                wgpu::BindGroupEntry { binding: 0, resource: self.params.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 1, resource: a.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 2, resource: b.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 3, resource: wgpu::BindingResource::TextureView(&self.view) },
            ],
        });
        let mut enc = gpu.device.create_command_encoder(&Default::default());
        {
            let mut pass = enc.begin_compute_pass(&Default::default());
            pass.set_pipeline(&self.pipeline);
            pass.set_bind_group(0, &group, &[]);
            pass.dispatch_workgroups(self.width.div_ceil(8), self.height.div_ceil(8), 1);
        }
        gpu.queue.submit([enc.finish()]);
        Ok(())
    }

    /// Writes the displayed image (exactly what the window shows of it) to a PNG.
    pub fn capture(&self, gpu: &Gpu, path: &Path) -> Result<()> {
        capture_texture(gpu, &self.texture, path)
    }
}

/// Reads an 8-bit RGBA or BGRA texture (COPY_SRC) back and writes it as an RGB PNG.
pub fn capture_texture(gpu: &Gpu, texture: &wgpu::Texture, path: &Path) -> Result<()> {
    let (width, height) = (texture.width(), texture.height());
    let bgra = matches!(texture.format(), wgpu::TextureFormat::Bgra8Unorm | wgpu::TextureFormat::Bgra8UnormSrgb);
    if !texture.usage().contains(wgpu::TextureUsages::COPY_SRC) {
        return Err(anyhow!("{}: this surface cannot be read back (no COPY_SRC)", path.display()));
    }
    {
        let row = (width * 4).next_multiple_of(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT);
        let buffer = gpu.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("capture"),
            size: (row * height) as u64,
            usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let mut enc = gpu.device.create_command_encoder(&Default::default());
        enc.copy_texture_to_buffer(
            wgpu::TexelCopyTextureInfo { texture, mip_level: 0, origin: wgpu::Origin3d::ZERO, aspect: wgpu::TextureAspect::All },
            wgpu::TexelCopyBufferInfo { buffer: &buffer, layout: wgpu::TexelCopyBufferLayout { offset: 0, bytes_per_row: Some(row), rows_per_image: None } },
            wgpu::Extent3d { width, height, depth_or_array_layers: 1 },
        );
        gpu.queue.submit([enc.finish()]);
        let (tx, rx) = std::sync::mpsc::channel();
        buffer.map_async(wgpu::MapMode::Read, .., move |r| {
            let _ = tx.send(r);
        });
        gpu.device.poll(wgpu::PollType::wait_indefinitely()).map_err(|e| anyhow!("GPU wait failed: {e}"))?;
        rx.recv().context("capture callback lost")?.map_err(|e| anyhow!("cannot map the capture: {e}"))?;
        let data = buffer.get_mapped_range(..).map_err(|e| anyhow!("{e:?}"))?.to_vec();
        let mut rgb = Vec::with_capacity((width * height * 3) as usize);
        for y in 0..height {
            for x in 0..width {
                let i = (y * row + x * 4) as usize;
                if bgra {
                    rgb.extend_from_slice(&[data[i + 2], data[i + 1], data[i]]);
                } else {
                    rgb.extend_from_slice(&data[i..i + 3]);
                }
            }
        }
        let img = image::RgbImage::from_raw(width, height, rgb).context("capture image")?;
        let mut bytes = Vec::new();
        img.write_to(&mut std::io::Cursor::new(&mut bytes), image::ImageFormat::Png).context("encoding the capture")?;
        crate::film::write_atomic(path, &bytes)
    }
}
