//! The "Fig. 3's boundaries and the bifurcation curves" part of the
//! report, read from `curves/curves.parquet` (the `curves` target) and
//! Fig. 3's cells `fig3/phase_diagram.parquet`, paired by
//! [`crate::figs::curves::boundaries`]. Without the curves the section is
//! one line saying how to build them, and nothing fails.

use crate::figs::common::FigError;
use crate::figs::curves::boundaries::{markdown, pair};
use crate::figs::curves::draw::{ATTRACTORS_STEM, FIG3_STEM};
use crate::figs::curves::ends::CODIM2_NOTE;
use crate::figs::curves::points::CurveRow;
use crate::figs::curves::read::read_curves;
use crate::figs::fig3::frame_rows;
use solver::stability::Symmetry;
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::Path;

/// The section's heading.
pub const HEADING: &str = "### Fig. 3's boundaries and the bifurcation curves — target `curves`";

/// The curves file under the data root.
pub const CURVES: &str = "curves/curves.parquet";

/// Fig. 3's cells under the data root.
pub const CELLS: &str = "fig3/phase_diagram.parquet";

/// The attractor map under the data root.
pub const ATTRACTORS: &str = "attractors/attractors.parquet";

/// The section (always written: a one-line note without `curves.parquet`
/// or without Fig. 3's cells); a file that exists and cannot be read is an
/// error naming it.
pub fn section(out: &mut String, root: &Path) -> Result<(), FigError> {
    let _ = writeln!(out, "{HEADING}\n");
    let curves_path = root.join(CURVES);
    if !curves_path.exists() {
        let _ = writeln!(out, "Not built: run `cargo xtask curves`.\n");
        return Ok(());
    }
    let cells_path = root.join(CELLS);
    if !cells_path.exists() {
        let _ = writeln!(
            out,
            "Fig. 3's cells are not built: run `cargo xtask fig3`, then `cargo xtask curves`.\n"
        );
        return Ok(());
    }
    let named = |p: &Path| {
        let p = p.display().to_string();
        move |e: FigError| FigError::Other(format!("{p}: {e}"))
    };
    let curves = read_curves(&curves_path).map_err(named(&curves_path))?;
    let cells = crate::io::read_parquet(&cells_path)
        .map_err(FigError::from)
        .and_then(|(df, _)| frame_rows(&df))
        .map_err(named(&cells_path))?;
    let _ = writeln!(out, "![curves over Fig. 3](figures/{FIG3_STEM}.png)\n");
    if root.join(ATTRACTORS).exists() {
        let _ = writeln!(
            out,
            "![curves over the attractor map](figures/{ATTRACTORS_STEM}.png)\n"
        );
    }
    let _ = writeln!(
        out,
        "The curves (`data/{CURVES}`, {} points) drawn over Fig. 3's classes{}; \
         colour and marker tell the kind, an open marker the symmetric orbit, a \
         filled one the antisymmetric orbit; grey pieces are points the finer \
         resolution does not confirm (listed below).\n",
        curves.len(),
        if root.join(ATTRACTORS).exists() {
            " and over the attractor map"
        } else {
            " (over the attractor map as well once `cargo xtask attractors` has run)"
        }
    );
    out.push_str(&markdown(&pair(&cells, &curves)));
    out.push_str(&unconfirmed(&curves));
    let sum = root.join(SUMMARY);
    if sum.exists() {
        let text = std::fs::read_to_string(&sum)
            .map_err(|e| FigError::Other(format!("{}: {e}", sum.display())))?;
        let v: serde_json::Value = serde_json::from_str(&text)
            .map_err(|e| FigError::Other(format!("{}: {e}", sum.display())))?;
        out.push_str(&codimension_two(&v));
    }
    Ok(())
}

/// The curves' summary under the data root.
pub const SUMMARY: &str = "curves/summary.json";

/// The codimension-two points the tracing found (the summary's
/// `codimension_two` notes, `crate::figs::curves::ends::CODIM2_NOTE`),
/// one item each; empty when there are none.
fn codimension_two(summary: &serde_json::Value) -> String {
    let items: Vec<&str> = summary["codimension_two"]
        .as_array()
        .map(|a| a.iter().filter_map(|n| n.as_str()).collect())
        .unwrap_or_default();
    if items.is_empty() {
        return String::new();
    }
    let mut out = String::from(
        "\n**Where a curve ends: codimension-two points.** Where a torus curve is \
         not tracked to the next γ and the whole branch there has no torus point of \
         its class, its end is bracketed in γ by bisection (each step a tracking from \
         its last point) and classified by its last two points:\n\n",
    );
    for n in items {
        let n = n.strip_prefix(CODIM2_NOTE).unwrap_or(n).trim();
        let _ = writeln!(out, "- {n}");
    }
    out.push('\n');
    out
}

/// The curve points without an error estimate (NaN `pe_error`: the finer
/// resolution did not find the event within a march of it), per kind,
/// orbit and class, with their count and Pe range; empty when there are
/// none.
fn unconfirmed(curves: &[CurveRow]) -> String {
    let mut groups: BTreeMap<(&str, &str, &str), (usize, f64, f64)> = BTreeMap::new();
    for r in curves.iter().filter(|r| !r.pe_error.is_finite()) {
        let class = match r.class {
            Symmetry::Symmetric => "symmetric",
            Symmetry::Antisymmetric => "antisymmetric",
        };
        let g =
            groups
                .entry((r.kind, r.orbit, class))
                .or_insert((0, f64::INFINITY, f64::NEG_INFINITY));
        *g = (g.0 + 1, g.1.min(r.pe), g.2.max(r.pe));
    }
    if groups.is_empty() {
        return String::new();
    }
    let mut out = String::from(
        "\n**Points the finer resolution does not confirm.** Each point is followed \
         from its own orbit to `N + 16` nodes and `dt / 2` at its γ; these were not \
         found there within a march of the point, so their Pe is not resolved at the \
         curves' resolution and they carry no error estimate (and explain no edge). \
         Where an unconfirmed crossing went under refinement, for the symmetric \
         orbit's symmetric-class period doubling through N 32, 48 and 64: \
         `docs/curves.md`.\n\n",
    );
    for ((kind, orbit, class), (n, lo, hi)) in groups {
        let _ = writeln!(
            out,
            "- {kind} of the {orbit} orbit ({class} multiplier): {n} points, Pe {lo:.3} … {hi:.3}"
        );
    }
    out.push('\n');
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::figs::curves::points::curve_frame;
    use crate::figs::fig3::{rows_frame, CellResult, Class};

    fn cell(pe: f64, class: Class) -> CellResult {
        CellResult {
            gamma_kg_s: 1e-5,
            pe,
            beyond_paper: false,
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
        }
    }

    #[test]
    fn without_curves_the_section_is_a_note() {
        let dir = tempfile::tempdir().unwrap();
        let mut out = String::new();
        section(&mut out, dir.path()).unwrap();
        assert!(out.starts_with(HEADING), "{out}");
        assert!(out.contains("cargo xtask curves"), "{out}");
        assert!(!out.contains("| γ (kg/s)"), "{out}");
    }

    #[test]
    fn with_curves_and_cells_the_section_has_the_table_and_figures() {
        let dir = tempfile::tempdir().unwrap();
        let root = dir.path();
        let cells = vec![cell(5.5, Class::Hss), cell(6.0, Class::NonMoving)];
        crate::io::write_parquet_atomic(&root.join(CELLS), &mut rows_frame(&cells).unwrap(), &[])
            .unwrap();
        let hopf = CurveRow {
            maximum: None,
            seed: None,
            kind: "hopf",
            orbit: "symmetric",
            gamma_kg_s: 1e-5,
            pe: 5.705,
            period_s: 27.0,
            multiplier_modulus: f64::NAN,
            multiplier_argument_rad: f64::NAN,
            pe_error: 5e-10,
            n: 32,
            dt_s: 0.05,
            class: Symmetry::Symmetric,
        };
        crate::io::write_parquet_atomic(
            &root.join(CURVES),
            &mut curve_frame(&[hopf]).unwrap(),
            &[],
        )
        .unwrap();
        let mut out = String::new();
        section(&mut out, root).unwrap();
        assert!(out.contains("figures/curves_over_fig3.png"), "{out}");
        assert!(!out.contains("figures/curves_over_attractors.png"), "{out}");
        assert!(
            out.contains("Edges: 1 (1 explained, 0 unexplained)"),
            "{out}"
        );
        assert!(
            out.contains("| 1e-5 | 5.5 → 6 | HSS → non-moving | hopf (symmetric)"),
            "{out}"
        );
    }

    #[test]
    fn codimension_two_notes_are_listed_without_their_prefix() {
        assert_eq!(codimension_two(&serde_json::json!({})), "");
        assert_eq!(
            codimension_two(&serde_json::json!({"codimension_two": []})),
            ""
        );
        let md = codimension_two(&serde_json::json!({"codimension_two": [
            format!("{CODIM2_NOTE} the torus curve ends at γ 1")
        ]}));
        assert!(md.contains("\n- the torus curve ends at γ 1\n"), "{md}");
    }

    #[test]
    fn unconfirmed_points_are_listed_per_kind_and_class() {
        let row = |pe: f64, err: f64| CurveRow {
            maximum: None,
            seed: None,
            kind: "period_doubling",
            orbit: "symmetric",
            gamma_kg_s: 1e-5,
            pe,
            period_s: 27.0,
            multiplier_modulus: 1.0,
            multiplier_argument_rad: std::f64::consts::PI,
            pe_error: err,
            n: 32,
            dt_s: 0.05,
            class: Symmetry::Symmetric,
        };
        assert_eq!(unconfirmed(&[row(7.39, 2.6e-5)]), "");
        let md = unconfirmed(&[
            row(9.1663, f64::NAN),
            row(8.9097, f64::NAN),
            row(7.39, 2.6e-5),
        ]);
        assert!(
            md.contains("- period_doubling of the symmetric orbit (symmetric multiplier): 2 points, Pe 8.910 … 9.166"),
            "{md}"
        );
    }

    #[test]
    fn a_broken_curves_file_is_an_error_naming_it() {
        let dir = tempfile::tempdir().unwrap();
        let root = dir.path();
        std::fs::create_dir_all(root.join("curves")).unwrap();
        std::fs::create_dir_all(root.join("fig3")).unwrap();
        std::fs::write(root.join(CURVES), b"not parquet").unwrap();
        std::fs::write(root.join(CELLS), b"not parquet").unwrap();
        let mut out = String::new();
        let e = section(&mut out, root).unwrap_err().to_string();
        assert!(e.contains("curves.parquet"), "{e}");
    }
}
