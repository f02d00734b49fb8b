//! One timed run of a setting on a window, and its errors against a reference.

use super::setting::Setting;
use crate::error::FigError;
use solver::diagnostics::period;
use solver::driver::{run, RunConfig, RunStats};
use solver::{Model, Params, Scene, State};

/// A window: parameters, start state per N, span.
pub(super) struct Window {
    pub(super) name: &'static str,
    pub(super) params: Params,
    /// Start state on the reference grid (None: the scene's perturbation).
    pub(super) start: Option<(Model, State)>,
    pub(super) t0: f64,
    pub(super) len: f64,
    /// Which signal defines the period.
    pub(super) period_of: Option<Signal>,
}

#[derive(Clone, Copy)]
pub(super) enum Signal {
    Position,
    CentreC,
}

/// What one run produced.
pub(super) struct RunOutcome {
    pub(super) end: State,
    pub(super) model: Model,
    pub(super) t: Vec<f64>,
    pub(super) x: Vec<f64>,
    pub(super) cc: Vec<f64>,
    pub(super) stats: RunStats,
    pub(super) wall_s: f64,
    pub(super) repeats: u32,
}

pub(super) fn start_on(w: &Window, model: &Model, scene: &Scene) -> State {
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

pub(super) fn once(
    w: &Window,
    scene: &Scene,
    s: &Setting,
    keep_at: Option<f64>,
) -> Result<(RunOutcome, Option<State>), FigError> {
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
        RunOutcome {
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

/// Run, and when the run is short (< 0.5 s) repeat it `repeats` times
/// more; the wall time is the minimum over all runs (the first one, which
/// also warms the caches, included) and `repeats` records the extra runs.
pub(super) fn timed(
    w: &Window,
    scene: &Scene,
    s: &Setting,
    repeats: u32,
) -> Result<RunOutcome, FigError> {
    let (mut best, _) = once(w, scene, s, None)?;
    if best.wall_s < 0.5 && repeats > 0 {
        for _ in 0..repeats {
            let (o, _) = once(w, scene, s, None)?;
            best.wall_s = best.wall_s.min(o.wall_s);
        }
        best.repeats = repeats;
    }
    Ok(best)
}

pub(super) fn uniform(m: &Model, f: &[f64]) -> Vec<f64> {
    let l = m.grid.length_um;
    let xs: Vec<f64> = (0..65).map(|i| l * i as f64 / 64.0).collect();
    m.grid.interpolation_matrix(&xs).apply(f)
}

pub(super) fn maxdiff(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

pub(super) fn window_period(w: &Window, o: &RunOutcome) -> Option<f64> {
    let y = match w.period_of? {
        Signal::Position => &o.x,
        Signal::CentreC => &o.cc,
    };
    period(&o.t, y, w.t0, w.t0 + w.len)
}

/// Errors of `o` against the reference `r`: (c, u rel, position rel, period rel).
pub(super) fn errors(w: &Window, o: &RunOutcome, r: &RunOutcome) -> (f64, f64, f64, f64) {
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

pub(super) fn window_period_range(o: &RunOutcome, a: f64, b: f64) -> Option<f64> {
    period(&o.t, &o.x, a, b)
}
