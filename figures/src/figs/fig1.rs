//! Fig. 1: regular oscillations of the droplet's position (top) with
//! spatially antisymmetric regulator oscillations (bottom), Pe = 6,
//! γ = 1e-5 kg/s. The scene is `figures/scenes/fig1.toml`.
//!
//! Key numbers (all from one run, windows defined here once):
//! - `transition_time_s`: first time `|X(0, t)|` reaches half the saturated
//!   position amplitude;
//! - saturated window: the last 2000 s of the run;
//! - `antisymmetric_period_s`: mean period of `X(0, t)` over the saturated
//!   window (interpolated crossings of its mean);
//! - `position_amplitude_um`: half the peak-to-peak range of `X(0, t)` there
//!   (the paper's `u_max`), `position_peak_to_peak_um` the range itself
//!   (the paper's displacement `d`);
//! - `max_speed_um_s`: the largest `|U(0, t)|` there (the paper's `v_drop`);
//! - `symmetric_period_s`: mean period of `c(L/2, t)` over
//!   `[500 s, transition_time_s / 2]`, inside the symmetric phase;
//! - `com_speed_max_um_s`: the largest `|<U>|` over the whole run (zero by the
//!   no-net-motion identity);
//! - `regulator_drift_rel`: the largest `|∫c(t) - ∫c(0)| / ∫c(0)`.
//!
//! Error estimate: the same scene at 1.5× the nodes and half the step; the
//! absolute differences of every key number are written beside them.

use super::cache::RunData;
use super::common::*;
use crate::plot::{save_png_svg, Colormap, Figure, HeatmapPanel, LinePanel, Series, DEFAULT_SIZE};
use solver::diagnostics::Observables;
use solver::diagnostics::{amplitude, first_reaching, max_abs, period};
use solver::record::Record;
use solver::stability::{critical_pe, Symmetry};
use solver::Scene;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// Figure id.
pub const ID: &str = "fig1";

/// Length of the saturated window at the end of the run (s).
pub const SATURATED_WINDOW_S: f64 = 2000.0;

/// The key numbers of a Fig. 1 run.
pub fn key_numbers(rec: &Record) -> Result<BTreeMap<String, f64>, FigError> {
    key_numbers_of(&rec.series)
}

/// [`key_numbers`] of a sampled series of observables.
pub fn key_numbers_of(s: &[Observables]) -> Result<BTreeMap<String, f64>, FigError> {
    let t: Vec<f64> = s.iter().map(|o| o.t_s).collect();
    let x: Vec<f64> = s.iter().map(|o| o.position_um).collect();
    let v: Vec<f64> = s.iter().map(|o| o.boundary_velocity_um_s).collect();
    let cc: Vec<f64> = s.iter().map(|o| o.c_centre).collect();
    let t_end = *t
        .last()
        .ok_or_else(|| FigError::Other("empty record".into()))?;
    let (wa, wb) = (t_end - SATURATED_WINDOW_S, t_end);
    let missing = |what: &str| FigError::Other(format!("fig1: could not measure {what}"));
    let amp = amplitude(&t, &x, wa, wb).ok_or_else(|| missing("the position amplitude"))?;
    let transition = first_reaching(&t, &x, amp, 0.5).ok_or_else(|| missing("the transition"))?;
    let mut out = BTreeMap::new();
    out.insert("transition_time_s".into(), transition);
    out.insert(
        "antisymmetric_period_s".into(),
        period(&t, &x, wa, wb).ok_or_else(|| missing("the antisymmetric period"))?,
    );
    out.insert("position_amplitude_um".into(), amp);
    out.insert("position_peak_to_peak_um".into(), 2.0 * amp);
    out.insert(
        "max_speed_um_s".into(),
        max_abs(&t, &v, wa, wb).ok_or_else(|| missing("the maximum speed"))?,
    );
    out.insert(
        "symmetric_period_s".into(),
        period(&t, &cc, 500.0, 0.5 * transition).ok_or_else(|| missing("the symmetric period"))?,
    );
    out.insert(
        "com_speed_max_um_s".into(),
        s.iter()
            .map(|o| o.com_velocity_um_s.abs())
            .fold(0.0, f64::max),
    );
    let q0 = s[0].total_regulator_um;
    out.insert(
        "regulator_drift_rel".into(),
        s.iter()
            .map(|o| ((o.total_regulator_um - q0) / q0).abs())
            .fold(0.0, f64::max),
    );
    Ok(out)
}

/// The refined scene of the error estimate: 1.5× the nodes, half the step, no fields.
pub fn refined(scene: &Scene) -> Scene {
    let mut r = scene.clone();
    r.params.n = (scene.params.n * 3).div_ceil(2);
    r.run.dt_s = 0.5 * scene.run.dt_s;
    r.record.field_points = 0;
    r
}

/// Everything Fig. 1 computes: the record, the key numbers and their error estimate.
pub struct Fig1 {
    /// The scene that was run.
    pub scene: Scene,
    /// The run (from the cache or simulated now).
    pub record: RunData,
    /// Key numbers.
    pub numbers: BTreeMap<String, f64>,
    /// `|value(refined) - value|` per key number.
    pub error_estimate: BTreeMap<String, f64>,
}

/// Run the Fig. 1 scene and its refinement (through the cache of `ctx`)
/// and compute the key numbers. Returns the runs' `(key, hit)` too.
pub fn compute(ctx: &Ctx, scene: &Scene) -> Result<(Fig1, Vec<(String, bool)>), FigError> {
    let runs = ctx
        .cache
        .run_many(&[scene.clone(), refined(scene)], ctx.force, ctx.jobs)?;
    let mut it = runs.into_iter();
    let (main, fine_run) = match (it.next(), it.next()) {
        (Some(a), Some(b)) => (a, b),
        _ => return Err(FigError::Other("fig1: missing run".into())),
    };
    let keys = vec![
        (main.key.clone(), main.hit),
        (fine_run.key.clone(), fine_run.hit),
    ];
    let record = main.data;
    let mut numbers = key_numbers_of(&record.series)?;
    // Linear stability of the HSS at the scene's parameters (the paper
    // quotes Pe_cr = 5.5 for γ = 1e-5 kg/s).
    for (sym, key) in [
        (Symmetry::Symmetric, "symmetric"),
        (Symmetry::Antisymmetric, "antisymmetric"),
    ] {
        let c = critical_pe(&scene.params, sym, 0.0, 40.0, 0.5, 1e-6)?;
        if let (Some(pe), Some(per)) = (c.pe_cr, c.onset_period_s) {
            numbers.insert(format!("pe_cr_{key}"), pe);
            numbers.insert(format!("onset_period_{key}_s"), per);
        }
    }
    let fine = key_numbers_of(&fine_run.data.series)?;
    let error_estimate = fine
        .iter()
        .map(|(k, v)| (k.clone(), (numbers[k] - v).abs()))
        .collect();
    Ok((
        Fig1 {
            scene: scene.clone(),
            record,
            numbers,
            error_estimate,
        },
        keys,
    ))
}

/// The summary written to `data/fig1/summary.json`.
pub fn summary(f: &Fig1) -> BTreeMap<String, serde_json::Value> {
    let mut m = summary_of(&f.numbers);
    m.insert("error_estimate".into(), serde_json::json!(f.error_estimate));
    let r = refined(&f.scene);
    m.insert(
        "resolution".into(),
        serde_json::json!({
            "scheme": f.scene.run.scheme, "n": f.scene.params.n, "dt_s": f.scene.run.dt_s,
            "reference_n": r.params.n, "reference_dt_s": r.run.dt_s,
            "steps": f.record.steps,
        }),
    );
    m
}

/// Number of periods shown in each zoom of Fig. 1.
pub const ZOOM_PERIODS: f64 = 4.0;

/// The two zoom windows of Fig. 1 (s): [`ZOOM_PERIODS`] symmetric periods
/// ending at half the transition time (inside the window the symmetric
/// period is measured over), and as many antisymmetric periods ending at the
/// end of the run (inside the saturated window).
pub fn zoom_windows(numbers: &BTreeMap<String, f64>, t_end: f64) -> Option<[(f64, f64); 2]> {
    let ts = *numbers.get("symmetric_period_s")?;
    let tas = *numbers.get("antisymmetric_period_s")?;
    let tr = *numbers.get("transition_time_s")?;
    let sym_end = 0.5 * tr;
    Some([
        ((sym_end - ZOOM_PERIODS * ts).max(0.0), sym_end),
        ((t_end - ZOOM_PERIODS * tas).max(0.0), t_end),
    ])
}

/// The position over `[a, b]` as a zoom panel.
fn zoom(t: &[f64], x: &[f64], (a, b): (f64, f64), title: &str) -> LinePanel {
    let r = index_window(t, a, b);
    LinePanel::new("time t (s)", "X(0, t) (µm)")
        .title(format!("{title}, {a:.0}–{b:.0} s"))
        .legend(crate::plot::Legend::None)
        .x_ticks(4)
        .with(Series::new("X(0, t)", t[r.clone()].to_vec(), x[r].to_vec()))
}

/// Draw Fig. 1 from the record: position over time, zooms of a few periods
/// in the symmetric and in the saturated phase (windows from the key
/// numbers, [`zoom_windows`]), and the body-frame kymograph of `c`.
pub fn plot(
    rec: &RunData,
    numbers: &BTreeMap<String, f64>,
    stem: &std::path::Path,
) -> Result<(), FigError> {
    let t: Vec<f64> = rec.series.iter().map(|o| o.t_s).collect();
    let x: Vec<f64> = rec.series.iter().map(|o| o.position_um).collect();
    let t_end = t.last().copied().unwrap_or(0.0);
    let zooms = zoom_windows(numbers, t_end);
    let top = LinePanel::new("time t (s)", "position X(0, t) (µm)")
        .title("Droplet position (left boundary, lab frame)")
        .legend(crate::plot::Legend::None)
        .with(Series::new("X(0, t)", t.clone(), x.clone()));
    let ft: Vec<f64> = rec.fields.iter().map(|f| f.t_s).collect();
    let z: Vec<f64> = rec
        .fields
        .iter()
        .flat_map(|f| f.c.iter().copied())
        .collect();
    let mut bottom = HeatmapPanel::new(
        ft,
        rec.field_x_um.clone(),
        z,
        "time t (s)",
        "body-frame position x (µm)",
        "regulator c",
    )
    .title("Regulator c(x, t), body reference frame")
    .colormap(Colormap::Viridis);
    bottom.max_cells = Some((1000, rec.field_x_um.len()));
    let mut fig = Figure::new()
        .title("Fig. 1: Pe = 6, γ = 1e-5 kg/s")
        .panel(top, 1.0);
    if let Some([sym, sat]) = zooms {
        fig = fig.panel(
            crate::plot::Panel::Row(vec![
                zoom(&t, &x, sym, "Symmetric phase (no motion)"),
                zoom(&t, &x, sat, "Saturated antisymmetric phase"),
            ]),
            1.0,
        );
    }
    let fig = fig.panel(bottom, 1.3);
    save_png_svg(stem, (DEFAULT_SIZE.0, DEFAULT_SIZE.1 * 4 / 3), &fig)
        .map_err(|e| FigError::Plot(e.to_string()))?;
    Ok(())
}

/// The whole target: simulate (or read the cache), write Parquet, plot,
/// write the summary.
pub fn build(ctx: &Ctx) -> Result<Outcome, FigError> {
    let (f, runs) = run_with(ctx)?;
    let paths = f.1;
    let mut numbers = f.0.numbers.clone();
    for (k, v) in &f.0.error_estimate {
        numbers.insert(format!("error_estimate.{k}"), *v);
    }
    Ok(Outcome {
        numbers,
        runs,
        paths,
    })
}

/// [`build`] returning the computed figure and the paths written.
pub fn run() -> Result<(Fig1, Vec<std::path::PathBuf>), FigError> {
    run_with(&Ctx::new(false, 1, false)).map(|(f, _)| f)
}

#[allow(clippy::type_complexity)]
fn run_with(ctx: &Ctx) -> Result<((Fig1, Vec<std::path::PathBuf>), Vec<(String, bool)>), FigError> {
    let scene = load_scene(ID)?;
    let (f, runs) = compute(ctx, &scene)?;
    let dir = data_dir(ID);
    let ts = dir.join("timeseries.parquet");
    let fields = dir.join("fields.parquet");
    write_frame(&ts, &mut series_frame(&f.record.series)?, &scene, ID)?;
    write_frame(
        &fields,
        &mut snapshots_frame(&f.record.field_x_um, &f.record.fields)?,
        &scene,
        ID,
    )?;
    let stem = figure_dir().join(ID);
    plot(&f.record, &f.numbers, &stem)?;
    let sum = dir.join("summary.json");
    write_summary(&sum, &summary(&f))?;
    Ok((
        (
            f,
            vec![
                ts,
                fields,
                stem.with_extension("png"),
                stem.with_extension("svg"),
                sum,
            ],
        ),
        runs,
    ))
}

/// The tail of a target that draws from Fig. 1's cached run: write
/// `summary.json` (its key numbers, `scene`, and its time window under
/// `window_key`) into `dir`, and report the data file, the PNG/SVG pair at
/// `stem` and the summary as written.
#[allow(clippy::too_many_arguments)]
pub fn finish_from_run(
    numbers: BTreeMap<String, f64>,
    run: (String, bool),
    dir: &Path,
    data_file: PathBuf,
    stem: &Path,
    window_key: &str,
    window_s: [f64; 2],
) -> Result<Outcome, FigError> {
    let sum = dir.join("summary.json");
    let mut m = summary_of(&numbers);
    m.insert("scene".into(), serde_json::json!(ID));
    m.insert(window_key.into(), serde_json::json!(window_s));
    write_summary(&sum, &m)?;
    Ok(Outcome {
        numbers,
        runs: vec![run],
        paths: vec![
            data_file,
            stem.with_extension("png"),
            stem.with_extension("svg"),
            sum,
        ],
    })
}
