//! Log-log plots of error against time, and equal-time images side by side, as PNG.

use super::font::{draw_text, put, text_width};
use super::output::{srgb_encode, write_atomic};
use anyhow::{Context, Result};
use glam::Vec3;
use std::path::Path;

pub const PALETTE: [[u8; 3]; 8] =
    [[31, 119, 180], [214, 39, 40], [44, 160, 44], [255, 127, 14], [148, 103, 189], [140, 86, 75], [227, 119, 194], [23, 190, 207]];

pub struct Series<'a> {
    pub label: &'a str,
    pub points: Vec<(f64, f64)>,
}

fn encode_png(img: &image::RgbImage, path: &Path) -> Result<()> {
    let mut bytes = Vec::new();
    img.write_to(&mut std::io::Cursor::new(&mut bytes), image::ImageFormat::Png).context("encoding PNG")?;
    write_atomic(path, &bytes)
}

fn line(img: &mut image::RgbImage, (x0, y0): (f64, f64), (x1, y1): (f64, f64), c: [u8; 3], width: i32) {
    let n = ((x1 - x0).abs().max((y1 - y0).abs()).ceil() as i32).max(1);
    for i in 0..=n {
        let t = i as f64 / n as f64;
        let (x, y) = (x0 + t * (x1 - x0), y0 + t * (y1 - y0));
        for d in 0..width {
            for e in 0..width {
                put(img, x as i32 + d - width / 2, y as i32 + e - width / 2, c);
            }
        }
    }
}

/// Log-log plot with decade grid lines, labelled axes and a legend.
pub fn log_log_plot(path: &Path, title: &str, x_label: &str, y_label: &str, series: &[Series]) -> Result<()> {
    let (w, h) = (900i32, 600i32);
    let (left, right, top, bottom) = (90, 20, 40, 60);
    let mut img = image::RgbImage::from_pixel(w as u32, h as u32, image::Rgb([255, 255, 255]));
    let pts: Vec<(f64, f64)> = series.iter().flat_map(|s| s.points.iter().copied()).filter(|(x, y)| *x > 0.0 && *y > 0.0).collect();
    let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    for (x, y) in &pts {
        x0 = x0.min(x.log10());
        x1 = x1.max(x.log10());
        y0 = y0.min(y.log10());
        y1 = y1.max(y.log10());
    }
    if pts.is_empty() {
        (x0, x1, y0, y1) = (0.0, 1.0, 0.0, 1.0);
    }
    let (x0, x1, y0, y1) = (x0.floor(), x1.ceil().max(x0.floor() + 1.0), y0.floor(), y1.ceil().max(y0.floor() + 1.0));
    let px = |x: f64| left as f64 + (x.log10() - x0) / (x1 - x0) * (w - left - right) as f64;
    let py = |y: f64| (h - bottom) as f64 - (y.log10() - y0) / (y1 - y0) * (h - top - bottom) as f64;
    let grey = [220, 220, 220];
    let black = [0, 0, 0];
    for d in x0 as i32..=x1 as i32 {
        let x = px(10f64.powi(d));
        line(&mut img, (x, top as f64), (x, (h - bottom) as f64), grey, 1);
        let label = format!("1e{d}");
        draw_text(&mut img, x as i32 - text_width(&label, 2) / 2, h - bottom + 8, &label, black, 2);
    }
    for d in y0 as i32..=y1 as i32 {
        let y = py(10f64.powi(d));
        line(&mut img, (left as f64, y), ((w - right) as f64, y), grey, 1);
        let label = format!("1e{d}");
        draw_text(&mut img, left - 8 - text_width(&label, 2), y as i32 - 7, &label, black, 2);
    }
    line(&mut img, (left as f64, top as f64), (left as f64, (h - bottom) as f64), black, 2);
    line(&mut img, (left as f64, (h - bottom) as f64), ((w - right) as f64, (h - bottom) as f64), black, 2);
    draw_text(&mut img, left, 12, title, black, 2);
    draw_text(&mut img, (w - text_width(x_label, 2)) / 2, h - 26, x_label, black, 2);
    draw_text(&mut img, left + 8, top + 4, y_label, black, 2);
    for (i, s) in series.iter().enumerate() {
        let c = PALETTE[i % PALETTE.len()];
        let p: Vec<(f64, f64)> = s.points.iter().filter(|(x, y)| *x > 0.0 && *y > 0.0).map(|(x, y)| (px(*x), py(*y))).collect();
        for pair in p.windows(2) {
            line(&mut img, pair[0], pair[1], c, 3);
        }
        for q in &p {
            line(&mut img, (q.0 - 3.0, q.1), (q.0 + 3.0, q.1), c, 3);
        }
        let ly = top + 10 + 20 * i as i32;
        line(&mut img, ((w - right - 200) as f64, ly as f64 + 7.0), ((w - right - 170) as f64, ly as f64 + 7.0), c, 4);
        draw_text(&mut img, w - right - 160, ly, s.label, black, 2);
    }
    encode_png(&img, path)
}

/// Images side by side with a caption over each (sRGB, 2^exposure, clamped).
pub fn side_by_side(path: &Path, width: u32, height: u32, images: &[(String, &[Vec3])], exposure: f32) -> Result<()> {
    let gap = 8u32;
    let text_scale = if width < 160 { 1 } else { 2 };
    let caption = 12 * text_scale as u32;
    let total_w = images.len() as u32 * (width + gap) + gap;
    let mut img = image::RgbImage::from_pixel(total_w, height + caption + gap, image::Rgb([255, 255, 255]));
    let scale = 2f32.powf(exposure);
    for (k, (label, px)) in images.iter().enumerate() {
        let ox = gap + k as u32 * (width + gap);
        draw_text(&mut img, ox as i32, 3, label, [0, 0, 0], text_scale);
        for y in 0..height {
            for x in 0..width {
                let v = px[(y * width + x) as usize];
                let c = v.to_array().map(|c| {
                    let c = if c.is_finite() { (c * scale).clamp(0.0, 1.0) } else { 0.0 };
                    (srgb_encode(c) * 255.0 + 0.5) as u8
                });
                img.put_pixel(ox + x, caption + y, image::Rgb(c));
            }
        }
    }
    encode_png(&img, path)
}
