//! Text for plots: the DejaVu Sans Mono the viewer already ships (assets/fonts), rasterised
//! with ab_glyph (anti-aliased coverage blended into the image).

use ab_glyph::{Font, FontRef, PxScale, ScaleFont};
use std::sync::OnceLock;

static FONT_BYTES: &[u8] = include_bytes!("../../assets/fonts/DejaVuSansMono.ttf");

fn font() -> &'static FontRef<'static> {
    static FONT: OnceLock<FontRef<'static>> = OnceLock::new();
    FONT.get_or_init(|| FontRef::try_from_slice(FONT_BYTES).expect("the shipped DejaVu Sans Mono parses"))
}

/// Width and height (ascent + descent) of `text` at `size` pixels.
pub fn text_size(text: &str, size: f32) -> (u32, u32) {
    let f = font().as_scaled(PxScale::from(size));
    let w: f32 = text.chars().map(|c| f.h_advance(f.glyph_id(c))).sum();
    (w.ceil() as u32, (f.ascent() - f.descent()).ceil() as u32)
}

/// Draws `text` with its top-left corner at (x, y), rotated by `quarter_turns` × 90° clockwise
/// about that corner; `blend(x, y, coverage)` composites one pixel.
pub fn draw_text(text: &str, size: f32, x: i32, y: i32, quarter_turns: u32, mut blend: impl FnMut(i32, i32, f32)) {
    let f = font().as_scaled(PxScale::from(size));
    let mut pen = 0.0f32;
    for c in text.chars() {
        let id = f.glyph_id(c);
        let glyph = id.with_scale_and_position(PxScale::from(size), ab_glyph::point(pen, f.ascent()));
        pen += f.h_advance(id);
        if let Some(outline) = font().outline_glyph(glyph) {
            let b = outline.px_bounds();
            outline.draw(|gx, gy, cov| {
                // (u, v): position in the unrotated text box.
                let (u, v) = (b.min.x as i32 + gx as i32, b.min.y as i32 + gy as i32);
                let (dx, dy) = match quarter_turns % 4 {
                    0 => (u, v),
                    1 => (-v, u),
                    2 => (-u, -v),
                    _ => (v, -u),
                };
                blend(x + dx, y + dy, cov);
            });
        }
    }
}
