//! Certifying that a trajectory has settled on a periodic orbit by its
//! return map, and the periodic extension of its samples.
//!
//! **Section.** The Poincaré section is `U(0) = 0` crossed downwards (a
//! maximum of the position `X(0, t) = u(0, t)`), detected between two steps
//! from the sign of the flux `J = U(0)` the step already computes. The
//! crossing time and the state there are interpolated by the quadratic
//! through the last three step states (`τ` in steps, nodes `-2, -1, 0`); its
//! error is at most `h³ max|y'''| / (9√3)`, about `2e-8` of the amplitude
//! for a 100 s period at `h = 0.1 s`.
//!
//! **Residual.** At crossing `k`, for a lag `ℓ` (crossings per period, 1 for
//! a single maximum per period) the residual is
//! `r = max(|Δu|∞ / |u*|∞, |Δc|∞ / |c*|∞)` with `Δ` the difference of the
//! section states `k` and `k - ℓ`. The orbit is certified with lag `ℓ` when
//! `r < tol` at `confirmations · ℓ` consecutive crossings (so over
//! `confirmations` periods), each period `t*_k - t*_{k-ℓ}` is at least
//! `min_period_s` and the position swings by at least `min_swing_um` over
//! it (a droplet at rest with a sign-flipping round-off `U(0)` is not a
//! cycle). A quasi-periodic or chaotic trajectory never closes and is
//! integrated to the end.
//!
//! **What the certificate means.** With `μ` the leading nontrivial Floquet
//! multiplier the distance to the orbit is about `r / (1 - μ)`; a stable
//! orbit approached at `μ = 0.99` is then within `1e-4` (relative) when the
//! residual has been below `1e-6` for five periods. That is far below what
//! the classifier resolves (`relative_power_threshold` 1e-3 in power) and
//! below the precision the mean speed is quoted to. The certificate does
//! not measure `μ`: an orbit approached with `μ` close to 1 can pass while
//! still drifting (a cubic section interpolant, with a lower floor than this
//! quadratic, let such a cell stop and miss its mean speed by 1e-2; the
//! Floquet multipliers of a shooting solve would close this gap). The
//! equivalence with
//! full runs is checked cell by cell (`tests/tests/fig3_early_exit.rs`,
//! the study in `figures/scenes/fig3_sweep_speed.md`).

use serde::{Deserialize, Serialize};
use std::collections::VecDeque;

/// Criteria of the return-map certificate (module docs).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CycleCriteria {
    /// Relative residual below which a return counts as closed.
    pub tol: f64,
    /// Periods over which every return must be closed.
    pub confirmations: usize,
    /// Largest number of section crossings per period tried.
    pub max_lag: usize,
    /// Shortest period accepted (s).
    pub min_period_s: f64,
    /// Smallest swing of `X(0)` over a period accepted (µm).
    pub min_swing_um: f64,
}

impl Default for CycleCriteria {
    fn default() -> Self {
        CycleCriteria {
            tol: 1e-6,
            confirmations: 5,
            max_lag: 4,
            min_period_s: 10.0,
            min_swing_um: 1e-2,
        }
    }
}

/// A certified periodic orbit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cycle {
    /// Time of the last section crossing (s).
    pub t_s: f64,
    /// Period (s): the time between crossings `ℓ` apart.
    pub period_s: f64,
    /// Section crossings per period.
    pub lag: usize,
    /// Largest residual over the confirming crossings.
    pub residual: f64,
}

/// The return-map detector of one trajectory.
#[derive(Debug, Clone)]
pub struct CycleDetector {
    crit: CycleCriteria,
    n: usize,
    /// The last three step states `[u; c]` (oldest first), their times and fluxes.
    states: VecDeque<(f64, Vec<f64>, f64)>,
    /// Section crossings: time, state, swing `(min, max)` of `u(0)` since the previous one.
    crossings: VecDeque<(f64, Vec<f64>, (f64, f64))>,
    swing: (f64, f64),
    /// Per lag: consecutive closed returns and the largest residual among them.
    streak: Vec<(usize, f64)>,
    /// Set once certified.
    pub cycle: Option<Cycle>,
}

impl CycleDetector {
    /// A detector for states with `n` nodes.
    pub fn new(crit: CycleCriteria, n: usize) -> Self {
        CycleDetector {
            crit,
            n,
            states: VecDeque::with_capacity(3),
            crossings: VecDeque::with_capacity(crit.max_lag + 1),
            swing: (f64::INFINITY, f64::NEG_INFINITY),
            streak: vec![(0, 0.0); crit.max_lag + 1],
            cycle: None,
        }
    }

    /// Feed the state `(u, c)` at step time `t_s` with its flux `J = U(0)`
    /// (µm/s). Returns the cycle when it is certified by this state.
    pub fn push(&mut self, t_s: f64, u: &[f64], c: &[f64], flux: f64) -> Option<Cycle> {
        if self.cycle.is_some() {
            return self.cycle;
        }
        let mut y = if self.states.len() == 3 {
            self.states.pop_front().map(|s| s.1).unwrap_or_default()
        } else {
            Vec::with_capacity(2 * self.n)
        };
        y.clear();
        y.extend_from_slice(u);
        y.extend_from_slice(c);
        self.swing.0 = self.swing.0.min(u[0]);
        self.swing.1 = self.swing.1.max(u[0]);
        self.states.push_back((t_s, y, flux));
        if self.states.len() < 3 {
            return None;
        }
        let (jm1, j0) = (self.states[1].2, self.states[2].2);
        if !(jm1 > 0.0 && j0 <= 0.0) {
            return None;
        }
        let (t_star, y_star) = self.interpolate();
        let swing = self.swing;
        self.swing = (u[0], u[0]);
        self.crossings.push_back((t_star, y_star, swing));
        if self.crossings.len() > self.crit.max_lag + 1 {
            self.crossings.pop_front();
        }
        self.check()
    }

    /// The section crossing between the last two states (module docs).
    fn interpolate(&self) -> (f64, Vec<f64>) {
        let (jm2, jm1, j0) = (self.states[0].2, self.states[1].2, self.states[2].2);
        let (t0, h) = (self.states[2].0, self.states[2].0 - self.states[1].0);
        let d1 = j0 - jm1;
        let d2 = 0.5 * ((j0 - jm1) - (jm1 - jm2));
        let p = |x: f64| j0 + d1 * x + d2 * x * (x + 1.0);
        let dp = |x: f64| d1 + d2 * (2.0 * x + 1.0);
        let mut tau = if d1 != 0.0 { -j0 / d1 } else { 0.0 };
        for _ in 0..4 {
            let g = dp(tau);
            if g == 0.0 {
                break;
            }
            tau = (tau - p(tau) / g).clamp(-1.0, 0.0);
        }
        let (l2, l1, l0) = (
            0.5 * tau * (tau + 1.0),
            -tau * (tau + 2.0),
            0.5 * (tau + 1.0) * (tau + 2.0),
        );
        let (a, b, c) = (&self.states[0].1, &self.states[1].1, &self.states[2].1);
        let y = a
            .iter()
            .zip(b)
            .zip(c)
            .map(|((&x2, &x1), &x0)| l2 * x2 + l1 * x1 + l0 * x0)
            .collect();
        (t0 + tau * h, y)
    }

    fn check(&mut self) -> Option<Cycle> {
        let k = self.crossings.len() - 1;
        let n = self.n;
        let (tk, yk, _) = &self.crossings[k];
        let norm = |v: &[f64]| v.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        let (us, cs) = (norm(&yk[..n]), norm(&yk[n..]));
        for lag in 1..=self.crit.max_lag {
            if lag > k {
                self.streak[lag] = (0, 0.0);
                continue;
            }
            let (tl, yl, _) = &self.crossings[k - lag];
            let du = yk[..n]
                .iter()
                .zip(&yl[..n])
                .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
            let dc = yk[n..]
                .iter()
                .zip(&yl[n..])
                .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
            let r = if us > 0.0 && cs > 0.0 {
                (du / us).max(dc / cs)
            } else {
                f64::INFINITY
            };
            let swing = self
                .crossings
                .range(k + 1 - lag..=k)
                .fold((f64::INFINITY, f64::NEG_INFINITY), |s, (_, _, w)| {
                    (s.0.min(w.0), s.1.max(w.1))
                });
            let period = tk - tl;
            let closed = r < self.crit.tol
                && period >= self.crit.min_period_s
                && swing.1 - swing.0 >= self.crit.min_swing_um;
            let s = &mut self.streak[lag];
            *s = if closed {
                (s.0 + 1, s.1.max(r))
            } else {
                (0, 0.0)
            };
        }
        for lag in 1..=self.crit.max_lag {
            let (count, worst) = self.streak[lag];
            if count >= self.crit.confirmations * lag {
                let c = Cycle {
                    t_s: *tk,
                    period_s: tk - self.crossings[k - lag].0,
                    lag,
                    residual: worst,
                };
                self.cycle = Some(c);
                return self.cycle;
            }
        }
        None
    }
}

/// Extend samples `(t, x)` taken every `sample_s` from `t[0]` periodically
/// with period `period_s` until `t_end_s`: a new sample at `t` takes the
/// value at `t - m P` inside the last recorded period, by 4-point Lagrange
/// interpolation of the recorded samples (error at most
/// `3 sample_s⁴ max|x''''| / 128`). Needs at least `P + 3 sample_s` of
/// recorded samples.
pub fn extend_periodic(
    t: &mut Vec<f64>,
    series: &mut [&mut Vec<f64>],
    period_s: f64,
    t_end_s: f64,
    sample_s: f64,
) {
    let Some(&t_last) = t.last() else { return };
    let t0 = t[0];
    let recorded = t.len();
    let total = ((t_end_s - t0) / sample_s).round() as usize + 1;
    for k in recorded..total {
        let tk = t0 + k as f64 * sample_s;
        let m = ((tk - t_last) / period_s).ceil();
        let tau = tk - m * period_s;
        // Fractional sample index of tau, and a 4-point stencil inside the record.
        let s = (tau - t0) / sample_s;
        let i1 = (s.floor() as isize).clamp(1, recorded as isize - 3) as usize;
        let i0 = i1 - 1;
        let x = s - i1 as f64; // position relative to node i1, nodes at -1, 0, 1, 2
        let w = [
            -x * (x - 1.0) * (x - 2.0) / 6.0,
            (x + 1.0) * (x - 1.0) * (x - 2.0) / 2.0,
            -(x + 1.0) * x * (x - 2.0) / 2.0,
            (x + 1.0) * x * (x - 1.0) / 6.0,
        ];
        for v in series.iter_mut() {
            let val = (0..4).map(|j| w[j] * v[i0 + j]).sum();
            v.push(val);
        }
        t.push(tk);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    /// A synthetic relaxing oscillation: `u(0) = A sin(ω t)` plus a decaying
    /// transient `e^{-λ t}`, `c = 1 + 0.1 cos(ω t)`: certified with the true
    /// period once the transient is below `tol`, not before.
    #[test]
    fn certifies_a_relaxed_orbit_with_its_period() {
        let (p, h, lambda) = (97.3, 0.1, 0.01);
        let w = 2.0 * PI / p;
        let crit = CycleCriteria::default();
        let mut d = CycleDetector::new(crit, 2);
        let mut found = None;
        for k in 0..200_000 {
            let t = k as f64 * h;
            let tr = 5.0 * (-lambda * t).exp();
            let u = [10.0 * (w * t).sin() + tr, 3.0 * (w * t).cos()];
            let c = [1.0 + 0.1 * (w * t).cos(), 1.0 - 0.1 * (w * t).sin()];
            // U(0) = du(0)/dt.
            let flux = 10.0 * w * (w * t).cos() - lambda * tr;
            if let Some(cy) = d.push(t, &u, &c, flux) {
                found = Some(cy);
                break;
            }
        }
        let cy = found.expect("certified");
        assert_eq!(cy.lag, 1);
        // The transient at certification is below tol relative to |u| ~ 10:
        // 5 e^{-λ t} < 1e-6 · 10 ⇒ t > ln(5e5)/λ ≈ 1312 s, plus the confirmations.
        assert!(cy.t_s > 1312.0, "{cy:?}");
        // Period from the interpolated crossings: quadratic error ~ h³ ω³ / 15 · P.
        assert!((cy.period_s - p).abs() < 1e-5, "{cy:?}");
    }

    #[test]
    fn rest_and_quasi_periodic_motion_are_not_cycles() {
        let crit = CycleCriteria::default();
        // Round-off sized U(0) flipping sign every step, position at rest.
        let mut d = CycleDetector::new(crit, 1);
        for k in 0..100_000 {
            let t = k as f64 * 0.1;
            let flux = if k % 2 == 0 { 1e-15 } else { -1e-15 };
            assert!(d.push(t, &[1.0], &[1.0], flux).is_none());
        }
        // Two incommensurate tones.
        let mut d = CycleDetector::new(crit, 1);
        let (w1, w2) = (2.0 * PI / 90.0, 2.0 * PI / (90.0 / 2f64.sqrt()));
        for k in 0..100_000 {
            let t = k as f64 * 0.1;
            let u = 10.0 * (w1 * t).sin() + 4.0 * (w2 * t).sin();
            let flux = 10.0 * w1 * (w1 * t).cos() + 4.0 * w2 * (w2 * t).cos();
            assert!(d.push(t, &[u], &[1.0 + 0.01 * u], flux).is_none());
        }
    }

    #[test]
    fn periodic_extension_reproduces_a_periodic_signal() {
        let p = 73.7;
        let f = |t: f64| (2.0 * PI * t / p).sin() + 0.3 * (4.0 * PI * t / p).cos();
        let mut t: Vec<f64> = (0..=400).map(|k| k as f64).collect();
        let mut x: Vec<f64> = t.iter().map(|&s| f(s)).collect();
        extend_periodic(&mut t, &mut [&mut x], p, 1000.0, 1.0);
        assert_eq!(t.len(), 1001);
        // 4-point Lagrange error: max|f^(4)| / 4! times the node polynomial
        // |(x+1) x (x-1) (x-2)|, at most 1 on the stencils used (x in [0, 2]).
        let bound = ((2.0 * PI / p).powi(4) + 0.3 * (4.0 * PI / p).powi(4)) / 24.0;
        for (&s, &v) in t.iter().zip(&x) {
            assert!((v - f(s)).abs() <= bound, "t {s}: {v} vs {}", f(s));
        }
    }
}
