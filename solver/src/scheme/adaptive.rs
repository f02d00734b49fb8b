//! Adaptive step-size control for embedded IMEX Runge–Kutta pairs
//! (ARK4(3)6L[2]SA), with cubic Hermite dense output.
//!
//! **Error norm.** The embedded difference `e = h Σ (b_j - b̂_j) F(Y_j)`
//! over both fields, weighted RMS (Hairer, Nørsett & Wanner I, §II.4,
//! eq. (4.11)):
//! `‖e‖ = sqrt( (1/2N) Σ_i (e_i / (atol + rtol max(|y_n,i|, |y_{n+1},i|)))² )`
//! with `u` in µm and `c` dimensionless; a step is accepted if `‖e‖ ≤ 1`.
//!
//! **Controller.** PI control (Gustafsson, ACM TOMS 17 (1991); Hairer &
//! Wanner II, §IV.2, eq. (2.43c)) with `k = p̂ + 1 = 4`:
//! `h_new = h · clamp(0.9 ‖e_n‖^{-0.7/k} ‖e_{n-1}‖^{0.4/k}, 0.2, 5)`; after a
//! rejection `h_new = h · max(0.2, 0.9 ‖e‖^{-1/k})` and the next step may not
//! grow. A step whose stages leave the domain (`c ≤ -1`, non-finite) is
//! rejected with factor 1/4; below `1e-10 ×` the initial step the run stops
//! with that error.
//!
//! **Step ladder.** Every stage solve is a product with the inverse of
//! `I - h/4 D L_N`, one per distinct `h`. Proposed steps are rounded down
//! to the ladder `h_0 2^{j/8}` (`j` integer, `h_0` the initial step), so a
//! few cached inverses serve the whole run (≤ 9% smaller steps than
//! proposed). Only a step cut to land on the end time leaves the ladder.
//!
//! **Dense output.** Stage 1 of ARK4(3)6L[2]SA is `y_n` (`c_1 = 0`,
//! explicit), so `F(y_{n+1})` is the first stage of the next step and the
//! cubic Hermite interpolant through `(y_n, F(y_n), y_{n+1}, F(y_{n+1}))`
//! costs nothing extra (local error `O(h^4)`). It preserves `∫ c` exactly
//! (`q^T F_c = 0` for both slopes). Samples between steps are interpolated.

use super::imex_rk::ImexRk;
use super::tableau::ImexTableau;
use crate::error::{Error, Result};
use crate::model::{Model, State};

/// Relative and absolute tolerances of an adaptive run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tolerance {
    /// Relative tolerance (dimensionless).
    pub rtol: f64,
    /// Absolute tolerance (µm for `u`, dimensionless for `c`).
    pub atol: f64,
}

impl Tolerance {
    /// Check both are positive and finite.
    pub fn validate(&self) -> Result<()> {
        for (field, v) in [("rtol", self.rtol), ("atol", self.atol)] {
            if !(v.is_finite() && v > 0.0) {
                return Err(Error::InvalidParameter {
                    field,
                    value: v.to_string(),
                    reason: "must be positive and finite",
                });
            }
        }
        Ok(())
    }
}

/// Ladder resolution: steps are `h_0 2^{j / LADDER}`.
const LADDER: f64 = 8.0;

/// An embedded IMEX RK pair with PI control and dense output.
pub struct AdaptiveRk {
    rk: ImexRk,
    tol: Tolerance,
    /// Exponent base `k = embedded order + 1`.
    k: f64,
    h0: f64,
    h: f64,
    err_prev: f64,
    no_growth: bool,
    /// `y_n`, and the slopes `F(y_n)`, `F(y_{n+1})` of the last accepted step.
    y0: State,
    f0_u: Vec<f64>,
    f0_c: Vec<f64>,
    f1_u: Vec<f64>,
    f1_c: Vec<f64>,
    ready: bool,
    accepted: u64,
    rejected: u64,
    h_sum: f64,
    direct_samples: u64,
}

impl AdaptiveRk {
    /// Build for `model`, an embedded `tableau` with an explicit first
    /// stage, the initial step `h0` (s) and the tolerances.
    pub fn new(model: &Model, tableau: ImexTableau, h0: f64, tol: Tolerance) -> Result<Self> {
        tol.validate()?;
        let p_hat = tableau.embedded_order.ok_or_else(|| Error::InvalidScheme {
            name: tableau.name.to_string(),
            reason: "adaptive stepping needs an embedded pair".into(),
        })?;
        let name = tableau.name;
        let rk = ImexRk::new(model, tableau);
        if !rk.explicit_first_stage() {
            return Err(Error::InvalidScheme {
                name: name.to_string(),
                reason: "dense output needs an explicit first stage at c = 0".into(),
            });
        }
        let n = model.n();
        Ok(AdaptiveRk {
            rk,
            tol,
            k: p_hat as f64 + 1.0,
            h0,
            h: h0,
            err_prev: 1.0,
            no_growth: false,
            y0: State {
                t_s: 0.0,
                u_um: vec![0.0; n],
                c: vec![0.0; n],
            },
            f0_u: vec![0.0; n],
            f0_c: vec![0.0; n],
            f1_u: vec![0.0; n],
            f1_c: vec![0.0; n],
            ready: false,
            accepted: 0,
            rejected: 0,
            h_sum: 0.0,
            direct_samples: 0,
        })
    }

    /// Accepted steps.
    pub fn accepted(&self) -> u64 {
        self.accepted
    }

    /// Rejected steps.
    pub fn rejected(&self) -> u64 {
        self.rejected
    }

    /// Explicit right-hand-side evaluations.
    pub fn rhs_evals(&self) -> u64 {
        self.rk.rhs_evals()
    }

    /// Mean accepted step (s).
    pub fn mean_step(&self) -> f64 {
        if self.accepted == 0 {
            self.h0
        } else {
            self.h_sum / self.accepted as f64
        }
    }

    fn ladder(&self, h: f64) -> f64 {
        let j = (LADDER * (h / self.h0).log2() + 1e-9).floor();
        self.h0 * 2f64.powf(j / LADDER)
    }

    fn norm(&self, state: &State) -> f64 {
        let (eu, ec) = self.rk.error_estimate();
        let (rt, at) = (self.tol.rtol, self.tol.atol);
        let mut acc = 0.0;
        for (i, e) in eu.iter().enumerate() {
            let sc = at + rt * state.u_um[i].abs().max(self.y0.u_um[i].abs());
            acc += (e / sc) * (e / sc);
        }
        for (i, e) in ec.iter().enumerate() {
            let sc = at + rt * state.c[i].abs().max(self.y0.c[i].abs());
            acc += (e / sc) * (e / sc);
        }
        (acc / (eu.len() + ec.len()) as f64).sqrt()
    }

    /// Take one accepted step from `state`, not beyond `t_stop` (s).
    /// Afterwards [`Self::interpolate`] covers `[t_n, t_{n+1}]`.
    pub fn advance(&mut self, model: &Model, state: &mut State, t_stop: f64) -> Result<()> {
        if !self.ready {
            self.rk.eval_first_stage(model, state)?;
            self.ready = true;
        }
        self.y0.t_s = state.t_s;
        self.y0.u_um.copy_from_slice(&state.u_um);
        self.y0.c.copy_from_slice(&state.c);
        self.rk.slope(&mut self.f0_u, &mut self.f0_c);
        loop {
            let remaining = t_stop - self.y0.t_s;
            let mut h = self.ladder(self.h);
            let last = h >= remaining * (1.0 - 1e-12);
            if last {
                h = remaining;
            }
            let outcome = self
                .rk
                .step_reusing(model, state, h)
                .and_then(|_| state.check());
            let err = match &outcome {
                Ok(()) => self.norm(state),
                Err(Error::BlowUp { .. }) => f64::INFINITY,
                Err(e) => return Err(e.clone()),
            };
            if err <= 1.0 {
                self.accepted += 1;
                self.h_sum += h;
                if last {
                    state.t_s = t_stop;
                }
                let e = err.max(1e-10);
                let mut fac = 0.9 * e.powf(-0.7 / self.k) * self.err_prev.powf(0.4 / self.k);
                fac = fac.clamp(0.2, 5.0);
                if self.no_growth {
                    fac = fac.min(1.0);
                }
                self.no_growth = false;
                self.err_prev = e;
                // A step shortened to hit t_stop keeps the proposal.
                self.h = if last && h < self.h { self.h } else { h * fac };
                self.rk.eval_first_stage(model, state)?;
                self.rk.slope(&mut self.f1_u, &mut self.f1_c);
                return Ok(());
            }
            self.rejected += 1;
            state.t_s = self.y0.t_s;
            state.u_um.copy_from_slice(&self.y0.u_um);
            state.c.copy_from_slice(&self.y0.c);
            let fac = if err.is_finite() {
                (0.9 * err.powf(-1.0 / self.k)).max(0.2)
            } else {
                0.25
            };
            self.h = h * fac;
            self.no_growth = true;
            if self.h < 1e-10 * self.h0 {
                return Err(match outcome {
                    Err(e) => e,
                    Ok(()) => Error::BlowUp {
                        t_s: state.t_s,
                        cause: format!(
                            "step size underflow (h = {:e} s) at tolerance rtol {:e}, atol {:e}",
                            self.h, self.tol.rtol, self.tol.atol
                        ),
                    },
                });
            }
        }
    }

    /// The state at `t` (s) inside the last accepted step `[t_n, t_{n+1}]`
    /// ending at `y1`, into `out`: the cubic Hermite interpolant, or, where
    /// the interpolant leaves the admissible range (`c <= -1` or not finite:
    /// it can overshoot across a steep step at loose tolerances, although
    /// both ends are admissible), direct steps of the pair from `y_n` to `t`
    /// (one, or up to 64 equal sub-steps if a stage leaves the range), after
    /// which the reused first stage is restored at `y1`.
    pub fn sample(&mut self, model: &Model, t: f64, y1: &State, out: &mut State) -> Result<()> {
        self.interpolate(t, y1.t_s, y1, out);
        if out.check().is_ok() {
            return Ok(());
        }
        // Direct steps from y_n: one, else 2, 4, ... 64 equal sub-steps
        // (each shorter than the accepted step, so within its tolerance).
        let span = t - self.y0.t_s;
        let mut result = Ok(());
        for level in 0..7 {
            let m = 1u32 << level;
            out.t_s = self.y0.t_s;
            out.u_um.copy_from_slice(&self.y0.u_um);
            out.c.copy_from_slice(&self.y0.c);
            result = (0..m).try_for_each(|_| {
                self.rk.step(model, out, span / m as f64)?;
                out.check()
            });
            if result.is_ok() {
                break;
            }
        }
        out.t_s = t;
        self.direct_samples += 1;
        self.rk.eval_first_stage(model, y1)?;
        result
    }

    /// Samples taken by a direct step instead of the interpolant.
    pub fn direct_samples(&self) -> u64 {
        self.direct_samples
    }

    /// The cubic Hermite interpolant of the last accepted step at `t`
    /// (s, within the step), into `out` (no allocation).
    pub fn interpolate(&self, t: f64, t1: f64, y1: &State, out: &mut State) {
        let t0 = self.y0.t_s;
        let h = t1 - t0;
        let th = ((t - t0) / h).clamp(0.0, 1.0);
        let (t2, t3) = (th * th, th * th * th);
        let h00 = 2.0 * t3 - 3.0 * t2 + 1.0;
        let h10 = (t3 - 2.0 * t2 + th) * h;
        let h01 = -2.0 * t3 + 3.0 * t2;
        let h11 = (t3 - t2) * h;
        for i in 0..out.u_um.len() {
            out.u_um[i] =
                h00 * self.y0.u_um[i] + h10 * self.f0_u[i] + h01 * y1.u_um[i] + h11 * self.f1_u[i];
            out.c[i] = h00 * self.y0.c[i] + h10 * self.f0_c[i] + h01 * y1.c[i] + h11 * self.f1_c[i];
        }
        out.t_s = t;
    }
}
