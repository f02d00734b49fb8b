//! Panels in a grid (row after row) with one shared legend below them.
//!
//! For figures whose panels show the same series: one legend for all,
//! in columns across the figure's width, instead of one per panel.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::line::{draw_glyph, legend_metrics, LineStyle};
use super::{split_title, Drawing, Panel, PlotError, Style, FONT};

/// One entry of a shared legend: a label and how its series is drawn.
#[derive(Clone, Debug, PartialEq)]
pub struct LegendEntry {
    /// Text.
    pub label: String,
    /// Colour of the glyph.
    pub color: RGBColor,
    /// Glyph: line, dashed line, marker, or line with marker.
    pub style: LineStyle,
}

impl LegendEntry {
    /// An entry.
    pub fn new(label: impl Into<String>, color: RGBColor, style: LineStyle) -> Self {
        LegendEntry {
            label: label.into(),
            color,
            style,
        }
    }
}

/// Panels in `cols` columns, filled row by row, with one legend below.
#[derive(Clone, Debug, Default)]
pub struct GridFigure {
    /// Optional overall title.
    pub title: Option<String>,
    /// Columns of the grid (≥ 1).
    pub cols: usize,
    /// The panels, row by row (their own legends are not drawn).
    pub panels: Vec<Panel>,
    /// The shared legend, in reading order (row after row).
    pub legend: Vec<LegendEntry>,
}

impl GridFigure {
    /// An empty grid of `cols` columns.
    pub fn new(cols: usize) -> Self {
        GridFigure {
            cols: cols.max(1),
            ..Default::default()
        }
    }
    /// Sets the overall title.
    pub fn title(mut self, t: impl Into<String>) -> Self {
        self.title = Some(t.into());
        self
    }
    /// Appends a panel.
    pub fn panel(mut self, p: impl Into<Panel>) -> Self {
        self.panels.push(p.into());
        self
    }
    /// Appends a legend entry.
    pub fn entry(mut self, e: LegendEntry) -> Self {
        self.legend.push(e);
        self
    }
}

/// Columns and height (px) of a legend of `entries` laid out across
/// `width` pixels.
fn legend_layout<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    entries: &[LegendEntry],
    st: &Style,
) -> (usize, i32, i32) {
    let font = TextStyle::from((FONT, st.legend()).into_font());
    let (pitch, glyph, gap, pad) = legend_metrics(st);
    let text_w = entries
        .iter()
        .map(|e| {
            area.estimate_text_size(&e.label, &font)
                .map(|(w, _)| w as i32)
                .unwrap_or(0)
        })
        .max()
        .unwrap_or(0);
    let cell = glyph + gap + text_w + 2 * pad;
    let width = area.dim_in_pixel().0 as i32 - 2 * pad;
    let cols = ((width / cell.max(1)).max(1) as usize).min(entries.len().max(1));
    let rows = entries.len().div_ceil(cols) as i32;
    (cols, cell, 2 * pad + rows * pitch)
}

/// Draw the legend centred in `area`, `cols` columns of `cell` pixels.
fn draw_shared_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    entries: &[LegendEntry],
    cols: usize,
    cell: i32,
    st: &Style,
) -> Result<(), PlotError> {
    use plotters::style::text_anchor::{HPos, Pos, VPos};
    let font = TextStyle::from((FONT, st.legend()).into_font());
    let style = font.pos(Pos::new(HPos::Left, VPos::Center));
    let (pitch, glyph, gap, pad) = legend_metrics(st);
    let (aw, _) = area.dim_in_pixel();
    let x_start = ((aw as i32 - cols as i32 * cell) / 2).max(0);
    for (k, e) in entries.iter().enumerate() {
        let (row, col) = ((k / cols) as i32, (k % cols) as i32);
        let yc = pad + pitch * row + pitch / 2;
        let xa = x_start + col * cell + pad;
        let xb = xa + glyph;
        draw_glyph(area, (xa, xb, yc), e.color, e.style, st)?;
        area.draw(&Text::new(e.label.clone(), (xb + gap, yc), style.clone()))?;
    }
    Ok(())
}

impl Drawing for GridFigure {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError> {
        let st = Style::for_area(root);
        let body = split_title(root, self.title.as_deref(), &st)?;
        let body = if self.legend.is_empty() {
            body
        } else {
            let (cols, cell, h) = legend_layout(&body, &self.legend, &st);
            let (_, bh) = body.dim_in_pixel();
            let (top, bottom) = body.split_vertically((bh as i32 - h).max(bh as i32 / 2));
            draw_shared_legend(&bottom, &self.legend, cols, cell, &st)?;
            top
        };
        let cols = self.cols.max(1);
        let rows = self.panels.len().div_ceil(cols).max(1);
        for (panel, area) in self.panels.iter().zip(body.split_evenly((rows, cols))) {
            let panel = match panel {
                Panel::Line(p) => Panel::Line(p.clone().legend(super::Legend::None)),
                other => other.clone(),
            };
            panel.draw_on(&area, &st)?;
        }
        Ok(())
    }
}
