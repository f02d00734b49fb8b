//! The bifurcation curves drawn over Fig. 3's classes and over the attractor
//! map, each on that figure's own grid (γ as equally spaced columns, Pe
//! up; a curve point between two columns is placed by interpolating
//! `log10 γ`, as Fig. 3 places `Pe_cr(γ)`; the γ = 0 column holds only
//! points at γ = 0).
//!
//! A curve is drawn as its connected pieces ([`pieces`]): the points of one
//! (kind, orbit, class) are one per γ and piece; the γ grid of a piece is
//! the set of γ at which its computation (kind and orbit) located any
//! point, and between two neighbouring γ of that grid each piece ending at
//! the first continues to the point of the second nearest in Pe (pairs
//! taken from the closest up, each point used once); a point left over
//! starts a new piece. Colour and marker tell the kind, the marker's fill
//! the orbit (open: symmetric, filled: antisymmetric); points without an
//! error estimate (not found again at the finer resolution) make pieces of
//! their own, drawn grey.

use super::ends::Resonance;
use super::points::{CurveKind, CurveRow};
use super::read::{kind_of, KINDS};
use crate::figs::attractors::draw::{map_panel, MapCell};
use crate::figs::common::FigError;
use crate::figs::fig3::draw::{class_color, class_panel, PanelChart};
use crate::figs::fig3::{CellResult, Class};
use crate::plot::{save_png_svg, Drawing, PlotError, Style, FONT};
use plotters::coord::Shift;
use plotters::prelude::*;
use solver::stability::Symmetry;
use std::path::Path;

/// File stem (under the figures directory) of the curves over Fig. 3.
pub const FIG3_STEM: &str = "curves_over_fig3";

/// File stem (under the figures directory) of the curves over the attractor
/// map.
pub const ATTRACTORS_STEM: &str = "curves_over_attractors";

/// Size of the curves over Fig. 3 (px).
pub const SIZE_FIG3: (u32, u32) = (1500, 950);

/// Size of the curves over the attractor map (px; taller than Fig. 3's, for
/// the legend of markers and lines).
pub const SIZE_ATTRACTORS: (u32, u32) = (1500, 1150);

/// One connected piece of a curve: its points `(γ kg/s, Pe)`, ascending in γ.
#[derive(Debug, Clone, PartialEq)]
pub struct Piece {
    /// What the curve is made of.
    pub kind: CurveKind,
    /// The orbit branch (`hopf`: the branch born there).
    pub orbit: &'static str,
    /// Symmetry class of the deciding multiplier (`hopf`: of the mode).
    pub class: Symmetry,
    /// The points, one per γ (kg/s, 1).
    pub points: Vec<(f64, f64)>,
    /// Whether its points carry an error estimate (found again at the
    /// finer resolution); unconfirmed points make pieces of their own,
    /// drawn grey.
    pub confirmed: bool,
}

/// γ within 1e-9 relative (γ = 0 only exactly).
pub fn same_gamma(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * a.abs().max(b.abs())
}

fn kind_rank(k: CurveKind) -> usize {
    KINDS.iter().position(|x| *x == k).unwrap_or(KINDS.len())
}

fn class_rank(c: Symmetry) -> usize {
    match c {
        Symmetry::Symmetric => 0,
        Symmetry::Antisymmetric => 1,
    }
}

/// The ascending, distinct γ (kg/s) of `gammas`, equal within
/// [`same_gamma`] merged; NaN left out.
fn grid_of(gammas: impl Iterator<Item = f64>) -> Vec<f64> {
    let mut g: Vec<f64> = gammas.filter(|x| !x.is_nan()).collect();
    g.sort_by(|a, b| a.total_cmp(b));
    g.dedup_by(|a, b| same_gamma(*a, *b));
    g
}

/// The connected pieces of every curve of `curves` (module docs), ordered by
/// kind (legend order), orbit, class, then first γ and Pe. Rows of an
/// unknown kind and rows with a NaN γ or Pe are left out.
pub fn pieces(curves: &[CurveRow]) -> Vec<Piece> {
    let rows: Vec<(CurveKind, &CurveRow)> = curves
        .iter()
        .filter(|r| !r.gamma_kg_s.is_nan() && !r.pe.is_nan())
        .filter_map(|r| Some((kind_of(r.kind)?, r)))
        .collect();
    let mut groups: Vec<(CurveKind, &'static str, Symmetry, bool)> = rows
        .iter()
        .map(|(k, r)| (*k, r.orbit, r.class, r.pe_error.is_finite()))
        .collect();
    groups.sort_by_key(|(k, o, c, f)| (kind_rank(*k), *o, class_rank(*c), !*f));
    groups.dedup();
    let mut out = Vec::new();
    for (kind, orbit, class, confirmed) in groups {
        let grid = grid_of(
            rows.iter()
                .filter(|(k, r)| *k == kind && r.orbit == orbit)
                .map(|(_, r)| r.gamma_kg_s),
        );
        let mut done: Vec<Vec<(f64, f64)>> = Vec::new();
        let mut open: Vec<Vec<(f64, f64)>> = Vec::new();
        for &g in &grid {
            let mut here: Vec<f64> = rows
                .iter()
                .filter(|(k, r)| {
                    *k == kind
                        && r.orbit == orbit
                        && r.class == class
                        && r.pe_error.is_finite() == confirmed
                        && same_gamma(r.gamma_kg_s, g)
                })
                .map(|(_, r)| r.pe)
                .collect();
            here.sort_by(|a, b| a.total_cmp(b));
            let mut pairs: Vec<(f64, usize, usize)> = Vec::new();
            for (i, p) in open.iter().enumerate() {
                let last = p.last().map_or(f64::NAN, |x| x.1);
                for (j, pe) in here.iter().enumerate() {
                    pairs.push(((pe - last).abs(), i, j));
                }
            }
            pairs.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)).then(a.2.cmp(&b.2)));
            let (mut used_p, mut used_q) = (vec![false; open.len()], vec![false; here.len()]);
            let mut next: Vec<Vec<(f64, f64)>> = Vec::new();
            for (_, i, j) in pairs {
                if !used_p[i] && !used_q[j] {
                    used_p[i] = true;
                    used_q[j] = true;
                    let mut p = std::mem::take(&mut open[i]);
                    p.push((g, here[j]));
                    next.push(p);
                }
            }
            for (i, p) in open.into_iter().enumerate() {
                if !used_p[i] {
                    done.push(p);
                }
            }
            for (j, pe) in here.iter().enumerate() {
                if !used_q[j] {
                    next.push(vec![(g, *pe)]);
                }
            }
            open = next;
        }
        done.extend(open);
        done.retain(|p| !p.is_empty());
        done.sort_by(|a, b| a[0].0.total_cmp(&b[0].0).then(a[0].1.total_cmp(&b[0].1)));
        out.extend(done.into_iter().map(|points| Piece {
            kind,
            orbit,
            class,
            points,
            confirmed,
        }));
    }
    out
}

/// The grey of the points not confirmed at the finer resolution.
pub const UNCONFIRMED: RGBColor = RGBColor(165, 165, 165);

/// The colour of a piece: its kind's, grey where unconfirmed.
fn piece_color(p: &Piece) -> RGBColor {
    if p.confirmed {
        kind_color(p.kind)
    } else {
        UNCONFIRMED
    }
}

/// The colour of a kind's curve.
pub fn kind_color(k: CurveKind) -> RGBColor {
    match k {
        CurveKind::Hopf => RGBColor(0, 0, 0),
        CurveKind::Torus => RGBColor(0x6a, 0x1b, 0x9a),
        CurveKind::PeriodDoubling => RGBColor(0xff, 0xc4, 0x00),
        CurveKind::Fold => RGBColor(0xff, 0x3d, 0xc8),
    }
}

/// The legend's name of a kind.
pub fn kind_label(k: CurveKind) -> &'static str {
    match k {
        CurveKind::Hopf => "Hopf",
        CurveKind::Torus => "torus",
        CurveKind::PeriodDoubling => "period doubling",
        CurveKind::Fold => "fold",
    }
}

/// The marker's outline at pixel offsets from its centre: circle (as many
/// vertices), diamond, square or triangle.
fn marker_shape(k: CurveKind, r: i32) -> Vec<(i32, i32)> {
    match k {
        CurveKind::Hopf => (0..16)
            .map(|i| {
                let a = i as f64 * std::f64::consts::PI / 8.0;
                (
                    (r as f64 * a.cos()).round() as i32,
                    (r as f64 * a.sin()).round() as i32,
                )
            })
            .collect(),
        CurveKind::Torus => vec![(0, -r - 2), (r + 2, 0), (0, r + 2), (-r - 2, 0)],
        CurveKind::PeriodDoubling => vec![(-r, -r), (r, -r), (r, r), (-r, r)],
        CurveKind::Fold => vec![(0, -r - 1), (r + 1, r), (-r - 1, r)],
    }
}

/// The marker of `kind` as pixel elements around the origin: a white halo,
/// then the shape filled with `col` (`filled`) or with white and outlined
/// in it.
fn marker_elements(
    kind: CurveKind,
    col: RGBColor,
    filled: bool,
    r: i32,
    w: u32,
) -> Vec<(Vec<(i32, i32)>, ShapeStyle)> {
    let shape = marker_shape(kind, r);
    let halo = marker_shape(kind, r + w as i32 + 1);
    let mut outline = shape.clone();
    if let Some(f) = shape.first() {
        outline.push(*f);
    }
    let mut v = vec![
        (halo, WHITE.filled()),
        (shape, if filled { col.filled() } else { WHITE.filled() }),
    ];
    if !filled {
        v.push((outline, col.stroke_width(w)));
    }
    v
}

fn draw_marker_at<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    (x, y): (i32, i32),
    kind: CurveKind,
    filled: bool,
    r: i32,
    w: u32,
) -> Result<(), PlotError> {
    for (pts, style) in marker_elements(kind, kind_color(kind), filled, r, w) {
        let pts: Vec<(i32, i32)> = pts.iter().map(|(a, b)| (x + a, y + b)).collect();
        if style.filled {
            area.draw(&Polygon::new(pts, style))?;
        } else {
            area.draw(&PathElement::new(pts, style))?;
        }
    }
    Ok(())
}

/// Every piece over `chart`: a white halo, the line, the markers; a point
/// whose γ has no column breaks its piece there.
fn draw_pieces<DB: DrawingBackend>(
    chart: &mut PanelChart<'_, DB>,
    col: &dyn Fn(f64) -> Option<f64>,
    pieces: &[Piece],
    st: &Style,
) -> Result<(), PlotError> {
    let (lw, hw) = (st.px(3.5), st.px(8.0));
    let r = st.px(7.0) as i32;
    let mw = st.px(2.5);
    for p in pieces {
        let mut runs: Vec<Vec<(f64, f64)>> = vec![Vec::new()];
        for &(g, pe) in &p.points {
            match col(g) {
                Some(x) => {
                    if let Some(v) = runs.last_mut() {
                        v.push((x, pe));
                    }
                }
                None => runs.push(Vec::new()),
            }
        }
        for run in runs.iter().filter(|v| v.len() > 1) {
            chart.draw_series(std::iter::once(PathElement::new(
                run.clone(),
                WHITE.stroke_width(hw),
            )))?;
            chart.draw_series(std::iter::once(PathElement::new(
                run.clone(),
                piece_color(p).stroke_width(lw),
            )))?;
        }
        let filled = p.orbit == "antisymmetric";
        for &pt in runs.iter().flatten() {
            for (shape, style) in marker_elements(p.kind, piece_color(p), filled, r, mw) {
                if style.filled {
                    chart.draw_series(std::iter::once(
                        EmptyElement::at(pt) + Polygon::new(shape, style),
                    ))?;
                } else {
                    chart.draw_series(std::iter::once(
                        EmptyElement::at(pt) + PathElement::new(shape, style),
                    ))?;
                }
            }
        }
    }
    Ok(())
}

/// A five-pointed star of outer radius `r` (px) around the origin: the
/// marker of a 1:2 resonance, where a torus curve ends.
fn star(r: i32) -> Vec<(i32, i32)> {
    (0..10)
        .map(|i| {
            let a = -std::f64::consts::FRAC_PI_2 + i as f64 * std::f64::consts::PI / 5.0;
            let rr = if i % 2 == 0 {
                r as f64
            } else {
                0.45 * r as f64
            };
            ((rr * a.cos()).round() as i32, (rr * a.sin()).round() as i32)
        })
        .collect()
}

/// Every resonance over `chart` as a black star with a white halo; one
/// whose γ has no place on the grid is left out.
fn draw_resonances<DB: DrawingBackend>(
    chart: &mut PanelChart<'_, DB>,
    col: &dyn Fn(f64) -> Option<f64>,
    resonances: &[Resonance],
    st: &Style,
) -> Result<(), PlotError> {
    let r = st.px(13.0) as i32;
    for z in resonances {
        let Some(x) = col(z.gamma_kg_s) else { continue };
        for (shape, style) in [(star(r + 4), WHITE.filled()), (star(r), BLACK.filled())] {
            chart.draw_series(std::iter::once(
                EmptyElement::at((x, z.pe)) + Polygon::new(shape, style),
            ))?;
        }
    }
    Ok(())
}

/// The resonances' legend entry at pixel row `y` of `bar` (none without
/// resonances); returns the first free row.
fn resonance_legend<DB: DrawingBackend>(
    bar: &DrawingArea<DB, Shift>,
    y: i32,
    resonances: &[Resonance],
    st: &Style,
) -> Result<i32, PlotError> {
    if resonances.is_empty() {
        return Ok(y);
    }
    let small = (FONT, st.px(18.0)).into_font().color(&BLACK);
    let (x0, sq) = (st.px(16.0) as i32, st.px(26.0) as i32);
    let c = (x0 + sq / 2, y + sq / 2);
    let pts: Vec<(i32, i32)> = star(st.px(12.0) as i32)
        .iter()
        .map(|(a, b)| (c.0 + a, c.1 + b))
        .collect();
    bar.draw(&Polygon::new(pts, BLACK.filled()))?;
    bar.draw_text(
        "star: 1:2 resonance",
        &small,
        (x0 + sq + 8, y + st.px(4.0) as i32),
    )?;
    Ok(y + sq + st.px(8.0) as i32)
}

/// The curves' legend from pixel row `y` of `bar` down: each kind present
/// (line and marker), then what the fill means.
fn curves_legend<DB: DrawingBackend>(
    bar: &DrawingArea<DB, Shift>,
    mut y: i32,
    pieces: &[Piece],
    resonances: &[Resonance],
    st: &Style,
) -> Result<(), PlotError> {
    let fs = (FONT, st.legend()).into_font().color(&BLACK);
    let x0 = st.px(16.0) as i32;
    let sq = st.px(26.0) as i32;
    let r = st.px(7.0) as i32;
    let mw = st.px(2.5);
    bar.draw_text("curves (line)", &fs, (x0, y))?;
    y += st.px(32.0) as i32;
    let kinds: Vec<CurveKind> = KINDS
        .into_iter()
        .filter(|k| pieces.iter().any(|p| p.kind == *k))
        .collect();
    if kinds.is_empty() {
        bar.draw_text("none", &fs, (x0, y))?;
        return Ok(());
    }
    let orbits = |k: CurveKind, o: &str| pieces.iter().any(|p| p.kind == k && p.orbit == o);
    for k in kinds {
        let mid = y + sq / 2;
        bar.draw(&PathElement::new(
            vec![(x0, mid), (x0 + 2 * sq, mid)],
            kind_color(k).stroke_width(st.px(3.5)),
        ))?;
        let filled = !orbits(k, "symmetric");
        draw_marker_at(bar, (x0 + sq, mid), k, filled, r, mw)?;
        bar.draw_text(kind_label(k), &fs, (x0 + 2 * sq + 10, y + 2))?;
        y += sq + st.px(12.0) as i32;
    }
    y += st.px(8.0) as i32;
    let small = (FONT, st.px(18.0)).into_font().color(&BLACK);
    bar.draw_text("orbit (marker fill)", &small, (x0, y))?;
    y += st.px(26.0) as i32;
    for (filled, text) in [(false, "open: symmetric"), (true, "filled: antisymmetric")] {
        draw_marker_at(
            bar,
            (x0 + sq / 2, y + sq / 2),
            CurveKind::Torus,
            filled,
            r,
            mw,
        )?;
        bar.draw_text(text, &small, (x0 + sq + 8, y + st.px(4.0) as i32))?;
        y += sq + st.px(8.0) as i32;
    }
    y = resonance_legend(bar, y, resonances, st)?;
    if pieces.iter().any(|p| !p.confirmed) {
        let mid = y + sq / 2;
        bar.draw(&PathElement::new(
            vec![(x0, mid), (x0 + sq, mid)],
            UNCONFIRMED.stroke_width(st.px(3.5)),
        ))?;
        bar.draw_text(
            "grey: unconfirmed",
            &small,
            (x0 + sq + 8, y + st.px(4.0) as i32),
        )?;
    }
    Ok(())
}

/// The classes' legend (Fig. 3's colours) from pixel row `y` of `bar`;
/// returns the first free row.
fn classes_legend<DB: DrawingBackend>(
    bar: &DrawingArea<DB, Shift>,
    mut y: i32,
    cells: &[CellResult],
    st: &Style,
) -> Result<i32, PlotError> {
    let fs = (FONT, st.legend()).into_font().color(&BLACK);
    let x0 = st.px(16.0) as i32;
    let sq = st.px(26.0) as i32;
    for c in Class::ALL {
        if c == Class::BlewUp && !cells.iter().any(|r| r.class == c) {
            continue;
        }
        bar.draw(&Rectangle::new(
            [(x0, y), (x0 + sq, y + sq)],
            class_color(c).filled(),
        ))?;
        bar.draw(&Rectangle::new(
            [(x0, y), (x0 + sq, y + sq)],
            BLACK.stroke_width(1),
        ))?;
        bar.draw_text(c.label(), &fs, (x0 + sq + 10, y + 2))?;
        y += sq + st.px(12.0) as i32;
    }
    Ok(y)
}

struct OverFig3<'a> {
    cells: &'a [CellResult],
    pieces: Vec<Piece>,
    resonances: &'a [Resonance],
}

impl Drawing for OverFig3<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError> {
        let st = Style::for_area(root);
        let body = crate::plot::split_title(
            root,
            Some("Bifurcation curves in (γ, Pe) over Fig. 3's mode of motion"),
            &st,
        )?;
        let overlay = |chart: &mut PanelChart<'_, DB>, col: &dyn Fn(f64) -> Option<f64>| {
            draw_pieces(chart, col, &self.pieces, &st)?;
            draw_resonances(chart, col, self.resonances, &st)
        };
        let legend = |bar: &DrawingArea<DB, Shift>, top: u32, _bottom: u32| {
            let y = classes_legend(bar, top as i32 + st.px(10.0) as i32, self.cells, &st)?;
            curves_legend(
                bar,
                y + st.px(24.0) as i32,
                &self.pieces,
                self.resonances,
                &st,
            )
        };
        class_panel(
            &body,
            self.cells,
            &[],
            "Fig. 3's classes (fill; left of the vertical line: γ < 1e-7, beyond the paper)",
            &overlay,
            &legend,
        )
    }
}

struct OverMap<'a> {
    cells: &'a [MapCell],
    pieces: Vec<Piece>,
    resonances: &'a [Resonance],
}

impl Drawing for OverMap<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError> {
        let st = Style::for_area(root);
        let overlay = |chart: &mut PanelChart<'_, DB>, col: &dyn Fn(f64) -> Option<f64>| {
            draw_pieces(chart, col, &self.pieces, &st)?;
            draw_resonances(chart, col, self.resonances, &st)
        };
        let tail = |bar: &DrawingArea<DB, Shift>, y: i32| {
            curves_legend(
                bar,
                y + st.px(16.0) as i32,
                &self.pieces,
                self.resonances,
                &st,
            )
        };
        map_panel(
            root,
            self.cells,
            "Bifurcation curves in (γ, Pe) over Fig. 3's attractors",
            &overlay,
            &tail,
        )
    }
}

/// Fig. 3's class cells `cells` (its colours and columns) with every curve
/// of `curves` drawn over them as its connected pieces and each of
/// `resonances` as a star, to `<stem>.png` and `<stem>.svg`; an error
/// without cells.
pub fn plot_over_fig3(
    curves: &[CurveRow],
    resonances: &[Resonance],
    cells: &[CellResult],
    stem: &Path,
) -> Result<(), FigError> {
    if cells.is_empty() {
        return Err(FigError::Plot("curves over fig3: no cells to draw".into()));
    }
    let fig = OverFig3 {
        cells,
        pieces: pieces(curves),
        resonances,
    };
    save_png_svg(stem, SIZE_FIG3, &fig).map_err(|e| FigError::Plot(e.to_string()))?;
    Ok(())
}

/// The attractor map of `cells` with every curve of `curves` drawn over it
/// as its connected pieces and each of `resonances` as a star, to
/// `<stem>.png` and `<stem>.svg`; an error without cells.
pub fn plot_over_attractors(
    curves: &[CurveRow],
    resonances: &[Resonance],
    cells: &[MapCell],
    stem: &Path,
) -> Result<(), FigError> {
    if cells.is_empty() {
        return Err(FigError::Plot(
            "curves over attractors: no cells to draw".into(),
        ));
    }
    let fig = OverMap {
        cells,
        pieces: pieces(curves),
        resonances,
    };
    save_png_svg(stem, SIZE_ATTRACTORS, &fig).map_err(|e| FigError::Plot(e.to_string()))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pt(kind: CurveKind, orbit: &'static str, gamma: f64, pe: f64) -> CurveRow {
        CurveRow {
            maximum: None,
            seed: None,
            kind: kind.name(),
            orbit,
            gamma_kg_s: gamma,
            pe,
            period_s: 30.0,
            multiplier_modulus: 1.0,
            multiplier_argument_rad: 1.0,
            pe_error: 1e-6,
            n: 48,
            dt_s: 0.05,
            class: if orbit == "symmetric" {
                Symmetry::Symmetric
            } else {
                Symmetry::Antisymmetric
            },
        }
    }

    #[test]
    fn two_points_a_gamma_make_two_pieces_joined_by_nearest_pe() {
        let f = CurveKind::Fold;
        let rows = vec![
            pt(f, "symmetric", 1e-6, 9.0),
            pt(f, "symmetric", 1e-6, 11.0),
            pt(f, "symmetric", 1e-5, 10.8),
            pt(f, "symmetric", 1e-5, 9.3),
            pt(f, "symmetric", 1e-4, 9.6),
        ];
        let p = pieces(&rows);
        assert_eq!(p.len(), 2, "{p:?}");
        assert_eq!(p[0].points, vec![(1e-6, 9.0), (1e-5, 9.3), (1e-4, 9.6)]);
        assert_eq!(p[1].points, vec![(1e-6, 11.0), (1e-5, 10.8)]);
    }

    #[test]
    fn a_gamma_without_a_point_of_the_class_breaks_the_piece() {
        let t = CurveKind::Torus;
        // The run (torus, symmetric orbit) has a point at 1e-5, of the other
        // class: the symmetric class has none there.
        let mut other = pt(t, "symmetric", 1e-5, 8.0);
        other.class = Symmetry::Antisymmetric;
        let rows = vec![
            pt(t, "symmetric", 1e-6, 7.0),
            other,
            pt(t, "symmetric", 1e-4, 7.2),
        ];
        let p = pieces(&rows);
        assert_eq!(p.len(), 3, "{p:?}");
        assert!(p.iter().all(|x| x.points.len() == 1), "{p:?}");
        // Another run (kind, orbit) does not join the grid: 1e-6 and 1e-4 of
        // the symmetric torus are neighbours.
        let rows = vec![
            pt(t, "symmetric", 1e-6, 7.0),
            pt(CurveKind::Hopf, "symmetric", 1e-5, 4.6),
            pt(t, "symmetric", 1e-4, 7.2),
        ];
        let p = pieces(&rows);
        assert_eq!(p.len(), 2, "{p:?}");
        assert_eq!(p[0].kind, CurveKind::Hopf);
        assert_eq!(p[1].points, vec![(1e-6, 7.0), (1e-4, 7.2)]);
    }

    #[test]
    fn unconfirmed_points_make_pieces_of_their_own() {
        let p = CurveKind::PeriodDoubling;
        let mut lost = pt(p, "symmetric", 1e-5, 9.2);
        lost.pe_error = f64::NAN;
        let rows = vec![
            pt(p, "symmetric", 1e-6, 9.0),
            lost,
            pt(p, "symmetric", 1e-4, 9.4),
        ];
        let pc = pieces(&rows);
        assert_eq!(pc.len(), 3, "{pc:?}");
        assert_eq!(pc.iter().filter(|x| !x.confirmed).count(), 1);
        assert_eq!(piece_color(&pc[2]), UNCONFIRMED);
        assert_eq!(piece_color(&pc[0]), kind_color(p));
    }

    #[test]
    fn kinds_are_ordered_and_nan_rows_left_out() {
        let rows = vec![
            pt(CurveKind::Fold, "symmetric", 1e-5, 9.0),
            pt(CurveKind::Hopf, "antisymmetric", 1e-5, 5.0),
            pt(CurveKind::Hopf, "antisymmetric", f64::NAN, 5.0),
        ];
        let p = pieces(&rows);
        let kinds: Vec<CurveKind> = p.iter().map(|x| x.kind).collect();
        assert_eq!(kinds, vec![CurveKind::Hopf, CurveKind::Fold]);
    }

    #[test]
    fn both_figures_are_drawn_from_small_inputs() {
        use crate::figs::attractors::verdict::Verdict;
        let mut cells = Vec::new();
        let mut map = Vec::new();
        for (g, beyond) in [(0.0, true), (1e-9, true), (1e-7, false), (1e-5, false)] {
            for (pe, class) in [
                (4.0, Class::Hss),
                (5.0, Class::Regular),
                (6.0, Class::Irregular),
            ] {
                let c = crate::figs::fig3::CellResult {
                    gamma_kg_s: g,
                    pe,
                    beyond_paper: beyond,
                    class,
                    k_modes: None,
                    mean_speed_um_s: None,
                    amplitude_um: None,
                    dominant_period_s: None,
                    transient_cut_s: None,
                    hss_growth_rate_1_s: 0.0,
                    n: 48,
                    dt_s: 0.05,
                    cache_key: None,
                };
                let verdict = if class == Class::Hss {
                    Verdict::Hss
                } else {
                    Verdict::Antisymmetric
                };
                map.push(MapCell {
                    gamma_kg_s: g,
                    pe,
                    class,
                    verdict,
                    switching: pe == 6.0,
                });
                cells.push(c);
            }
        }
        let curves = vec![
            pt(CurveKind::Hopf, "antisymmetric", 0.0, 4.6),
            pt(CurveKind::Hopf, "antisymmetric", 1e-8, 4.6),
            pt(CurveKind::Hopf, "antisymmetric", 1e-5, 4.8),
            pt(CurveKind::Torus, "symmetric", 1e-7, 5.4),
            pt(CurveKind::Torus, "symmetric", 1e-5, 5.6),
            // Beyond the columns: left out of the drawing.
            pt(CurveKind::Fold, "symmetric", 1e-3, 5.0),
        ];
        // A resonance between two columns, and one beyond them (left out).
        let res = |gamma_kg_s: f64| Resonance {
            orbit: "symmetric".into(),
            gamma_kg_s,
            pe: 5.5,
            gamma_error_kg_s: None,
            n: 32,
        };
        let resonances = [res(3e-6), res(1e-3)];
        let dir = tempfile::tempdir().unwrap();
        plot_over_fig3(&curves, &resonances, &cells, &dir.path().join(FIG3_STEM)).unwrap();
        plot_over_attractors(
            &curves,
            &resonances,
            &map,
            &dir.path().join(ATTRACTORS_STEM),
        )
        .unwrap();
        for stem in [FIG3_STEM, ATTRACTORS_STEM] {
            for ext in ["png", "svg"] {
                let p = dir.path().join(format!("{stem}.{ext}"));
                let len = std::fs::metadata(&p).map_or(0, |m| m.len());
                assert!(len > 1000, "{}: {len} bytes", p.display());
            }
        }
    }

    #[test]
    fn no_cells_is_an_error_not_a_panic() {
        let dir = tempfile::tempdir().unwrap();
        let stem = dir.path().join("x");
        assert!(plot_over_fig3(&[], &[], &[], &stem).is_err());
        assert!(plot_over_attractors(&[], &[], &[], &stem).is_err());
    }
}
