//! One stepping loop for every IMEX Runge–Kutta tableau (see [`super::tableau`]).
//!
//! Split: `D L_N c` implicit; `U` and `-D1 (w∘c)` explicit, evaluated at the
//! stage's own `(u, c)` (no lagged `w`). Because the implicit part is linear
//! and constant, each stage solve is a product with the precomputed inverse
//! `(I - h aI_ii D L_N)^{-1}`, built once per distinct `(h, aI_ii)` and kept.
//! The loop allocates nothing.

use super::tableau::ImexTableau;
use crate::error::Result;
use crate::linalg::Dense;
use crate::model::{with_time, Model, State, Workspace};

/// Stepper state for an IMEX RK scheme: the tableau, the cached stage
/// inverses and every buffer, sized once.
pub struct ImexRk {
    tableau: ImexTableau,
    /// Cache of `(h, aI_ii) -> (I - h aI_ii D L_N)^{-1}`.
    inverses: Vec<(f64, f64, Dense)>,
    ke_u: Vec<Vec<f64>>,
    ke_c: Vec<Vec<f64>>,
    ki_c: Vec<Vec<f64>>,
    stage_u: Vec<f64>,
    stage_c: Vec<f64>,
    rhs_c: Vec<f64>,
    ws: Workspace,
    rhs_evals: u64,
    /// Embedded error estimate of the last step, `h Σ (b_j - b̂_j) F(Y_j)`
    /// (µm and dimensionless); zero for tableaux without an embedding.
    err_u: Vec<f64>,
    err_c: Vec<f64>,
}

/// At most this many cached stage inverses (distinct step sizes); the
/// oldest is dropped first. Adaptive stepping keeps its steps on a ladder
/// (see [`super::adaptive`]) so that a handful of entries is reused.
const MAX_CACHED_INVERSES: usize = 24;

/// The stage inverse `(I - h a D L_N)^{-1}` (`h` in s), with its weighted
/// column sums `q^T M^{-1} = q^T` restored to round-off (they hold exactly
/// for the exact inverse because `q^T D L_N = 0`), so that stage solves
/// conserve the total regulator.
pub(crate) fn stage_inverse(model: &Model, h: f64, a: f64) -> Result<Dense> {
    let n = model.n();
    let mut m = model.diffusion_operator().clone();
    m.scale(-h * a);
    for i in 0..n {
        m[(i, i)] += 1.0;
    }
    let mut inv = m.inverse()?;
    inv.correct_weighted_column_sums(&model.grid.q_um, &model.grid.q_um);
    Ok(inv)
}

impl ImexRk {
    /// A stepper for `tableau` on `model`.
    pub fn new(model: &Model, tableau: ImexTableau) -> Self {
        let n = model.n();
        let s = tableau.stages;
        ImexRk {
            tableau,
            inverses: Vec::new(),
            ke_u: vec![vec![0.0; n]; s],
            ke_c: vec![vec![0.0; n]; s],
            ki_c: vec![vec![0.0; n]; s],
            stage_u: vec![0.0; n],
            stage_c: vec![0.0; n],
            rhs_c: vec![0.0; n],
            ws: Workspace::new(n),
            rhs_evals: 0,
            err_u: vec![0.0; n],
            err_c: vec![0.0; n],
        }
    }

    /// The tableau.
    pub fn tableau(&self) -> &ImexTableau {
        &self.tableau
    }

    /// Explicit right-hand side evaluations so far.
    pub fn rhs_evals(&self) -> u64 {
        self.rhs_evals
    }

    fn inverse_index(&mut self, model: &Model, h: f64, a: f64) -> Result<usize> {
        if let Some(k) = self
            .inverses
            .iter()
            .position(|(hh, aa, _)| *hh == h && *aa == a)
        {
            return Ok(k);
        }
        let inv = stage_inverse(model, h, a)?;
        if self.inverses.len() >= MAX_CACHED_INVERSES {
            self.inverses.remove(0);
        }
        self.inverses.push((h, a, inv));
        Ok(self.inverses.len() - 1)
    }

    /// Prepare the factorisations for step `h` (optional: `step` does it lazily).
    pub fn prepare(&mut self, model: &Model, h: f64) -> Result<()> {
        for i in 0..self.tableau.stages {
            let a = self.tableau.aij(i, i);
            if a != 0.0 {
                self.inverse_index(model, h, a)?;
            }
        }
        Ok(())
    }

    /// Advance `state` by one step `h` (s).
    pub fn step(&mut self, model: &Model, state: &mut State, h: f64) -> Result<()> {
        self.step_impl(model, state, h, false)
    }

    /// True if stage 1 is `y_n` itself (`c_1 = 0`, no implicit weight on it),
    /// so that its right-hand side is `F(y_n)`, reusable across a rejected
    /// step and as the dense-output slope.
    pub fn explicit_first_stage(&self) -> bool {
        self.tableau.c[0] == 0.0 && self.tableau.aij(0, 0) == 0.0
    }

    /// Evaluate stage 1's right-hand side at `state` (requires
    /// [`Self::explicit_first_stage`]): afterwards [`Self::step_reusing`]
    /// skips that evaluation and [`Self::slope`] gives `F(state)`.
    pub fn eval_first_stage(&mut self, model: &Model, state: &State) -> Result<()> {
        debug_assert!(self.explicit_first_stage());
        model
            .explicit_rhs(
                &state.u_um,
                &state.c,
                &mut self.ke_u[0],
                &mut self.ke_c[0],
                &mut self.ws,
            )
            .map_err(|e| with_time(e, state.t_s))?;
        self.rhs_evals += 1;
        model.implicit_rhs(&state.c, &mut self.ki_c[0], &mut self.rhs_c);
        Ok(())
    }

    /// `F(y)` of the state given to the last [`Self::eval_first_stage`]
    /// (or the last step's start): `(du/dt, dc/dt)` into the buffers.
    pub fn slope(&self, du: &mut [f64], dc: &mut [f64]) {
        du.copy_from_slice(&self.ke_u[0]);
        for ((d, a), b) in dc.iter_mut().zip(&self.ke_c[0]).zip(&self.ki_c[0]) {
            *d = a + b;
        }
    }

    /// One step `h` whose stage 1 was already evaluated at `state` by
    /// [`Self::eval_first_stage`] (or by a rejected step from the same state).
    pub fn step_reusing(&mut self, model: &Model, state: &mut State, h: f64) -> Result<()> {
        debug_assert!(self.explicit_first_stage());
        self.step_impl(model, state, h, true)
    }

    /// Embedded error estimate of the last step (`u` in µm, `c`); zero
    /// without an embedding.
    pub fn error_estimate(&self) -> (&[f64], &[f64]) {
        (&self.err_u, &self.err_c)
    }

    fn step_impl(
        &mut self,
        model: &Model,
        state: &mut State,
        h: f64,
        first_ready: bool,
    ) -> Result<()> {
        let s = self.tableau.stages;
        let n = model.n();
        let stiffly = self.tableau.stiffly_accurate();
        for i in 0..s {
            if i == 0 && first_ready {
                continue;
            }
            // Assemble the stage right-hand sides from earlier stages.
            self.stage_u.copy_from_slice(&state.u_um);
            self.rhs_c.copy_from_slice(&state.c);
            for j in 0..i {
                let (ae, ai) = (self.tableau.aej(i, j), self.tableau.aij(i, j));
                if ae != 0.0 {
                    let f = h * ae;
                    for k in 0..n {
                        self.stage_u[k] += f * self.ke_u[j][k];
                        self.rhs_c[k] += f * self.ke_c[j][k];
                    }
                }
                if ai != 0.0 {
                    let f = h * ai;
                    for k in 0..n {
                        self.rhs_c[k] += f * self.ki_c[j][k];
                    }
                }
            }
            let aii = self.tableau.aij(i, i);
            if aii != 0.0 {
                // (I - h a D L_N)^{-1} maps constants to themselves: apply it
                // to the deviation from c_0 to keep round-off small.
                let idx = self.inverse_index(model, h, aii)?;
                let c0 = model.params.c0;
                self.rhs_c.iter_mut().for_each(|v| *v -= c0);
                self.inverses[idx]
                    .2
                    .apply_into(&self.rhs_c, &mut self.stage_c);
                self.stage_c.iter_mut().for_each(|v| *v += c0);
            } else {
                self.stage_c.copy_from_slice(&self.rhs_c);
            }
            if stiffly && i == s - 1 {
                break; // the last stage is the new solution
            }
            model
                .explicit_rhs(
                    &self.stage_u,
                    &self.stage_c,
                    &mut self.ke_u[i],
                    &mut self.ke_c[i],
                    &mut self.ws,
                )
                .map_err(|e| with_time(e, state.t_s + self.tableau.c[i] * h))?;
            self.rhs_evals += 1;
            model.implicit_rhs(&self.stage_c, &mut self.ki_c[i], &mut self.rhs_c);
        }
        if let (Some(beh), Some(bih)) = (&self.tableau.be_hat, &self.tableau.bi_hat) {
            self.err_u.iter_mut().for_each(|v| *v = 0.0);
            self.err_c.iter_mut().for_each(|v| *v = 0.0);
            for j in 0..s {
                let de = h * (self.tableau.be[j] - beh[j]);
                let di = h * (self.tableau.bi[j] - bih[j]);
                if de == 0.0 && di == 0.0 {
                    continue;
                }
                for k in 0..n {
                    self.err_u[k] += de * self.ke_u[j][k];
                    self.err_c[k] += de * self.ke_c[j][k] + di * self.ki_c[j][k];
                }
            }
        }
        if stiffly {
            state.u_um.copy_from_slice(&self.stage_u);
            state.c.copy_from_slice(&self.stage_c);
        } else {
            for j in 0..s {
                let (be, bi) = (h * self.tableau.be[j], h * self.tableau.bi[j]);
                for k in 0..n {
                    state.u_um[k] += be * self.ke_u[j][k];
                    state.c[k] += be * self.ke_c[j][k] + bi * self.ki_c[j][k];
                }
            }
        }
        state.t_s += h;
        Ok(())
    }
}
