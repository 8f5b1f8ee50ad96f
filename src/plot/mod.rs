//! Plots (not film): error against time on log-log axes with plotters, and equal-time images
//! side by side with captions, as PNG. Text is the shipped DejaVu Sans Mono (`text.rs`).

mod backend;
mod text;

use crate::film::srgb_encode;
use crate::film::write_atomic;
use anyhow::{anyhow, Context, Result};
use backend::ImageBackend;
use glam::Vec3;
use plotters::prelude::*;
use std::path::Path;

pub struct Series<'a> {
    pub label: &'a str,
    pub points: Vec<(f64, f64)>,
}

const PALETTE: [RGBColor; 8] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(23, 190, 207),
];

fn encode_png(img: &image::RgbImage, path: &Path) -> Result<()> {
    let mut bytes = Vec::new();
    img.write_to(&mut std::io::Cursor::new(&mut bytes), image::ImageFormat::Png).context("encoding PNG")?;
    write_atomic(path, &bytes)
}

/// Decades that hold `values` (at least one decade wide).
fn decades(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::MAX, f64::MIN);
    for v in values.filter(|v| *v > 0.0 && v.is_finite()) {
        lo = lo.min(v.log10());
        hi = hi.max(v.log10());
    }
    if lo > hi {
        return (1.0, 10.0);
    }
    let (lo, hi) = (lo.floor(), hi.ceil().max(lo.floor() + 1.0));
    (10f64.powf(lo), 10f64.powf(hi))
}

/// Log-log plot: decade grid, labelled axes, a legend, lines with point markers.
pub fn log_log_plot(path: &Path, title: &str, x_label: &str, y_label: &str, series: &[Series]) -> Result<()> {
    let mut img = image::RgbImage::from_pixel(900, 600, image::Rgb([255, 255, 255]));
    {
        let root = ImageBackend { image: &mut img }.into_drawing_area();
        let pts = || series.iter().flat_map(|s| s.points.iter().copied());
        let (x0, x1) = decades(pts().map(|p| p.0));
        let (y0, y1) = decades(pts().map(|p| p.1));
        let plot_err = |e: DrawingAreaErrorKind<backend::NoError>| anyhow!("drawing {}: {e}", path.display());
        let mut chart = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 22))
            .margin(12)
            .x_label_area_size(44)
            .y_label_area_size(72)
            .build_cartesian_2d((x0..x1).log_scale(), (y0..y1).log_scale())
            .map_err(plot_err)?;
        chart
            .configure_mesh()
            .x_desc(x_label)
            .y_desc(y_label)
            .x_label_formatter(&|v| format!("{v:.0e}"))
            .y_label_formatter(&|v| format!("{v:.0e}"))
            .label_style(("sans-serif", 14))
            .axis_desc_style(("sans-serif", 16))
            .light_line_style(RGBColor(235, 235, 235))
            .bold_line_style(RGBColor(200, 200, 200))
            .draw()
            .map_err(plot_err)?;
        for (i, s) in series.iter().enumerate() {
            let c = PALETTE[i % PALETTE.len()];
            let p: Vec<(f64, f64)> = s.points.iter().copied().filter(|(x, y)| *x > 0.0 && *y > 0.0 && x.is_finite() && y.is_finite()).collect();
            chart
                .draw_series(LineSeries::new(p.clone(), c.stroke_width(2)))
                .map_err(plot_err)?
                .label(s.label)
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 24, y)], c.stroke_width(3)));
            chart.draw_series(p.iter().map(|&q| Circle::new(q, 3, c.filled()))).map_err(plot_err)?;
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .label_font(("sans-serif", 15))
            .background_style(WHITE.mix(0.9))
            .border_style(BLACK)
            .draw()
            .map_err(plot_err)?;
        root.present().map_err(plot_err)?;
    }
    encode_png(&img, path)
}

/// Images side by side with a caption over each (sRGB, 2^exposure, clamped).
pub fn side_by_side(path: &Path, width: u32, height: u32, images: &[(String, &[Vec3])], exposure: f32) -> Result<()> {
    let gap = 8u32;
    let size = if width < 160 { 11.0 } else { 18.0 };
    let caption = text::text_size("Ag", size).1 + 4;
    let total_w = images.len() as u32 * (width + gap) + gap;
    let mut img = image::RgbImage::from_pixel(total_w, height + caption + gap, image::Rgb([255, 255, 255]));
    let scale = 2f32.powf(exposure);
    for (k, (label, px)) in images.iter().enumerate() {
        let ox = gap + k as u32 * (width + gap);
        {
            let mut b = ImageBackend { image: &mut img };
            let style = TextStyle::from(("sans-serif", size as f64)).color(&BLACK);
            b.draw_text(label, &style, (ox as i32, 2)).map_err(|e| anyhow!("caption: {e:?}"))?;
        }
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
