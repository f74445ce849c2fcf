//! The PNG side of a [`Scene`]: anti-aliased shapes by tiny-skia, text by ab_glyph from the
//! bundled DejaVu Sans (so a picture looks the same on every machine, with no system font).

use super::{Anchor, Item, PictureError, Rgb, Scene};
use ab_glyph::{Font, FontRef, PxScale, ScaleFont};
use tiny_skia::{
    Color, FillRule, LineCap, LineJoin, Paint, PathBuilder, Pixmap, Rect, Stroke, Transform,
};

/// The font of every picture (DejaVu Sans, the same the SVG names first).
pub(crate) fn font() -> Result<FontRef<'static>, PictureError> {
    FontRef::try_from_slice(dejavu::sans::regular())
        .map_err(|e| PictureError::Encode(format!("the bundled font: {e}")))
}

fn paint(c: Rgb) -> Paint<'static> {
    let mut p = Paint::default();
    p.set_color(Color::from_rgba8(c.0, c.1, c.2, 255));
    p.anti_alias = true;
    p
}

/// The width of `text` at `size` pixels (for anchoring, in both formats).
pub(crate) fn text_width(font: &FontRef<'_>, text: &str, size: f64) -> f64 {
    let scaled = font.as_scaled(PxScale::from(size as f32));
    let mut width = 0.0f32;
    let mut prev = None;
    for ch in text.chars() {
        let id = scaled.glyph_id(ch);
        if let Some(p) = prev {
            width += scaled.kern(p, id);
        }
        width += scaled.h_advance(id);
        prev = Some(id);
    }
    f64::from(width)
}

/// Draws `text` with its baseline at `y` (pixels), anchored at `x`, blending its coverage into
/// the pixmap.
fn draw_text(
    pm: &mut Pixmap,
    font: &FontRef<'_>,
    at: (f64, f64),
    text: &str,
    size: f64,
    c: Rgb,
    a: Anchor,
) {
    let scaled = font.as_scaled(PxScale::from(size as f32));
    let width = text_width(font, text, size);
    let mut x = match a {
        Anchor::Start => at.0,
        Anchor::Middle => at.0 - width / 2.0,
        Anchor::End => at.0 - width,
    } as f32;
    let y = at.1 as f32;
    let (w, h) = (pm.width() as i64, pm.height() as i64);
    let data = pm.data_mut();
    let mut prev = None;
    for ch in text.chars() {
        let id = scaled.glyph_id(ch);
        if let Some(p) = prev {
            x += scaled.kern(p, id);
        }
        let glyph = id.with_scale_and_position(scaled.scale(), ab_glyph::point(x, y));
        x += scaled.h_advance(id);
        prev = Some(id);
        let Some(outline) = font.outline_glyph(glyph) else {
            continue;
        };
        let bounds = outline.px_bounds();
        outline.draw(|gx, gy, coverage| {
            let px = bounds.min.x as i64 + i64::from(gx);
            let py = bounds.min.y as i64 + i64::from(gy);
            if px < 0 || py < 0 || px >= w || py >= h {
                return;
            }
            let i = ((py * w + px) * 4) as usize;
            let a = coverage.clamp(0.0, 1.0);
            for (k, v) in [c.0, c.1, c.2].into_iter().enumerate() {
                let dst = f32::from(data[i + k]);
                data[i + k] = (f32::from(v) * a + dst * (1.0 - a)).round() as u8;
            }
        });
    }
}

/// The scene rasterised and encoded as PNG.
pub(crate) fn png(scene: &Scene) -> Result<Vec<u8>, PictureError> {
    let font = font()?;
    let mut pm = Pixmap::new(scene.width, scene.height).ok_or(PictureError::Size {
        width: scene.width,
        height: scene.height,
    })?;
    pm.fill(Color::WHITE);
    let id = Transform::identity();
    let path_of = |pts: &[(f64, f64)], close: bool| {
        let mut pb = PathBuilder::new();
        for (n, &(x, y)) in pts.iter().enumerate() {
            if n == 0 {
                pb.move_to(x as f32, y as f32);
            } else {
                pb.line_to(x as f32, y as f32);
            }
        }
        if close {
            pb.close();
        }
        pb.finish()
    };
    for item in &scene.items {
        match item {
            Item::Rect(x, y, w, h, c) => {
                if let Some(r) = Rect::from_xywh(*x as f32, *y as f32, *w as f32, *h as f32) {
                    let mut p = paint(*c);
                    p.anti_alias = false;
                    pm.fill_rect(r, &p, id, None);
                }
            }
            Item::Line(pts, c, width) => {
                if let Some(path) = path_of(pts, false) {
                    let stroke = Stroke {
                        width: *width as f32,
                        line_cap: LineCap::Round,
                        line_join: LineJoin::Round,
                        ..Stroke::default()
                    };
                    pm.stroke_path(&path, &paint(*c), &stroke, id, None);
                }
            }
            Item::Polygon(pts, c) => {
                if let Some(path) = path_of(pts, true) {
                    pm.fill_path(&path, &paint(*c), FillRule::EvenOdd, id, None);
                }
            }
            Item::Disk((x, y), r, f, o) => {
                if let Some(path) =
                    PathBuilder::from_circle(*x as f32, *y as f32, r.max(0.5) as f32)
                {
                    pm.fill_path(&path, &paint(*f), FillRule::Winding, id, None);
                    if let Some(o) = o {
                        let stroke = Stroke {
                            width: 1.5,
                            ..Stroke::default()
                        };
                        pm.stroke_path(&path, &paint(*o), &stroke, id, None);
                    }
                }
            }
            Item::Text((x, y), t, size, c, a) => {
                // The scene's text position is the vertical middle of lower-case letters, as in the
                // SVG (baseline = y + 0.35 size).
                draw_text(&mut pm, &font, (*x, y + size * 0.35), t, *size, *c, *a);
            }
        }
    }
    pm.encode_png()
        .map_err(|e| PictureError::Encode(e.to_string()))
}
