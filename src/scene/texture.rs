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

fn linear_to_srgb(c: f32) -> f32 {
    if c <= 0.0031308 {
        c * 12.92
    } else {
        1.055 * c.powf(1.0 / 2.4) - 0.055
    }
}

impl Texture {
    /// Half the size in each dimension (odd sizes round up): each texel the mean of its 2 × 2
    /// block (edge texels repeated), averaged in linear light for sRGB textures and linearly
    /// otherwise (alpha always linearly), as a mip level would be.
    pub fn downsampled(&self) -> Texture {
        let (w, h) = ((self.width + 1) / 2, (self.height + 1) / 2);
        let decode = |t: u32, c: u32| -> f32 {
            let v = ((t >> (8 * c)) & 255) as f32 / 255.0;
            if self.srgb && c < 3 { srgb_to_linear(v) } else { v }
        };
        let encode = |v: f32, c: u32| -> u32 {
            let v = if self.srgb && c < 3 { linear_to_srgb(v) } else { v };
            ((v.clamp(0.0, 1.0) * 255.0 + 0.5) as u32) << (8 * c)
        };
        let mut texels = Vec::with_capacity((w * h) as usize);
        for y in 0..h {
            for x in 0..w {
                let mut t = 0u32;
                for c in 0..4 {
                    let mut sum = 0.0;
                    for (dx, dy) in [(0, 0), (1, 0), (0, 1), (1, 1)] {
                        let sx = (2 * x + dx).min(self.width - 1);
                        let sy = (2 * y + dy).min(self.height - 1);
                        sum += decode(self.texels[(sy * self.width + sx) as usize], c);
                    }
                    t |= encode(sum / 4.0, c);
                }
                texels.push(t);
            }
        }
        Texture { width: w, height: h, texels, ..self.clone() }
    }
}

/// Textures that fit `max_bytes` of RGBA8 texels together: the largest halved until they do
/// (a texture larger than the device can hold is more detail than a path tracer needs at that
/// size, and beats refusing the scene). Returns the warnings saying which were reduced.
pub fn fit_within(textures: &[Texture], max_bytes: u64) -> (std::borrow::Cow<'_, [Texture]>, Vec<String>) {
    let bytes = |t: &[Texture]| t.iter().map(|t| t.texels.len() as u64 * 4).sum::<u64>();
    let mut warnings = Vec::new();
    if bytes(textures) <= max_bytes {
        return (std::borrow::Cow::Borrowed(textures), warnings);
    }
    let mut out = textures.to_vec();
    while bytes(&out) > max_bytes {
        let Some((k, _)) = out.iter().enumerate().filter(|(_, t)| t.width > 1 || t.height > 1).max_by_key(|(_, t)| t.texels.len()) else { break };
        let (w, h) = (out[k].width, out[k].height);
        out[k] = out[k].downsampled();
        warnings.push(format!("texture {k} ({w}×{h}) downsampled to {}×{} to fit the device's {} MiB storage binding", out[k].width, out[k].height, max_bytes >> 20));
    }
    (std::borrow::Cow::Owned(out), warnings)
}
