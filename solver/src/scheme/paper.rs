//! The paper's own scheme (Appendix A), faithfully: per Euler step,
//!
//! 1. the monolithic collocation system for `(u, U, v, p)` at `t + Δt` with
//!    `T(c^t)`:
//!    `u - Δt U = u^t`; eq. (a) and eq. (b) at the interior nodes;
//!    the stress-free condition `S = 0` and no permeation `U = v` at both
//!    ends; incompressibility `ρ_g U' + ρ_f v' = 0` at the nodes;
//! 2. the semi-implicit advection–diffusion solve
//!    `(1 - Δt D_c ∂_xx + Δt ∂_x w^t) c = c^t` at the interior nodes, with
//!    the no-flux rows `c' = 0` at both ends (`w = 0` there), where `w^t` is
//!    the `v - U` just obtained in step 1 (from `c^t`).
//!
//! **Rank.** With incompressibility collocated at all `N` nodes the
//! monolithic matrix has rank `4N - 1`: `D1` annihilates constants, so the
//! `N` incompressibility rows only say `ρ_g U + ρ_f v = const` (`N - 1`
//! conditions) and one condition is missing (see the test
//! `monolithic_matrix_rank_deficiency`). We replace the incompressibility
//! row at `x = 0` by the global force balance `∫ U dx = 0` (Clenshaw–Curtis
//! weights), the exact consequence of the two stress-free ends and constant
//! friction (the paper's no-net-motion argument). The matrix is constant:
//! it is inverted once. The paper solved both systems with GMRES and an ILU
//! preconditioner; we use dense LU, which solves the same linear systems.

use crate::error::{Error, Result};
use crate::linalg::{Dense, Lu};
use crate::model::{Model, State};

/// Which row replaces the redundant incompressibility row.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Closure {
    /// Keep all `N` incompressibility rows (singular: rank `4N - 1`).
    None,
    /// Replace the row at `x = 0` by `∫ U dx = 0` (used by the scheme).
    GlobalForceBalance,
}

/// Assemble the monolithic `4N × 4N` mechanics matrix for step `dt` (s);
/// unknowns ordered `[u, U, v, p]`. With `dt = 0` it is the instantaneous
/// mechanics of a given `u`.
pub fn monolithic_matrix(model: &Model, dt: f64, closure: Closure) -> Dense {
    let p = &model.params;
    let g = &model.grid;
    let n = g.n;
    let (rg, rf) = (p.rho_g, p.rho_f());
    let (iu, iuu, iv, ip) = (0, n, 2 * n, 3 * n);
    let mut a = Dense::zeros(4 * n, 4 * n);
    for i in 0..n {
        // u - dt U = u^t
        a[(i, iu + i)] = 1.0;
        a[(i, iuu + i)] = -dt;
        let (ra, rb, rc) = (n + i, 2 * n + i, 3 * n + i);
        if i == 0 || i == n - 1 {
            // S = ρg(E u' + ηg U') + ρf ηf v' - p = -ρg T(c)
            for j in 0..n {
                a[(ra, iu + j)] = rg * p.youngs_modulus * g.d1[(i, j)];
                a[(ra, iuu + j)] = rg * p.eta_g * g.d1[(i, j)];
                a[(ra, iv + j)] = rf * p.eta_f * g.d1[(i, j)];
            }
            a[(ra, ip + i)] -= 1.0;
            // U = v
            a[(rb, iuu + i)] = 1.0;
            a[(rb, iv + i)] = -1.0;
        } else {
            for j in 0..n {
                // (a) ρf ηf v'' + ρg ηg U'' + ρg E u'' - ρg γ U - p' = -ρg T'
                a[(ra, iv + j)] = rf * p.eta_f * g.d2[(i, j)];
                a[(ra, iuu + j)] = rg * p.eta_g * g.d2[(i, j)];
                a[(ra, iu + j)] = rg * p.youngs_modulus * g.d2[(i, j)];
                a[(ra, ip + j)] = -g.d1[(i, j)];
                // (b) ηf v'' - ρg β (v - U) - p' = 0
                a[(rb, iv + j)] = p.eta_f * g.d2[(i, j)];
                a[(rb, ip + j)] = -g.d1[(i, j)];
            }
            a[(ra, iuu + i)] -= rg * p.gamma;
            a[(rb, iv + i)] -= rg * p.beta;
            a[(rb, iuu + i)] += rg * p.beta;
        }
        // (c) (ρg U + ρf v)' = 0
        if i == 0 && closure == Closure::GlobalForceBalance {
            for j in 0..n {
                a[(rc, iuu + j)] = g.q_um[j];
            }
        } else {
            for j in 0..n {
                a[(rc, iuu + j)] = rg * g.d1[(i, j)];
                a[(rc, iv + j)] = rf * g.d1[(i, j)];
            }
        }
    }
    a
}

/// Right-hand side of the monolithic system for the state `(u^t, c^t)`.
pub fn monolithic_rhs(model: &Model, state: &State, out: &mut [f64], tension: &mut [f64]) {
    let p = &model.params;
    let g = &model.grid;
    let n = g.n;
    for (t, &c) in tension.iter_mut().zip(&state.c) {
        *t = p.tension(c);
    }
    out.iter_mut().for_each(|v| *v = 0.0);
    out[..n].copy_from_slice(&state.u_um);
    for i in 0..n {
        out[n + i] = if i == 0 || i == n - 1 {
            -p.rho_g * tension[i]
        } else {
            -p.rho_g * crate::linalg::dot(g.d1.row(i), tension)
        };
    }
}

/// The paper's scheme: explicit inverse of the monolithic matrix (constant)
/// and one LU of the advection–diffusion matrix per step.
pub struct PaperScheme {
    dt: f64,
    inverse: Dense,
    rhs: Vec<f64>,
    sol: Vec<f64>,
    tension: Vec<f64>,
    w: Vec<f64>,
    cmat: Dense,
    steps: u64,
}

impl PaperScheme {
    /// Build for `model` with the fixed step `dt` (s).
    pub fn new(model: &Model, dt: f64) -> Result<Self> {
        let n = model.n();
        let a = monolithic_matrix(model, dt, Closure::GlobalForceBalance);
        let inverse = a.inverse().map_err(|_| {
            Error::LinearAlgebra(format!(
                "the paper scheme's mechanics matrix is singular at gamma = {}",
                model.params.gamma
            ))
        })?;
        Ok(PaperScheme {
            dt,
            inverse,
            rhs: vec![0.0; 4 * n],
            sol: vec![0.0; 4 * n],
            tension: vec![0.0; n],
            w: vec![0.0; n],
            cmat: Dense::zeros(n, n),
            steps: 0,
        })
    }

    /// The fixed step (s).
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// Steps taken.
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// Solve the mechanics for `(u^t, c^t)`: returns `[u, U, v, p]` at `t + dt`.
    pub fn solve_mechanics(&mut self, model: &Model, state: &State) -> &[f64] {
        monolithic_rhs(model, state, &mut self.rhs, &mut self.tension);
        self.inverse.apply_into(&self.rhs, &mut self.sol);
        &self.sol
    }

    /// One Euler step of the paper's scheme.
    pub fn step(&mut self, model: &Model, state: &mut State) -> Result<()> {
        let n = model.n();
        let dt = self.dt;
        let d = model.params.diffusion_um2_s;
        self.solve_mechanics(model, state);
        for i in 0..n {
            self.w[i] = self.sol[2 * n + i] - self.sol[n + i];
        }
        let g = &model.grid;
        // (1 - dt D ∂xx + dt ∂x(w ·)) c = c^t at interior nodes; c' = 0 at the ends.
        for i in 0..n {
            let row = self.cmat.row_mut(i);
            if i == 0 || i == n - 1 {
                row.copy_from_slice(g.d1.row(i));
                continue;
            }
            for j in 0..n {
                row[j] = -dt * d * g.d2[(i, j)] + dt * g.d1[(i, j)] * self.w[j];
            }
            row[i] += 1.0;
        }
        let mut c_new = state.c.clone();
        c_new[0] = 0.0;
        c_new[n - 1] = 0.0;
        Lu::new(&self.cmat)?.solve_in_place(&mut c_new)?;
        state.u_um.copy_from_slice(&self.sol[..n]);
        state.c = c_new;
        state.t_s += dt;
        self.steps += 1;
        Ok(())
    }
}
