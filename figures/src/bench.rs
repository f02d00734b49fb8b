//! `porodrop bench` (`cargo xtask bench`): speed against error of every
//! time scheme on three windows of the paper's dynamics, the speed-up over
//! the paper's own scheme at its own error, and the cost of the 4000 s Fig. 1
//! scene at relative period error ≤ 1e-6.
//!
//! **Windows** (Fig. 1 parameters, `figures/scenes/fig1.toml`):
//! - `symmetric`: `[0, 500] s` from the scene's initial perturbation (the
//!   symmetric oscillation phase);
//! - `antisymmetric`: `[3000, 3500] s` from the saturated state at
//!   `t = 3000 s` of the Fig. 1 run, recomputed here by the first reference
//!   and interpolated (barycentric, spectrally accurate) to each grid;
//! - `irregular`: Pe = 9.5, `[1000, 1020] s` from a state at `t = 1000 s`
//!   (ark436l2sa N 48, rtol 1e-6: it only has to lie on the attractor);
//!   20 s is shorter than the Lyapunov time, which is measured
//!   (`lyapunov_time_s` in the summary: 26.5 s in the full bench), so the
//!   errors there measure accuracy, not chaotic amplification;
//! - `paper_window`: the first 100 s of `antisymmetric`. The paper scheme at
//!   its own settings (N 120, dt 1e-3 s, ~0.6 ms a step) is run there only,
//!   once, and every other setting is run on the same window for the
//!   speed-up ratio.
//!
//! **Reference:** ark436l2sa at N 96, rtol 1e-10 (atol 1e-12); a second one
//! at N 80, rtol 1e-9 bounds its error (`reference_error` columns). Errors
//! (all at the window's end, fields compared on 65 uniform points by
//! barycentric interpolation): `err_c = max|Δc|`, `err_u_rel = max|Δu| /
//! max|u_ref|`, `err_pos_rel = max_t |ΔX(0,t)| / max|u_ref|` over the samples
//! (0.5 s), `err_period_rel` of `X(0,t)` (antisymmetric) or `c(L/2,t)`
//! (symmetric) where defined; `error = max(err_c, err_u_rel, err_pos_rel)`.
//!
//! **Work:** wall time of the stepping plus set-up (factorisations, φ's),
//! the minimum over 3 runs after a warm-up for runs under 0.5 s, else one
//! run; steps, right-hand-side evaluations, rejected steps.
//!
//! `--quick` (CI, < 60 s): N 32/48, reference N 64 at rtol 1e-8, 100 s
//! windows (paper point on 10 s), fewer settings.

use crate::figs::common::{figure_dir, load_scene, workspace_root, FigError};
use crate::io::{write_atomic, write_parquet_atomic};
use crate::plot::{
    save_png_svg, Figure, Legend, LinePanel, LineStyle, Series, DEFAULT_SIZE, PALETTE,
};
use polars::prelude::{Column, DataFrame};
use solver::diagnostics::period;
use solver::driver::{run, RunConfig, RunStats};
use solver::{Model, Params, Scene, State};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Length of the irregular (Pe 9.5) window (s): shorter than the measured
/// Lyapunov time (26.5 s), so that errors measure accuracy, not chaos.
pub const IRREGULAR_WINDOW_S: f64 = 20.0;

/// One scheme setting: a fixed step or (adaptive) a tolerance.
#[derive(Debug, Clone)]
struct Setting {
    scheme: &'static str,
    n: usize,
    dt_s: f64,
    rtol: Option<f64>,
}

/// A window: parameters, start state per N, span.
struct Window {
    name: &'static str,
    params: Params,
    /// Start state on the reference grid (None: the scene's perturbation).
    start: Option<(Model, State)>,
    t0: f64,
    len: f64,
    /// Which signal defines the period.
    period_of: Option<Signal>,
}

#[derive(Clone, Copy)]
enum Signal {
    Position,
    CentreC,
}

/// What one run produced.
struct Outcome {
    end: State,
    model: Model,
    t: Vec<f64>,
    x: Vec<f64>,
    cc: Vec<f64>,
    stats: RunStats,
    wall_s: f64,
    repeats: u32,
}

struct Row {
    window: String,
    s: Setting,
    o_stats: RunStats,
    wall_s: f64,
    repeats: u32,
    err_c: f64,
    err_u: f64,
    err_pos: f64,
    err_period: f64,
}

impl Row {
    fn error(&self) -> f64 {
        self.err_c.max(self.err_u).max(self.err_pos)
    }
}

fn start_on(w: &Window, model: &Model, scene: &Scene) -> State {
    match &w.start {
        None => scene.initial.state(model),
        Some((rm, rs)) => {
            let ip = rm.grid.interpolation_matrix(&model.grid.x_um);
            State {
                t_s: rs.t_s,
                u_um: ip.apply(&rs.u_um),
                c: ip.apply(&rs.c),
            }
        }
    }
}

fn once(
    w: &Window,
    scene: &Scene,
    s: &Setting,
    keep_at: Option<f64>,
) -> Result<(Outcome, Option<State>), FigError> {
    let mut p = w.params.clone();
    p.n = s.n;
    let model = Model::new(p)?;
    let mut st = start_on(w, &model, scene);
    let rtol = s.rtol.unwrap_or(solver::driver::DEFAULT_RTOL);
    let cfg = RunConfig {
        rtol,
        atol: rtol * 1e-2,
        ..RunConfig::new(s.scheme, s.dt_s, w.t0 + w.len, 0.5)
    };
    let (mut t, mut x, mut cc) = (Vec::new(), Vec::new(), Vec::new());
    let mut kept = None;
    let stats = run(&model, &mut st, &cfg, |m, s| {
        t.push(s.t_s);
        x.push(s.u_um[0]);
        cc.push(m.grid.interpolate(&s.c, 0.5 * m.grid.length_um));
        if let Some(tk) = keep_at {
            if (s.t_s - tk).abs() < 1e-9 {
                kept = Some(s.clone());
            }
        }
        Ok(())
    })?;
    let wall_s = stats.wall_s + stats.setup_s;
    Ok((
        Outcome {
            end: st,
            model,
            t,
            x,
            cc,
            stats,
            wall_s,
            repeats: 1,
        },
        kept,
    ))
}

/// Run, repeating (min wall time) when a run is short.
fn timed(w: &Window, scene: &Scene, s: &Setting) -> Result<Outcome, FigError> {
    let (mut best, _) = once(w, scene, s, None)?;
    if best.wall_s < 0.5 {
        for _ in 0..3 {
            let (o, _) = once(w, scene, s, None)?;
            best.wall_s = best.wall_s.min(o.wall_s);
        }
        best.repeats = 3;
    }
    Ok(best)
}

fn uniform(m: &Model, f: &[f64]) -> Vec<f64> {
    let l = m.grid.length_um;
    let xs: Vec<f64> = (0..65).map(|i| l * i as f64 / 64.0).collect();
    m.grid.interpolation_matrix(&xs).apply(f)
}

fn maxdiff(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

fn window_period(w: &Window, o: &Outcome) -> Option<f64> {
    let y = match w.period_of? {
        Signal::Position => &o.x,
        Signal::CentreC => &o.cc,
    };
    period(&o.t, y, w.t0, w.t0 + w.len)
}

/// Errors of `o` against the reference `r`: (c, u rel, position rel, period rel).
fn errors(w: &Window, o: &Outcome, r: &Outcome) -> (f64, f64, f64, f64) {
    let (uc, ur) = (uniform(&o.model, &o.end.c), uniform(&r.model, &r.end.c));
    let (uu, uur) = (
        uniform(&o.model, &o.end.u_um),
        uniform(&r.model, &r.end.u_um),
    );
    let us = uur.iter().map(|v| v.abs()).fold(0.0, f64::max).max(1e-300);
    let n = o.x.len().min(r.x.len());
    let pos = maxdiff(&o.x[..n], &r.x[..n]) / us;
    let per = match (window_period(w, o), window_period(w, r)) {
        (Some(a), Some(b)) => ((a - b) / b).abs(),
        _ => f64::NAN,
    };
    (maxdiff(&uc, &ur), maxdiff(&uu, &uur) / us, pos, per)
}

fn settings(quick: bool, ns: &[usize]) -> Vec<Setting> {
    let mut v = Vec::new();
    let fixed: Vec<(&'static str, Vec<f64>)> = if quick {
        vec![
            ("ars443", vec![0.1, 0.05]),
            ("sbdf2", vec![0.05]),
            ("sbdf3", vec![0.1]),
            ("sbdf4", vec![0.2, 0.1]),
            ("etdrk4", vec![0.5, 0.25]),
            ("ars443-lin", vec![0.1]),
            ("paper", vec![0.02]),
        ]
    } else {
        vec![
            ("ars443", vec![0.2, 0.1, 0.05, 0.025]),
            ("ars222", vec![0.1, 0.05, 0.025]),
            ("sbdf2", vec![0.05, 0.025, 0.0125]),
            ("sbdf3", vec![0.1, 0.05, 0.025]),
            ("sbdf4", vec![0.2, 0.1, 0.05]),
            ("etdrk4", vec![0.5, 0.25, 0.125, 0.0625]),
            ("ars443-lin", vec![0.2, 0.1, 0.05]),
            ("ars443-linc", vec![0.2, 0.1, 0.05]),
            ("paper", vec![0.02]),
        ]
    };
    let tols: Vec<f64> = if quick {
        vec![1e-4, 1e-6]
    } else {
        vec![1e-4, 1e-6, 1e-8, 1e-10]
    };
    for &n in ns {
        for (scheme, dts) in &fixed {
            for &dt_s in dts {
                v.push(Setting {
                    scheme,
                    n,
                    dt_s,
                    rtol: None,
                });
            }
        }
        for &r in &tols {
            v.push(Setting {
                scheme: "ark436l2sa",
                n,
                dt_s: 0.05,
                rtol: Some(r),
            });
        }
    }
    v
}

fn setting_label(s: &Setting) -> String {
    match s.rtol {
        Some(r) => format!("{} N{} rtol {r:.0e}", s.scheme, s.n),
        None => format!("{} N{} dt {}", s.scheme, s.n, s.dt_s),
    }
}

/// Entry point of `porodrop bench`.
pub fn bench(quick: bool, out: Option<PathBuf>) -> Result<(), FigError> {
    let t_all = Instant::now();
    let root = workspace_root();
    let data_dir = out
        .clone()
        .unwrap_or_else(|| root.join("data").join("bench"));
    let fig_dir = out.unwrap_or_else(figure_dir);
    let scene = load_scene("fig1")?;
    let (n_ref, rtol_ref, n_ref2, rtol_ref2) = if quick {
        (64, 1e-8, 48, 1e-7)
    } else {
        (96, 1e-10, 80, 1e-9)
    };
    let ns: Vec<usize> = if quick { vec![32, 48] } else { vec![48, 64] };
    let (wlen, plen) = if quick { (100.0, 10.0) } else { (500.0, 100.0) };
    let refs = [
        Setting {
            scheme: "ark436l2sa",
            n: n_ref,
            dt_s: 0.05,
            rtol: Some(rtol_ref),
        },
        Setting {
            scheme: "ark436l2sa",
            n: n_ref2,
            dt_s: 0.05,
            rtol: Some(rtol_ref2),
        },
    ];
    let log = |m: String| eprintln!("[bench {:6.1} s] {m}", t_all.elapsed().as_secs_f64());

    // The long Fig. 1 run (0-4000 s) at both reference accuracies: the
    // reference period of the 4000 s target and the saturated start state.
    let long = Window {
        name: "fig1_4000s",
        params: scene.params.clone(),
        start: None,
        t0: 0.0,
        len: 4000.0,
        period_of: Some(Signal::Position),
    };
    let mut long_refs = Vec::new();
    let mut sat_state = None;
    for (k, r) in refs.iter().enumerate() {
        let (o, kept) = once(&long, &scene, r, Some(3000.0))?;
        log(format!(
            "long reference {} in {:.1} s",
            setting_label(r),
            o.wall_s
        ));
        if k == 0 {
            sat_state = kept.map(|s| (o.model.clone(), s));
        }
        long_refs.push(o);
    }
    let sat_state = sat_state.ok_or_else(|| FigError::Other("no state at 3000 s".into()))?;
    // Pe 9.5 irregular state at t = 1000 s.
    let mut pe95 = scene.params.clone();
    pe95.pe = 9.5;
    let pre = Window {
        name: "pe95_prefix",
        params: pe95.clone(),
        start: None,
        t0: 0.0,
        len: 1000.0,
        period_of: None,
    };
    // The prefix only has to reach the attractor, not to be accurate.
    let prefix = Setting {
        scheme: "ark436l2sa",
        n: 48,
        dt_s: 0.05,
        rtol: Some(1e-6),
    };
    let (po, _) = once(&pre, &scene, &prefix, None)?;
    log(format!("Pe 9.5 prefix in {:.1} s", po.wall_s));
    let irregular_start = (po.model.clone(), po.end.clone());
    let lyap = lyapunov(&pe95, &irregular_start, if quick { 150.0 } else { 300.0 })?;
    log(format!("Lyapunov exponent {lyap:.4} 1/s"));

    let windows = vec![
        Window {
            name: "symmetric",
            params: scene.params.clone(),
            start: None,
            t0: 0.0,
            len: wlen,
            period_of: Some(Signal::CentreC),
        },
        Window {
            name: "antisymmetric",
            params: scene.params.clone(),
            start: Some(sat_state.clone()),
            t0: 3000.0,
            len: wlen,
            period_of: Some(Signal::Position),
        },
        Window {
            name: "irregular",
            params: pe95.clone(),
            start: Some(irregular_start),
            t0: 1000.0,
            len: IRREGULAR_WINDOW_S,
            period_of: None,
        },
        Window {
            name: "paper_window",
            params: scene.params.clone(),
            start: Some(sat_state),
            t0: 3000.0,
            len: plen,
            period_of: None,
        },
    ];
    let mut rows: Vec<Row> = Vec::new();
    let mut ref_err = std::collections::BTreeMap::new();
    for w in &windows {
        let (r, _) = once(w, &scene, &refs[0], None)?;
        let (r2, _) = once(w, &scene, &refs[1], None)?;
        let e2 = errors(w, &r2, &r);
        ref_err.insert(
            w.name.to_string(),
            serde_json::json!({"err_c": e2.0, "err_u_rel": e2.1, "err_pos_rel": e2.2,
                               "err_period_rel": e2.3, "error": e2.0.max(e2.1).max(e2.2)}),
        );
        log(format!(
            "window {}: references agree to {:.2e}",
            w.name,
            e2.0.max(e2.1).max(e2.2)
        ));
        let mut list = settings(quick, &ns);
        if w.name == "paper_window" {
            list.push(Setting {
                scheme: "paper",
                n: 120,
                dt_s: 1e-3,
                rtol: None,
            });
        }
        for s in list {
            let o = match timed(w, &scene, &s) {
                Ok(o) => o,
                Err(e) => {
                    log(format!("{} {}: {e}", w.name, setting_label(&s)));
                    continue;
                }
            };
            let (ec, eu, ep, eper) = errors(w, &o, &r);
            rows.push(Row {
                window: w.name.to_string(),
                s: s.clone(),
                o_stats: o.stats,
                wall_s: o.wall_s,
                repeats: o.repeats,
                err_c: ec,
                err_u: eu,
                err_pos: ep,
                err_period: eper,
            });
            let row = rows.last().unwrap();
            log(format!(
                "{:13} {:26} error {:.2e} wall {:.4} s ({} steps, {} rhs, {} rejected)",
                w.name,
                setting_label(&s),
                row.error(),
                row.wall_s,
                o.stats.steps,
                o.stats.rhs_evals,
                o.stats.rejected_steps
            ));
        }
    }

    // The 4000 s Fig. 1 target.
    let period_ref = window_period_range(&long_refs[0], 2000.0, 4000.0);
    let period_ref2 = window_period_range(&long_refs[1], 2000.0, 4000.0);
    let mut candidates = Vec::new();
    let cand_n: Vec<usize> = vec![32, 48];
    for &n in &cand_n {
        for (scheme, dt, rtol) in [
            ("sbdf4", 0.25, None),
            ("sbdf4", 0.2, None),
            ("sbdf4", 0.1, None),
            ("etdrk4", 0.5, None),
            ("etdrk4", 0.25, None),
            ("ars443", 0.1, None),
            ("ark436l2sa", 0.05, Some(1e-4)),
            ("ark436l2sa", 0.05, Some(1e-5)),
            ("ark436l2sa", 0.05, Some(1e-6)),
        ] {
            let s = Setting {
                scheme,
                n,
                dt_s: dt,
                rtol,
            };
            let o = match timed(&long, &scene, &s) {
                Ok(o) => o,
                Err(e) => {
                    log(format!("fig1 4000 s {}: {e}", setting_label(&s)));
                    continue;
                }
            };
            let p = window_period_range(&o, 2000.0, 4000.0);
            let rel = match (p, period_ref) {
                (Some(a), Some(b)) => ((a - b) / b).abs(),
                _ => f64::NAN,
            };
            log(format!(
                "fig1 4000 s {:26} period error {rel:.2e} wall {:.4} s",
                setting_label(&s),
                o.wall_s
            ));
            candidates.push((s, rel, o.wall_s, o.stats));
        }
    }
    let best_4000 = candidates
        .iter()
        .filter(|c| c.1 <= 1e-6)
        .min_by(|a, b| a.2.total_cmp(&b.2));

    // Speed-up at the paper's own error.
    let paper_own = rows
        .iter()
        .find(|r| r.window == "paper_window" && r.s.scheme == "paper" && r.s.n == 120);
    let fastest_equal = paper_own.and_then(|p| {
        rows.iter()
            .filter(|r| {
                r.window == "paper_window" && r.s.scheme != "paper" && r.error() <= p.error()
            })
            .min_by(|a, b| a.wall_s.total_cmp(&b.wall_s))
    });

    write_outputs(&data_dir, &fig_dir, &rows, quick)?;
    // The sweep section only in the full bench: the quick one runs inside `cargo xtask figures`.
    let sweep = if quick {
        serde_json::Value::Null
    } else {
        crate::sweep_bench::run(false, &data_dir, &fig_dir)?
    };
    let summary = serde_json::json!({
        "sweep": sweep,
        "quick": quick,
        "bench_wall_s": t_all.elapsed().as_secs_f64(),
        "reference": {"scheme": "ark436l2sa", "n": n_ref, "rtol": rtol_ref,
                      "second": {"n": n_ref2, "rtol": rtol_ref2},
                      "error_estimate_per_window": ref_err,
                      "fig1_4000s_period_s": period_ref,
                      "fig1_4000s_period_second_s": period_ref2},
        "lyapunov_exponent_per_s": lyap,
        "lyapunov_time_s": if lyap > 0.0 { 1.0 / lyap } else { f64::INFINITY },
        "paper_own": paper_own.map(|p| serde_json::json!({
            "window_s": [3000.0, 3000.0 + plen], "n": 120, "dt_s": 1e-3,
            "error": p.error(), "wall_s": p.wall_s, "steps": p.o_stats.steps})),
        "fastest_at_paper_error": fastest_equal.map(|f| serde_json::json!({
            "setting": setting_label(&f.s), "scheme": f.s.scheme, "n": f.s.n,
            "dt_s": f.s.dt_s, "rtol": f.s.rtol, "error": f.error(), "wall_s": f.wall_s,
            "speedup": paper_own.map(|p| p.wall_s / f.wall_s),
        })),
        "target_1000x_met": match (paper_own, fastest_equal) {
            (Some(p), Some(f)) => Some(p.wall_s / f.wall_s >= 1000.0),
            _ => None,
        },
        "fig1_4000s": {
            "candidates": candidates.iter().map(|c| serde_json::json!({
                "setting": setting_label(&c.0), "period_error_rel": c.1, "wall_s": c.2,
                "steps": c.3.steps, "rhs_evals": c.3.rhs_evals})).collect::<Vec<_>>(),
            "best": best_4000.map(|c| serde_json::json!({
                "setting": setting_label(&c.0), "scheme": c.0.scheme, "n": c.0.n,
                "dt_s": c.0.dt_s, "rtol": c.0.rtol, "period_error_rel": c.1, "wall_s": c.2})),
            "target_0_2s_met": best_4000.map(|c| c.2 <= 0.2),
        },
        "defaults": defaults(&rows, &candidates, best_4000.map(|c| &c.0)),
        "linearised_vs_plain": linearised_vs_plain(&rows),
    });
    write_atomic(
        &data_dir.join("summary.json"),
        serde_json::to_string_pretty(&summary)
            .unwrap_or_default()
            .as_bytes(),
    )?;
    println!(
        "{}",
        serde_json::to_string_pretty(&summary).unwrap_or_default()
    );
    Ok(())
}

fn window_period_range(o: &Outcome, a: f64, b: f64) -> Option<f64> {
    period(&o.t, &o.x, a, b)
}

/// Largest Lyapunov exponent at the irregular state (1/s): two runs from
/// states `1e-8` apart (antisymmetric `cos(πx/L)` in `c`, N 48, ars443,
/// fixed dt 0.01 s: the same step sequence for both), slope of
/// `ln max|Δc|` between 20 s and the end (or the first time the separation
/// exceeds 1e-2, before saturation).
fn lyapunov(params: &Params, start: &(Model, State), len: f64) -> Result<f64, FigError> {
    let mut p = params.clone();
    p.n = 48;
    let model = Model::new(p)?;
    let ip = start.0.grid.interpolation_matrix(&model.grid.x_um);
    let a = State {
        t_s: start.1.t_s,
        u_um: ip.apply(&start.1.u_um),
        c: ip.apply(&start.1.c),
    };
    let mut b = a.clone();
    let l = model.grid.length_um;
    for (cj, &x) in b.c.iter_mut().zip(&model.grid.x_um) {
        *cj += 1e-8 * (std::f64::consts::PI * x / l).cos();
    }
    let cfg = RunConfig::new("ars443", 0.01, a.t_s + len, 1.0);
    let mut sa = Vec::new();
    let mut sb = Vec::new();
    let mut x = a.clone();
    run(&model, &mut x, &cfg, |_, s| {
        sa.push(s.c.clone());
        Ok(())
    })?;
    let mut y = b;
    run(&model, &mut y, &cfg, |_, s| {
        sb.push(s.c.clone());
        Ok(())
    })?;
    let d: Vec<f64> = sa.iter().zip(&sb).map(|(p, q)| maxdiff(p, q)).collect();
    let k0 = 20.min(d.len() - 1);
    let k1 = d
        .iter()
        .position(|&v| v > 1e-2)
        .unwrap_or(d.len() - 1)
        .max(k0 + 1);
    Ok((d[k1] / d[k0]).ln() / (k1 - k0) as f64)
}

/// Does treating the mechanics implicitly pay? For every window, N and step
/// where ars443 and a linearised variant both ran: their errors and wall
/// times at the same step, and the fastest wall time of each at the
/// linearised run's error or better (any step).
fn linearised_vs_plain(rows: &[Row]) -> serde_json::Value {
    let mut out = Vec::new();
    for lin in rows.iter().filter(|r| r.s.scheme.starts_with("ars443-lin")) {
        let same = rows.iter().find(|r| {
            r.window == lin.window
                && r.s.scheme == "ars443"
                && r.s.n == lin.s.n
                && r.s.dt_s == lin.s.dt_s
        });
        let fastest_plain_at = rows
            .iter()
            .filter(|r| {
                r.window == lin.window
                    && r.s.scheme == "ars443"
                    && r.s.n == lin.s.n
                    && r.error() <= lin.error()
            })
            .map(|r| r.wall_s)
            .min_by(f64::total_cmp);
        out.push(serde_json::json!({
            "window": lin.window, "scheme": lin.s.scheme, "n": lin.s.n, "dt_s": lin.s.dt_s,
            "error": lin.error(), "wall_s": lin.wall_s,
            "ars443_error_same_step": same.map(|r| r.error()),
            "ars443_wall_same_step_s": same.map(|r| r.wall_s),
            "ars443_fastest_wall_at_this_error_s": fastest_plain_at,
        }));
    }
    serde_json::Value::Array(out)
}

/// `scheme N n dt dt_s` of a committed scene (what a figure uses).
fn scene_setting(id: &str) -> String {
    match load_scene(id) {
        Ok(sc) => format!("{} N{} dt {}", sc.run.scheme, sc.params.n, sc.run.dt_s),
        Err(e) => format!("({e})"),
    }
}

/// The scheme each figure uses (read from its scene) beside the measured
/// evidence for it: the study's fastest settings per window, the Fig. 1
/// candidates, and the Fig. 3 sweep study (`figures/scenes/fig3_scheme_study.md`).
fn defaults(
    rows: &[Row],
    candidates: &[(Setting, f64, f64, RunStats)],
    best_4000: Option<&Setting>,
) -> serde_json::Value {
    // For each window, the fastest setting at error <= 1e-6 (regular
    // windows) or <= 1e-4 (irregular: statistics only need that).
    let mut out = serde_json::Map::new();
    for (w, target) in [
        ("symmetric", 1e-6),
        ("antisymmetric", 1e-6),
        ("irregular", 1e-4),
    ] {
        let best = rows
            .iter()
            .filter(|r| r.window == w && r.error() <= target)
            .min_by(|a, b| a.wall_s.total_cmp(&b.wall_s));
        out.insert(
            format!("fastest_{w}_at_{target:.0e}"),
            best.map(|b| serde_json::json!({"setting": setting_label(&b.s), "error": b.error(), "wall_s": b.wall_s}))
                .unwrap_or(serde_json::Value::Null),
        );
    }
    let fig1 = scene_setting("fig1");
    let fig1_measured = candidates
        .iter()
        .find(|c| setting_label(&c.0) == fig1)
        .map(|c| {
            format!(
                "period error {:.2e} in {:.3} s over the 4000 s scene",
                c.1, c.2
            )
        })
        .unwrap_or_else(|| "not among the 4000 s candidates".into());
    out.insert(
        "fig1_fig2_fig5_appendix_b".into(),
        serde_json::json!({
            "in_use": fig1,
            "measured": fig1_measured,
            "fastest_at_1e-6": best_4000.map(setting_label),
            "reason": "inside the 1e-6 period target by a wide margin at half the step and 1.5x the N of the fastest setting, which sits at sbdf4's stability limit; one run serves Figs. 1, 2, 5 and B (fields need N >= 48)",
        }),
    );
    out.insert(
        "fig4".into(),
        serde_json::json!({
            "in_use": scene_setting("fig4"),
            "reason": "irregular (Pe 9.5): past the Lyapunov time only statistics are comparable; the test irregular_statistics_are_stable (tests/tests/hard_cases.rs, in CI) checks that ars443 at dt 0.1 and 0.05, N 48 and 64, ark436l2sa at rtol 1e-4 and etdrk4 at dt 0.1 all give the irregular class and the same mean speed within 10 %. ars443 at dt 0.05 s is well inside its stable step at Pe 9.5, sbdf4 blows up there (figures/scenes/fig3_scheme_study.md, stiff_probe)",
        }),
    );
    out.insert(
        "fig3".into(),
        serde_json::json!({
            "in_use": "ars443 N48 dt 0.1 (Pe <= 10), N64 dt 0.05 (Pe > 10)",
            "reason": "full sweeps at other schemes, steps and tolerances, compared cell by cell with this one, are in figures/scenes/fig3_scheme_study.md (with the commands): none was both cheaper and free of class changes and blow-ups. The step is limited by the solution's own time scale at Pe > 10, not by the IMEX split: the linearised schemes, with the exact step Jacobian implicit, fail at the same steps",
        }),
    );
    serde_json::Value::Object(out)
}

fn write_outputs(
    data_dir: &Path,
    fig_dir: &Path,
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
    let mut fig = Figure::new()
        .title("Work–precision (solid: smallest N, dashed: larger N, dots: single runs)");
    let mut schemes: Vec<&str> = rows.iter().map(|r| r.s.scheme).collect();
    schemes.sort();
    schemes.dedup();
    for w in ["symmetric", "antisymmetric", "irregular", "paper_window"] {
        let mut panel = LinePanel::new("wall time (s)", "error (max-norm, relative)")
            .title(w)
            .log_log()
            .legend(Legend::OutsideRight);
        // Labelled series first, then the rest, so the legend lists one entry
        // per scheme in registry order.
        let (mut labelled, mut rest) = (Vec::new(), Vec::new());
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
                // One legend entry per scheme and panel.
                let label = if j == 0 {
                    format!(
                        "{sc} (N {})",
                        ns.iter()
                            .map(|n| n.to_string())
                            .collect::<Vec<_>>()
                            .join(", ")
                    )
                } else {
                    String::new()
                };
                // A lone point (e.g. the paper scheme at N 120) needs a marker.
                let style = if pts.len() == 1 {
                    LineStyle::Markers
                } else if j == 0 {
                    LineStyle::LineMarkers
                } else {
                    LineStyle::Dashed
                };
                let series = Series::new(
                    label.clone(),
                    pts.iter().map(|p| p.0).collect(),
                    pts.iter().map(|p| p.1).collect(),
                )
                .color(PALETTE[k % PALETTE.len()])
                .style(style);
                if label.is_empty() {
                    rest.push(series);
                } else {
                    labelled.push(series);
                }
            }
        }
        for series in labelled.into_iter().chain(rest) {
            panel = panel.with(series);
        }
        fig = fig.panel(panel, 1.0);
    }
    save_png_svg(
        &fig_dir.join("work_precision"),
        (DEFAULT_SIZE.0 + 300, DEFAULT_SIZE.1 * 3),
        &fig,
    )
    .map_err(|e| FigError::Plot(e.to_string()))?;
    Ok(())
}
