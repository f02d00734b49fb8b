//! Fig. 3's region boundaries paired with the bifurcation curves.
//!
//! A boundary edge is a pair of Pe-neighbouring cells of one γ row of
//! Fig. 3 whose classes differ. The curve points at that γ (equal within
//! 1e-9 relative; the curves are computed on Fig. 3's γ grid) whose Pe lies
//! in `[pe_lo − pe_error, pe_hi + pe_error]` are the edge's points; the
//! edge is *explained* when one of them is of the kind that changes the
//! stability the edge separates (a Hopf point for an edge with HSS on one
//! side, a torus, period-doubling or fold point for any other edge) and has
//! an error estimate: a point with a NaN `pe_error` was not found again at
//! the finer resolution, so it is shown in its edge but explains nothing.
//! Curve
//! points at a γ row of Fig. 3 inside no edge lie inside a stretch of one
//! class; points at a γ without a row, or beyond the row's Pe range, are
//! outside the diagram.

use super::points::{CurveKind, CurveRow};
use super::read::kind_of;
use crate::figs::curves::draw::same_gamma;
use crate::figs::fig3::{CellResult, Class};
use std::fmt::Write as _;

/// An edge between two Pe-neighbouring cells of one γ row whose classes
/// differ.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Edge {
    /// Substrate friction γ of the row (kg/s).
    pub gamma_kg_s: f64,
    /// Pe of the lower cell.
    pub pe_lo: f64,
    /// Pe of the upper cell.
    pub pe_hi: f64,
    /// Class of the lower cell.
    pub class_lo: Class,
    /// Class of the upper cell.
    pub class_hi: Class,
}

impl Edge {
    /// HSS on one side (and not on the other).
    pub fn is_hss(&self) -> bool {
        self.class_lo == Class::Hss || self.class_hi == Class::Hss
    }

    /// Whether a point of `kind` can explain the edge: Hopf for an HSS edge,
    /// torus, period doubling or fold for the others.
    pub fn explained_by(&self, kind: CurveKind) -> bool {
        (kind == CurveKind::Hopf) == self.is_hss()
    }
}

/// A curve point as the pairing cites it.
#[derive(Debug, Clone, PartialEq)]
pub struct Point {
    /// What the curve is made of.
    pub kind: CurveKind,
    /// The orbit branch (`hopf`: the branch born there).
    pub orbit: &'static str,
    /// Substrate friction γ (kg/s).
    pub gamma_kg_s: f64,
    /// Péclet number of the point.
    pub pe: f64,
    /// Error estimate of `pe`.
    pub pe_error: f64,
}

/// One edge with the curve points in it.
#[derive(Debug, Clone, PartialEq)]
pub struct EdgeMatch {
    /// The edge.
    pub edge: Edge,
    /// Every curve point in the edge, ascending in Pe.
    pub points: Vec<Point>,
    /// One of `points` is of a kind that explains the edge.
    pub explained: bool,
}

/// A curve point inside a stretch of one class (no edge contains it).
#[derive(Debug, Clone, PartialEq)]
pub struct Interior {
    /// The point.
    pub point: Point,
    /// The stretch's class.
    pub class: Class,
    /// Pe of the stretch's lowest cell.
    pub pe_from: f64,
    /// Pe of the stretch's highest cell.
    pub pe_to: f64,
}

/// The pairing of Fig. 3's edges with the curves.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Pairing {
    /// Every edge, by γ then Pe, with its points.
    pub edges: Vec<EdgeMatch>,
    /// The edges no curve point explains.
    pub unexplained: Vec<Edge>,
    /// The curve points inside a stretch of one class.
    pub interior: Vec<Interior>,
    /// The curve points at a γ without a Fig. 3 row or beyond its Pe range.
    pub outside: Vec<Point>,
}

/// The cells of `cells` as γ rows, each ascending in Pe (rows ascending in
/// γ; cells with a NaN γ or Pe left out).
fn rows_of(cells: &[CellResult]) -> Vec<(f64, Vec<&CellResult>)> {
    let mut c: Vec<&CellResult> = cells
        .iter()
        .filter(|c| !c.gamma_kg_s.is_nan() && !c.pe.is_nan())
        .collect();
    c.sort_by(|a, b| {
        a.gamma_kg_s
            .total_cmp(&b.gamma_kg_s)
            .then(a.pe.total_cmp(&b.pe))
    });
    let mut rows: Vec<(f64, Vec<&CellResult>)> = Vec::new();
    for cell in c {
        match rows.last_mut() {
            Some((g, v)) if same_gamma(*g, cell.gamma_kg_s) => v.push(cell),
            _ => rows.push((cell.gamma_kg_s, vec![cell])),
        }
    }
    rows
}

/// Every edge of `cells`, by γ then Pe.
pub fn edges(cells: &[CellResult]) -> Vec<Edge> {
    rows_of(cells)
        .into_iter()
        .flat_map(|(g, row)| {
            row.windows(2)
                .filter(|w| w[0].class != w[1].class)
                .map(|w| Edge {
                    gamma_kg_s: g,
                    pe_lo: w[0].pe,
                    pe_hi: w[1].pe,
                    class_lo: w[0].class,
                    class_hi: w[1].class,
                })
                .collect::<Vec<_>>()
        })
        .collect()
}

/// Whether `p` lies in `e` (same γ, Pe within the edge widened by the
/// point's error estimate).
fn in_edge(e: &Edge, p: &Point) -> bool {
    let err = if p.pe_error.is_finite() {
        p.pe_error.abs()
    } else {
        0.0
    };
    same_gamma(e.gamma_kg_s, p.gamma_kg_s) && p.pe >= e.pe_lo - err && p.pe <= e.pe_hi + err
}

/// Fig. 3's edges of `cells` paired with the points of `curves` (module
/// docs). Rows of an unknown kind and points with a NaN γ or Pe are left
/// out.
pub fn pair(cells: &[CellResult], curves: &[CurveRow]) -> Pairing {
    let mut pts: Vec<Point> = curves
        .iter()
        .filter(|r| !r.gamma_kg_s.is_nan() && !r.pe.is_nan())
        .filter_map(|r| {
            Some(Point {
                kind: kind_of(r.kind)?,
                orbit: r.orbit,
                gamma_kg_s: r.gamma_kg_s,
                pe: r.pe,
                pe_error: r.pe_error,
            })
        })
        .collect();
    pts.sort_by(|a, b| {
        a.gamma_kg_s
            .total_cmp(&b.gamma_kg_s)
            .then(a.pe.total_cmp(&b.pe))
    });
    let mut out = Pairing::default();
    for e in edges(cells) {
        let points: Vec<Point> = pts.iter().filter(|p| in_edge(&e, p)).cloned().collect();
        let explained = points
            .iter()
            .any(|p| e.explained_by(p.kind) && p.pe_error.is_finite());
        if !explained {
            out.unexplained.push(e);
        }
        out.edges.push(EdgeMatch {
            edge: e,
            points,
            explained,
        });
    }
    let rows = rows_of(cells);
    for p in pts {
        if out.edges.iter().any(|m| in_edge(&m.edge, &p)) {
            continue;
        }
        let Some((_, row)) = rows.iter().find(|(g, _)| same_gamma(*g, p.gamma_kg_s)) else {
            out.outside.push(p);
            continue;
        };
        let (first, last) = (row[0].pe, row[row.len() - 1].pe);
        if p.pe < first || p.pe > last {
            out.outside.push(p);
            continue;
        }
        // The cell at or below the point; no edge contains the point, so the
        // cell above (if any) has the same class.
        let i = row.iter().rposition(|c| c.pe <= p.pe).unwrap_or(0);
        let class = row[i].class;
        let lo = row[..=i]
            .iter()
            .rposition(|c| c.class != class)
            .map_or(0, |j| j + 1);
        let hi = row[i..]
            .iter()
            .position(|c| c.class != class)
            .map_or(row.len() - 1, |j| i + j - 1);
        out.interior.push(Interior {
            point: p,
            class,
            pe_from: row[lo].pe,
            pe_to: row[hi].pe,
        });
    }
    out
}

/// γ as text (kg/s): `0`, or three significant digits (`1e-5`, `3.16e-5`).
pub fn fmt_gamma(g: f64) -> String {
    if g == 0.0 {
        return "0".into();
    }
    let s = format!("{g:.2e}");
    match s.split_once('e') {
        Some((m, e)) => {
            let m = m.trim_end_matches('0').trim_end_matches('.');
            format!("{m}e{e}")
        }
        None => s,
    }
}

/// A point as text: kind, orbit, Pe and its error estimate.
fn fmt_point(p: &Point) -> String {
    let err = if p.pe_error.is_finite() {
        format!(" ± {:.1e}", p.pe_error)
    } else {
        " (not found at the finer resolution)".to_string()
    };
    format!("{} ({}) at Pe {:.4}{err}", p.kind.name(), p.orbit, p.pe)
}

/// An edge as text: classes and Pe of its two cells.
fn fmt_edge(e: &Edge) -> String {
    format!(
        "γ {} kg/s, Pe {} → {}: {} → {}",
        fmt_gamma(e.gamma_kg_s),
        e.pe_lo,
        e.pe_hi,
        e.class_lo.label(),
        e.class_hi.label()
    )
}

/// The report section's body (no heading): what the pairing means, the
/// counts, the table of every edge with its curve points, the unexplained
/// edges, the points inside one class and those outside the diagram.
pub fn markdown(p: &Pairing) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "Fig. 3 classifies each cell by the linear stability of the homogeneous \
         steady state (HSS) and, where it is unstable, by a simulation; the \
         bifurcation curves are computed by continuation and are where the linear \
         stability of the HSS (Hopf points) or of a periodic orbit (torus, \
         period-doubling and fold points) changes. A boundary edge is a pair of \
         cells, neighbours in Pe in one γ row, whose classes differ. A curve point \
         at the row's γ lies in the edge when its Pe is between the two cells' Pe, \
         widened by its error estimate; it explains the edge when it is a Hopf \
         point and the edge has HSS on one side, or a torus, period-doubling or \
         fold point and the edge separates two oscillating classes (or a run that \
         blew up), and it was found again at the finer resolution (a point \
         without an error estimate explains nothing). An edge that no curve explains is not a local bifurcation of \
         the computed orbits: there the classifier's window and threshold, a \
         global bifurcation, or bistability (which attractor the simulation \
         reaches from its start) decides the class. A curve point inside a \
         stretch of one class is a change of stability the classifier does not \
         see, for example an orbit that loses or gains stability while the \
         simulation stays on another attractor.\n"
    );
    let n = p.edges.len();
    let explained = p.edges.iter().filter(|m| m.explained).count();
    let hss: Vec<&EdgeMatch> = p.edges.iter().filter(|m| m.edge.is_hss()).collect();
    let hss_ok = hss.iter().filter(|m| m.explained).count();
    let _ = writeln!(
        out,
        "**Counts.** Edges: {n} ({explained} explained, {} unexplained). With \
         HSS on one side: {} ({hss_ok} explained by a Hopf point); the others: {} \
         ({} explained by a torus, period-doubling or fold point). Curve points \
         inside a stretch of one class: {}; outside the diagram (a γ without a \
         row, or beyond its Pe range): {}.\n",
        p.unexplained.len(),
        hss.len(),
        n - hss.len(),
        explained - hss_ok,
        p.interior.len(),
        p.outside.len()
    );
    if n > 0 {
        let _ = writeln!(
            out,
            "| γ (kg/s) | Pe | classes | curve points in the edge | explained |\n\
             |---|---|---|---|---|"
        );
        for m in &p.edges {
            let e = &m.edge;
            let pts = if m.points.is_empty() {
                "none".to_string()
            } else {
                m.points
                    .iter()
                    .map(fmt_point)
                    .collect::<Vec<_>>()
                    .join("; ")
            };
            let _ = writeln!(
                out,
                "| {} | {} → {} | {} → {} | {pts} | {} |",
                fmt_gamma(e.gamma_kg_s),
                e.pe_lo,
                e.pe_hi,
                e.class_lo.label(),
                e.class_hi.label(),
                if m.explained { "yes" } else { "no" }
            );
        }
        let _ = writeln!(out);
    }
    if p.unexplained.is_empty() {
        let _ = writeln!(out, "**Unexplained edges:** none.\n");
    } else {
        let _ = writeln!(out, "**Unexplained edges** ({}):\n", p.unexplained.len());
        for e in &p.unexplained {
            let _ = writeln!(out, "- {}", fmt_edge(e));
        }
        let _ = writeln!(out);
    }
    if !p.interior.is_empty() {
        let _ = writeln!(
            out,
            "**Curve points inside a stretch of one class** ({}):\n",
            p.interior.len()
        );
        for i in &p.interior {
            let _ = writeln!(
                out,
                "- γ {} kg/s: {}, inside {} (Pe {} … {})",
                fmt_gamma(i.point.gamma_kg_s),
                fmt_point(&i.point),
                i.class.label(),
                i.pe_from,
                i.pe_to
            );
        }
        let _ = writeln!(out);
    }
    if !p.outside.is_empty() {
        let _ = writeln!(
            out,
            "**Curve points outside the diagram** ({}):\n",
            p.outside.len()
        );
        for q in &p.outside {
            let _ = writeln!(
                out,
                "- γ {} kg/s: {}",
                fmt_gamma(q.gamma_kg_s),
                fmt_point(q)
            );
        }
        let _ = writeln!(out);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use solver::stability::Symmetry;

    fn cell(gamma: f64, pe: f64, class: Class) -> CellResult {
        CellResult {
            gamma_kg_s: gamma,
            pe,
            beyond_paper: false,
            class,
            k_modes: None,
            mean_speed_um_s: None,
            amplitude_um: None,
            dominant_period_s: None,
            transient_cut_s: None,
            hss_growth_rate_1_s: -1.0,
            n: 48,
            dt_s: 0.05,
            cache_key: None,
        }
    }

    fn point(kind: CurveKind, orbit: &'static str, gamma: f64, pe: f64, err: f64) -> CurveRow {
        CurveRow {
            maximum: None,
            seed: None,
            kind: kind.name(),
            orbit,
            gamma_kg_s: gamma,
            pe,
            period_s: 30.0,
            multiplier_modulus: f64::NAN,
            multiplier_argument_rad: f64::NAN,
            pe_error: err,
            n: 48,
            dt_s: 0.05,
            class: Symmetry::Symmetric,
        }
    }

    /// One row: HSS 4, 4.5 | non-moving 5, 5.5 | regular 6, 6.5, 7 |
    /// irregular 7.5.
    fn row(g: f64) -> Vec<CellResult> {
        use Class::*;
        [
            (4.0, Hss),
            (4.5, Hss),
            (5.0, NonMoving),
            (5.5, NonMoving),
            (6.0, Regular),
            (6.5, Regular),
            (7.0, Regular),
            (7.5, Irregular),
        ]
        .iter()
        .map(|&(pe, c)| cell(g, pe, c))
        .collect()
    }

    #[test]
    fn edges_are_the_class_changes_of_each_row() {
        let mut cells = row(1e-5);
        cells.extend(row(0.0));
        cells.reverse();
        let e = edges(&cells);
        assert_eq!(e.len(), 6);
        assert_eq!(e[0].gamma_kg_s, 0.0);
        assert_eq!(
            (e[3].pe_lo, e[3].pe_hi, e[3].class_lo, e[3].class_hi),
            (4.5, 5.0, Class::Hss, Class::NonMoving)
        );
        assert!(e[3].is_hss() && !e[4].is_hss());
    }

    #[test]
    fn an_edge_with_a_hopf_point_is_explained_one_without_is_not() {
        let g = 1e-5;
        let cells = row(g);
        let curves = vec![
            // In the HSS edge 4.5 → 5 (γ equal within 1e-9 relative).
            point(CurveKind::Hopf, "symmetric", g * (1.0 + 1e-12), 4.62, 5e-10),
            // Just below the regular → irregular edge 7 → 7.5, inside it
            // only by its error estimate.
            point(CurveKind::Torus, "symmetric", g, 6.99, 0.02),
            // Inside the regular stretch.
            point(CurveKind::PeriodDoubling, "symmetric", g, 6.2, 1e-6),
            // A γ without a row.
            point(CurveKind::Fold, "symmetric", 3e-5, 9.0, 1e-6),
            // A Hopf point in the non-moving → regular edge: the wrong kind.
            point(CurveKind::Hopf, "antisymmetric", g, 5.8, 5e-10),
        ];
        let p = pair(&cells, &curves);
        assert_eq!(p.edges.len(), 3);
        assert!(p.edges[0].explained, "{:?}", p.edges[0]);
        assert_eq!(p.edges[0].points[0].kind, CurveKind::Hopf);
        assert!(!p.edges[1].explained);
        assert_eq!(p.edges[1].points.len(), 1);
        assert!(p.edges[2].explained);
        assert_eq!(p.unexplained, vec![p.edges[1].edge]);
        assert_eq!(p.interior.len(), 1);
        assert_eq!(p.interior[0].class, Class::Regular);
        assert_eq!((p.interior[0].pe_from, p.interior[0].pe_to), (6.0, 7.0));
        assert_eq!(p.outside.len(), 1);
        let md = markdown(&p);
        assert!(md.contains("Edges: 3 (2 explained, 1 unexplained)"), "{md}");
        assert!(
            md.contains(
                "| 1e-5 | 5.5 → 6 | non-moving → regular | hopf (antisymmetric) at Pe 5.8000"
            ),
            "{md}"
        );
        assert!(
            md.contains("- γ 1e-5 kg/s, Pe 5.5 → 6: non-moving → regular"),
            "{md}"
        );
        assert!(md.contains("inside regular (Pe 6 … 7)"), "{md}");
    }

    /// A point that the finer resolution did not find (NaN error) is listed
    /// in its edge but does not explain it.
    #[test]
    fn a_point_without_an_error_estimate_explains_nothing() {
        let g = 1e-5;
        let cells = row(g);
        let p = pair(
            &cells,
            &[point(CurveKind::Torus, "symmetric", g, 5.8, f64::NAN)],
        );
        assert_eq!(p.edges[1].points.len(), 1);
        assert!(!p.edges[1].explained);
        assert!(
            markdown(&p)
                .contains("torus (symmetric) at Pe 5.8000 (not found at the finer resolution)"),
            "{}",
            markdown(&p)
        );
    }

    #[test]
    fn a_point_outside_the_error_window_is_not_in_the_edge() {
        let g = 1e-5;
        let cells = row(g);
        let p = pair(
            &cells,
            &[point(CurveKind::Torus, "symmetric", g, 6.99, 1e-3)],
        );
        assert!(!p.edges[2].explained);
        assert_eq!(p.interior.len(), 1);
        assert_eq!(p.unexplained.len(), 3);
    }

    #[test]
    fn no_cells_and_no_curves_give_an_empty_pairing() {
        let p = pair(&[], &[]);
        assert_eq!(p, Pairing::default());
        assert!(markdown(&p).contains("Edges: 0 (0 explained, 0 unexplained)"));
    }

    #[test]
    fn gammas_print_with_three_digits() {
        assert_eq!(fmt_gamma(0.0), "0");
        assert_eq!(fmt_gamma(1e-5), "1e-5");
        assert_eq!(fmt_gamma(3.1622776601684e-5), "3.16e-5");
        assert_eq!(fmt_gamma(5e-4), "5e-4");
    }
}
