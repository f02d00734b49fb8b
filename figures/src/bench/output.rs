//! The bench's files: `work_precision.parquet` (one row per window and
//! setting; schema in `data/README.md`) and the work-precision plot.

use super::windows::Row;
use crate::error::FigError;
use crate::io::write_parquet_atomic;
use crate::plot::{save_png_svg, GridFigure, LegendEntry, LinePanel, LineStyle, Series, PALETTE};
use polars::prelude::{Column, DataFrame};
use std::path::Path;

/// The windows in plot order (two by two).
const WINDOWS: [&str; 4] = ["symmetric", "antisymmetric", "irregular", "paper_window"];

/// Colour of the line-style entries of the legend (black: no scheme has it).
const GREY: plotters::style::RGBColor = plotters::style::RGBColor(0, 0, 0);

/// Write `work_precision.parquet` into `data_dir` and the plot to `plot_stem`
/// (`.png` and `.svg`).
pub(super) fn write_outputs(
    data_dir: &Path,
    plot_stem: &Path,
    rows: &[Row],
    quick: bool,
) -> Result<(), FigError> {
    let s = |f: &dyn Fn(&Row) -> String| rows.iter().map(f).collect::<Vec<String>>();
    let fl = |f: &dyn Fn(&Row) -> f64| rows.iter().map(f).collect::<Vec<f64>>();
    let u = |f: &dyn Fn(&Row) -> u64| rows.iter().map(f).collect::<Vec<u64>>();
    let mut df = DataFrame::new_infer_height(vec![
        Column::new("window".into(), s(&|r| r.window.clone())),
        Column::new("scheme".into(), s(&|r| r.s.scheme.to_string())),
        Column::new("n".into(), u(&|r| r.s.n as u64)),
        Column::new("dt_s".into(), fl(&|r| r.s.dt_s)),
        Column::new("rtol".into(), fl(&|r| r.s.rtol.unwrap_or(f64::NAN))),
        Column::new("mean_dt_s".into(), fl(&|r| r.o_stats.dt_s)),
        Column::new("steps".into(), u(&|r| r.o_stats.steps)),
        Column::new("rhs_evals".into(), u(&|r| r.o_stats.rhs_evals)),
        Column::new("rejected_steps".into(), u(&|r| r.o_stats.rejected_steps)),
        Column::new("wall_s".into(), fl(&|r| r.wall_s)),
        Column::new("setup_s".into(), fl(&|r| r.o_stats.setup_s)),
        Column::new("repeats".into(), u(&|r| r.repeats as u64)),
        Column::new("err_c".into(), fl(&|r| r.err_c)),
        Column::new("err_u_rel".into(), fl(&|r| r.err_u)),
        Column::new("err_pos_rel".into(), fl(&|r| r.err_pos)),
        Column::new("err_period_rel".into(), fl(&|r| r.err_period)),
        Column::new("error".into(), fl(&|r| r.error())),
    ])?;
    let meta = vec![
        ("porodrop.figure".to_string(), "bench".to_string()),
        ("porodrop.quick".to_string(), quick.to_string()),
        (
            "porodrop.git_commit".to_string(),
            crate::figs::common::git_commit(),
        ),
    ];
    write_parquet_atomic(&data_dir.join("work_precision.parquet"), &mut df, &meta)?;
    plot(plot_stem, rows)
}

/// Error against wall time, one panel per window in a 2 × 2 grid, one legend
/// for all: scheme by colour; the smaller N of a scheme solid with markers,
/// the larger dashed; a setting run at a single step (the paper scheme) as
/// dots.
fn plot(stem: &Path, rows: &[Row]) -> Result<(), FigError> {
    let mut schemes: Vec<&str> = rows.iter().map(|r| r.s.scheme).collect();
    schemes.sort();
    schemes.dedup();
    let mut all_n: Vec<usize> = rows
        .iter()
        .filter(|r| r.s.scheme != "paper")
        .map(|r| r.s.n)
        .collect();
    all_n.sort();
    all_n.dedup();
    let mut fig = GridFigure::new(2).title("Work–precision: error against wall time per window");
    for w in WINDOWS {
        let mut panel = LinePanel::new("wall time (s)", "error (max-norm, relative)")
            .title(w)
            .log_log();
        for (k, sc) in schemes.iter().enumerate() {
            // The resolutions this scheme ran at in this window, smallest first.
            let mut ns: Vec<usize> = rows
                .iter()
                .filter(|r| r.window == w && r.s.scheme == *sc)
                .map(|r| r.s.n)
                .collect();
            ns.sort();
            ns.dedup();
            for (j, &n) in ns.iter().enumerate() {
                let mut pts: Vec<(f64, f64)> = rows
                    .iter()
                    .filter(|r| r.window == w && r.s.scheme == *sc && r.s.n == n)
                    .map(|r| (r.wall_s, r.error().max(1e-16)))
                    .collect();
                pts.sort_by(|a, b| a.0.total_cmp(&b.0));
                let style = if pts.len() == 1 {
                    LineStyle::Markers
                } else if j == 0 {
                    LineStyle::LineMarkers
                } else {
                    LineStyle::Dashed
                };
                panel = panel.with(
                    Series::new(
                        "",
                        pts.iter().map(|p| p.0).collect(),
                        pts.iter().map(|p| p.1).collect(),
                    )
                    .color(PALETTE[k % PALETTE.len()])
                    .style(style),
                );
            }
        }
        fig = fig.panel(panel);
    }
    for (k, sc) in schemes.iter().enumerate() {
        let style = if *sc == "paper" {
            LineStyle::Markers
        } else {
            LineStyle::LineMarkers
        };
        fig = fig.entry(LegendEntry::new(*sc, PALETTE[k % PALETTE.len()], style));
    }
    if let (Some(lo), Some(hi)) = (all_n.first(), all_n.last()) {
        fig = fig.entry(LegendEntry::new(
            format!("N {lo}"),
            GREY,
            LineStyle::LineMarkers,
        ));
        if hi > lo {
            fig = fig.entry(LegendEntry::new(format!("N {hi}"), GREY, LineStyle::Dashed));
        }
        fig = fig.entry(LegendEntry::new("single setting", GREY, LineStyle::Markers));
    }
    save_png_svg(stem, (1800, 1500), &fig).map_err(|e| FigError::Plot(e.to_string()))?;
    Ok(())
}
