//! The Fig. 1 transition, predicted from the Floquet spectrum of the
//! symmetric orbit (`cargo xtask transition`).
//!
//! At Pe 6, γ 1e-5 kg/s (Fig. 1's scene) the symmetric oscillation is a
//! periodic orbit that is stable within its class and unstable against
//! antisymmetric perturbations, with leading antisymmetric Floquet exponent
//! `λ = ln|μ| / T` ([`solver::orbit`]). A seeded antisymmetric perturbation
//! of amplitude `A_0` grows like `A_0 e^{λ t}` once the symmetric orbit is
//! reached, so the time at which the motion saturates is
//! `t(A_0) = t_* + ln(1 / A_0) / λ` with a constant `t_*` (the symmetric
//! growth and the nonlinear saturation; the projection of the seeded modes
//! onto the Floquet mode is the same for every `A_0`, because the seed is).
//! The slope `dt / d ln(1/A_0) = 1/λ` is predicted; `t_*` is fitted (one
//! number for all runs). Simulations: Fig. 1's scene with
//! `antisymmetric_amplitude = 1e-4, 1e-6, 1e-8, 1e-10`, 7000 s each,
//! transition time as in Fig. 1 (first time `|X(0, t)|` reaches half the
//! position amplitude of the last 2000 s).

use super::common::*;
use crate::plot::{save_png_svg, Figure, LinePanel, LineStyle, Series, DEFAULT_SIZE};
use polars::prelude::{Column, DataFrame};
use solver::diagnostics::{amplitude, first_reaching};
use solver::orbit::shooting::ShootingOptions;
use solver::orbit::{guess, solve, Branch};
use solver::stability::Symmetry;
use solver::Model;
use std::collections::BTreeMap;

/// Target id.
pub const ID: &str = "transition";

/// The seeded antisymmetric amplitudes.
pub const AMPLITUDES: [f64; 4] = [1e-4, 1e-6, 1e-8, 1e-10];

/// Length of each run (s).
pub const T_END_S: f64 = 7000.0;

/// Build the target.
pub fn build(ctx: &Ctx) -> Result<Outcome, FigError> {
    let base = load_scene(super::fig1::ID)?;
    // The orbit and its exponent (cheap: not cached).
    let model = Model::new(base.params.clone())?;
    let dt = 0.05;
    let g = guess::from_simulation(&model, Branch::Symmetric, dt, 20000.0)?;
    let orbit = solve(
        &model,
        Branch::Symmetric,
        &g.x,
        g.period_s,
        &ShootingOptions {
            dt_s: dt,
            ..ShootingOptions::default()
        },
    )?;
    let mu = orbit
        .floquet
        .leading(Symmetry::Antisymmetric)
        .cloned()
        .ok_or_else(|| FigError::Other("transition: no antisymmetric multiplier".into()))?;
    let lambda = mu.exponent_1_s;
    if lambda <= 0.0 {
        return Err(FigError::Other(format!(
            "transition: the symmetric orbit is stable against antisymmetric perturbations (λ = {lambda})"
        )));
    }
    let scenes: Vec<_> = AMPLITUDES
        .iter()
        .map(|&a| {
            let mut s = base.clone();
            s.initial.antisymmetric_amplitude = a;
            s.run.t_end_s = T_END_S;
            s.record.field_points = 0;
            s
        })
        .collect();
    let runs = ctx.cache.run_many(&scenes, ctx.force, ctx.jobs)?;
    let mut times = Vec::new();
    for (a, r) in AMPLITUDES.iter().zip(&runs) {
        let t: Vec<f64> = r.data.series.iter().map(|o| o.t_s).collect();
        let x: Vec<f64> = r.data.series.iter().map(|o| o.position_um).collect();
        let amp = amplitude(&t, &x, T_END_S - 2000.0, T_END_S)
            .ok_or_else(|| FigError::Other(format!("transition: no amplitude at A0 = {a}")))?;
        let tt = first_reaching(&t, &x, amp, 0.5)
            .ok_or_else(|| FigError::Other(format!("transition: no transition at A0 = {a}")))?;
        times.push(tt);
    }
    // Fit t_* with the slope fixed at 1/λ; and the free slope for comparison.
    let xs: Vec<f64> = AMPLITUDES.iter().map(|a| (1.0 / a).ln()).collect();
    let k = xs.len() as f64;
    let t_star = times
        .iter()
        .zip(&xs)
        .map(|(t, x)| t - x / lambda)
        .sum::<f64>()
        / k;
    let predicted: Vec<f64> = xs.iter().map(|x| t_star + x / lambda).collect();
    let (mx, mt) = (xs.iter().sum::<f64>() / k, times.iter().sum::<f64>() / k);
    let sxx: f64 = xs.iter().map(|x| (x - mx).powi(2)).sum();
    let sxt: f64 = xs
        .iter()
        .zip(&times)
        .map(|(x, t)| (x - mx) * (t - mt))
        .sum();
    let slope_fit = sxt / sxx;
    let residual: Vec<f64> = times.iter().zip(&predicted).map(|(a, b)| a - b).collect();
    let max_res = residual.iter().map(|r| r.abs()).fold(0.0, f64::max);

    let dir = data_dir(ID);
    let pq = dir.join("transition.parquet");
    let mut df = DataFrame::new_infer_height(vec![
        Column::new("antisymmetric_amplitude".into(), AMPLITUDES.to_vec()),
        Column::new("transition_time_s".into(), times.clone()),
        Column::new("predicted_time_s".into(), predicted.clone()),
        Column::new("residual_s".into(), residual.clone()),
    ])?;
    let mut scene = base.clone();
    scene.run.t_end_s = T_END_S;
    scene.record.field_points = 0;
    write_frame(&pq, &mut df, &scene, ID)?;

    let line_x: Vec<f64> = vec![xs[0] - 1.0, xs[xs.len() - 1] + 1.0];
    let line_t: Vec<f64> = line_x.iter().map(|x| t_star + x / lambda).collect();
    let panel = LinePanel::new("ln(1 / A0)", "transition time (s)")
        .title(format!(
            "Fig. 1 transition: slope 1/λ = {:.0} s predicted, {:.0} s fitted",
            1.0 / lambda,
            slope_fit
        ))
        .with(Series::new("t* + ln(1/A0)/λ (Floquet)", line_x, line_t))
        .with(Series::new("simulations", xs.clone(), times.clone()).style(LineStyle::Markers));
    let stem = figure_dir().join(ID);
    save_png_svg(
        stem.as_path(),
        DEFAULT_SIZE,
        &Figure::new().panel(panel, 1.0),
    )
    .map_err(|e| FigError::Plot(e.to_string()))?;

    let mut numbers = BTreeMap::new();
    numbers.insert("symmetric_orbit_period_s".into(), orbit.period_s);
    numbers.insert("antisymmetric_multiplier_modulus".into(), mu.modulus);
    numbers.insert(
        "antisymmetric_multiplier_argument_rad".into(),
        mu.argument_rad.abs(),
    );
    numbers.insert("antisymmetric_exponent_1_s".into(), lambda);
    numbers.insert("predicted_slope_s".into(), 1.0 / lambda);
    numbers.insert("fitted_slope_s".into(), slope_fit);
    numbers.insert("fitted_offset_s".into(), t_star);
    numbers.insert("max_residual_s".into(), max_res);
    for ((a, t), p) in AMPLITUDES.iter().zip(&times).zip(&predicted) {
        numbers.insert(format!("transition_time_s_a{a:.0e}"), *t);
        numbers.insert(format!("predicted_time_s_a{a:.0e}"), *p);
    }
    let sum = dir.join("summary.json");
    let mut m = summary_of(&numbers);
    m.insert("scene".into(), serde_json::json!(super::fig1::ID));
    write_summary(&sum, &m)?;
    Ok(Outcome {
        numbers,
        runs: runs.iter().map(|r| (r.key.clone(), r.hit)).collect(),
        paths: vec![
            pq,
            stem.with_extension("png"),
            stem.with_extension("svg"),
            sum,
        ],
    })
}
