//! The sweep section of `cargo xtask bench`: what ensemble stepping
//! (`solver::ensemble`) buys for a Fig. 3 style sweep.
//!
//! - **Throughput against batch size.** Model seconds per wall second per
//!   cell for `B = 1, 2, 4, 8, 16, 32` cells of the Fig. 3 base scene (γ
//!   1e-5, Pe spread over 6 … 9.5, all unstable, none blowing up in the
//!   span) at the sweep's two resolutions (N 48 / dt 0.1 s and N 64 /
//!   dt 0.05 s), against the one-scene driver (`solver::record::simulate`:
//!   mat-vecs and a full `Observables` per sample) on the same cells.
//! - **Cost of one step** by scheme (`ars111`, `ars222`, `ars443`) and `N`:
//!   the one-scene stepper (`solver::scheme::Stepper`, before) and the block
//!   stepper per column at `B = 16` (after).
//! - **Early exit** in the Fig. 3 sweep: read from `data/fig3/timings.json`
//!   (the bench does not run the sweep).
//!
//! Timings are the minimum over repeats on a machine shared with other
//! work; they are ratios' raw material, not absolute promises. Outputs:
//! `<data>/sweep_bench.parquet` (schema in `data/README.md`), the `sweep`
//! block of `<data>/summary.json`, and `<figures>/sweep_bench.{png,svg}`.

use crate::figs::common::{data_dir, FigError};
use crate::figs::fig3;
use crate::io::write_parquet_atomic;
use crate::plot::{
    save_png_svg, Figure, Legend, LinePanel, LineStyle, Series, DEFAULT_SIZE, PALETTE,
};
use polars::prelude::*;
use solver::ensemble::block::BlockModel;
use solver::ensemble::run_batch;
use solver::ensemble::stepper::{block_of, BlockStepper};
use solver::scheme::{imex_tableau, Stepper};
use solver::{Model, Scene};
use std::path::Path;
use std::time::Instant;

/// One measured setting.
#[derive(Debug, Clone)]
struct Row {
    kind: &'static str,
    path: &'static str,
    scheme: &'static str,
    n: usize,
    dt_s: f64,
    batch: usize,
    model_s: f64,
    wall_s: f64,
}

impl Row {
    /// Model seconds per wall second per cell.
    fn rate(&self) -> f64 {
        self.model_s / self.wall_s
    }
    /// Wall time of one step of one cell (µs).
    fn step_us(&self) -> f64 {
        1e6 * self.wall_s / (self.model_s / self.dt_s)
    }
}

/// The sweep's two resolutions: `(N, dt_s)`.
const RESOLUTIONS: [(usize, f64); 2] = [(48, 0.1), (64, 0.05)];
/// Batch sizes measured.
const BATCHES: [usize; 6] = [1, 2, 4, 8, 16, 32];

fn scenes(n: usize, dt: f64, span: f64, b: usize) -> Result<Vec<Scene>, FigError> {
    let cfg = fig3::Config::load()?;
    Ok((0..b)
        .map(|k| {
            let mut s = cfg.cell_scene(1e-5, 6.0 + 3.5 * k as f64 / b.max(2) as f64);
            s.params.n = n;
            s.run.dt_s = dt;
            s.run.t_end_s = span;
            s
        })
        .collect())
}

fn min_wall(repeats: usize, mut f: impl FnMut() -> Result<(), FigError>) -> Result<f64, FigError> {
    let mut best = f64::INFINITY;
    for _ in 0..repeats {
        let t = Instant::now();
        f()?;
        best = best.min(t.elapsed().as_secs_f64());
    }
    Ok(best)
}

fn throughput(quick: bool) -> Result<Vec<Row>, FigError> {
    let span = if quick { 20.0 } else { 100.0 };
    let repeats = if quick { 1 } else { 3 };
    let mut rows = Vec::new();
    for (n, dt) in RESOLUTIONS {
        let one = scenes(n, dt, span, 1)?;
        let wall = min_wall(repeats, || {
            solver::record::simulate(&one[0])?;
            Ok(())
        })?;
        rows.push(Row {
            kind: "throughput",
            path: "single",
            scheme: "ars443",
            n,
            dt_s: dt,
            batch: 1,
            model_s: span,
            wall_s: wall,
        });
        for b in BATCHES {
            let sc = scenes(n, dt, span, b)?;
            let wall = min_wall(repeats, || {
                for r in run_batch(&sc, None)? {
                    r?;
                }
                Ok(())
            })?;
            rows.push(Row {
                kind: "throughput",
                path: "ensemble",
                scheme: "ars443",
                n,
                dt_s: dt,
                batch: b,
                model_s: span,
                wall_s: wall / b as f64,
            });
        }
    }
    Ok(rows)
}

fn step_cost(quick: bool) -> Result<Vec<Row>, FigError> {
    let steps = if quick { 200 } else { 1000 };
    let b = 16;
    let mut rows = Vec::new();
    for scheme in ["ars111", "ars222", "ars443"] {
        for (n, dt) in RESOLUTIONS {
            let sc = scenes(n, dt, 1.0, b)?;
            let model = Model::new(sc[0].params.clone())?;
            let init = sc[0].initial.state(&model);
            let wall = min_wall(3, || {
                let mut st = Stepper::new(scheme, &model, dt)?;
                let mut s = init.clone();
                for _ in 0..steps {
                    st.step(&model, &mut s, dt)?;
                }
                Ok(())
            })?;
            let mut row = Row {
                kind: "step",
                path: "single",
                scheme,
                n,
                dt_s: dt,
                batch: 1,
                model_s: steps as f64 * dt,
                wall_s: wall,
            };
            rows.push(row.clone());
            let tab = imex_tableau(scheme).expect("registered")?;
            let pes: Vec<f64> = sc.iter().map(|s| s.params.pe).collect();
            let ops = BlockModel::new(&model, &pes);
            let wall = min_wall(3, || {
                let mut st = BlockStepper::new(&model, tab.clone(), dt, b)?;
                let mut u = block_of(&init.u_um, b);
                let mut c = block_of(&init.c, b);
                let mut failed = vec![None; b];
                for k in 0..steps {
                    st.step(&ops, &mut u, &mut c, &mut failed, k as f64 * dt);
                }
                Ok(())
            })?;
            row.path = "ensemble";
            row.batch = b;
            row.wall_s = wall / b as f64;
            rows.push(row);
        }
    }
    Ok(rows)
}

/// The early-exit numbers of the last Fig. 3 sweep, if it ran.
fn early_exit_of_fig3() -> serde_json::Value {
    let p = data_dir(fig3::ID).join("timings.json");
    match std::fs::read_to_string(&p)
        .ok()
        .and_then(|t| serde_json::from_str::<serde_json::Value>(&t).ok())
    {
        Some(v) if v.get("early_exit").is_some() => v["early_exit"].clone(),
        _ => serde_json::json!(format!(
            "not available: {} has no early_exit block (run `cargo xtask fig3`)",
            p.display()
        )),
    }
}

/// Run the sweep section; write its Parquet and plot; return its summary block.
pub fn run(quick: bool, data: &Path, figs: &Path) -> Result<serde_json::Value, FigError> {
    let mut rows = throughput(quick)?;
    rows.extend(step_cost(quick)?);
    let col_s = |f: &dyn Fn(&Row) -> String| rows.iter().map(f).collect::<Vec<String>>();
    let col_f = |f: &dyn Fn(&Row) -> f64| rows.iter().map(f).collect::<Vec<f64>>();
    let col_u = |f: &dyn Fn(&Row) -> u32| rows.iter().map(f).collect::<Vec<u32>>();
    let mut df = DataFrame::new_infer_height(vec![
        Column::new("kind".into(), col_s(&|r| r.kind.to_string())),
        Column::new("path".into(), col_s(&|r| r.path.to_string())),
        Column::new("scheme".into(), col_s(&|r| r.scheme.to_string())),
        Column::new("n".into(), col_u(&|r| r.n as u32)),
        Column::new("dt_s".into(), col_f(&|r| r.dt_s)),
        Column::new("batch".into(), col_u(&|r| r.batch as u32)),
        Column::new("model_s".into(), col_f(&|r| r.model_s)),
        Column::new("wall_s_per_cell".into(), col_f(&|r| r.wall_s)),
        Column::new("model_s_per_wall_s_per_cell".into(), col_f(&|r| r.rate())),
        Column::new("step_us_per_cell".into(), col_f(&|r| r.step_us())),
    ])?;
    let meta = vec![
        ("porodrop.figure".to_string(), "bench_sweep".to_string()),
        ("porodrop.quick".to_string(), quick.to_string()),
        (
            "porodrop.git_commit".to_string(),
            crate::figs::common::git_commit(),
        ),
    ];
    write_parquet_atomic(&data.join("sweep_bench.parquet"), &mut df, &meta)?;
    plot(&rows, figs)?;
    let single = |n: usize| {
        rows.iter()
            .find(|r| r.kind == "throughput" && r.path == "single" && r.n == n)
            .map(Row::rate)
    };
    let summary_rows = |kind: &str| {
        rows.iter()
            .filter(|r| r.kind == kind)
            .map(|r| {
                serde_json::json!({
                    "path": r.path, "scheme": r.scheme, "n": r.n, "dt_s": r.dt_s,
                    "batch": r.batch, "model_s_per_wall_s_per_cell": r.rate(),
                    "step_us_per_cell": r.step_us(),
                    "speedup_vs_single": single(r.n).map(|s| r.rate() / s),
                })
            })
            .collect::<Vec<_>>()
    };
    Ok(serde_json::json!({
        "throughput": summary_rows("throughput"),
        "step_cost": summary_rows("step"),
        "fig3_early_exit": early_exit_of_fig3(),
    }))
}

fn plot(rows: &[Row], figs: &Path) -> Result<(), FigError> {
    let mut panel = LinePanel::new("batch size B (cells)", "model s per wall s per cell")
        .title("Ensemble stepping (ars443): throughput per cell")
        .log_log()
        .legend(Legend::OutsideRight);
    for (k, (n, _)) in RESOLUTIONS.iter().enumerate() {
        let pts: Vec<&Row> = rows
            .iter()
            .filter(|r| r.kind == "throughput" && r.path == "ensemble" && r.n == *n)
            .collect();
        panel = panel.with(
            Series::new(
                format!("ensemble, N {n}"),
                pts.iter().map(|r| r.batch as f64).collect(),
                pts.iter().map(|r| r.rate()).collect(),
            )
            .color(PALETTE[k])
            .style(LineStyle::LineMarkers),
        );
        if let Some(s) = rows
            .iter()
            .find(|r| r.kind == "throughput" && r.path == "single" && r.n == *n)
        {
            panel = panel.with(
                Series::new(
                    format!("one scene at a time, N {n}"),
                    BATCHES.iter().map(|&b| b as f64).collect(),
                    BATCHES.iter().map(|_| s.rate()).collect(),
                )
                .color(PALETTE[k])
                .style(LineStyle::Dashed),
            );
        }
    }
    let fig = Figure::new().panel(panel, 1.0);
    save_png_svg(
        &figs.join("sweep_bench"),
        (DEFAULT_SIZE.0 + 300, DEFAULT_SIZE.1),
        &fig,
    )
    .map_err(|e| FigError::Plot(e.to_string()))?;
    Ok(())
}
