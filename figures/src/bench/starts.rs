//! The start states of the windows: the long Fig. 1 run at both reference
//! accuracies (the 4000 s target's reference period and the saturated state
//! at 3000 s), the irregular state at Pe 9.5, and the Lyapunov exponent there.

use super::run::{maxdiff, once, RunOutcome, Signal, Window};
use super::setting::{setting_label, Plan};
use crate::error::FigError;
use solver::driver::{run, RunConfig};
use solver::{Model, Params, Scene, State};

/// What the windows start from.
pub(super) struct Starts {
    /// The 0–4000 s Fig. 1 window.
    pub(super) long: Window,
    /// Its runs at the two reference accuracies.
    pub(super) long_refs: Vec<RunOutcome>,
    /// The first reference's state at 3000 s (saturated), with its model.
    pub(super) saturated: (Model, State),
    /// Fig. 1's parameters at Pe 9.5.
    pub(super) pe95: Params,
    /// A state on the Pe 9.5 attractor at 1000 s, with its model.
    pub(super) irregular: (Model, State),
    /// Largest Lyapunov exponent at Pe 9.5 (1/s).
    pub(super) lyapunov_per_s: f64,
}

/// Compute the start states (the costly prelude of the bench).
pub(super) fn prepare(
    plan: &Plan,
    scene: &Scene,
    log: &dyn Fn(String),
) -> Result<Starts, FigError> {
    let long = Window {
        name: "fig1_4000s",
        params: scene.params.clone(),
        start: None,
        t0: 0.0,
        len: 4000.0,
        period_of: Some(Signal::Position),
    };
    let mut long_refs = Vec::new();
    let mut saturated = None;
    for (k, r) in plan.refs.iter().enumerate() {
        let (o, kept) = once(&long, scene, r, Some(3000.0))?;
        log(format!(
            "long reference {} in {:.1} s",
            setting_label(r),
            o.wall_s
        ));
        if k == 0 {
            saturated = kept.map(|s| (o.model.clone(), s));
        }
        long_refs.push(o);
    }
    let saturated = saturated.ok_or_else(|| FigError::Other("no state at 3000 s".into()))?;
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
    let (po, _) = once(&pre, scene, &plan.prefix, None)?;
    log(format!(
        "Pe 9.5 prefix {} in {:.1} s",
        setting_label(&plan.prefix),
        po.wall_s
    ));
    let irregular = (po.model.clone(), po.end.clone());
    let lyapunov_per_s = lyapunov(&pe95, &irregular, plan.lyapunov_s)?;
    log(format!("Lyapunov exponent {lyapunov_per_s:.4} 1/s"));
    Ok(Starts {
        long,
        long_refs,
        saturated,
        pe95,
        irregular,
        lyapunov_per_s,
    })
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
