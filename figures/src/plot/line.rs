//! Line panels: several (x, y) series, legend, axis titles, optional log axes.

use std::ops::Range;

use plotters::coord::ranged1d::{AsRangedCoord, ValueFormatter};
use plotters::coord::Shift;
use plotters::prelude::*;

use super::{fmt_log_tick, fmt_tick, split_title, PlotError, Style, FONT};

/// Default series colours (matplotlib "tab10").
pub const PALETTE: [RGBColor; 10] = [
    RGBColor(0x1f, 0x77, 0xb4),
    RGBColor(0xff, 0x7f, 0x0e),
    RGBColor(0x2c, 0xa0, 0x2c),
    RGBColor(0xd6, 0x27, 0x28),
    RGBColor(0x94, 0x67, 0xbd),
    RGBColor(0x8c, 0x56, 0x4b),
    RGBColor(0xe3, 0x77, 0xc2),
    RGBColor(0x7f, 0x7f, 0x7f),
    RGBColor(0xbc, 0xbd, 0x22),
    RGBColor(0x17, 0xbe, 0xcf),
];

/// How a series is stroked.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum LineStyle {
    /// Solid line.
    #[default]
    Solid,
    /// Dashed line.
    Dashed,
    /// Markers only (filled circles), no line.
    Markers,
    /// Solid line with markers at the data points.
    LineMarkers,
}

/// Where the legend goes (or none).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Legend {
    /// No legend.
    None,
    /// Upper right corner (default).
    #[default]
    UpperRight,
    /// Upper left corner.
    UpperLeft,
    /// Lower right corner.
    LowerRight,
    /// Lower left corner.
    LowerLeft,
    /// Outside the plot, right of it (the panel's width is shared; the
    /// plot keeps its full height).
    OutsideRight,
}

/// One (x, y) data series.
#[derive(Clone, Debug, Default)]
pub struct Series {
    /// Legend label; empty → not listed in the legend.
    pub label: String,
    /// Abscissae.
    pub x: Vec<f64>,
    /// Ordinates (same length as `x`). Non-finite values break the line.
    pub y: Vec<f64>,
    /// Colour; `None` → next colour of [`PALETTE`].
    pub color: Option<RGBColor>,
    /// Stroke style.
    pub style: LineStyle,
}

impl Series {
    /// Solid series with a label and palette colour.
    pub fn new(label: impl Into<String>, x: Vec<f64>, y: Vec<f64>) -> Self {
        Series {
            label: label.into(),
            x,
            y,
            ..Default::default()
        }
    }
    /// Sets the colour.
    pub fn color(mut self, c: RGBColor) -> Self {
        self.color = Some(c);
        self
    }
    /// Sets the stroke style.
    pub fn style(mut self, s: LineStyle) -> Self {
        self.style = s;
        self
    }
}

/// A panel of line plots.
#[derive(Clone, Debug, Default)]
pub struct LinePanel {
    /// Optional title above the panel.
    pub title: Option<String>,
    /// Horizontal axis title, with unit, e.g. `"time t (s)"`.
    pub x_label: String,
    /// Vertical axis title, with unit, e.g. `"position (µm)"`.
    pub y_label: String,
    /// The data.
    pub series: Vec<Series>,
    /// Logarithmic horizontal axis (non-positive x are dropped).
    pub log_x: bool,
    /// Logarithmic vertical axis (non-positive y are dropped).
    pub log_y: bool,
    /// Fixed x range; `None` → data range.
    pub x_range: Option<(f64, f64)>,
    /// Fixed y range; `None` → data range with 5 % padding.
    pub y_range: Option<(f64, f64)>,
    /// Legend position.
    pub legend: Legend,
    /// Horizontal reference lines (e.g. y = 0), drawn thin and grey.
    pub h_lines: Vec<f64>,
    /// Most tick labels on the horizontal axis; `None` → 8 (fewer for a
    /// narrow panel, so that labels do not run into each other).
    pub x_ticks: Option<usize>,
}

impl LinePanel {
    /// Empty panel with axis titles.
    pub fn new(x_label: impl Into<String>, y_label: impl Into<String>) -> Self {
        LinePanel {
            x_label: x_label.into(),
            y_label: y_label.into(),
            ..Default::default()
        }
    }
    /// Sets the title.
    pub fn title(mut self, t: impl Into<String>) -> Self {
        self.title = Some(t.into());
        self
    }
    /// Adds a series.
    pub fn with(mut self, s: Series) -> Self {
        self.series.push(s);
        self
    }
    /// Log-log axes.
    pub fn log_log(mut self) -> Self {
        self.log_x = true;
        self.log_y = true;
        self
    }
    /// Sets the legend position.
    pub fn legend(mut self, l: Legend) -> Self {
        self.legend = l;
        self
    }
    /// Sets the most tick labels of the horizontal axis.
    pub fn x_ticks(mut self, n: usize) -> Self {
        self.x_ticks = Some(n);
        self
    }

    fn keep(&self, x: f64, y: f64) -> bool {
        x.is_finite() && y.is_finite() && (!self.log_x || x > 0.0) && (!self.log_y || y > 0.0)
    }

    /// Runs of plottable points of series `s` (a non-plottable point breaks the line).
    fn segments(&self, s: &Series) -> Vec<Vec<(f64, f64)>> {
        let mut out = Vec::new();
        let mut cur = Vec::new();
        for (&x, &y) in s.x.iter().zip(&s.y) {
            if self.keep(x, y) {
                cur.push((x, y));
            } else if !cur.is_empty() {
                out.push(std::mem::take(&mut cur));
            }
        }
        if !cur.is_empty() {
            out.push(cur);
        }
        out
    }

    fn data_range(&self, pick_x: bool) -> Option<(f64, f64)> {
        let mut lo = f64::INFINITY;
        let mut hi = f64::NEG_INFINITY;
        for s in &self.series {
            for (&x, &y) in s.x.iter().zip(&s.y) {
                if self.keep(x, y) {
                    let v = if pick_x { x } else { y };
                    lo = lo.min(v);
                    hi = hi.max(v);
                }
            }
        }
        if !pick_x {
            for &v in &self.h_lines {
                if v.is_finite() && (!self.log_y || v > 0.0) {
                    lo = lo.min(v);
                    hi = hi.max(v);
                }
            }
        }
        (lo <= hi).then_some((lo, hi))
    }

    /// Draws the panel onto `area`.
    pub fn draw_on<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        style: &Style,
    ) -> Result<(), PlotError> {
        for s in &self.series {
            if s.x.len() != s.y.len() {
                return Err(PlotError::Data(format!(
                    "series '{}': x has {} points, y has {}",
                    s.label,
                    s.x.len(),
                    s.y.len()
                )));
            }
        }
        let area = split_title(area, self.title.as_deref(), style)?;
        let (w, _) = area.dim_in_pixel();
        let area = if style.reserve_right > 0 && style.reserve_right < w {
            area.split_horizontally(w - style.reserve_right).0
        } else {
            area
        };
        let xr = axis_range(self.x_range, self.data_range(true), self.log_x, 0.0);
        let yr = axis_range(self.y_range, self.data_range(false), self.log_y, 0.05);
        match (self.log_x, self.log_y) {
            (false, false) => self.draw_in(&area, style, xr, yr),
            (true, false) => self.draw_in(&area, style, xr.log_scale(), yr),
            (false, true) => self.draw_in(&area, style, xr, yr.log_scale()),
            (true, true) => self.draw_in(&area, style, xr.log_scale(), yr.log_scale()),
        }
    }

    fn draw_in<DB, X, Y>(
        &self,
        area: &DrawingArea<DB, Shift>,
        st: &Style,
        xr: X,
        yr: Y,
    ) -> Result<(), PlotError>
    where
        DB: DrawingBackend,
        X: AsRangedCoord<Value = f64>,
        Y: AsRangedCoord<Value = f64>,
        X::CoordDescType: ValueFormatter<f64>,
        Y::CoordDescType: ValueFormatter<f64>,
    {
        // An outside legend takes a strip on the right, sized to its text.
        let labelled: Vec<&str> = self
            .series
            .iter()
            .filter(|s| !s.label.is_empty())
            .map(|s| s.label.as_str())
            .collect();
        let (area, strip) = if self.legend == Legend::OutsideRight && !labelled.is_empty() {
            let w = legend_size(area, &labelled, st).0 + st.px(12.0) as i32;
            let (aw, _) = area.dim_in_pixel();
            let (l, r) = area.split_horizontally((aw as i32 - w).max(aw as i32 / 2));
            (l, Some(r))
        } else {
            (area.clone(), None)
        };
        let mut chart = ChartBuilder::on(&area)
            .margin(st.margin())
            .margin_right(st.px(30.0))
            .x_label_area_size(st.px(70.0))
            .y_label_area_size(st.px(100.0))
            .build_cartesian_2d(xr, yr)?;

        let xfmt = if self.log_x { fmt_log_tick } else { fmt_tick };
        let yfmt = if self.log_y { fmt_log_tick } else { fmt_tick };
        let xf = |v: &f64| xfmt(*v);
        let yf = |v: &f64| yfmt(*v);
        chart
            .configure_mesh()
            .x_desc(self.x_label.as_str())
            .y_desc(self.y_label.as_str())
            .axis_desc_style((FONT, st.label()))
            .label_style((FONT, st.tick()))
            .x_label_formatter(&xf)
            .y_label_formatter(&yf)
            .x_labels(self.x_ticks.unwrap_or(8))
            .y_labels(8)
            .x_max_light_lines(2)
            .y_max_light_lines(2)
            .light_line_style(RGBColor(235, 235, 235))
            .bold_line_style(RGBColor(215, 215, 215))
            .axis_style(BLACK.stroke_width(st.px(1.5)))
            .draw()?;

        let (x0, x1) = {
            let r: Range<f64> = chart.x_range();
            (r.start, r.end)
        };
        for &h in &self.h_lines {
            chart.draw_series(LineSeries::new(
                [(x0, h), (x1, h)],
                RGBColor(120, 120, 120).stroke_width(st.px(1.5)),
            ))?;
        }

        let lw = st.line_width();
        let mut entries: Vec<(String, RGBColor, LineStyle)> = Vec::new();
        for (i, s) in self.series.iter().enumerate() {
            let color = s.color.unwrap_or(PALETTE[i % PALETTE.len()]);
            let stroke = color.stroke_width(lw);
            let r = st.px(4.0);
            let mut first = true;
            for seg in self.segments(s) {
                match s.style {
                    LineStyle::Solid | LineStyle::LineMarkers => {
                        chart.draw_series(LineSeries::new(seg.iter().copied(), stroke))?
                    }
                    LineStyle::Dashed => chart.draw_series(DashedLineSeries::new(
                        seg.iter().copied(),
                        st.px(12.0),
                        st.px(7.0),
                        stroke,
                    ))?,
                    LineStyle::Markers => {
                        chart.draw_series(seg.iter().map(|&p| Circle::new(p, r, color.filled())))?
                    }
                };
                if first && !s.label.is_empty() {
                    entries.push((s.label.clone(), color, s.style));
                }
                first = false;
                if s.style == LineStyle::LineMarkers {
                    chart.draw_series(seg.iter().map(|&p| Circle::new(p, r, color.filled())))?;
                }
            }
        }

        if let Some(strip) = strip {
            let top = st.margin() as i32;
            draw_legend(&strip.margin(top, 0, 0, 0), &entries, Legend::UpperLeft, st)?;
        } else if !entries.is_empty() && self.legend != Legend::None {
            draw_legend(
                &chart.plotting_area().strip_coord_spec(),
                &entries,
                self.legend,
                st,
            )?;
        }
        Ok(())
    }
}

/// Row pitch, glyph width, glyph-text gap and padding of a legend (px).
pub(super) fn legend_metrics(st: &Style) -> (i32, i32, i32, i32) {
    (
        (st.legend() as f64 * 1.35).ceil() as i32,
        st.px(28.0) as i32,
        st.px(8.0) as i32,
        st.px(8.0) as i32,
    )
}

/// Width and height (px) of the legend box of `labels`.
fn legend_size<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    labels: &[&str],
    st: &Style,
) -> (i32, i32) {
    let font = TextStyle::from((FONT, st.legend()).into_font());
    let (pitch, glyph, gap, pad) = legend_metrics(st);
    let text_w = labels
        .iter()
        .map(|l| {
            area.estimate_text_size(l, &font)
                .map(|(w, _)| w as i32)
                .unwrap_or(0)
        })
        .max()
        .unwrap_or(0);
    (
        pad * 2 + glyph + gap + text_w,
        pad * 2 + pitch * labels.len() as i32,
    )
}

/// The legend, laid out by hand: one row per entry at a fixed pitch, the
/// text vertically centred on its glyph (plotters' own series labels let
/// the text drift from the glyphs as rows accumulate).
fn draw_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    entries: &[(String, RGBColor, LineStyle)],
    corner: Legend,
    st: &Style,
) -> Result<(), PlotError> {
    use plotters::style::text_anchor::{HPos, Pos, VPos};
    let font = TextStyle::from((FONT, st.legend()).into_font());
    let pitch = (st.legend() as f64 * 1.35).ceil() as i32;
    let glyph = st.px(28.0) as i32;
    let gap = st.px(8.0) as i32;
    let pad = st.px(8.0) as i32;
    let margin = st.px(12.0) as i32;
    let text_w = entries
        .iter()
        .map(|(l, _, _)| {
            area.estimate_text_size(l, &font)
                .map(|(w, _)| w as i32)
                .unwrap_or(0)
        })
        .max()
        .unwrap_or(0);
    let (w, h) = (
        pad * 2 + glyph + gap + text_w,
        pad * 2 + pitch * entries.len() as i32,
    );
    let (aw, ah) = area.dim_in_pixel();
    let (aw, ah) = (aw as i32, ah as i32);
    let (x0, y0) = match corner {
        Legend::UpperLeft => (margin, margin),
        Legend::LowerLeft => (margin, ah - margin - h),
        Legend::LowerRight => (aw - margin - w, ah - margin - h),
        _ => (aw - margin - w, margin),
    };
    area.draw(&Rectangle::new(
        [(x0, y0), (x0 + w, y0 + h)],
        WHITE.mix(0.85).filled(),
    ))?;
    area.draw(&Rectangle::new(
        [(x0, y0), (x0 + w, y0 + h)],
        RGBColor(160, 160, 160).stroke_width(1),
    ))?;
    let style = font.pos(Pos::new(HPos::Left, VPos::Center));
    for (k, (label, color, sty)) in entries.iter().enumerate() {
        let yc = y0 + pad + pitch * k as i32 + pitch / 2;
        let (xa, xb) = (x0 + pad, x0 + pad + glyph);
        draw_glyph(area, (xa, xb, yc), *color, *sty, st)?;
        area.draw(&Text::new(label.clone(), (xb + gap, yc), style.clone()))?;
    }
    Ok(())
}

/// A legend glyph from `xa` to `xb` at height `yc` (px): a line, a dashed
/// line (two dashes), a marker, or a line with a marker.
pub(super) fn draw_glyph<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    (xa, xb, yc): (i32, i32, i32),
    color: RGBColor,
    sty: LineStyle,
    st: &Style,
) -> Result<(), PlotError> {
    let stroke = color.stroke_width(st.line_width());
    match sty {
        LineStyle::Dashed => {
            let seg = (xb - xa) / 3;
            area.draw(&PathElement::new(vec![(xa, yc), (xa + seg, yc)], stroke))?;
            area.draw(&PathElement::new(vec![(xb - seg, yc), (xb, yc)], stroke))?;
        }
        LineStyle::Markers => {}
        _ => area.draw(&PathElement::new(vec![(xa, yc), (xb, yc)], stroke))?,
    }
    if matches!(sty, LineStyle::Markers | LineStyle::LineMarkers) {
        area.draw(&Circle::new(
            ((xa + xb) / 2, yc),
            st.px(4.0),
            color.filled(),
        ))?;
    }
    Ok(())
}

/// Axis range from a fixed range or the data range (padded by `pad` of the
/// span, multiplicatively on log axes); never empty.
fn axis_range(
    fixed: Option<(f64, f64)>,
    data: Option<(f64, f64)>,
    log: bool,
    pad: f64,
) -> Range<f64> {
    if let Some((a, b)) = fixed {
        return a..b;
    }
    let (lo, hi) = data.unwrap_or(if log { (0.1, 10.0) } else { (0.0, 1.0) });
    if log {
        let (l, h) = (lo.log10(), hi.log10());
        let (l, h) = if h > l { (l, h) } else { (l - 0.5, h + 0.5) };
        let p = (h - l) * pad;
        10f64.powf(l - p)..10f64.powf(h + p)
    } else {
        let (l, h) = if hi > lo {
            (lo, hi)
        } else {
            let d = if lo == 0.0 { 1.0 } else { lo.abs() * 0.05 };
            (lo - d, hi + d)
        };
        let p = (h - l) * pad;
        (l - p)..(h + p)
    }
}
