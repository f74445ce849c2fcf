//! Pictures: one scene description drawn as SVG (vector) or PNG (raster, with a built-in pixel
//! font), so every figure exists in both forms from the same drawing code.

pub mod plots;
mod raster;
pub mod volume;

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Why a picture could not be written.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum PictureError {
    /// The path does not end in `.svg` or `.png`.
    #[error("{}: pictures are written as .svg or .png", path.display())]
    UnsupportedFormat {
        /// The path.
        path: PathBuf,
    },
    /// The picture has more pixels than [`MAX_PIXELS`] (or none).
    #[error("a picture of {width} x {height} pixels: give 1 to {max} pixels", max = MAX_PIXELS)]
    Size {
        /// Width asked for.
        width: u32,
        /// Height asked for.
        height: u32,
    },
    /// The PNG encoder refused the image.
    #[error("cannot encode the PNG image: {0}")]
    Encode(String),
    /// The file could not be written.
    #[error("cannot write {}: {error}", path.display())]
    Write {
        /// The path.
        path: PathBuf,
        /// The I/O error.
        error: std::io::Error,
    },
}

/// The most pixels a raster picture may have (about 8000 x 8000).
pub const MAX_PIXELS: u64 = 64 << 20;

/// An RGB colour.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Rgb(pub u8, pub u8, pub u8);

impl Rgb {
    /// White.
    pub const WHITE: Rgb = Rgb(255, 255, 255);
    /// Black.
    pub const BLACK: Rgb = Rgb(0, 0, 0);
    fn hex(self) -> String {
        format!("#{:02x}{:02x}{:02x}", self.0, self.1, self.2)
    }
}

/// Where a text sits relative to its point.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Anchor {
    /// Left edge at the point.
    Start,
    /// Centred on the point.
    Middle,
    /// Right edge at the point.
    End,
}

/// One thing drawn, in pixel coordinates (y down).
#[derive(Clone, Debug, PartialEq)]
pub enum Item {
    /// A filled rectangle `x, y, width, height`.
    Rect(f64, f64, f64, f64, Rgb),
    /// A polyline with a stroke width.
    Line(Vec<(f64, f64)>, Rgb, f64),
    /// A disk: centre, radius, fill, optional outline.
    Disk((f64, f64), f64, Rgb, Option<Rgb>),
    /// A filled polygon (even-odd rule).
    Polygon(Vec<(f64, f64)>, Rgb),
    /// A text: position (baseline-centre vertically), size in pixels, colour, anchor.
    Text((f64, f64), String, f64, Rgb, Anchor),
}

/// A picture: a size and what is drawn, back to front.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Scene {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// Items, drawn in order.
    pub items: Vec<Item>,
}

/// Text for SVG: markup characters escaped, and control characters (which XML cannot hold)
/// written visibly as `\u{..}`.
fn esc(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            c if c.is_control() => out.push_str(&c.escape_unicode().to_string()),
            c => out.push(c),
        }
    }
    out
}

impl Scene {
    /// An empty white scene.
    pub fn new(width: u32, height: u32) -> Scene {
        Scene {
            width,
            height,
            items: vec![Item::Rect(
                0.0,
                0.0,
                width as f64,
                height as f64,
                Rgb::WHITE,
            )],
        }
    }

    /// The scene as an SVG document.
    pub fn to_svg(&self) -> String {
        let mut s = String::new();
        let _ = writeln!(
            s,
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}" font-family="DejaVu Sans, Verdana, sans-serif">"#,
            w = self.width,
            h = self.height
        );
        for item in &self.items {
            let _ = match item {
                Item::Rect(x, y, w, h, c) => writeln!(
                    s,
                    r#"<rect x="{x:.2}" y="{y:.2}" width="{w:.2}" height="{h:.2}" fill="{}" shape-rendering="crispEdges"/>"#,
                    c.hex()
                ),
                Item::Line(pts, c, w) => {
                    let p: Vec<String> =
                        pts.iter().map(|(x, y)| format!("{x:.2},{y:.2}")).collect();
                    writeln!(
                        s,
                        r#"<polyline points="{}" fill="none" stroke="{}" stroke-width="{w:.2}" stroke-linejoin="round" stroke-linecap="round"/>"#,
                        p.join(" "),
                        c.hex()
                    )
                }
                Item::Polygon(pts, c) => {
                    let p: Vec<String> =
                        pts.iter().map(|(x, y)| format!("{x:.2},{y:.2}")).collect();
                    writeln!(
                        s,
                        r#"<polygon points="{}" fill="{}" fill-rule="evenodd"/>"#,
                        p.join(" "),
                        c.hex()
                    )
                }
                Item::Disk((x, y), r, f, o) => writeln!(
                    s,
                    r#"<circle cx="{x:.2}" cy="{y:.2}" r="{r:.2}" fill="{}"{}/>"#,
                    f.hex(),
                    o.map(|o| format!(r#" stroke="{}" stroke-width="1.5""#, o.hex()))
                        .unwrap_or_default()
                ),
                Item::Text((x, y), t, size, c, a) => writeln!(
                    s,
                    r#"<text x="{x:.2}" y="{:.2}" font-size="{size:.1}" fill="{}" text-anchor="{}">{}</text>"#,
                    y + size * 0.35,
                    c.hex(),
                    match a {
                        Anchor::Start => "start",
                        Anchor::Middle => "middle",
                        Anchor::End => "end",
                    },
                    esc(t)
                ),
            };
        }
        s.push_str("</svg>\n");
        s
    }

    /// The scene as PNG bytes: anti-aliased, with real text in the bundled DejaVu Sans.
    pub fn to_png(&self) -> Result<Vec<u8>, PictureError> {
        let pixels = u64::from(self.width) * u64::from(self.height);
        if pixels == 0 || pixels > MAX_PIXELS {
            return Err(PictureError::Size {
                width: self.width,
                height: self.height,
            });
        }
        raster::png(self)
    }

    /// Whether `path` ends in a picture format the scenes are written as (`.svg`, `.png`).
    pub fn supported(path: &Path) -> bool {
        let ext = path
            .extension()
            .map(|e| e.to_string_lossy().to_ascii_lowercase());
        matches!(ext.as_deref(), Some("svg" | "png"))
    }

    /// The scene encoded for `path`: SVG for `.svg`, PNG for `.png`; any other ending is refused.
    pub fn encode(&self, path: &Path) -> Result<Vec<u8>, PictureError> {
        let ext = path
            .extension()
            .map(|e| e.to_string_lossy().to_ascii_lowercase());
        match ext.as_deref() {
            Some("svg") => Ok(self.to_svg().into_bytes()),
            Some("png") => self.to_png(),
            _ => Err(PictureError::UnsupportedFormat {
                path: path.to_path_buf(),
            }),
        }
    }

    /// Writes the scene to `path` ([`Scene::encode`]), whole or not at all
    /// ([`crate::write_whole`]).
    pub fn write(&self, path: &Path) -> Result<(), PictureError> {
        let bytes = self.encode(path)?;
        crate::write_whole(path, &bytes).map_err(|error| PictureError::Write {
            path: path.to_path_buf(),
            error,
        })
    }
}
