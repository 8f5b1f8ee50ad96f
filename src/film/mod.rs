//! The film: per-pixel sums of the measurement (box filter), and images written from it.

pub mod exr_io;
mod output;
pub mod tev;

pub use output::{read_exr, srgb_encode, write_atomic, write_image, ImageFormat};

use crate::gpu::layout::FilmPixel;
use glam::Vec3;

#[derive(Clone, Debug)]
pub struct Film {
    pub width: u32,
    pub height: u32,
    /// Samples per pixel.
    pub spp: u32,
    pub sum: Vec<Vec3>,
    pub sum_sq: Vec<Vec3>,
}

impl Film {
    pub fn from_sums(width: u32, height: u32, spp: u32, px: &[FilmPixel]) -> Film {
        Film {
            width,
            height,
            spp,
            sum: px.iter().map(|p| Vec3::new(p.sum[0], p.sum[1], p.sum[2])).collect(),
            sum_sq: px.iter().map(|p| Vec3::new(p.sum_sq[0], p.sum_sq[1], p.sum_sq[2])).collect(),
        }
    }

    /// Pixel estimates: the mean of the samples.
    pub fn mean(&self) -> Vec<Vec3> {
        let n = self.spp.max(1) as f32;
        self.sum.iter().map(|s| *s / n).collect()
    }

    /// Firefly statistic: the largest pixel sample over the image's mean value (all pixels and
    /// channels); 0 for a black image.
    pub fn firefly_ratio(&self, max_sample: f32) -> f64 {
        let n = (self.spp.max(1) as f64) * self.sum.len().max(1) as f64 * 3.0;
        let mean = self.sum.iter().map(|s| s.x as f64 + s.y as f64 + s.z as f64).sum::<f64>() / n;
        if mean > 0.0 { max_sample as f64 / mean } else { 0.0 }
    }

    /// Unbiased sample variance of each pixel's samples (per channel).
    pub fn sample_variance(&self) -> Vec<Vec3> {
        let n = self.spp as f32;
        if self.spp < 2 {
            return vec![Vec3::ZERO; self.sum.len()];
        }
        self.sum
            .iter()
            .zip(&self.sum_sq)
            .map(|(s, q)| ((*q - *s * *s / n) / (n - 1.0)).max(Vec3::ZERO))
            .collect()
    }

    pub fn count_nonfinite(&self) -> usize {
        self.sum.iter().chain(&self.sum_sq).filter(|v| !v.is_finite()).count()
    }
}
