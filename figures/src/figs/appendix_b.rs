//! Appendix B (Fig. 6): the regulator `c` of Fig. 1's saturated
//! antisymmetric oscillation in the body reference frame (top, over `x`) and
//! in the lab frame (bottom, over `X = x + u(x, t)`), same time window: the
//! last [`WINDOW_S`] seconds of Fig. 1's run (scene `fig1.toml`, from the
//! cache; snapshots every 2 s on 64 points).
//!
//! Lab frame: for each snapshot every material segment `[x_{j-1}, x_j]` is
//! placed at `[X_{j-1}, X_j]`, `X_j = x_j + u(x_j, t)`, and `c` is linearly
//! interpolated along it onto a uniform lab grid of [`LAB_POINTS`] points
//! spanning the whole window's lab extent; points no segment covers are NaN
//! (drawn grey).
//!
//! **The map is not one-to-one.** In the saturated oscillation `X(x)` folds
//! near the boundaries (`ΔX/Δx < 0`, key `min_dX_dx`; `folded_fraction` of
//! the snapshots). This is forced by the model, not by the numerics: the
//! no-net-motion identity gives `∫ U dx = 0`, hence `∫ u dx = 0`, and with
//! `u(0) = u(L) = u_0` (constant length) a monotone `X` (`u' > -1`) needs
//! `∫ u dx ≥ 2 (u_0 L/2 - L²/8)`, i.e. `u_0 ≤ L/4 = 31 µm`; the paper's
//! (and our) `u_max ≈ 42 µm` exceeds it. Where segments overlap, the one of
//! larger `x` is drawn on top.
//!
//! Key numbers:
//! - `period_s`: mean period of `c(0, t)` over the window;
//! - `lab_extent_um`: width of the lab region the droplet sweeps;
//! - `min_dX_dx`: smallest discrete `ΔX / Δx` over the window (> 0 would
//!   mean the map to the lab frame is one-to-one);
//! - `folded_fraction`: fraction of the window's snapshots where it is not;
//! - `moves_towards_high_c_fraction`: fraction of the samples of Fig. 1's
//!   saturated window (last 2000 s) at which the droplet velocity `U(0, t)`
//!   has the sign of `c(L, t) - c(0, t)` (the paper: it moves towards the
//!   boundary where `c` is high, i.e. a fraction near 1).

use super::cache::RunData;
use super::common::*;
use super::fig1;
use crate::plot::{save_png_svg, Colormap, Figure, HeatmapPanel, TimeAxis, DEFAULT_SIZE};
use polars::prelude::*;
use solver::diagnostics::period;
use std::collections::BTreeMap;

/// Figure id.
pub const ID: &str = "appendix_b";

/// Length of the shown window at the end of the run (s): about four periods.
pub const WINDOW_S: f64 = 400.0;

/// Points of the uniform lab-frame grid.
pub const LAB_POINTS: usize = 240;

/// The lab-frame field: grid and `c` (row-major over time, NaN outside).
pub struct LabFrame {
    /// Snapshot times (s).
    pub t_s: Vec<f64>,
    /// Uniform lab positions (µm).
    pub lab_x_um: Vec<f64>,
    /// `c` at `(t_i, X_j)`, `t_s.len() * lab_x_um.len()` values.
    pub c: Vec<f64>,
    /// Smallest `ΔX / Δx` seen.
    pub min_dx: f64,
    /// Fraction of snapshots where `X(x)` is not increasing (the map folds).
    pub folded_fraction: f64,
}

/// Map the snapshots with `t >= t_a` to the lab frame.
pub fn lab_frame(run: &RunData, t_a: f64) -> Result<LabFrame, FigError> {
    let x = &run.field_x_um;
    let sel: Vec<_> = run.fields.iter().filter(|f| f.t_s >= t_a).collect();
    if sel.is_empty() || x.len() < 2 {
        return Err(FigError::Other("appendix_b: no field snapshots".into()));
    }
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    let mut min_dx = f64::INFINITY;
    let mut folded = 0usize;
    for f in &sel {
        let xs: Vec<f64> = x.iter().zip(&f.u_um).map(|(a, b)| a + b).collect();
        let mut snap_min = f64::INFINITY;
        for j in 1..xs.len() {
            lo = lo.min(xs[j].min(xs[j - 1]));
            hi = hi.max(xs[j].max(xs[j - 1]));
            snap_min = snap_min.min((xs[j] - xs[j - 1]) / (x[j] - x[j - 1]));
        }
        if snap_min <= 0.0 {
            folded += 1;
        }
        min_dx = min_dx.min(snap_min);
    }
    if hi.partial_cmp(&lo) != Some(std::cmp::Ordering::Greater) {
        return Err(FigError::Other("appendix_b: empty lab extent".into()));
    }
    let lab: Vec<f64> = (0..LAB_POINTS)
        .map(|k| lo + (hi - lo) * k as f64 / (LAB_POINTS - 1) as f64)
        .collect();
    let dl = (hi - lo) / (LAB_POINTS - 1) as f64;
    let mut c = Vec::with_capacity(sel.len() * LAB_POINTS);
    for f in &sel {
        let xs: Vec<f64> = x.iter().zip(&f.u_um).map(|(a, b)| a + b).collect();
        let mut row = vec![f64::NAN; LAB_POINTS];
        // Paint each material segment [x_{j-1}, x_j] at its lab position, in
        // the order of x (where the map folds, the larger x is on top).
        for j in 1..xs.len() {
            let (xa, xb, ca, cb) = (xs[j - 1], xs[j], f.c[j - 1], f.c[j]);
            let (l0, l1) = (xa.min(xb), xa.max(xb));
            let k0 = ((l0 - lo) / dl).ceil().max(0.0) as usize;
            let k1 = (((l1 - lo) / dl).floor() as usize).min(LAB_POINTS - 1);
            for k in k0..=k1 {
                let xl = lab[k];
                let s = if xb != xa {
                    ((xl - xa) / (xb - xa)).clamp(0.0, 1.0)
                } else {
                    0.0
                };
                row[k] = ca + s * (cb - ca);
            }
        }
        c.extend(row);
    }
    Ok(LabFrame {
        t_s: sel.iter().map(|f| f.t_s).collect(),
        lab_x_um: lab,
        c,
        min_dx,
        folded_fraction: folded as f64 / sel.len() as f64,
    })
}

/// Key numbers (see the module docs).
pub fn key_numbers(run: &RunData, lab: &LabFrame) -> Result<BTreeMap<String, f64>, FigError> {
    let t = run.t();
    let cl = run.col(|o| o.c_left);
    let t_end = *t.last().unwrap_or(&0.0);
    let mut n = BTreeMap::new();
    n.insert(
        "period_s".into(),
        period(&t, &cl, t_end - WINDOW_S, t_end)
            .ok_or_else(|| FigError::Other("appendix_b: no period".into()))?,
    );
    n.insert(
        "lab_extent_um".into(),
        lab.lab_x_um[lab.lab_x_um.len() - 1] - lab.lab_x_um[0],
    );
    n.insert("min_dX_dx".into(), lab.min_dx);
    n.insert("folded_fraction".into(), lab.folded_fraction);
    let wa = t_end - fig1::SATURATED_WINDOW_S;
    let (mut agree, mut total) = (0usize, 0usize);
    for o in run.series.iter().filter(|o| o.t_s >= wa) {
        total += 1;
        if o.boundary_velocity_um_s * (o.c_right - o.c_left) > 0.0 {
            agree += 1;
        }
    }
    n.insert(
        "moves_towards_high_c_fraction".into(),
        agree as f64 / total.max(1) as f64,
    );
    Ok(n)
}

/// The lab-frame field as a long frame (schema in `data/README.md`).
pub fn frame(lab: &LabFrame) -> Result<DataFrame, FigError> {
    let m = lab.lab_x_um.len();
    let t: Vec<f64> = (0..lab.c.len()).map(|k| lab.t_s[k / m]).collect();
    let x: Vec<f64> = (0..lab.c.len()).map(|k| lab.lab_x_um[k % m]).collect();
    Ok(DataFrame::new_infer_height(vec![
        Column::new("t_s".into(), t),
        Column::new("lab_x_um".into(), x),
        Column::new("c".into(), lab.c.clone()),
    ])?)
}

/// Draw body frame above lab frame.
pub fn plot(
    run: &RunData,
    lab: &LabFrame,
    t_a: f64,
    stem: &std::path::Path,
) -> Result<(), FigError> {
    let sel: Vec<_> = run.fields.iter().filter(|f| f.t_s >= t_a).collect();
    let zb: Vec<f64> = sel.iter().flat_map(|f| f.c.iter().copied()).collect();
    let (lo, hi) = zb
        .iter()
        .chain(lab.c.iter().filter(|v| v.is_finite()))
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        });
    let mut top = HeatmapPanel::new(
        lab.t_s.clone(),
        run.field_x_um.clone(),
        zb,
        "time t (s)",
        "body-frame position x (µm)",
        "regulator c",
    )
    .title("Body reference frame: c(x, t)")
    .colormap(Colormap::Viridis)
    .z_range(lo, hi);
    top.time_axis = TimeAxis::Horizontal;
    top.max_cells = Some((sel.len(), run.field_x_um.len()));
    let mut bottom = HeatmapPanel::new(
        lab.t_s.clone(),
        lab.lab_x_um.clone(),
        lab.c.clone(),
        "time t (s)",
        "lab position X = x + u(x, t) (µm)",
        "regulator c",
    )
    .title("Lab frame: c(X, t), X = x + u (grey: outside; where X(x) folds, larger x on top)")
    .colormap(Colormap::Viridis)
    .z_range(lo, hi);
    bottom.max_cells = Some((lab.t_s.len(), lab.lab_x_um.len()));
    let fig = Figure::new()
        .title("Appendix B: Pe = 6, γ = 1e-5 kg/s, saturated antisymmetric oscillation")
        .panel(top, 1.0)
        .panel(bottom, 1.4);
    save_png_svg(stem, DEFAULT_SIZE, &fig).map_err(|e| FigError::Plot(e.to_string()))?;
    Ok(())
}

/// The target: Fig. 1's run from the cache → lab frame, data, plot, summary.
pub fn build(ctx: &Ctx) -> Result<Outcome, FigError> {
    let scene = load_scene(fig1::ID)?;
    let run = ctx.cache.run(&scene, ctx.force)?;
    let t_end = run.data.field_t().last().copied().unwrap_or(0.0);
    let t_a = t_end - WINDOW_S;
    let lab = lab_frame(&run.data, t_a)?;
    let numbers = key_numbers(&run.data, &lab)?;
    let dir = data_dir(ID);
    let pq = dir.join("lab_frame.parquet");
    write_frame(&pq, &mut frame(&lab)?, &scene, ID)?;
    let stem = figure_dir().join(ID);
    plot(&run.data, &lab, t_a, &stem)?;
    fig1::finish_from_run(
        numbers,
        (run.key, run.hit),
        &dir,
        pq,
        &stem,
        "window_s",
        [t_a, t_end],
    )
}
