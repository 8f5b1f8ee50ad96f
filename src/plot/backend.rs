//! A plotters drawing backend on an RGB image whose text is drawn with the shipped font
//! (plotters' own text needs system fonts through font-kit).

use super::text::{draw_text, text_size};
use plotters_backend::text_anchor::{HPos, VPos};
use plotters_backend::{BackendColor, BackendCoord, BackendTextStyle, DrawingBackend, DrawingErrorKind, FontTransform};

#[derive(Debug)]
pub struct NoError;

impl std::fmt::Display for NoError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("plot backend error")
    }
}

impl std::error::Error for NoError {}

pub struct ImageBackend<'a> {
    pub image: &'a mut image::RgbImage,
}

impl ImageBackend<'_> {
    fn blend(&mut self, x: i32, y: i32, rgb: (u8, u8, u8), alpha: f64) {
        if x < 0 || y < 0 || x >= self.image.width() as i32 || y >= self.image.height() as i32 {
            return;
        }
        let a = alpha.clamp(0.0, 1.0);
        let p = self.image.get_pixel_mut(x as u32, y as u32);
        for (c, v) in p.0.iter_mut().zip([rgb.0, rgb.1, rgb.2]) {
            *c = (*c as f64 * (1.0 - a) + v as f64 * a).round() as u8;
        }
    }
}

fn quarter_turns(t: FontTransform) -> u32 {
    match t {
        FontTransform::None => 0,
        FontTransform::Rotate90 => 1,
        FontTransform::Rotate180 => 2,
        FontTransform::Rotate270 => 3,
    }
}

impl DrawingBackend for ImageBackend<'_> {
    type ErrorType = NoError;

    fn get_size(&self) -> (u32, u32) {
        (self.image.width(), self.image.height())
    }

    fn ensure_prepared(&mut self) -> Result<(), DrawingErrorKind<NoError>> {
        Ok(())
    }

    fn present(&mut self) -> Result<(), DrawingErrorKind<NoError>> {
        Ok(())
    }

    fn draw_pixel(&mut self, point: BackendCoord, color: BackendColor) -> Result<(), DrawingErrorKind<NoError>> {
        self.blend(point.0, point.1, color.rgb, color.alpha);
        Ok(())
    }

    fn estimate_text_size<S: BackendTextStyle>(&self, text: &str, style: &S) -> Result<(u32, u32), DrawingErrorKind<NoError>> {
        let (w, h) = text_size(text, style.size() as f32);
        Ok(if quarter_turns(style.transform()) % 2 == 1 { (h, w) } else { (w, h) })
    }

    fn draw_text<S: BackendTextStyle>(&mut self, text: &str, style: &S, pos: BackendCoord) -> Result<(), DrawingErrorKind<NoError>> {
        let size = style.size() as f32;
        let (w, h) = text_size(text, size);
        let (w, h) = (w as i32, h as i32);
        let turns = quarter_turns(style.transform());
        let anchor = style.anchor();
        // Offsets of the anchor inside the unrotated box.
        let ax = match anchor.h_pos {
            HPos::Left => 0,
            HPos::Center => w / 2,
            HPos::Right => w,
        };
        let ay = match anchor.v_pos {
            VPos::Top => 0,
            VPos::Center => h / 2,
            VPos::Bottom => h,
        };
        // The box's top-left corner, rotated about the anchor.
        let (ox, oy) = match turns % 4 {
            0 => (-ax, -ay),
            1 => (ay, -ax),
            2 => (ax, ay),
            _ => (-ay, ax),
        };
        let color = style.color();
        draw_text(text, size, pos.0 + ox, pos.1 + oy, turns, |x, y, cov| self.blend(x, y, color.rgb, color.alpha * cov as f64));
        Ok(())
    }
}
