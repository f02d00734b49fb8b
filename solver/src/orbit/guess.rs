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

/// The settling test of [`from_simulation`] (relative, [`settled_period`]).
const SETTLED: f64 = 1e-5;

/// The fallback at `t_max_s`: an oscillation settled to this (a slow
/// modulation left, as on the N 64 antisymmetric orbits at γ 0, Pe 11.5:
/// peak `|c(0) - c(L)|` modulated by 7e-5 relative after 10 000 s, decaying
/// by ~1e-5 per second) is still a starting guess; Newton decides.
const NEARLY_SETTLED: f64 = 1e-3;

/// Most upward crossings of the observable per period that
/// [`settled_period`] looks for.
const MAX_CROSSINGS_PER_PERIOD: usize = 4;

/// The period once the oscillation has settled, from the upward crossing
/// times of the observable and the largest `|observable|` between them:
/// the smallest `m <= MAX_CROSSINGS_PER_PERIOD` such that the last three
/// periods of `m` crossings each, and the largest `|observable|` in each,
/// agree to `tol` relative. An `m > 1` counts only where successive
/// crossing intervals differ by more than 1 % (an orbit whose observable
/// crosses upwards `m` times per period, as the antisymmetric orbits of the
/// N 64 band do; a simple orbit still settling must not be read as one of
/// twice its period).
fn settled_period(crossings: &[f64], amps: &[f64], tol: f64) -> Option<f64> {
    let k = crossings.len();
    let mut simple_spread = f64::INFINITY;
    for m in 1..=MAX_CROSSINGS_PER_PERIOD {
        if k < 3 * m + 1 {
            break;
        }
        let p: Vec<f64> = (0..3)
            .map(|j| crossings[k - 1 - j * m] - crossings[k - 1 - (j + 1) * m])
            .collect();
        let spread = (p[0] - p[1]).abs().max((p[1] - p[2]).abs()) / p[0];
        let peak = |j: usize| {
            amps[k - (j + 1) * m..k - j * m]
                .iter()
                .fold(0.0f64, |a, b| a.max(*b))
        };
        let a = [peak(0), peak(1), peak(2)];
        let growth = (a[0] - a[1]).abs().max((a[1] - a[2]).abs()) / a[0];
        if m == 1 {
            simple_spread = spread;
        } else if simple_spread <= 1e-2 {
            return None;
        }
        if spread < tol && growth < tol {
            return Some(p[0]);
        }
    }
    None
}

/// Simulate from the weakly perturbed HSS (symmetric amplitude 1e-3; for the
/// antisymmetric branch also an antisymmetric one of 1e-3, seed 1; the
/// symmetric run is re-symmetrised every 200 steps so that round-off cannot
/// seed the antisymmetric instability) until three successive periods of the
/// observable and the largest `|observable|` in each agree to `1e-5` relative
/// ([`settled_period`]: periods of up to four crossings), at most `t_max_s`;
/// failing that, the last state where they agreed to [`NEARLY_SETTLED`].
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
    // The last state where the oscillation had nearly settled.
    let mut nearly: Option<(Vec<f64>, f64, f64)> = None;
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
        let symmetric_only = branch == Branch::Antisymmetric && peak < 1e-6 * peak_sym;
        if let Some(period_s) = settled_period(&crossings, &amps, SETTLED) {
            if symmetric_only {
                return Err(Error::Invalid(format!(
                    "no antisymmetric orbit found at Pe = {}: the simulation settles on a symmetric oscillation",
                    model.params.pe
                )));
            }
            return Ok(Guess {
                x,
                period_s,
                simulated_s: t,
            });
        }
        if !symmetric_only {
            if let Some(period_s) = settled_period(&crossings, &amps, NEARLY_SETTLED) {
                nearly = Some((x.clone(), period_s, t));
            }
        }
        if peak_sym < 1e-8 {
            break;
        }
        peak = 0.0;
        peak_sym = 0.0;
    }
    if let Some((x, period_s, simulated_s)) = nearly.filter(|_| t >= t_max_s) {
        return Ok(Guess {
            x,
            period_s,
            simulated_s,
        });
    }
    Err(Error::Invalid(format!(
        "no {} periodic orbit found at Pe = {}, gamma = {}: no stationary oscillation after {t} s of simulation (the HSS may be stable here)",
        branch.name(),
        model.params.pe,
        model.params.gamma
    )))
}

#[cfg(test)]
mod tests {
    use super::settled_period;

    /// Crossing times of a signal with `m` crossings per period `T`, the
    /// intervals inside a period uneven by `skew` (relative).
    fn crossings(m: usize, period: f64, skew: f64, count: usize) -> Vec<f64> {
        let inner: Vec<f64> = (0..m)
            .map(|i| period / m as f64 * (1.0 + skew * (i as f64 - 0.5 * (m - 1) as f64)))
            .collect();
        let mut t = vec![0.0];
        for i in 1..count {
            t.push(t[i - 1] + inner[i % m]);
        }
        t
    }

    #[test]
    fn simple_orbit_gives_its_period() {
        let c = crossings(1, 97.8, 0.0, 6);
        assert_eq!(settled_period(&c, &[1.0; 6], 1e-5), Some(c[5] - c[4]));
    }

    #[test]
    fn three_crossings_per_period_give_the_whole_period() {
        // Uneven intervals (skew 0.3): no single interval repeats.
        let c = crossings(3, 150.0, 0.3, 12);
        let p = settled_period(&c, &[1.0; 12], 1e-5).expect("settled");
        assert!((p - 150.0).abs() < 1e-9 * 150.0, "{p}");
    }

    #[test]
    fn settling_simple_orbit_is_not_read_as_a_longer_one() {
        // Intervals alternating by 0.1 % (below the 1 % rule): m = 1 fails
        // its 1e-5 test and m = 2 must not be taken.
        let c = crossings(2, 100.0, 1e-3, 12);
        assert_eq!(settled_period(&c, &[1.0; 12], 1e-5), None);
    }
}
