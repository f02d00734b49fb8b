//! Drawing Fig. 3: classes over `(γ, Pe)` (top, categorical colours, legend)
//! and mean speed (bottom, viridis, colour bar), both with the linear
//! stability line `Pe_cr(γ)` in thick black. γ is drawn as equally spaced
//! columns labelled with their values (the grid mixes half-decades with
//! 5e-5, 5e-4 and γ = 0, which no log axis can place); the line is placed
//! between columns by interpolating `log10 γ`. Columns below the paper's
//! range are marked "beyond paper". [`class_panel`] draws the class panel
//! with an overlay over the cells (the bifurcation curves) and another
//! legend.

use super::{CellResult, Class, PeCr};
use crate::figs::common::FigError;
use crate::plot::{save_png_svg, viridis, Drawing, PlotError, Style, FONT};
use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

/// Figure size (px).
pub const SIZE: (u32, u32) = (1500, 1400);

/// Colour of each class.
pub fn class_color(c: Class) -> RGBColor {
    match c {
        Class::Hss => RGBColor(0xd9, 0xd9, 0xd9),
        Class::NonMoving => RGBColor(0x4d, 0x9d, 0xe0),
        Class::Regular => RGBColor(0x3b, 0xb2, 0x73),
        Class::Irregular => RGBColor(0xe1, 0x5a, 0x3a),
        Class::BlewUp => RGBColor(0x20, 0x20, 0x20),
    }
}

fn gamma_label(g: f64) -> String {
    if g == 0.0 {
        return "0".into();
    }
    let e = g.log10().floor();
    let m = g / 10f64.powf(e);
    let m = (m * 10.0).round() / 10.0;
    if (m - 1.0).abs() < 1e-9 {
        format!("1e{}", e as i64)
    } else {
        format!("{m}e{}", e as i64)
    }
}

/// Draws the strip right of a panel (legend or colour bar), given the
/// plot area's top and bottom margins (px).
pub type RightStrip<'a, DB> =
    dyn Fn(&DrawingArea<DB, Shift>, u32, u32) -> Result<(), PlotError> + 'a;

/// A class panel's chart: x the γ column (one unit a column), y Pe.
pub type PanelChart<'a, DB> = ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// Draws over a panel's cells, given the column position of a γ (kg/s;
/// [`column_of`] over the panel's columns).
pub type Overlay<'a, DB> =
    dyn Fn(&mut PanelChart<'_, DB>, &dyn Fn(f64) -> Option<f64>) -> Result<(), PlotError> + 'a;

/// Column position of friction `g` (kg/s) among the ascending column values
/// `gammas`: the index of a column within 1e-9 relative (γ = 0 only
/// exactly), else interpolated in `log10 γ` between two positive
/// neighbouring columns; `None` outside them.
pub fn column_of(gammas: &[f64], g: f64) -> Option<f64> {
    if let Some(i) = gammas
        .iter()
        .position(|x| (x - g).abs() <= 1e-9 * g.abs().max(1e-300))
    {
        return Some(i as f64);
    }
    if g <= 0.0 {
        return None;
    }
    for i in 1..gammas.len() {
        let (a, b) = (gammas[i - 1], gammas[i]);
        if a > 0.0 && g > a && g < b {
            let f = (g.log10() - a.log10()) / (b.log10() - a.log10());
            return Some(i as f64 - 1.0 + f);
        }
    }
    None
}

struct Fig3<'a> {
    rows: &'a [CellResult],
    line: &'a [PeCr],
    gammas: Vec<(f64, bool)>,
    columns: Vec<f64>,
    pes: Vec<f64>,
}

impl<'a> Fig3<'a> {
    /// The columns (γ ascending, with their beyond-paper flag) and Pe
    /// levels of `rows`; an error without cells.
    fn new(rows: &'a [CellResult], line: &'a [PeCr]) -> Result<Self, FigError> {
        let mut gammas: Vec<(f64, bool)> = rows
            .iter()
            .map(|r| (r.gamma_kg_s, r.beyond_paper))
            .collect();
        gammas.sort_by(|a, b| a.0.total_cmp(&b.0));
        gammas.dedup_by(|a, b| a.0 == b.0);
        let mut pes: Vec<f64> = rows.iter().map(|r| r.pe).collect();
        pes.sort_by(|a, b| a.total_cmp(b));
        pes.dedup();
        if gammas.is_empty() || pes.is_empty() {
            return Err(FigError::Plot("fig3: no cells to draw".into()));
        }
        let columns = gammas.iter().map(|(g, _)| *g).collect();
        Ok(Fig3 {
            rows,
            line,
            gammas,
            columns,
            pes,
        })
    }
}

impl Fig3<'_> {
    /// Column position of γ (None if outside the drawable columns).
    fn col_of(&self, g: f64) -> Option<f64> {
        column_of(&self.columns, g)
    }

    fn line_points(&self) -> Vec<(f64, f64)> {
        let mut pts: Vec<(f64, f64)> = self
            .line
            .iter()
            .filter_map(|p| Some((self.col_of(p.gamma_kg_s)?, p.overall()?)))
            .collect();
        pts.sort_by(|a, b| a.0.total_cmp(&b.0));
        pts
    }

    #[allow(clippy::too_many_arguments)]
    fn panel<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        st: &Style,
        title: &str,
        color: &dyn Fn(&CellResult) -> RGBColor,
        right: &RightStrip<'_, DB>,
        overlay: &Overlay<'_, DB>,
    ) -> Result<(), PlotError> {
        let area = crate::plot::split_title(area, Some(title), st)?;
        let (w, _) = area.dim_in_pixel();
        let cb_w = st.px(230.0).min(w / 3);
        let (main, bar) = area.split_horizontally(w - cb_w);
        let ncol = self.gammas.len();
        let step = if self.pes.len() > 1 {
            self.pes[1] - self.pes[0]
        } else {
            1.0
        };
        let (plo, phi) = (
            self.pes[0] - 0.5 * step,
            self.pes[self.pes.len() - 1] + 0.5 * step,
        );
        let xlab = st.px(110.0);
        let margin = st.margin();
        let mut chart = ChartBuilder::on(&main)
            .margin(margin)
            .margin_top(margin + st.px(22.0))
            .x_label_area_size(xlab)
            .y_label_area_size(st.px(90.0))
            .build_cartesian_2d(-0.5..(ncol as f64 - 0.5), plo..phi)?;
        chart.draw_series(self.rows.iter().filter_map(|r| {
            let c = self.col_of(r.gamma_kg_s)?;
            Some(Rectangle::new(
                [(c - 0.5, r.pe - 0.5 * step), (c + 0.5, r.pe + 0.5 * step)],
                color(r).filled(),
            ))
        }))?;
        // Thin white cell borders for readability.
        chart.draw_series(self.rows.iter().filter_map(|r| {
            let c = self.col_of(r.gamma_kg_s)?;
            Some(Rectangle::new(
                [(c - 0.5, r.pe - 0.5 * step), (c + 0.5, r.pe + 0.5 * step)],
                WHITE.stroke_width(1),
            ))
        }))?;
        let labels: Vec<String> = self.gammas.iter().map(|(g, _)| gamma_label(*g)).collect();
        // γ tick labels are drawn below the axis by hand (plotters' rotated
        // labels run up across the axis into the lowest row of cells).
        let fx = |_: &f64| String::new();
        let fy = |v: &f64| crate::plot::fmt_tick(*v);
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc("substrate friction γ (kg/s)")
            .y_desc("Péclet number Pe")
            .axis_desc_style((FONT, st.label()))
            .y_label_style((FONT, st.tick()))
            .x_label_formatter(&fx)
            .y_label_formatter(&fy)
            .x_labels(ncol)
            .y_labels(10)
            .axis_style(BLACK.stroke_width(st.px(1.5)))
            .draw()?;
        draw_gamma_labels(&main, &chart, &labels, plo, st)?;
        // Beyond-paper separator and note.
        let nb = self.gammas.iter().filter(|(_, b)| *b).count();
        if nb > 0 && nb < ncol {
            let x = nb as f64 - 0.5;
            chart.draw_series(std::iter::once(PathElement::new(
                vec![(x, plo), (x, phi)],
                BLACK.stroke_width(st.px(2.0)),
            )))?;
        }
        let pts = self.line_points();
        chart.draw_series(std::iter::once(PathElement::new(
            pts,
            BLACK.stroke_width(st.px(5.0)),
        )))?;
        overlay(&mut chart, &|g| self.col_of(g))?;
        right(&bar, margin + st.px(22.0), margin + xlab)?;
        Ok(())
    }
}

/// The γ labels centred under their columns, horizontal, below the axis; in
/// two staggered rows when the widest label is wider than a column.
fn draw_gamma_labels<DB: DrawingBackend>(
    main: &DrawingArea<DB, Shift>,
    chart: &ChartContext<'_, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>,
    labels: &[String],
    pe_low: f64,
    st: &Style,
) -> Result<(), PlotError> {
    use plotters::style::text_anchor::{HPos, Pos, VPos};
    let font = TextStyle::from((FONT, st.tick()).into_font());
    let widest = labels
        .iter()
        .map(|l| {
            main.estimate_text_size(l, &font)
                .map_or(0, |(w, _)| w as i32)
        })
        .max()
        .unwrap_or(0);
    let x_of = |i: usize| chart.backend_coord(&(i as f64, pe_low));
    let column = if labels.len() > 1 {
        x_of(1).0 - x_of(0).0
    } else {
        i32::MAX
    };
    let stagger = widest as f64 > 0.92 * column as f64;
    let (bx, by) = main.get_base_pixel();
    let gap = st.px(12.0) as i32;
    let line = (st.tick() as f64 * 1.25).ceil() as i32;
    let style = font.pos(Pos::new(HPos::Center, VPos::Top));
    for (i, label) in labels.iter().enumerate() {
        let (px, py) = x_of(i);
        let row = if stagger { (i % 2) as i32 } else { 0 };
        let y = py - by + gap + row * line;
        if row == 1 {
            // A short leader from the axis to the lower label.
            main.draw(&PathElement::new(
                vec![(px - bx, py - by + gap / 2), (px - bx, y - 2)],
                RGBColor(150, 150, 150).stroke_width(1),
            ))?;
        }
        main.draw(&Text::new(label.clone(), (px - bx, y), style.clone()))?;
    }
    Ok(())
}

impl Drawing for Fig3<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError> {
        let st = Style::for_area(root);
        let body = crate::plot::split_title(
            root,
            Some("Fig. 3: mode of motion and mean speed over substrate friction γ and Pe"),
            &st,
        )?;
        let (_, h) = body.dim_in_pixel();
        let (top, bottom) = body.split_vertically(h / 2);
        let class_legend = |bar: &DrawingArea<DB, Shift>, top_px: u32, _b: u32| {
            let fs = st.legend();
            let sq = st.px(26.0);
            let mut y = top_px as i32 + st.px(10.0) as i32;
            let x0 = st.px(16.0) as i32;
            let mut items: Vec<(String, RGBColor)> = Class::ALL
                .iter()
                .filter(|c| **c != Class::BlewUp || self.rows.iter().any(|r| r.class == **c))
                .map(|c| (c.label().to_string(), class_color(*c)))
                .collect();
            items.push(("Pe_cr (linear".into(), BLACK));
            for (i, (label, col)) in items.iter().enumerate() {
                if i + 1 == items.len() {
                    bar.draw(&PathElement::new(
                        vec![(x0, y + sq as i32 / 2), (x0 + sq as i32, y + sq as i32 / 2)],
                        BLACK.stroke_width(st.px(5.0)),
                    ))?;
                } else {
                    bar.draw(&Rectangle::new(
                        [(x0, y), (x0 + sq as i32, y + sq as i32)],
                        col.filled(),
                    ))?;
                    bar.draw(&Rectangle::new(
                        [(x0, y), (x0 + sq as i32, y + sq as i32)],
                        BLACK.stroke_width(1),
                    ))?;
                }
                bar.draw_text(
                    label,
                    &(FONT, fs).into_font().color(&BLACK),
                    (x0 + sq as i32 + st.px(10.0) as i32, y + st.px(2.0) as i32),
                )?;
                y += sq as i32 + st.px(14.0) as i32;
            }
            bar.draw_text(
                "stability)",
                &(FONT, fs).into_font().color(&BLACK),
                (x0 + st.px(36.0) as i32, y - st.px(12.0) as i32),
            )?;
            let notes = [
                "K = excited Fourier",
                "modes of X(0, t):",
                "regular 1-4,",
                "irregular >= 5",
            ];
            y += st.px(30.0) as i32;
            for n in notes {
                bar.draw_text(n, &(FONT, st.px(18.0)).into_font().color(&BLACK), (x0, y))?;
                y += st.px(24.0) as i32;
            }
            Ok(())
        };
        self.panel(
            &top,
            &st,
            "Mode of motion (left of the vertical line: γ < 1e-7, beyond the paper)",
            &|r| class_color(r.class),
            &class_legend,
            &|_, _| Ok(()),
        )?;
        let vmax = self
            .rows
            .iter()
            .filter_map(|r| r.mean_speed_um_s)
            .fold(0.0, f64::max)
            .max(1e-9);
        let speed_color = |r: &CellResult| match (r.class, r.mean_speed_um_s) {
            (Class::Hss, _) => class_color(Class::Hss),
            (_, Some(v)) => viridis(v / vmax),
            _ => class_color(Class::BlewUp),
        };
        let colorbar = |bar: &DrawingArea<DB, Shift>, top_px: u32, bottom_px: u32| {
            let (bw, bh) = bar.dim_in_pixel();
            let x0 = st.px(16.0) as i32;
            let x1 = x0 + st.px(34.0) as i32;
            let y0 = top_px as i32;
            let y1 = bh as i32 - bottom_px as i32;
            let n = 128;
            for k in 0..n {
                let ya = y1 - (y1 - y0) * k / n;
                let yb = y1 - (y1 - y0) * (k + 1) / n;
                bar.draw(&Rectangle::new(
                    [(x0, yb), (x1, ya)],
                    viridis((k as f64 + 0.5) / n as f64).filled(),
                ))?;
            }
            bar.draw(&Rectangle::new([(x0, y0), (x1, y1)], BLACK.stroke_width(1)))?;
            let ticks = 5;
            for k in 0..=ticks {
                let v = vmax * k as f64 / ticks as f64;
                let y = y1 - (y1 - y0) * k / ticks;
                bar.draw(&PathElement::new(
                    vec![(x1, y), (x1 + st.px(7.0) as i32, y)],
                    BLACK.stroke_width(1),
                ))?;
                bar.draw_text(
                    &format!("{v:.1}"),
                    &(FONT, st.tick()).into_font().color(&BLACK),
                    (x1 + st.px(10.0) as i32, y - st.px(10.0) as i32),
                )?;
            }
            let _ = bw;
            bar.draw_text(
                "mean speed (µm/s)",
                &TextStyle::from((FONT, st.label()).into_font())
                    .transform(FontTransform::Rotate90)
                    .color(&BLACK),
                (x1 + st.px(85.0) as i32, y0 + st.px(10.0) as i32),
            )?;
            Ok(())
        };
        self.panel(
            &bottom,
            &st,
            "Mean speed <|U(0, t)|>, t ≥ 5000 s (grey: HSS, not simulated)",
            &speed_color,
            &colorbar,
            &|_, _| Ok(()),
        )?;
        Ok(())
    }
}

/// Fig. 3's class panel on `area`: the cells of `rows` in their class
/// colours as Fig. 3 draws them (γ as equally spaced columns with their
/// labels, Pe up, the beyond-paper separator, the line `Pe_cr(γ)` of
/// `line`; none for an empty `line`), then `overlay` over the cells, then `right` in the
/// strip right of the chart (legend).
pub fn class_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    rows: &[CellResult],
    line: &[PeCr],
    title: &str,
    overlay: &Overlay<'_, DB>,
    right: &RightStrip<'_, DB>,
) -> Result<(), PlotError> {
    let fig = Fig3::new(rows, line).map_err(|e| PlotError::Data(e.to_string()))?;
    let st = Style::for_area(area);
    fig.panel(area, &st, title, &|r| class_color(r.class), right, overlay)
}

/// Draw `rows` and the stability `line` to `<stem>.png` and `<stem>.svg`.
pub fn plot(rows: &[CellResult], line: &[PeCr], stem: &Path) -> Result<(), FigError> {
    let fig = Fig3::new(rows, line)?;
    save_png_svg(stem, SIZE, &fig).map_err(|e| FigError::Plot(e.to_string()))?;
    Ok(())
}
