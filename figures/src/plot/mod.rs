//! Plotting: the same drawing code rendered to PNG and SVG.
//!
//! * [`LinePanel`] — (x, y) series with legend, axis titles, optional log axes.
//! * [`HeatmapPanel`] — kymograph / space-time plot on a (t, x) grid with a
//!   colour bar ([`Colormap::Viridis`] or [`Colormap::Diverging`]).
//! * [`Figure`] — panels stacked vertically with relative heights.
//! * [`GridFigure`] — panels in a grid with one shared legend below.
//!
//! Anything implementing [`Drawing`] (a [`Figure`], a single panel, or your own
//! type drawing onto split `DrawingArea`s) renders with [`save_png`],
//! [`save_svg`] or [`save_png_svg`]. Writes are atomic and deterministic.
//!
//! Custom composition example:
//! ```no_run
//! use figures::plot::*;
//! use plotters::coord::Shift;
//! use plotters::prelude::*;
//! struct Mine { top: LinePanel, bottom: HeatmapPanel }
//! impl Drawing for Mine {
//!     fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError> {
//!         let style = Style::for_area(root);
//!         let (a, b) = root.split_vertically(root.dim_in_pixel().1 * 2 / 5);
//!         self.top.draw_on(&a, &style)?;
//!         self.bottom.draw_on(&b, &style)
//!     }
//! }
//! ```

mod colormap;
mod figure;
mod font;
mod grid;
mod heatmap;
mod line;

use std::io::Cursor;
use std::path::{Path, PathBuf};

use plotters::coord::Shift;
use plotters::prelude::*;

pub use colormap::{diverging, viridis, Colormap, NAN_COLOR};
pub use figure::{split_weighted, Figure, Panel};
pub use font::{ensure_fonts, FONT};
pub use grid::{GridFigure, LegendEntry};
pub use heatmap::{downsample_grid, HeatmapPanel, TimeAxis};
pub use line::{Legend, LinePanel, LineStyle, Series, PALETTE};

use crate::io::{write_atomic, IoError};

/// Default figure size in pixels (width, height).
pub const DEFAULT_SIZE: (u32, u32) = (1200, 900);

/// Errors of the plotting layer.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    /// A plotters drawing error (message of the backend error).
    #[error("drawing: {0}")]
    Draw(String),
    /// Invalid input data (mismatched lengths, empty series, …).
    #[error("plot data: {0}")]
    Data(String),
    /// PNG encoding failed.
    #[error("png encoding: {0}")]
    Encode(String),
    /// Writing the output file failed.
    #[error(transparent)]
    Io(#[from] IoError),
}

impl<E: std::error::Error + Send + Sync> From<DrawingAreaErrorKind<E>> for PlotError {
    fn from(e: DrawingAreaErrorKind<E>) -> Self {
        PlotError::Draw(e.to_string())
    }
}

/// Pixel sizes of text, lines and margins, scaled with the figure size.
/// At 1200×900: title 30 px, axis titles 26 px, tick labels 21 px.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Style {
    /// Multiplier relative to a 1200×900 figure.
    pub scale: f64,
    /// Pixels kept free at the right of line panels, so that their plot area
    /// lines up with heatmap panels (which put a colour bar there). [`Figure`]
    /// sets it automatically when it holds a heatmap.
    pub reserve_right: u32,
}

impl Style {
    /// Style for a whole figure of `(w, h)` pixels.
    pub fn for_size((w, h): (u32, u32)) -> Self {
        let s = ((w as f64 * h as f64) / (1200.0 * 900.0)).sqrt();
        Style {
            scale: s.clamp(0.4, 4.0),
            reserve_right: 0,
        }
    }

    /// Style for the figure whose root area is `root`.
    pub fn for_area<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>) -> Self {
        Self::for_size(root.dim_in_pixel())
    }

    /// `base` pixels at 1200×900, scaled.
    pub fn px(&self, base: f64) -> u32 {
        (base * self.scale).round().max(1.0) as u32
    }
    /// Width of a heatmap's colour-bar strip in a panel `panel_w` pixels wide.
    pub fn colorbar_width(&self, panel_w: u32) -> u32 {
        self.px(190.0).min(panel_w / 3)
    }
    /// Panel title font size.
    pub fn title(&self) -> u32 {
        self.px(30.0)
    }
    /// Axis title font size (≥ 16 px at 1200×900).
    pub fn label(&self) -> u32 {
        self.px(26.0)
    }
    /// Tick label font size.
    pub fn tick(&self) -> u32 {
        self.px(21.0)
    }
    /// Legend font size.
    pub fn legend(&self) -> u32 {
        self.px(21.0)
    }
    /// Data line width.
    pub fn line_width(&self) -> u32 {
        self.px(2.5)
    }
    /// Outer margin of a panel.
    pub fn margin(&self) -> u32 {
        self.px(14.0)
    }
}

/// Something drawable onto any plotters backend (PNG and SVG share this code).
pub trait Drawing {
    /// Draws onto `root` (already filled white by the save functions).
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError>;
}

/// Draws `drawing` into an in-memory RGB buffer and returns PNG bytes.
pub fn render_png_bytes<D: Drawing + ?Sized>(
    drawing: &D,
    size: (u32, u32),
) -> Result<Vec<u8>, PlotError> {
    ensure_fonts();
    let (w, h) = size;
    if w == 0 || h == 0 {
        return Err(PlotError::Data(format!("empty image size {w}x{h}")));
    }
    let mut rgb = vec![0u8; w as usize * h as usize * 3];
    {
        let root = BitMapBackend::with_buffer(&mut rgb, size).into_drawing_area();
        root.fill(&WHITE)?;
        drawing.draw(&root)?;
        root.present()?;
    }
    let img = image::RgbImage::from_raw(w, h, rgb)
        .ok_or_else(|| PlotError::Encode("buffer size mismatch".into()))?;
    let mut out = Cursor::new(Vec::new());
    img.write_to(&mut out, image::ImageOutputFormat::Png)
        .map_err(|e| PlotError::Encode(e.to_string()))?;
    Ok(out.into_inner())
}

/// Draws `drawing` as an SVG document string.
pub fn render_svg_string<D: Drawing + ?Sized>(
    drawing: &D,
    size: (u32, u32),
) -> Result<String, PlotError> {
    ensure_fonts();
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        root.fill(&WHITE)?;
        drawing.draw(&root)?;
        root.present()?;
    }
    Ok(svg)
}

/// Renders `drawing` to a PNG file at `path` (atomic write).
pub fn save_png<D: Drawing + ?Sized>(
    path: &Path,
    size: (u32, u32),
    drawing: &D,
) -> Result<(), PlotError> {
    let bytes = render_png_bytes(drawing, size)?;
    Ok(write_atomic(path, &bytes)?)
}

/// Renders `drawing` to an SVG file at `path` (atomic write).
pub fn save_svg<D: Drawing + ?Sized>(
    path: &Path,
    size: (u32, u32),
    drawing: &D,
) -> Result<(), PlotError> {
    let svg = render_svg_string(drawing, size)?;
    Ok(write_atomic(path, svg.as_bytes())?)
}

/// `stem` + `.ext` (keeps dots already in the stem: `fig1.v2` → `fig1.v2.png`).
pub fn with_suffix(stem: &Path, ext: &str) -> PathBuf {
    let mut name = stem
        .file_name()
        .map(|n| n.to_os_string())
        .unwrap_or_default();
    name.push(".");
    name.push(ext);
    stem.with_file_name(name)
}

/// Renders the same drawing to `<stem>.png` and `<stem>.svg`; returns both paths.
pub fn save_png_svg<D: Drawing + ?Sized>(
    stem: &Path,
    size: (u32, u32),
    drawing: &D,
) -> Result<(PathBuf, PathBuf), PlotError> {
    let png = with_suffix(stem, "png");
    let svg = with_suffix(stem, "svg");
    save_png(&png, size, drawing)?;
    save_svg(&svg, size, drawing)?;
    Ok((png, svg))
}

/// Tick-label formatter: up to 4 significant decimals, no float noise
/// (`0.30000000000000004` → `0.3`), scientific for very large/small values.
pub fn fmt_tick(v: f64) -> String {
    if !v.is_finite() {
        return format!("{v}");
    }
    if v == 0.0 {
        return "0".into();
    }
    let a = v.abs();
    if !(1e-3..1e5).contains(&a) {
        let s = format!("{v:.2e}");
        // 1.50e-4 → 1.5e-4
        if let Some((m, e)) = s.split_once('e') {
            let m = if m.contains('.') {
                m.trim_end_matches('0').trim_end_matches('.')
            } else {
                m
            };
            return format!("{m}e{e}");
        }
        return s;
    }
    let s = format!("{v:.4}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" {
        "0".into()
    } else {
        s.to_string()
    }
}

/// Tick label for a log axis: exact powers of ten as `10⁻³`, others via [`fmt_tick`].
pub fn fmt_log_tick(v: f64) -> String {
    if v > 0.0 && v.is_finite() {
        let e = v.log10();
        if (e - e.round()).abs() < 1e-9 {
            let e = e.round() as i64;
            if (-2..=3).contains(&e) {
                return fmt_tick(v);
            }
            let sup: String = e
                .to_string()
                .chars()
                .map(|c| match c {
                    '-' => '⁻',
                    '0' => '⁰',
                    '1' => '¹',
                    '2' => '²',
                    '3' => '³',
                    '4' => '⁴',
                    '5' => '⁵',
                    '6' => '⁶',
                    '7' => '⁷',
                    '8' => '⁸',
                    _ => '⁹',
                })
                .collect();
            return format!("10{sup}");
        }
    }
    fmt_tick(v)
}

/// Draws a centred title line at the top of `area`; returns the remaining area.
pub(crate) fn split_title<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    title: Option<&str>,
    style: &Style,
) -> Result<DrawingArea<DB, Shift>, PlotError> {
    let Some(title) = title.filter(|t| !t.is_empty()) else {
        return Ok(area.clone());
    };
    let h = style.title() + style.px(16.0);
    let (top, rest) = area.split_vertically(h);
    let (w, th) = top.dim_in_pixel();
    // Shrink a title wider than the figure so that it is never clipped.
    let mut size = style.title() as f64;
    let fits = 0.96 * w as f64;
    if let Ok((tw, _)) = top.estimate_text_size(
        title,
        &TextStyle::from((FONT, size).into_font().style(FontStyle::Bold)),
    ) {
        if tw as f64 > fits {
            size *= fits / tw as f64;
        }
    }
    let font = (FONT, size).into_font().style(FontStyle::Bold);
    let text = font
        .color(&BLACK)
        .pos(plotters::style::text_anchor::Pos::new(
            plotters::style::text_anchor::HPos::Center,
            plotters::style::text_anchor::VPos::Center,
        ));
    top.draw_text(
        title,
        &text,
        ((w / 2) as i32, (th / 2) as i32 + style.px(4.0) as i32),
    )?;
    Ok(rest)
}

#[cfg(test)]
mod tests;
