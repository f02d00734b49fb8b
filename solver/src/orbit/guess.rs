//! Starting guesses for the shooting: a simulated approach to the orbit, or
//! the Hopf mode of the HSS.

use super::period_map::FlowMap;
use super::symmetrise;
use super::Branch;
use crate::error::{Error, Result};
use crate::initial::Perturbation;
use crate::model::Model;
use crate::scheme::tableau::ars443;

/// A state near an orbit and its period estimate.
#[derive(Debug, Clone)]
pub struct Guess {
    /// State `[u (µm); c]`.
    pub x: Vec<f64>,
    /// Period estimate (s).
    pub period_s: f64,
    /// Simulated time used (s).
    pub simulated_s: f64,
}

/// The observable whose upward zero crossings define the period:
/// `c(0) - c_0` for the symmetric branch, `c(0) - c(L)` for the
/// antisymmetric one (zero on every symmetric state).
fn observable(branch: Branch, x: &[f64], c0: f64) -> f64 {
    let n = x.len() / 2;
    match branch {
        Branch::Symmetric => x[n] - c0,
        Branch::Antisymmetric => x[n] - x[2 * n - 1],
    }
}

/// Simulate from the weakly perturbed HSS (symmetric amplitude 1e-3; for the
/// antisymmetric branch also an antisymmetric one of 1e-3, seed 1; the
/// symmetric run is re-symmetrised every 200 steps so that round-off cannot
/// seed the antisymmetric instability) until three successive periods of the
/// observable and the largest `|observable|` in each agree to `1e-5` relative, at most `t_max_s`.
pub fn from_simulation(model: &Model, branch: Branch, dt_s: f64, t_max_s: f64) -> Result<Guess> {
    let pert = Perturbation {
        symmetric_amplitude: 1e-3,
        antisymmetric_amplitude: match branch {
            Branch::Symmetric => 0.0,
            Branch::Antisymmetric => 1e-3,
        },
        seed: 1,
    };
    let s0 = pert.state(model);
    let n = model.n();
    let c0 = model.params.c0;
    let mut x = [s0.u_um, s0.c].concat();
    let mut map = FlowMap::new(model, ars443())?;
    let chunk = 200usize;
    let mut t = 0.0;
    let mut prev = observable(branch, &x, c0);
    let mut crossings: Vec<f64> = Vec::new();
    // Largest |g| between successive upward crossings (one per period).
    let mut amps: Vec<f64> = Vec::new();
    let mut amp_now = 0.0f64;
    let mut peak = 0.0f64;
    let mut peak_sym = 0.0f64;
    while t < t_max_s {
        let t_start = t;
        map.advance(&mut x, dt_s, chunk, None, |k, s| {
            if k == 0 {
                return;
            }
            let g = observable(branch, s, c0);
            if prev < 0.0 && g >= 0.0 {
                crossings.push(t_start + dt_s * ((k - 1) as f64 + prev / (prev - g)));
                amps.push(amp_now);
                amp_now = 0.0;
            }
            amp_now = amp_now.max(g.abs());
            peak = peak.max(g.abs());
            peak_sym = peak_sym.max((s[n] - c0).abs());
            prev = g;
        })
        // The map counts time from the start of its call: make it absolute.
        .map_err(|e| match e {
            Error::BlowUp { t_s, cause } => Error::BlowUp {
                t_s: t_start + t_s,
                cause,
            },
            e => e,
        })?;
        t += chunk as f64 * dt_s;
        if branch == Branch::Symmetric {
            symmetrise(&mut x);
        }
        let k = crossings.len();
        if k >= 4 {
            let p: Vec<f64> = crossings[k - 4..].windows(2).map(|w| w[1] - w[0]).collect();
            let spread = (p[2] - p[1]).abs().max((p[1] - p[0]).abs()) / p[2];
            let a = &amps[k - 3..];
            let growth = (a[2] - a[1]).abs().max((a[1] - a[0]).abs()) / a[2];
            if spread < 1e-5 && growth < 1e-5 {
                if branch == Branch::Antisymmetric && peak < 1e-6 * peak_sym {
                    return Err(Error::Invalid(format!(
                        "no antisymmetric orbit found at Pe = {}: the simulation settles on a symmetric oscillation",
                        model.params.pe
                    )));
                }
                return Ok(Guess {
                    x,
                    period_s: p[2],
                    simulated_s: t,
                });
            }
        }
        if peak_sym < 1e-8 {
            break;
        }
        peak = 0.0;
        peak_sym = 0.0;
    }
    Err(Error::Invalid(format!(
        "no {} periodic orbit found at Pe = {}, gamma = {}: no stationary oscillation after {t} s of simulation (the HSS may be stable here)",
        branch.name(),
        model.params.pe,
        model.params.gamma
    )))
}
