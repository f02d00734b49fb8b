//! Linearised IMEX Runge–Kutta: the Jacobian of the whole right-hand side,
//! frozen at the start of each step, is the implicit part.
//!
//! **Why.** With the plain split ([`super::imex_rk`]: diffusion implicit,
//! everything else explicit) the explicit part has a large *positive* real
//! eigenvalue — the active stress `-(c w[T(c)])'`, whose rate
//! `≈ ξ c |T'(c)| / η_eff` reaches 20–100 1/s in saturated and transient
//! states (Pe 9.5 to 13) — which the implicit diffusion cancels in the full
//! Jacobian (whose largest real part stays below 0.5 1/s). Explicit stages
//! cannot follow that cancellation, so every plain IMEX and ETD scheme is
//! stability-limited to steps of 0.05–0.3 s there (measured: see
//! `solver/examples/stiff_probe.rs` and the report's speed section).
//!
//! **Scheme.** At the start of a step, at `y_n`, form the Jacobian `J_n` of
//! `F` (analytic, below) and split `F(y) = E(y) + I(y)` with the affine
//! implicit part `I(y) = J_n (y - y_n)` and `E = F - I`. Both parts are
//! smooth, so any IMEX RK tableau keeps its order (the split is additive
//! and constant over the step); the explicit remainder has Jacobian
//! `F'(y) - J_n = O(h)` over the step, so the explicit stability limit no
//! longer bites. With a constant implicit diagonal `γ` (ARS(4,4,3):
//! `γ = 1/2`) each step needs one LU of `I - h γ J_n` (size `2N`), and each
//! stage one solve; `I(Y_i)` is recovered as `(Z_i - R_i) / (h γ)` without a
//! product. With [`Coupling::Regulator`] only the `c`–`c` block is implicit
//! (size `N`), `u` stays explicit.
//!
//! **Jacobian** (notation of [`crate::model`]): `ŵ = W_u u + W_T T(c)`,
//! `w = P ŵ` with `P = I - γ r g1 qᵀ`, `r = ρ_f / (L (1 + γ ρ_f <G1>))`;
//! `U = Q ŵ` with `Q = r 1 qᵀ - ρ_f P`; `dc = A (w∘c) + D L_N (c - c_0)`:
//!
//! ```text
//!   ∂U/∂u = Q W_u               ∂U/∂c = Q W_T diag(T'(c))
//!   ∂dc/∂u = A diag(c) P W_u    ∂dc/∂c = A diag(c) P W_T diag(T'(c)) + A diag(w) + D L_N
//! ```
//!
//! `Q W_u`, `Q W_T`, `P W_u`, `P W_T` are built once; a step costs one
//! `N × N × 2N` product and one LU ([`crate::linalg::LuInPlace`]: faer's
//! in-place LU, allocation-free). Rows 0 and `N-1` of `diag(c) P W` vanish (`w = 0` at
//! the ends), so `qᵀ ∂dc/∂· = qᵀ D L_N = 0`: the total regulator is still
//! conserved to round-off.

use super::tableau::ImexTableau;
use crate::error::{Error, Result};
use crate::linalg::{Dense, LuInPlace};
use crate::model::{with_time, Model, State, Workspace};

/// Which blocks of the Jacobian are implicit.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Coupling {
    /// The whole `2N × 2N` Jacobian (`u` and `c` coupled).
    Full,
    /// Only `∂dc/∂c` (`N × N`); `u` and the `c`–`u` coupling stay explicit.
    Regulator,
}

/// Stepper state: constant operators, the per-step Jacobian and its LU,
/// and every buffer (sized once; the step allocates nothing).
pub struct LinearisedImex {
    tableau: ImexTableau,
    coupling: Coupling,
    /// The implicit diagonal `γ` of the tableau.
    gamma: f64,
    /// Chebyshev nodes `N`.
    nodes: usize,
    /// `[P W_u | P W_T]` (`N × 2N`).
    pw: Dense,
    /// `Q W_u`, `Q W_T` (`N × N`).
    qw_u: Dense,
    qw_t: Dense,
    /// Scratch `diag(c) [P W_u | P W_T]` (`N × 2N`).
    c_pw: Dense,
    /// Scratch `A diag(c) [P W_u | P W_T]` (`N × 2N`).
    a_c_pw: Dense,
    /// The implicit operator `J_n` (`2N × 2N`, or `N × N` for `Regulator`).
    jac: Dense,
    /// LU of `I - h γ J_n`.
    lu: LuInPlace,
    /// `T'(c)` at the step's start (kg µm⁻¹ s⁻², per node).
    tension_slope: Vec<f64>,
    /// Advection velocity `w` at the step's start (µm/s, per node).
    w_um_s: Vec<f64>,
    /// Active tension `T(c)` (scratch of the advection velocity).
    tension: Vec<f64>,
    /// Explicit stage values `E_j = F(Y_j) - I(Y_j)` (`2N` each).
    explicit: Vec<Vec<f64>>,
    /// Implicit stage values `I(Y_j) = J_n (Y_j - y_n)` (`2N` each).
    implicit: Vec<Vec<f64>>,
    /// `R = h Σ_{j<i} (a^E_ij E_j + a^I_ij I_j)` of the current stage.
    history: Vec<f64>,
    /// Stage increment `Z_i = Y_i - y_n`.
    increment: Vec<f64>,
    /// `F` at the current stage.
    rhs: Vec<f64>,
    /// The current stage `Y_i = [u; c]`.
    stage: Vec<f64>,
    ws: Workspace,
    scratch: Vec<f64>,
    rhs_evals: u64,
    jacobians: u64,
}

impl LinearisedImex {
    /// A stepper for `tableau` (every implicit stage with the same diagonal
    /// `γ`, the first stage explicit) on `model`.
    pub fn new(model: &Model, tableau: ImexTableau, coupling: Coupling) -> Result<Self> {
        let s = tableau.stages;
        let gamma = tableau.aij(s - 1, s - 1);
        let ok = tableau.aij(0, 0) == 0.0 && (1..s).all(|i| tableau.aij(i, i) == gamma);
        if !ok || gamma <= 0.0 {
            return Err(Error::Invalid(format!(
                "{}: the linearised loop needs an explicit first stage and one implicit diagonal",
                tableau.name
            )));
        }
        let n = model.n();
        let p = &model.params;
        let (w_u, w_t, g1, den) = model.mechanics_operators();
        let q = &model.grid.q_um;
        let r = p.rho_f() / (model.grid.length_um * den);
        // P W = W - γ r g1 (qᵀ W); Q W = r 1 (qᵀ W) - ρ_f P W.
        let project = |wm: &Dense| {
            let qt: Vec<f64> = (0..n)
                .map(|j| (0..n).map(|i| q[i] * wm[(i, j)]).sum())
                .collect();
            let mut pw = wm.clone();
            for i in 0..n {
                for j in 0..n {
                    pw[(i, j)] -= p.gamma * r * g1[i] * qt[j];
                }
            }
            let mut qw = Dense::zeros(n, n);
            for i in 0..n {
                for j in 0..n {
                    qw[(i, j)] = r * qt[j] - p.rho_f() * pw[(i, j)];
                }
            }
            (pw, qw)
        };
        let (pw_u, qw_u) = project(w_u);
        let (pw_t, qw_t) = project(w_t);
        let mut pw = Dense::zeros(n, 2 * n);
        for i in 0..n {
            pw.row_mut(i)[..n].copy_from_slice(pw_u.row(i));
            pw.row_mut(i)[n..].copy_from_slice(pw_t.row(i));
        }
        let size = match coupling {
            Coupling::Full => 2 * n,
            Coupling::Regulator => n,
        };
        let z = || vec![0.0; 2 * n];
        Ok(LinearisedImex {
            tableau,
            coupling,
            gamma,
            nodes: n,
            pw,
            qw_u,
            qw_t,
            c_pw: Dense::zeros(n, 2 * n),
            a_c_pw: Dense::zeros(n, 2 * n),
            jac: Dense::zeros(size, size),
            lu: LuInPlace::new(size),
            tension_slope: vec![0.0; n],
            w_um_s: vec![0.0; n],
            tension: vec![0.0; n],
            explicit: vec![z(); s],
            implicit: vec![z(); s],
            history: z(),
            increment: z(),
            rhs: z(),
            stage: z(),
            ws: Workspace::new(n),
            scratch: vec![0.0; n],
            rhs_evals: 0,
            jacobians: 0,
        })
    }

    /// Explicit right-hand-side evaluations so far.
    pub fn rhs_evals(&self) -> u64 {
        self.rhs_evals
    }

    /// Jacobians formed (and factored) so far: one per step.
    pub fn jacobians(&self) -> u64 {
        self.jacobians
    }

    /// The implicit operator of the last step (`2N × 2N` for
    /// [`Coupling::Full`], the `c`–`c` block for [`Coupling::Regulator`]).
    pub fn jacobian(&self) -> &Dense {
        &self.jac
    }

    /// `[P W_u | P W_T]` and `[Q W_u | Q W_T]` (each `N × 2N`), for
    /// matrix-free products with `J` (`crate::orbit::period_map`).
    pub(crate) fn mechanics_blocks(&self) -> (&Dense, Dense) {
        let n = self.nodes;
        let mut qw = Dense::zeros(n, 2 * n);
        for i in 0..n {
            qw.row_mut(i)[..n].copy_from_slice(self.qw_u.row(i));
            qw.row_mut(i)[n..].copy_from_slice(self.qw_t.row(i));
        }
        (&self.pw, qw)
    }

    /// Form `J` at `(u, c)` into `self.jac` (no allocation).
    pub fn assemble(&mut self, model: &Model, u: &[f64], c: &[f64]) -> Result<()> {
        let n = self.nodes;
        model.advection_velocity_into(u, c, &mut self.tension, &mut self.w_um_s)?;
        let xi = model.params.xi();
        for (t, &cj) in self.tension_slope.iter_mut().zip(c) {
            *t = -xi / ((1.0 + cj) * (1.0 + cj));
        }
        let full = self.coupling == Coupling::Full;
        let lo = if full { 0 } else { n };
        // B = diag(c) [P W_u | P W_T] (only the columns needed).
        for i in 0..n {
            let (src, dst) = (self.pw.row(i), self.c_pw.row_mut(i));
            for j in lo..2 * n {
                dst[j] = c[i] * src[j];
            }
        }
        // M = A B.
        let a = model.advection_operator();
        for i in 0..n {
            let dst = self.a_c_pw.row_mut(i);
            dst[lo..].iter_mut().for_each(|v| *v = 0.0);
            for k in 0..n {
                let aik = a[(i, k)];
                if aik == 0.0 {
                    continue;
                }
                let brow = &self.c_pw.data[k * 2 * n + lo..(k + 1) * 2 * n];
                for (d, &bv) in dst[lo..].iter_mut().zip(brow) {
                    *d += aik * bv;
                }
            }
        }
        let dl = model.diffusion_operator();
        let off = if full { n } else { 0 };
        for i in 0..n {
            let mrow = self.a_c_pw.row(i);
            let (arow, drow) = (a.row(i), dl.row(i));
            let jrow = self.jac.row_mut(off + i);
            if full {
                jrow[..n].copy_from_slice(&mrow[..n]);
            }
            for j in 0..n {
                jrow[off + j] =
                    mrow[n + j] * self.tension_slope[j] + arow[j] * self.w_um_s[j] + drow[j];
            }
        }
        if full {
            for i in 0..n {
                let (qu, qt) = (self.qw_u.row(i), self.qw_t.row(i));
                let jrow = self.jac.row_mut(i);
                jrow[..n].copy_from_slice(qu);
                for j in 0..n {
                    jrow[n + j] = qt[j] * self.tension_slope[j];
                }
            }
        }
        self.jacobians += 1;
        Ok(())
    }

    /// `F(y)` of the stage `y = [u; c]` into `self.rhs`.
    fn eval(&mut self, model: &Model, t: f64) -> Result<()> {
        let n = self.nodes;
        let (yu, yc) = self.stage.split_at(n);
        let (fu, fc) = self.rhs.split_at_mut(n);
        model
            .explicit_rhs(yu, yc, fu, fc, &mut self.ws)
            .map_err(|e| with_time(e, t))?;
        model.implicit_rhs(yc, &mut self.scratch, &mut self.tension);
        for (a, b) in fc.iter_mut().zip(&self.scratch) {
            *a += b;
        }
        self.rhs_evals += 1;
        Ok(())
    }

    /// Advance `state` by one step `h` (s).
    pub fn step(&mut self, model: &Model, state: &mut State, h: f64) -> Result<()> {
        let n = self.nodes;
        let s = self.tableau.stages;
        let t = state.t_s;
        self.assemble(model, &state.u_um, &state.c)
            .map_err(|e| with_time(e, t))?;
        let hg = h * self.gamma;
        self.lu
            .factor_shifted(&self.jac, -hg)
            .map_err(|e| with_blow_up(e, t))?;
        let stiffly = self.tableau.stiffly_accurate();
        let lo = if self.coupling == Coupling::Full {
            0
        } else {
            n
        };
        for st in 0..s {
            // R = h Σ_{j<st} (aE E_j + aI I_j).
            self.history.iter_mut().for_each(|v| *v = 0.0);
            for j in 0..st {
                let (ae, ai) = (h * self.tableau.aej(st, j), h * self.tableau.aij(st, j));
                for k in 0..2 * n {
                    self.history[k] += ae * self.explicit[j][k] + ai * self.implicit[j][k];
                }
            }
            self.increment.copy_from_slice(&self.history);
            if st == 0 {
                self.implicit[0].iter_mut().for_each(|v| *v = 0.0); // Z_0 = 0
            } else {
                self.lu
                    .solve_in_place(&mut self.increment[lo..])
                    .map_err(|e| with_blow_up(e, t))?;
                for k in 0..2 * n {
                    self.implicit[st][k] = (self.increment[k] - self.history[k]) / hg;
                }
            }
            for k in 0..n {
                self.stage[k] = state.u_um[k] + self.increment[k];
                self.stage[n + k] = state.c[k] + self.increment[n + k];
            }
            if stiffly && st == s - 1 {
                break;
            }
            let ts = t + self.tableau.c[st] * h;
            self.eval(model, ts)?;
            for k in 0..2 * n {
                self.explicit[st][k] = self.rhs[k] - self.implicit[st][k];
            }
        }
        if stiffly {
            state.u_um.copy_from_slice(&self.stage[..n]);
            state.c.copy_from_slice(&self.stage[n..]);
        } else {
            for j in 0..s {
                let (be, bi) = (h * self.tableau.be[j], h * self.tableau.bi[j]);
                for k in 0..n {
                    state.u_um[k] += be * self.explicit[j][k] + bi * self.implicit[j][k];
                    state.c[k] += be * self.explicit[j][n + k] + bi * self.implicit[j][n + k];
                }
            }
        }
        state.t_s += h;
        if let Some(j) = state.c.iter().position(|v| !v.is_finite()) {
            return Err(Error::BlowUp {
                t_s: state.t_s,
                cause: format!("c is not finite at node {j}"),
            });
        }
        Ok(())
    }
}

/// A singular step matrix is a blow-up of the run at `t` (its state has
/// left the range where `I - h γ J` is invertible).
fn with_blow_up(e: Error, t_s: f64) -> Error {
    match e {
        Error::LinearAlgebra(cause) => Error::BlowUp {
            t_s,
            cause: format!("linearised step matrix: {cause}"),
        },
        other => other,
    }
}
