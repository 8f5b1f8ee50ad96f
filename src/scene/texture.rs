//! Textures as the GPU samples them: RGBA8 texels packed in u32, with the glTF sampler's wrap
//! modes and filter, and whether the texels are sRGB-encoded (baseColor, emissive).

use super::SceneError;
use std::path::Path;

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Wrap {
    Repeat = 0,
    Clamp = 1,
    Mirror = 2,
}

#[derive(Clone, Debug)]
pub struct Texture {
    pub width: u32,
    pub height: u32,
    /// RGBA8, R in the low byte (WGSL's unpack4x8unorm order); row 0 is the image's top.
    pub texels: Vec<u32>,
    pub wrap_s: Wrap,
    pub wrap_t: Wrap,
    pub nearest: bool,
    pub srgb: bool,
}

impl Texture {
    /// Mean of the decoded (linear) RGB: used only for light selection power.
    pub fn mean_rgb(&self) -> glam::Vec3 {
        let mut sum = glam::Vec3::ZERO;
        for &t in &self.texels {
            let c = glam::Vec3::new((t & 255) as f32, ((t >> 8) & 255) as f32, ((t >> 16) & 255) as f32) / 255.0;
            sum += if self.srgb { c.to_array().map(srgb_to_linear).into() } else { c };
        }
        sum / self.texels.len().max(1) as f32
    }
}

pub fn srgb_to_linear(c: f32) -> f32 {
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

fn wrap(m: gltf::texture::WrappingMode) -> Wrap {
    match m {
        gltf::texture::WrappingMode::Repeat => Wrap::Repeat,
        gltf::texture::WrappingMode::ClampToEdge => Wrap::Clamp,
        gltf::texture::WrappingMode::MirroredRepeat => Wrap::Mirror,
    }
}

/// Converts a decoded glTF image to RGBA8 (16-bit channels keep their high byte, floats are
/// clamped to [0, 1]).
pub fn from_gltf(path: &Path, img: &gltf::image::Data, sampler: &gltf::texture::Sampler, srgb: bool) -> Result<Texture, SceneError> {
    use gltf::image::Format::*;
    let n = (img.width * img.height) as usize;
    let (channels, bytes_per) = match img.format {
        R8 => (1, 1),
        R8G8 => (2, 1),
        R8G8B8 => (3, 1),
        R8G8B8A8 => (4, 1),
        R16 => (1, 2),
        R16G16 => (2, 2),
        R16G16B16 => (3, 2),
        R16G16B16A16 => (4, 2),
        R32G32B32FLOAT => (3, 4),
        R32G32B32A32FLOAT => (4, 4),
    };
    if img.pixels.len() < n * channels * bytes_per || n == 0 {
        return Err(SceneError::invalid(path, format!("a {}×{} texture has {} bytes of pixels", img.width, img.height, img.pixels.len())));
    }
    let channel = |i: usize, c: usize| -> u32 {
        let k = (i * channels + c) * bytes_per;
        match bytes_per {
            1 => img.pixels[k] as u32,
            2 => img.pixels[k + 1] as u32, // little-endian: the high byte
            _ => {
                let f = f32::from_le_bytes([img.pixels[k], img.pixels[k + 1], img.pixels[k + 2], img.pixels[k + 3]]);
                (f.clamp(0.0, 1.0) * 255.0 + 0.5) as u32
            }
        }
    };
    let texels = (0..n)
        .map(|i| {
            let (r, g, b, a) = match channels {
                1 => (channel(i, 0), channel(i, 0), channel(i, 0), 255),
                2 => (channel(i, 0), channel(i, 0), channel(i, 0), channel(i, 1)),
                3 => (channel(i, 0), channel(i, 1), channel(i, 2), 255),
                _ => (channel(i, 0), channel(i, 1), channel(i, 2), channel(i, 3)),
            };
            r | g << 8 | b << 16 | a << 24
        })
        .collect();
    let nearest = matches!(sampler.mag_filter(), Some(gltf::texture::MagFilter::Nearest));
    Ok(Texture { width: img.width, height: img.height, texels, wrap_s: wrap(sampler.wrap_s()), wrap_t: wrap(sampler.wrap_t()), nearest, srgb })
}
