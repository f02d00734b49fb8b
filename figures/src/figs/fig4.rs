//! Fig. 4: irregular oscillations at Pe = 9.5, γ = 1e-5 kg/s (scene
//! `figures/scenes/fig4.toml`): the droplet position over time (top), the
//! body-frame kymograph of `c` (middle) and, as the paper's "data not shown",
//! the power spectrum of the position (bottom) beside that of the regular
//! Pe = 6 case (Fig. 1's run, from the cache).
//!
//! Definitions (fixed here, a priori):
//! - transient: `t < TRANSIENT_S` = 2000 s is discarded for every number
//!   (the Pe 6 reference uses Fig. 1's saturated window, its last 2000 s);
//! - `mean_speed_um_s`: time average of `|U(0, t)|` (boundary speed) after
//!   the transient (the paper's "averaged speed of its boundary");
//! - `excited_modes_k`: `K` of `solver::spectrum::excited_modes` with its
//!   default criteria (Hann window after removing the weighted mean, excited
//!   = power ≥ 1e-3 of the strongest bin, modes = local maxima at least 2
//!   bins apart), on `X(0, t)` after the transient; the spectrum drawn is the
//!   same `solver::spectrum::power_spectrum`;
//! - `lyapunov_per_s`: the largest Lyapunov exponent estimated from two runs
//!   on the attractor whose states differ by `1e-8` (max norm of `c`): the
//!   state of the Pe 9.5 run at `t = TRANSIENT_S` (from a cached spin-up run
//!   of the same scene to that time), continued as it is — which is the main
//!   run itself after `TRANSIENT_S`, so it is not run again ([`twin`]) — and
//!   with `c += 1e-8 cos(πx/L)` (an antisymmetric, mass-conserving offset),
//!   the one continuation run beside the main one. (Two
//!   runs 1e-8 apart at `t = 0` would measure the growth away from the
//!   unstable homogeneous state during the transient, not the chaos.) The
//!   separation is `d(t) = |X_a(0, t) - X_b(0, t)|` (µm). Its envelope is the maximum of
//!   `d` over consecutive blocks of [`BLOCK_S`] = 100 s (one oscillation,
//!   removing the zeros of an oscillating difference). The linear range of
//!   `ln` envelope is taken from the end of the transient to the first block
//!   whose envelope reaches [`SATURATION_FRACTION`] = 10 % of the position
//!   amplitude (half peak-to-peak of `X_a` after the transient); `λ` is the
//!   least-squares slope of `ln` envelope against block centre time over it,
//!   with its coefficient of determination `lyapunov_fit_r2`. With fewer than
//!   4 blocks in range no exponent is reported.

use super::cache::{Cached, Job, RunData, Start};
use super::common::*;
use super::fig1;
use crate::plot::{
    save_png_svg, Colormap, Figure, HeatmapPanel, Legend, LinePanel, Series, DEFAULT_SIZE,
};
use polars::prelude::*;
use solver::diagnostics::{amplitude, max_abs, mean_abs};
use solver::spectrum::{excited_modes_after, power_spectrum, Criteria, Spectrum};
use solver::{Model, Scene, State};
use std::collections::BTreeMap;

/// Figure id.
pub const ID: &str = "fig4";

/// End of the discarded transient (s).
pub const TRANSIENT_S: f64 = 2000.0;

/// Block length of the separation envelope (s).
pub const BLOCK_S: f64 = 100.0;

/// End of the linear range: envelope reaching this fraction of the amplitude.
pub const SATURATION_FRACTION: f64 = 0.1;

/// Initial-state offset of the twin run (in `initial.symmetric_amplitude`).
pub const TWIN_OFFSET: f64 = 1e-8;

/// The position and kymograph panels show the last this many seconds (the
/// irregular dynamics are unreadable over the whole run); the spectrum uses
/// everything after the transient.
pub const PLOT_WINDOW_S: f64 = 1000.0;

/// Highest frequency drawn in the spectrum panel (Hz).
pub const F_MAX_HZ: f64 = 0.1;

/// `scene` without field recording (the Lyapunov runs need only `X(0, t)`).
pub fn no_fields(scene: &Scene) -> Scene {
    let mut s = scene.clone();
    s.record.field_points = 0;
    s.record.field_sample_s = 0.0;
    s
}

/// The spin-up run: `scene` to `TRANSIENT_S`, no fields (its final state is
/// the start of the perturbed Lyapunov continuation).
pub fn spin_up(scene: &Scene) -> Scene {
    let mut s = no_fields(scene);
    s.run.t_end_s = TRANSIENT_S;
    s
}

/// The perturbed Lyapunov continuation from the spin-up's final state:
/// `c += TWIN_OFFSET cos(π x / L)`. Its unperturbed partner is the main
/// run itself after `TRANSIENT_S`: the spin-up is the main scene stopped
/// there, and a run continued from a state retraces the uninterrupted run
/// bit for bit (the scheme is one-step and the model autonomous;
/// `solver::record` tests).
pub fn twin(scene: &Scene, spin_key: &str, state: &State) -> Result<Job, FigError> {
    let model = Model::new(scene.params.clone())?;
    let l = scene.params.length_um;
    let mut p = state.clone();
    for (c, x) in p.c.iter_mut().zip(&model.grid.x_um) {
        *c += TWIN_OFFSET * (std::f64::consts::PI * x / l).cos();
    }
    Ok(Job {
        scene: no_fields(scene),
        start: Some(Start {
            parent_key: spin_key.to_string(),
            label: format!("c += {TWIN_OFFSET:e} cos(pi x / L)"),
            state: p,
        }),
    })
}

/// A least-squares fit of the log separation.
#[derive(Debug, Clone, PartialEq)]
pub struct LyapunovFit {
    /// Slope (1/s).
    pub lambda_per_s: f64,
    /// Fit range: first and last block centre (s).
    pub from_s: f64,
    /// See `from_s`.
    pub to_s: f64,
    /// Coefficient of determination.
    pub r2: f64,
    /// Blocks used.
    pub blocks: usize,
}

/// Block envelope `(centre time, max d)` of `d(t)`.
pub fn envelope(t: &[f64], d: &[f64], block_s: f64) -> Vec<(f64, f64)> {
    let Some(&t0) = t.first() else {
        return Vec::new();
    };
    let mut out: Vec<(f64, f64)> = Vec::new();
    let mut cur = 0usize;
    let mut mx = 0.0f64;
    for (k, (&tt, &dd)) in t.iter().zip(d).enumerate() {
        let b = ((tt - t0) / block_s).floor() as usize;
        if b != cur && k > 0 {
            out.push((t0 + (cur as f64 + 0.5) * block_s, mx));
            cur = b;
            mx = 0.0;
        }
        mx = mx.max(dd);
    }
    out.push((t0 + (cur as f64 + 0.5) * block_s, mx));
    out
}

/// Fit `ln` envelope over `[from, first block reaching ceiling)` (module docs).
pub fn lyapunov_fit(env: &[(f64, f64)], from_s: f64, ceiling: f64) -> Option<LyapunovFit> {
    let pts: Vec<(f64, f64)> = env
        .iter()
        .filter(|(t, _)| *t >= from_s)
        .take_while(|(_, d)| *d < ceiling)
        .filter(|(_, d)| *d > 0.0)
        .map(|&(t, d)| (t, d.ln()))
        .collect();
    if pts.len() < 4 {
        return None;
    }
    let n = pts.len() as f64;
    let mx = pts.iter().map(|p| p.0).sum::<f64>() / n;
    let my = pts.iter().map(|p| p.1).sum::<f64>() / n;
    let sxy: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let sxx: f64 = pts.iter().map(|p| (p.0 - mx).powi(2)).sum();
    let syy: f64 = pts.iter().map(|p| (p.1 - my).powi(2)).sum();
    let slope = sxy / sxx;
    Some(LyapunovFit {
        lambda_per_s: slope,
        from_s: pts[0].0,
        to_s: pts[pts.len() - 1].0,
        r2: if syy > 0.0 {
            sxy * sxy / (sxx * syy)
        } else {
            1.0
        },
        blocks: pts.len(),
    })
}

/// Everything Fig. 4 computes.
pub struct Fig4 {
    /// Key numbers.
    pub numbers: BTreeMap<String, f64>,
    /// Spectrum of `X(0, t)` at Pe 9.5 after the transient.
    pub spectrum: Spectrum,
    /// Spectrum of the regular Pe 6 case (Fig. 1's saturated window).
    pub regular_spectrum: Spectrum,
    /// `(t, d)` of the twin separation.
    pub separation: (Vec<f64>, Vec<f64>),
    /// Block envelope of the separation.
    pub envelope: Vec<(f64, f64)>,
    /// The fit, if any.
    pub fit: Option<LyapunovFit>,
}

fn after(t: &[f64], y: &[f64], t_cut: f64) -> Vec<f64> {
    t.iter()
        .zip(y)
        .filter(|(tt, _)| **tt >= t_cut)
        .map(|(_, v)| *v)
        .collect()
}

/// Compute Fig. 4 from its run, the perturbed Lyapunov continuation
/// `twin` (its partner is `main` after `TRANSIENT_S`, [`twin`]) and
/// Fig. 1's run.
pub fn compute(main: &RunData, twin: &RunData, regular: &RunData) -> Result<Fig4, FigError> {
    let crit = Criteria::default();
    let t = main.t();
    let x = main.col(|o| o.position_um);
    let v = main.col(|o| o.boundary_velocity_um_s);
    let t_end = *t.last().unwrap_or(&0.0);
    let missing = |w: &str| FigError::Other(format!("fig4: could not measure {w}"));
    let modes = excited_modes_after(&t, &x, TRANSIENT_S, &crit)?;
    let dt = main.scene.run.sample_s;
    let spectrum = power_spectrum(&after(&t, &x, TRANSIENT_S), dt)?;
    let rt = regular.t();
    let rx = regular.col(|o| o.position_um);
    let rv = regular.col(|o| o.boundary_velocity_um_s);
    let r_end = *rt.last().unwrap_or(&0.0);
    let r_cut = r_end - fig1::SATURATED_WINDOW_S;
    let rmodes = excited_modes_after(&rt, &rx, r_cut, &crit)?;
    let regular_spectrum = power_spectrum(&after(&rt, &rx, r_cut), regular.scene.run.sample_s)?;
    // Lyapunov
    let tb = twin.t();
    let xb_ = twin.col(|o| o.position_um);
    // The unperturbed partner: the main run's samples at the twin's times.
    let ta = after(&t, &t, tb.first().copied().unwrap_or(f64::INFINITY));
    let xa_ = after(&t, &x, tb.first().copied().unwrap_or(f64::INFINITY));
    if xa_.len() != xb_.len() || ta.iter().zip(&tb).any(|(a, b)| (a - b).abs() > 1e-6) {
        return Err(FigError::Other(
            "fig4: the perturbed continuation and the main run differ in sampling".into(),
        ));
    }
    let d: Vec<f64> = xa_.iter().zip(&xb_).map(|(a, b)| (a - b).abs()).collect();
    let env = envelope(&ta, &d, BLOCK_S);
    let amp = amplitude(&t, &x, TRANSIENT_S, t_end).ok_or_else(|| missing("the amplitude"))?;
    let fit = lyapunov_fit(&env, TRANSIENT_S, SATURATION_FRACTION * amp);
    let mut n = BTreeMap::new();
    n.insert(
        "mean_speed_um_s".into(),
        mean_abs(&t, &v, TRANSIENT_S, t_end).ok_or_else(|| missing("the mean speed"))?,
    );
    n.insert(
        "max_speed_um_s".into(),
        max_abs(&t, &v, TRANSIENT_S, t_end).ok_or_else(|| missing("the max speed"))?,
    );
    n.insert("position_amplitude_um".into(), amp);
    let xa = after(&t, &x, TRANSIENT_S);
    n.insert(
        "mean_position_um".into(),
        xa.iter().sum::<f64>() / xa.len().max(1) as f64,
    );
    n.insert("excited_modes_k".into(), modes.k as f64);
    if let Some(p) = modes.dominant_period_s {
        n.insert("dominant_period_s".into(), p);
    }
    n.insert("spectrum_bin_hz".into(), modes.bin_hz);
    n.insert("regular_excited_modes_k".into(), rmodes.k as f64);
    if let Some(p) = rmodes.dominant_period_s {
        n.insert("regular_dominant_period_s".into(), p);
    }
    n.insert(
        "regular_mean_speed_um_s".into(),
        mean_abs(&rt, &rv, r_cut, r_end).ok_or_else(|| missing("the Pe 6 mean speed"))?,
    );
    n.insert("initial_separation".into(), TWIN_OFFSET);
    n.insert(
        "final_separation_um".into(),
        env.last().map(|e| e.1).unwrap_or(f64::NAN),
    );
    if let Some(f) = &fit {
        n.insert("lyapunov_per_s".into(), f.lambda_per_s);
        n.insert("lyapunov_fit_from_s".into(), f.from_s);
        n.insert("lyapunov_fit_to_s".into(), f.to_s);
        n.insert("lyapunov_fit_r2".into(), f.r2);
    }
    Ok(Fig4 {
        numbers: n,
        spectrum,
        regular_spectrum,
        separation: (ta, d),
        envelope: env,
        fit,
    })
}

fn spectrum_frame(f: &Fig4) -> Result<DataFrame, FigError> {
    let mut case = Vec::new();
    let (mut fr, mut p) = (vec![], vec![]);
    for (name, s) in [
        ("pe_9.5", &f.spectrum),
        ("pe_6_regular", &f.regular_spectrum),
    ] {
        for (a, b) in s.frequency_hz.iter().zip(&s.power) {
            case.push(name);
            fr.push(*a);
            p.push(*b);
        }
    }
    Ok(DataFrame::new_infer_height(vec![
        Column::new("case".into(), case),
        Column::new("frequency_hz".into(), fr),
        Column::new("power_um2".into(), p),
    ])?)
}

fn separation_frame(f: &Fig4) -> Result<DataFrame, FigError> {
    Ok(DataFrame::new_infer_height(vec![
        Column::new("t_s".into(), f.separation.0.clone()),
        Column::new("separation_um".into(), f.separation.1.clone()),
    ])?)
}

fn spectrum_series(s: &Spectrum, label: &str, floor: f64) -> Series {
    let (x, y): (Vec<f64>, Vec<f64>) = s
        .frequency_hz
        .iter()
        .zip(&s.power)
        .skip(1)
        .filter(|(f, _)| **f <= F_MAX_HZ)
        .map(|(f, p)| (*f, p.max(floor)))
        .unzip();
    Series::new(label, x, y)
}

/// Draw position, kymograph and spectra.
pub fn plot(main: &RunData, f: &Fig4, stem: &std::path::Path) -> Result<(), FigError> {
    let t_end = main.t().last().copied().unwrap_or(0.0);
    let t_a = t_end - PLOT_WINDOW_S;
    let (t, x) = solver::diagnostics::window(&main.t(), &main.col(|o| o.position_um), t_a, t_end);
    let top = LinePanel::new("time t (s)", "position X(0, t) (µm)")
        .title(format!(
            "Droplet position (left boundary, lab frame), last {PLOT_WINDOW_S:.0} s"
        ))
        .with(Series::new("X(0, t)", t, x))
        .legend(Legend::None);
    let sel: Vec<_> = main.fields.iter().filter(|f| f.t_s >= t_a).collect();
    let ft: Vec<f64> = sel.iter().map(|f| f.t_s).collect();
    let z: Vec<f64> = sel.iter().flat_map(|s| s.c.iter().copied()).collect();
    let mut mid = HeatmapPanel::new(
        ft,
        main.field_x_um.clone(),
        z,
        "time t (s)",
        "body-frame position x (µm)",
        "regulator c",
    )
    .title("Regulator c(x, t), body reference frame")
    .colormap(Colormap::Viridis);
    mid.max_cells = Some((sel.len(), main.field_x_um.len()));
    let top_p = f
        .spectrum
        .power
        .iter()
        .chain(&f.regular_spectrum.power)
        .skip(1)
        .fold(0.0f64, |a, b| a.max(*b));
    let floor = top_p * 1e-9;
    let mut spec = LinePanel::new("frequency f (Hz)", "power of X(0, t) (µm²)")
        .title(format!(
            "Spectra of X(0, t), Hann window: K = {} (Pe 9.5), K = {} (Pe 6)",
            f.numbers["excited_modes_k"], f.numbers["regular_excited_modes_k"]
        ))
        .with(spectrum_series(&f.spectrum, "Pe 9.5 (irregular)", floor))
        .with(spectrum_series(
            &f.regular_spectrum,
            "Pe 6 (regular, Fig. 1)",
            floor,
        ))
        .legend(Legend::UpperRight);
    spec.log_y = true;
    spec.x_range = Some((0.0, F_MAX_HZ));
    spec.y_range = Some((floor, top_p * 3.0));
    let fig = Figure::new()
        .title("Fig. 4: Pe = 9.5, γ = 1e-5 kg/s")
        .panel(top, 1.0)
        .panel(mid, 1.2)
        .panel(spec, 1.1);
    save_png_svg(stem, (DEFAULT_SIZE.0, 1250), &fig).map_err(|e| FigError::Plot(e.to_string()))?;
    Ok(())
}

/// Draw the Lyapunov separation and its fit (a side figure).
pub fn plot_separation(f: &Fig4, stem: &std::path::Path) -> Result<(), FigError> {
    let (t, d) = &f.separation;
    let (te, de): (Vec<f64>, Vec<f64>) = f.envelope.iter().copied().unzip();
    let mut p = LinePanel::new("time t (s)", "separation |X_a(0,t) − X_b(0,t)| (µm)")
        .title(
            "Twin runs 1e-8 apart from t = 2000 s (Pe 9.5): separation, 100 s block envelope, fit",
        )
        .with(Series::new("separation", t.clone(), d.clone()))
        .with(Series::new("envelope", te, de).style(crate::plot::LineStyle::LineMarkers))
        .legend(Legend::LowerRight);
    if let Some(fit) = &f.fit {
        let env_at = f
            .envelope
            .iter()
            .find(|e| e.0 >= fit.from_s)
            .map(|e| e.1)
            .unwrap_or(1.0);
        let tt = vec![fit.from_s, fit.to_s];
        let yy = tt
            .iter()
            .map(|s| env_at * (fit.lambda_per_s * (s - fit.from_s)).exp())
            .collect();
        p = p.with(
            Series::new(format!("fit: λ = {:.2e} 1/s", fit.lambda_per_s), tt, yy)
                .style(crate::plot::LineStyle::Dashed),
        );
    }
    p.log_y = true;
    save_png_svg(stem, (DEFAULT_SIZE.0, 600), &p).map_err(|e| FigError::Plot(e.to_string()))?;
    Ok(())
}

/// The target: the Pe 9.5 run, its spin-up and perturbed continuation
/// (cache), Fig. 1's run (cache),
/// data, plots, summary.
pub fn build(ctx: &Ctx) -> Result<Outcome, FigError> {
    let scene = load_scene(ID)?;
    let reg_scene = load_scene(fig1::ID)?;
    // Two chains side by side: the main run (and Fig. 1's, cached), and the
    // spin-up followed by the perturbed continuation from its final state.
    let jobs = ctx.jobs.max(1);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs.min(2))
        .build()
        .map_err(|e| FigError::Other(format!("thread pool: {e}")))?;
    let (main_runs, chain) = pool.install(|| {
        rayon::join(
            || {
                ctx.cache
                    .run_many(&[scene.clone(), reg_scene], ctx.force, 1)
            },
            || -> Result<[Cached; 2], FigError> {
                let spin = ctx.cache.run(&spin_up(&scene), ctx.force)?;
                let state =
                    spin.data.final_state.clone().ok_or_else(|| {
                        FigError::Other("fig4: spin-up has no final state".into())
                    })?;
                let job = twin(&scene, &spin.key, &state)?;
                let tw = ctx.cache.run_job(&job, ctx.force)?;
                Ok([spin, tw])
            },
        )
    });
    let mut runs: Vec<Cached> = main_runs?;
    runs.extend(chain?);
    // runs: main, Fig. 1, spin-up, perturbed continuation.
    let f = compute(&runs[0].data, &runs[3].data, &runs[1].data)?;
    let dir = data_dir(ID);
    let (ts, fields, spec, sep) = (
        dir.join("timeseries.parquet"),
        dir.join("fields.parquet"),
        dir.join("spectrum.parquet"),
        dir.join("separation.parquet"),
    );
    let main = &runs[0].data;
    write_frame(&ts, &mut series_frame(&main.series)?, &scene, ID)?;
    write_frame(
        &fields,
        &mut snapshots_frame(&main.field_x_um, &main.fields)?,
        &scene,
        ID,
    )?;
    write_frame(&spec, &mut spectrum_frame(&f)?, &scene, ID)?;
    write_frame(&sep, &mut separation_frame(&f)?, &scene, ID)?;
    let stem = figure_dir().join(ID);
    plot(main, &f, &stem)?;
    let stem_sep = figure_dir().join(format!("{ID}_lyapunov"));
    plot_separation(&f, &stem_sep)?;
    let sum = dir.join("summary.json");
    let mut m = summary_of(&f.numbers);
    m.insert(
        "definitions".into(),
        serde_json::json!({
            "transient_s": TRANSIENT_S, "block_s": BLOCK_S,
            "saturation_fraction": SATURATION_FRACTION,
            "criteria": Criteria::default(),
        }),
    );
    write_summary(&sum, &m)?;
    let mut paths = vec![ts, fields, spec, sep, sum];
    for s in [&stem, &stem_sep] {
        paths.push(s.with_extension("png"));
        paths.push(s.with_extension("svg"));
    }
    Ok(Outcome {
        numbers: f.numbers,
        runs: runs.iter().map(|r| (r.key.clone(), r.hit)).collect(),
        paths,
    })
}
