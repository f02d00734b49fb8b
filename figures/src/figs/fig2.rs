//! Fig. 2: snapshots of the spatially symmetric (left) and antisymmetric
//! (right) regulator oscillations of Fig. 1's run (the same scene,
//! `figures/scenes/fig1.toml`, so the run comes from the cache).
//!
//! Windows (defined once, here):
//! - symmetric phase: `[500 s, t_tr / 2]` as in Fig. 1 (`t_tr` its
//!   transition time); the snapshots are taken in its last two symmetric
//!   periods: "centre high" = the field snapshot with the largest
//!   `c(L/2) - (c(0) + c(L)) / 2`, "boundaries high" the smallest;
//! - antisymmetric phase: Fig. 1's saturated window (last 2000 s); the
//!   snapshots are taken in its last two antisymmetric periods: "left high"
//!   = the largest `c(0) - c(L)`, "right high" the smallest.
//!
//! Each panel: `c` (blue, left axis), the active tension gradient `∂x T(c)`
//! (red, right axis, in its own unit kg µm⁻² s⁻², not normalised; with
//! `T(c) = T_0 - ξ c / (1 + c)` it is `-ξ ∂x c / (1 + c)²`, the paper's
//! "∂x T ∼ ∂x c / (1 + c)" up to sign and power), and
//! black arrows for the advection velocity `w = v - U` at 11 points, their
//! length proportional to `|w|` on one common scale for all four panels (the
//! longest arrow of the figure is 7.5 % of `L`). Antisymmetric panels add a
//! green arrow for the droplet velocity `U(0, t)`.
//!
//! Key numbers: `symmetric_period_s` (mean period of `c(L/2, t)` over the
//! symmetric window), `antisymmetric_period_s` (of `c(0, t)` over the
//! saturated window), `max_droplet_speed_um_s` (largest `|U(0, t)|` over the
//! saturated window), `symmetric_phase_max_speed_um_s` (largest `|U(0, t)|`
//! over the symmetric window: "no movement occurs"), the snapshot times and
//! the largest `|w|` of each phase's snapshots.

use super::cache::RunData;
use super::common::*;
use super::fig1;
use crate::plot::{save_png_svg, split_title, Drawing, PlotError, Style, FONT};
use plotters::coord::Shift;
use plotters::prelude::*;
use polars::prelude::*;
use solver::diagnostics::{max_abs, period};
use solver::record::FieldSnapshot;
use std::collections::BTreeMap;

/// Figure id.
pub const ID: &str = "fig2";

/// The four snapshots, in panel order (top left, bottom left, top right, bottom right).
pub const PANELS: [&str; 4] = [
    "symmetric_centre_high",
    "symmetric_boundaries_high",
    "antisymmetric_left_high",
    "antisymmetric_right_high",
];

/// Start of the symmetric window (s), as Fig. 1.
pub const SYMMETRIC_FROM_S: f64 = 500.0;

/// Everything Fig. 2 computes.
pub struct Fig2 {
    /// Key numbers.
    pub numbers: BTreeMap<String, f64>,
    /// The four snapshots in [`PANELS`] order.
    pub snapshots: Vec<FieldSnapshot>,
    /// Droplet velocity `U(0, t)` at each snapshot (µm/s).
    pub droplet_velocity_um_s: Vec<f64>,
    /// Field grid (µm).
    pub x_um: Vec<f64>,
}

fn pick(
    run: &RunData,
    t_a: f64,
    t_b: f64,
    score: impl Fn(&FieldSnapshot) -> f64,
) -> Option<(usize, usize)> {
    let idx: Vec<usize> = (0..run.fields.len())
        .filter(|&i| run.fields[i].t_s >= t_a && run.fields[i].t_s <= t_b)
        .collect();
    let best = |sign: f64| {
        idx.iter().copied().max_by(|&a, &b| {
            (sign * score(&run.fields[a])).total_cmp(&(sign * score(&run.fields[b])))
        })
    };
    Some((best(1.0)?, best(-1.0)?))
}

/// Compute Fig. 2 from Fig. 1's run.
pub fn compute(run: &RunData) -> Result<Fig2, FigError> {
    let m = run.field_x_um.len();
    if m < 3 || run.fields.is_empty() {
        return Err(FigError::Other("fig2: the run recorded no fields".into()));
    }
    let f1 = fig1::key_numbers_of(&run.series)?;
    let t = run.t();
    let cc = run.col(|o| o.c_centre);
    let cl = run.col(|o| o.c_left);
    let v = run.col(|o| o.boundary_velocity_um_s);
    let t_end = *t.last().unwrap_or(&0.0);
    let missing = |w: &str| FigError::Other(format!("fig2: could not measure {w}"));
    let sym_end = 0.5 * f1["transition_time_s"];
    let (sa, sb) = (t_end - fig1::SATURATED_WINDOW_S, t_end);
    let ts = period(&t, &cc, SYMMETRIC_FROM_S, sym_end).ok_or_else(|| missing("T_s"))?;
    let tas = period(&t, &cl, sa, sb).ok_or_else(|| missing("T_as"))?;
    let mid = m / 2;
    let (i_ch, i_bh) = pick(run, sym_end - 2.0 * ts, sym_end, |f| {
        f.c[mid] - 0.5 * (f.c[0] + f.c[m - 1])
    })
    .ok_or_else(|| missing("symmetric snapshots"))?;
    let (i_lh, i_rh) = pick(run, sb - 2.0 * tas, sb, |f| f.c[0] - f.c[m - 1])
        .ok_or_else(|| missing("antisymmetric snapshots"))?;
    let snaps: Vec<FieldSnapshot> = [i_ch, i_bh, i_lh, i_rh]
        .iter()
        .map(|&i| run.fields[i].clone())
        .collect();
    let vel: Vec<f64> = snaps.iter().map(|f| f.gel_velocity_um_s[0]).collect();
    let wmax = |a: &FieldSnapshot, b: &FieldSnapshot| {
        a.w_um_s
            .iter()
            .chain(&b.w_um_s)
            .fold(0.0f64, |m, w| m.max(w.abs()))
    };
    let mut n = BTreeMap::new();
    n.insert("symmetric_period_s".to_string(), ts);
    n.insert("antisymmetric_period_s".to_string(), tas);
    n.insert(
        "max_droplet_speed_um_s".to_string(),
        max_abs(&t, &v, sa, sb).ok_or_else(|| missing("the speed"))?,
    );
    n.insert(
        "symmetric_phase_max_speed_um_s".to_string(),
        max_abs(&t, &v, SYMMETRIC_FROM_S, sym_end).ok_or_else(|| missing("the speed"))?,
    );
    n.insert(
        "symmetric_snapshot_max_w_um_s".to_string(),
        wmax(&snaps[0], &snaps[1]),
    );
    n.insert(
        "antisymmetric_snapshot_max_w_um_s".to_string(),
        wmax(&snaps[2], &snaps[3]),
    );
    for (p, s) in PANELS.iter().zip(&snaps) {
        n.insert(format!("t_{p}_s"), s.t_s);
    }
    Ok(Fig2 {
        numbers: n,
        snapshots: snaps,
        droplet_velocity_um_s: vel,
        x_um: run.field_x_um.clone(),
    })
}

/// The snapshots as a long frame (schema in `data/README.md`).
pub fn frame(f: &Fig2) -> Result<DataFrame, FigError> {
    let m = f.x_um.len();
    let mut panel = Vec::new();
    let (mut t, mut x, mut c, mut dt, mut w, mut u) =
        (vec![], vec![], vec![], vec![], vec![], vec![]);
    for (k, s) in f.snapshots.iter().enumerate() {
        for j in 0..m {
            panel.push(PANELS[k]);
            t.push(s.t_s);
            x.push(f.x_um[j]);
            c.push(s.c[j]);
            dt.push(s.tension_gradient[j]);
            w.push(s.w_um_s[j]);
            u.push(f.droplet_velocity_um_s[k]);
        }
    }
    Ok(DataFrame::new_infer_height(vec![
        Column::new("panel".into(), panel),
        Column::new("t_s".into(), t),
        Column::new("x_um".into(), x),
        Column::new("c".into(), c),
        Column::new("tension_gradient_kg_um2_s2".into(), dt),
        Column::new("w_um_s".into(), w),
        Column::new("droplet_velocity_um_s".into(), u),
    ])?)
}

struct Plot<'a> {
    f: &'a Fig2,
}

fn span(v: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = v.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
        (a.min(x), b.max(x))
    });
    let pad = 0.08 * (hi - lo).max(1e-12);
    (lo - pad, hi + pad)
}

impl Drawing for Plot<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError> {
        let st = Style::for_area(root);
        let body = split_title(
            root,
            Some("Fig. 2: snapshots of Fig. 1's run (Pe = 6, γ = 1e-5 kg/s)"),
            &st,
        )?;
        let f = self.f;
        let l = *f.x_um.last().unwrap_or(&1.0);
        let wmax = f
            .snapshots
            .iter()
            .flat_map(|s| s.w_um_s.iter())
            .fold(0.0f64, |m, w| m.max(w.abs()))
            .max(1e-300);
        let cells = body.split_evenly((2, 2));
        // panel order: columns = phase, rows = the two configurations
        let order = [0usize, 2, 1, 3];
        let titles = [
            "symmetric: c high at the centre",
            "symmetric: c high at the boundaries",
            "antisymmetric: c high at the left",
            "antisymmetric: c high at the right",
        ];
        for (cell, &k) in cells.iter().zip(order.iter()) {
            let s = &f.snapshots[k];
            let (c_lo, c_hi) = span(s.c.iter().copied());
            // room below for the arrows
            let c_lo = c_lo - 0.35 * (c_hi - c_lo);
            let dmax = s
                .tension_gradient
                .iter()
                .fold(0.0f64, |m, v| m.max(v.abs()))
                .max(1e-300);
            let caption = format!("{} (t = {:.0} s)", titles[k], s.t_s);
            let mut chart = ChartBuilder::on(cell)
                .caption(caption, (FONT, st.px(21.0)))
                .margin(st.px(10.0))
                .x_label_area_size(st.px(55.0))
                .y_label_area_size(st.px(80.0))
                .right_y_label_area_size(st.px(95.0))
                .build_cartesian_2d(0.0..l, c_lo..c_hi)?
                .set_secondary_coord(0.0..l, -1.15 * dmax..1.15 * dmax);
            let fmt = |v: &f64| crate::plot::fmt_tick(*v);
            chart
                .configure_mesh()
                .x_desc("body-frame position x (µm)")
                .y_desc("regulator c (blue)")
                .axis_desc_style((FONT, st.px(19.0)))
                .label_style((FONT, st.px(16.0)))
                .x_label_formatter(&fmt)
                .y_label_formatter(&fmt)
                .x_labels(6)
                .y_labels(6)
                .light_line_style(RGBColor(240, 240, 240))
                .bold_line_style(RGBColor(220, 220, 220))
                .draw()?;
            chart
                .configure_secondary_axes()
                .y_desc("∂x T (kg µm⁻² s⁻², red)")
                .axis_desc_style((FONT, st.px(19.0)))
                .label_style((FONT, st.px(16.0)))
                .y_label_formatter(&fmt)
                .y_labels(6)
                .draw()?;
            let lw = st.line_width();
            chart.draw_secondary_series(LineSeries::new(
                [(0.0, 0.0), (l, 0.0)],
                RGBColor(200, 150, 150).stroke_width(1),
            ))?;
            chart.draw_series(LineSeries::new(
                f.x_um.iter().copied().zip(s.c.iter().copied()),
                RGBColor(0x1f, 0x77, 0xb4).stroke_width(lw),
            ))?;
            chart.draw_secondary_series(LineSeries::new(
                f.x_um
                    .iter()
                    .copied()
                    .zip(s.tension_gradient.iter().copied()),
                RGBColor(0xd6, 0x27, 0x28).stroke_width(lw),
            ))?;
            // advection arrows along a baseline near the bottom
            let yb = c_lo + 0.15 * (c_hi - c_lo);
            let head_h = 0.035 * (c_hi - c_lo);
            let m = f.x_um.len();
            for a in 0..11 {
                let xa = l * (0.05 + 0.09 * a as f64);
                let j = ((xa / l) * (m - 1) as f64).round() as usize;
                let w = s.w_um_s[j.min(m - 1)];
                let len = 0.075 * l * w / wmax;
                arrow(
                    &mut chart,
                    xa - 0.5 * len,
                    yb,
                    len,
                    head_h,
                    0.025 * l,
                    &BLACK,
                    st.px(2.0),
                )?;
            }
            if k >= 2 {
                let u = f.droplet_velocity_um_s[k];
                let yg = c_hi - 0.1 * (c_hi - c_lo);
                let len = 0.12 * l * u.signum();
                arrow(
                    &mut chart,
                    0.5 * l - 0.5 * len,
                    yg,
                    len,
                    head_h,
                    0.03 * l,
                    &RGBColor(0x2c, 0xa0, 0x2c),
                    st.px(3.0),
                )?;
                chart.draw_series(std::iter::once(Text::new(
                    format!("U(0, t) = {u:+.2} µm/s"),
                    (0.5 * l + 0.1 * l, yg + 0.4 * head_h),
                    (FONT, st.px(17.0))
                        .into_font()
                        .color(&RGBColor(0x1a, 0x70, 0x1a)),
                )))?;
            }
            chart.draw_series(std::iter::once(Text::new(
                format!("arrows: w = v − U, longest = {wmax:.2} µm/s"),
                (0.02 * l, c_lo + 0.05 * (c_hi - c_lo)),
                (FONT, st.px(14.0)).into_font().color(&BLACK),
            )))?;
        }
        Ok(())
    }
}

/// Draw a horizontal arrow from `(x, y)` of signed length `len` (data units),
/// head at most `head_len` long and `2 head_h` high.
#[allow(clippy::too_many_arguments)]
fn arrow<DB: DrawingBackend, Y: Ranged<ValueType = f64>>(
    chart: &mut ChartContext<'_, DB, Cartesian2d<plotters::coord::types::RangedCoordf64, Y>>,
    x: f64,
    y: f64,
    len: f64,
    head_h: f64,
    head_len: f64,
    color: &RGBColor,
    width: u32,
) -> Result<(), PlotError> {
    if len.abs() < 1e-9 {
        return Ok(());
    }
    let tip = x + len;
    let hl = len.signum() * (0.5 * len.abs()).min(head_len);
    chart.draw_series(std::iter::once(PathElement::new(
        vec![(x, y), (tip, y)],
        color.stroke_width(width),
    )))?;
    chart.draw_series(std::iter::once(Polygon::new(
        vec![(tip, y), (tip - hl, y + head_h), (tip - hl, y - head_h)],
        color.filled(),
    )))?;
    Ok(())
}

/// The target: read Fig. 1's run from the cache, write data, plot, summary.
pub fn build(ctx: &Ctx) -> Result<Outcome, FigError> {
    let scene = load_scene(fig1::ID)?;
    let run = ctx.cache.run(&scene, ctx.force)?;
    let f = compute(&run.data)?;
    let dir = data_dir(ID);
    let snap = dir.join("snapshots.parquet");
    write_frame(&snap, &mut frame(&f)?, &scene, ID)?;
    let stem = figure_dir().join(ID);
    let (png, svg) = save_png_svg(&stem, (1500, 1050), &Plot { f: &f })
        .map_err(|e| FigError::Plot(e.to_string()))?;
    let sum = dir.join("summary.json");
    let mut m = summary_of(&f.numbers);
    m.insert("scene".into(), serde_json::json!(fig1::ID));
    write_summary(&sum, &m)?;
    Ok(Outcome {
        numbers: f.numbers,
        runs: vec![(run.key, run.hit)],
        paths: vec![snap, png, svg, sum],
    })
}
