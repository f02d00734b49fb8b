//! Fig. 5 (top): the gel velocity `U(x, t)` in the body frame as a
//! space-time plot, from Fig. 1's run (scene `figures/scenes/fig1.toml`,
//! read from the cache) in its saturated antisymmetric regime.
//!
//! Windows: the numbers use Fig. 1's saturated window (the last 2000 s); the
//! plot shows its last [`PLOT_WINDOW_S`] seconds. Field snapshots every
//! `record.field_sample_s` (2 s) on a uniform grid of 64 points.
//!
//! Key numbers:
//! - `gel_velocity_period_s`: mean period of `U(0, t)` at the fixed body
//!   position `x = 0` (interpolated upward crossings of its window mean);
//!   `gel_velocity_period_quarter_s` the same at `x ≈ L/4`, where `U` has
//!   strong harmonics and crosses its mean several times per cycle (so that
//!   number is not the oscillation period; it is kept to show it);
//! - `gel_velocity_period_centre_s`: the same at `L/2`;
//! - `centre_to_boundary_rms_ratio`: RMS of `U(L/2, t)` over the mean of the
//!   RMS of `U(0, t)` and `U(L, t)` (the paper: the centre is weaker, < 1);
//! - `centre_boundary_correlation`: Pearson correlation of `U(L/2, t)` with
//!   `(U(0, t) + U(L, t)) / 2` (the paper: opposite, < 0);
//! - `mean_gel_velocity_um_s`: the space-time mean of `U` over the window;
//! - `net_velocity_um_s`: drift of the position: the difference of the mean
//!   of `X(0, t)` over the last and the first full period of the window,
//!   divided by the time between them (the paper: no net motion, 0).

use super::cache::RunData;
use super::common::*;
use super::fig1;
use crate::plot::{save_png_svg, Colormap, Figure, HeatmapPanel, DEFAULT_SIZE};
use polars::prelude::*;
use solver::diagnostics::{period, upward_crossings};
use std::collections::BTreeMap;

/// Figure id.
pub const ID: &str = "fig5";

/// Length of the plotted window at the end of the run (s).
pub const PLOT_WINDOW_S: f64 = 500.0;

fn rms(v: &[f64]) -> f64 {
    (v.iter().map(|x| x * x).sum::<f64>() / v.len().max(1) as f64).sqrt()
}

fn pearson(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len().min(b.len()) as f64;
    let (ma, mb) = (a.iter().sum::<f64>() / n, b.iter().sum::<f64>() / n);
    let (mut sab, mut saa, mut sbb) = (0.0, 0.0, 0.0);
    for (x, y) in a.iter().zip(b) {
        sab += (x - ma) * (y - mb);
        saa += (x - ma) * (x - ma);
        sbb += (y - mb) * (y - mb);
    }
    sab / (saa * sbb).sqrt()
}

/// The key numbers of Fig. 5 from Fig. 1's run.
pub fn key_numbers(run: &RunData) -> Result<BTreeMap<String, f64>, FigError> {
    let m = run.field_x_um.len();
    if m < 3 || run.fields.is_empty() {
        return Err(FigError::Other("fig5: the run recorded no fields".into()));
    }
    let ft = run.field_t();
    let t_end = *ft.last().unwrap_or(&0.0);
    let (wa, wb) = (t_end - fig1::SATURATED_WINDOW_S, t_end);
    let r = index_window(&ft, wa, wb);
    let tw = &ft[r.clone()];
    let at = |j: usize| -> Vec<f64> {
        run.fields[r.clone()]
            .iter()
            .map(|f| f.gel_velocity_um_s[j])
            .collect()
    };
    let l = run.scene.params.length_um;
    let nearest = |x: f64| {
        (0..m)
            .min_by(|&a, &b| {
                (run.field_x_um[a] - x)
                    .abs()
                    .total_cmp(&(run.field_x_um[b] - x).abs())
            })
            .unwrap_or(0)
    };
    let (uq, uc, u0, ul) = (
        at(nearest(0.25 * l)),
        at(nearest(0.5 * l)),
        at(0),
        at(m - 1),
    );
    let missing = |w: &str| FigError::Other(format!("fig5: could not measure {w}"));
    let mut n = BTreeMap::new();
    n.insert(
        "gel_velocity_period_s".into(),
        period(tw, &u0, wa, wb).ok_or_else(|| missing("the period at x = 0"))?,
    );
    n.insert(
        "gel_velocity_period_quarter_s".into(),
        period(tw, &uq, wa, wb).ok_or_else(|| missing("the period at L/4"))?,
    );
    n.insert(
        "gel_velocity_period_centre_s".into(),
        period(tw, &uc, wa, wb).ok_or_else(|| missing("the period at L/2"))?,
    );
    n.insert(
        "centre_to_boundary_rms_ratio".into(),
        rms(&uc) / (0.5 * (rms(&u0) + rms(&ul))),
    );
    let ub: Vec<f64> = u0.iter().zip(&ul).map(|(a, b)| 0.5 * (a + b)).collect();
    n.insert("centre_boundary_correlation".into(), pearson(&uc, &ub));
    let all: Vec<f64> = run.fields[r.clone()]
        .iter()
        .flat_map(|f| f.gel_velocity_um_s.iter().copied())
        .collect();
    n.insert(
        "mean_gel_velocity_um_s".into(),
        all.iter().sum::<f64>() / all.len().max(1) as f64,
    );
    n.insert(
        "max_abs_gel_velocity_um_s".into(),
        all.iter().fold(0.0f64, |a, v| a.max(v.abs())),
    );
    // Net drift of the position between the first and last full period.
    let t = run.t();
    let x = run.col(|o| o.position_um);
    let (twx, xw) = solver::diagnostics::window(&t, &x, wa, wb);
    let mean = xw.iter().sum::<f64>() / xw.len().max(1) as f64;
    let cr = upward_crossings(&twx, &xw, mean);
    if cr.len() < 4 {
        return Err(missing("the net drift"));
    }
    let cycle_mean = |a: f64, b: f64| {
        let (_, y) = solver::diagnostics::window(&twx, &xw, a, b);
        y.iter().sum::<f64>() / y.len().max(1) as f64
    };
    let k = cr.len();
    let first = cycle_mean(cr[0], cr[1]);
    let last = cycle_mean(cr[k - 2], cr[k - 1]);
    n.insert(
        "net_velocity_um_s".into(),
        (last - first) / (cr[k - 2] - cr[0]),
    );
    Ok(n)
}

/// `U(x, t)` of the plotted window as a long frame (schema in `data/README.md`).
pub fn frame(run: &RunData, t_a: f64) -> Result<DataFrame, FigError> {
    let (mut t, mut x, mut u) = (vec![], vec![], vec![]);
    for f in run.fields.iter().filter(|f| f.t_s >= t_a) {
        for (j, v) in f.gel_velocity_um_s.iter().enumerate() {
            t.push(f.t_s);
            x.push(run.field_x_um[j]);
            u.push(*v);
        }
    }
    Ok(DataFrame::new_infer_height(vec![
        Column::new("t_s".into(), t),
        Column::new("x_um".into(), x),
        Column::new("gel_velocity_um_s".into(), u),
    ])?)
}

/// Draw the space-time plot of `U` over `[t_a, end]`.
pub fn plot(run: &RunData, t_a: f64, stem: &std::path::Path) -> Result<(), FigError> {
    let sel: Vec<&solver::record::FieldSnapshot> =
        run.fields.iter().filter(|f| f.t_s >= t_a).collect();
    let t: Vec<f64> = sel.iter().map(|f| f.t_s).collect();
    let z: Vec<f64> = sel
        .iter()
        .flat_map(|f| f.gel_velocity_um_s.iter().copied())
        .collect();
    let zmax = z.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    let mut p = HeatmapPanel::new(
        t,
        run.field_x_um.clone(),
        z,
        "time t (s)",
        "body-frame position x (µm)",
        "gel velocity U (µm/s)",
    )
    .title("Gel velocity U(x, t) = ∂t u, body reference frame (saturated regime)")
    .colormap(Colormap::Diverging)
    .z_range(-zmax, zmax);
    p.max_cells = Some((sel.len(), run.field_x_um.len()));
    let fig = Figure::new()
        .title("Fig. 5: Pe = 6, γ = 1e-5 kg/s (Fig. 1's run)")
        .panel(p, 1.0);
    save_png_svg(stem, (DEFAULT_SIZE.0, 650), &fig).map_err(|e| FigError::Plot(e.to_string()))?;
    Ok(())
}

/// The target: Fig. 1's run from the cache → data, plot, summary.
pub fn build(ctx: &Ctx) -> Result<Outcome, FigError> {
    let scene = load_scene(fig1::ID)?;
    let run = ctx.cache.run(&scene, ctx.force)?;
    let numbers = key_numbers(&run.data)?;
    let t_end = run.data.field_t().last().copied().unwrap_or(0.0);
    let t_a = t_end - PLOT_WINDOW_S;
    let dir = data_dir(ID);
    let pq = dir.join("gel_velocity.parquet");
    write_frame(&pq, &mut frame(&run.data, t_a)?, &scene, ID)?;
    let stem = figure_dir().join(ID);
    plot(&run.data, t_a, &stem)?;
    fig1::finish_from_run(
        numbers,
        (run.key, run.hit),
        &dir,
        pq,
        &stem,
        "plot_window_s",
        [t_a, t_end],
    )
}
