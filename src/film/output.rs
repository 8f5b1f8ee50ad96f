//! EXR (linear 32-bit float RGB) and PNG (exposure, clamp, sRGB) output, written atomically:
//! to a temporary file beside the target, then renamed over it.

use anyhow::{bail, Context, Result};
use glam::Vec3;
use std::io::Write;
use std::path::Path;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ImageFormat {
    Exr,
    Png,
}

impl ImageFormat {
    pub fn from_path(path: &Path) -> Result<ImageFormat> {
        match path.extension().and_then(|e| e.to_str()).map(|e| e.to_ascii_lowercase()).as_deref() {
            Some("exr") => Ok(ImageFormat::Exr),
            Some("png") => Ok(ImageFormat::Png),
            _ => bail!("{}: output must end in .exr or .png", path.display()),
        }
    }
}

/// sRGB transfer function (IEC 61966-2-1).
pub fn srgb_encode(x: f32) -> f32 {
    if x <= 0.0031308 {
        12.92 * x
    } else {
        1.055 * x.powf(1.0 / 2.4) - 0.055
    }
}

pub fn write_image(path: &Path, width: u32, height: u32, pixels: &[Vec3], exposure: f32) -> Result<()> {
    let format = ImageFormat::from_path(path)?;
    if pixels.len() != (width * height) as usize {
        bail!("internal: {} pixels for a {width}×{height} image", pixels.len());
    }
    let mut bytes = Vec::new();
    let cursor = &mut std::io::Cursor::new(&mut bytes);
    match format {
        ImageFormat::Exr => {
            let data: Vec<f32> = pixels.iter().flat_map(|p| p.to_array()).collect();
            let img = image::Rgb32FImage::from_raw(width, height, data).context("building EXR image")?;
            img.write_to(cursor, image::ImageFormat::OpenExr).context("encoding EXR")?;
        }
        ImageFormat::Png => {
            let scale = 2f32.powf(exposure);
            let data: Vec<u8> = pixels
                .iter()
                .flat_map(|p| p.to_array())
                .map(|v| {
                    let v = if v.is_finite() { (v * scale).clamp(0.0, 1.0) } else { 0.0 };
                    (srgb_encode(v) * 255.0 + 0.5) as u8
                })
                .collect();
            let img = image::RgbImage::from_raw(width, height, data).context("building PNG image")?;
            img.write_to(cursor, image::ImageFormat::Png).context("encoding PNG")?;
        }
    }
    write_atomic(path, &bytes)
}

/// Write to `.name.tmp-PID` in the same directory, then rename: never a half-written file.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    let dir = path.parent().filter(|d| !d.as_os_str().is_empty()).unwrap_or(Path::new("."));
    if !dir.is_dir() {
        bail!("{}: directory {} does not exist", path.display(), dir.display());
    }
    let name = path.file_name().with_context(|| format!("{}: not a file name", path.display()))?;
    let tmp = dir.join(format!(".{}.tmp-{}", name.to_string_lossy(), std::process::id()));
    let result = (|| -> Result<()> {
        let mut f = std::fs::File::create(&tmp).with_context(|| format!("cannot create {}", tmp.display()))?;
        f.write_all(bytes).with_context(|| format!("cannot write {}", tmp.display()))?;
        f.sync_all().ok();
        std::fs::rename(&tmp, path).with_context(|| format!("cannot rename {} to {}", tmp.display(), path.display()))
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}

/// Reads a linear RGB EXR (e.g. a reference render) as (width, height, pixels).
pub fn read_exr(path: &Path) -> Result<(u32, u32, Vec<Vec3>)> {
    let img = image::ImageReader::open(path)
        .with_context(|| format!("{}: cannot open", path.display()))?
        .with_guessed_format()
        .with_context(|| format!("{}: cannot read", path.display()))?
        .decode()
        .with_context(|| format!("{}: not a readable image", path.display()))?
        .into_rgb32f();
    let (w, h) = img.dimensions();
    Ok((w, h, img.pixels().map(|p| Vec3::new(p[0], p[1], p[2])).collect()))
}
