//! Run drivers: integration from a state to an end time, calling an
//! observer at every sample time. Recording lives here, not in the
//! steppers; the observer decides what to keep, so memory stays bounded.
//!
//! Fixed-step schemes take `dt_s` (reduced to divide `sample_s`) and land on
//! every sample time. Adaptive schemes (registry `adaptive = true`) start
//! from `dt_s`, control the step by `rtol`/`atol`, step straight through the
//! sample times and deliver the samples by dense output
//! ([`crate::scheme::adaptive`]); only the end time is hit by a step.

use crate::error::{Error, Result};
use crate::model::{Model, State};
use crate::scene::RunSpec;
use crate::scheme::adaptive::{AdaptiveRk, Tolerance};
use crate::scheme::{imex_tableau, info, names, Stepper};
use std::time::Instant;

pub use crate::scene::{DEFAULT_ATOL, DEFAULT_RTOL};

/// What to run: the scheme, its step, the end time, the sampling and the
/// tolerances. It is the scene's `[run]` table itself ([`RunSpec`]), so a
/// scene's time stepping is handed to the driver as it stands.
pub type RunConfig = RunSpec;

/// Work done by a run.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RunStats {
    /// Steps taken.
    pub steps: u64,
    /// Explicit right-hand-side evaluations.
    pub rhs_evals: u64,
    /// Rejected steps (adaptive schemes; 0 otherwise).
    pub rejected_steps: u64,
    /// Step actually used (s); the mean accepted step of an adaptive run.
    pub dt_s: f64,
    /// Wall time of the stepping (s), excluding set-up.
    pub wall_s: f64,
    /// Wall time of the set-up (factorisations) (s).
    pub setup_s: f64,
}

/// Integrate `state` to `cfg.t_end_s`, calling `observe` at the start and
/// after each sample interval. Stops with [`Error::BlowUp`] (naming the time
/// and cause) on a non-finite value or `c <= -1`.
pub fn run<F>(model: &Model, state: &mut State, cfg: &RunConfig, mut observe: F) -> Result<RunStats>
where
    F: FnMut(&Model, &State) -> Result<()>,
{
    if !(cfg.sample_s.is_finite() && cfg.sample_s > 0.0) {
        return Err(Error::InvalidParameter {
            field: "sample_s",
            value: cfg.sample_s.to_string(),
            reason: "must be positive and finite",
        });
    }
    if !(cfg.dt_s.is_finite() && cfg.dt_s > 0.0) {
        return Err(Error::InvalidParameter {
            field: "dt_s",
            value: cfg.dt_s.to_string(),
            reason: "must be positive and finite",
        });
    }
    let span = cfg.t_end_s - state.t_s;
    if !(span.is_finite() && span >= 0.0) {
        return Err(Error::InvalidParameter {
            field: "t_end_s",
            value: cfg.t_end_s.to_string(),
            reason: "must be finite and not before the start time",
        });
    }
    let samples = (span / cfg.sample_s).round() as u64;
    if ((samples as f64) * cfg.sample_s - span).abs() > 1e-9 * span.max(1.0) {
        return Err(Error::Invalid(format!(
            "t_end_s - t_start ({span} s) is not a whole number of sample intervals ({} s)",
            cfg.sample_s
        )));
    }
    let scheme =
        info(&cfg.scheme).ok_or_else(|| Error::UnknownScheme(cfg.scheme.clone(), names()))?;
    if scheme.adaptive {
        return run_adaptive(model, state, cfg, samples, observe);
    }
    let per_sample = (cfg.sample_s / cfg.dt_s - 1e-9).ceil().max(1.0) as u64;
    let dt = cfg.sample_s / per_sample as f64;
    let t_setup = Instant::now();
    let mut stepper = Stepper::new(&cfg.scheme, model, dt)?;
    let setup_s = t_setup.elapsed().as_secs_f64();
    state.check()?;
    observe(model, state)?;
    let t0 = state.t_s;
    let start = Instant::now();
    let mut steps = 0u64;
    for k in 1..=samples {
        for _ in 0..per_sample {
            stepper.step(model, state, dt)?;
            steps += 1;
            state.check()?;
        }
        // Snap the clock to the sample grid (no drift from repeated addition).
        state.t_s = t0 + k as f64 * cfg.sample_s;
        state.check()?;
        observe(model, state)?;
    }
    Ok(RunStats {
        steps,
        rhs_evals: stepper.rhs_evals(),
        rejected_steps: 0,
        dt_s: dt,
        wall_s: start.elapsed().as_secs_f64(),
        setup_s,
    })
}

fn run_adaptive<F>(
    model: &Model,
    state: &mut State,
    cfg: &RunConfig,
    samples: u64,
    mut observe: F,
) -> Result<RunStats>
where
    F: FnMut(&Model, &State) -> Result<()>,
{
    let tol = Tolerance {
        rtol: cfg.rtol,
        atol: cfg.atol,
    };
    let tableau = imex_tableau(&cfg.scheme)
        .ok_or_else(|| Error::UnknownScheme(cfg.scheme.clone(), names()))??;
    let t_setup = Instant::now();
    let mut ad = AdaptiveRk::new(model, tableau, cfg.dt_s, tol)?;
    let setup_s = t_setup.elapsed().as_secs_f64();
    state.check()?;
    observe(model, state)?;
    let t0 = state.t_s;
    let t_end = t0 + samples as f64 * cfg.sample_s;
    let mut sample = state.clone();
    let start = Instant::now();
    for k in 1..=samples {
        let tk = t0 + k as f64 * cfg.sample_s;
        if k == samples {
            while state.t_s < t_end {
                ad.advance(model, state, t_end)?;
            }
            state.t_s = t_end;
            observe(model, state)?;
        } else {
            while state.t_s < tk {
                ad.advance(model, state, t_end)?;
            }
            ad.sample(model, tk, state, &mut sample)?;
            observe(model, &sample)?;
        }
    }
    Ok(RunStats {
        steps: ad.accepted(),
        rhs_evals: ad.rhs_evals(),
        rejected_steps: ad.rejected(),
        dt_s: ad.mean_step(),
        wall_s: start.elapsed().as_secs_f64(),
        setup_s,
    })
}
