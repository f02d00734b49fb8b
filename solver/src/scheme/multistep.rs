//! One stepping loop for every IMEX multistep (SBDF) table.
//!
//! A `k`-step semi-implicit BDF scheme for `y' = F_E(y) + F_I(y)` with a
//! fixed step `h` (Ascher, Ruuth & Wetton, SIAM J. Numer. Anal. 32 (1995)
//! 797–823, §3, "SBDF"; the general `k`-step form in Hundsdorfer & Verwer,
//! *Numerical Solution of Time-Dependent Advection-Diffusion-Reaction
//! Equations* (2003), §IV.4.2, eq. (4.12)):
//!
//! ```text
//!   Σ_{j=0..k} α_j y_{n+1-j} = h Σ_{j=1..k} β_j F_E(y_{n+1-j}) + h F_I(y_{n+1})
//! ```
//!
//! `α` are the BDF-k coefficients, `β` the extrapolation weights of order
//! `k`. In porodrop `F_I = [0; D L_N c]`, so `u_{n+1} = r_u / α_0` and
//! `c_{n+1} = c_0 + (I - (h/α_0) D L_N)^{-1} (r_c / α_0 - c_0)` with the
//! inverse built once per `(params, h)` and corrected to `q^T M = q^T`
//! (conservation to round-off). One explicit evaluation per step.
//!
//! **Startup:** the first `k - 1` steps are taken by the named one-step
//! scheme [`MultistepTable::startup`] (ars443, third order: its `k - 1`
//! local errors `O(h^4)` do not lower the global order of SBDF2–4), and the
//! explicit terms of those states are evaluated afterwards for the history.

use super::imex_rk::ImexRk;
use crate::error::Result;
use crate::linalg::Dense;
use crate::model::{with_time, Model, State, Workspace};

/// One SBDF scheme as a table.
#[derive(Debug, Clone, PartialEq)]
pub struct MultistepTable {
    /// Registry name.
    pub name: &'static str,
    /// Design order `k` (= number of steps).
    pub order: u32,
    /// Where the coefficients come from.
    pub source: &'static str,
    /// `α_0 .. α_k`: weights of `y_{n+1}, y_n, ..., y_{n+1-k}`.
    pub alpha: Vec<f64>,
    /// `β_1 .. β_k`: weights of `F_E(y_n), ..., F_E(y_{n+1-k})`.
    pub beta: Vec<f64>,
    /// The IMEX RK scheme that takes the first `k - 1` steps.
    pub startup: &'static str,
}

/// SBDF2 (Ascher, Ruuth & Wetton 1995, eq. (3.4)).
pub fn sbdf2() -> MultistepTable {
    MultistepTable {
        name: "sbdf2",
        order: 2,
        source: "Ascher, Ruuth, Wetton (1995) eq. (3.4)",
        alpha: vec![1.5, -2.0, 0.5],
        beta: vec![2.0, -1.0],
        startup: "ars443",
    }
}

/// SBDF3 (BDF3 with third-order extrapolation; Hundsdorfer & Verwer 2003 §IV.4.2).
pub fn sbdf3() -> MultistepTable {
    MultistepTable {
        name: "sbdf3",
        order: 3,
        source: "Hundsdorfer & Verwer (2003) §IV.4.2, k = 3",
        alpha: vec![11.0 / 6.0, -3.0, 1.5, -1.0 / 3.0],
        beta: vec![3.0, -3.0, 1.0],
        startup: "ars443",
    }
}

/// SBDF4 (BDF4 with fourth-order extrapolation; Hundsdorfer & Verwer 2003 §IV.4.2).
pub fn sbdf4() -> MultistepTable {
    MultistepTable {
        name: "sbdf4",
        order: 4,
        source: "Hundsdorfer & Verwer (2003) §IV.4.2, k = 4",
        alpha: vec![25.0 / 12.0, -4.0, 3.0, -4.0 / 3.0, 0.25],
        beta: vec![4.0, -6.0, 4.0, -1.0],
        startup: "ars443",
    }
}

impl MultistepTable {
    /// Check shapes and the order conditions `Σ α_j = 0`,
    /// `Σ_j α_j (1 - j)^m / m = Σ_j β_j (1 - j)^{m-1}` for `m = 1..k`
    /// (exactness on polynomials of degree `k`, both parts).
    pub fn checked(self) -> Result<Self> {
        let k = self.order as usize;
        let fail = |reason: String| crate::Error::InvalidScheme {
            name: self.name.to_string(),
            reason,
        };
        if self.alpha.len() != k + 1 || self.beta.len() != k {
            return Err(fail("alpha needs k + 1 and beta k entries".into()));
        }
        if self.alpha.iter().sum::<f64>().abs() > 1e-12 {
            return Err(fail("alpha does not sum to zero".into()));
        }
        for m in 1..=k as i32 {
            // y = t^m at t_{n+1-j} = (1 - j) h, h = 1.
            let lhs: f64 = (0..=k)
                .map(|j| self.alpha[j] * (1.0 - j as f64).powi(m))
                .sum();
            let rhs_e: f64 = (1..=k)
                .map(|j| self.beta[j - 1] * m as f64 * (1.0 - j as f64).powi(m - 1))
                .sum();
            let rhs_i = m as f64; // F_I at t_{n+1} = 1
            if (lhs - rhs_e).abs() > 1e-12 || (lhs - rhs_i).abs() > 1e-12 {
                return Err(fail(format!("order condition {m} fails")));
            }
        }
        Ok(self)
    }
}

/// Every multistep table, in registry order.
pub fn tables() -> Vec<MultistepTable> {
    vec![sbdf2(), sbdf3(), sbdf4()]
}

/// Stepper state: table, the inverse, the history ring and buffers.
pub struct Multistep {
    table: MultistepTable,
    h: f64,
    inverse: Dense,
    startup: ImexRk,
    /// History `y_{n}, y_{n-1}, ...` and `F_E` of each, slot `(n - j) mod k`.
    hist_u: Vec<Vec<f64>>,
    hist_c: Vec<Vec<f64>>,
    hist_fu: Vec<Vec<f64>>,
    hist_fc: Vec<Vec<f64>>,
    ru: Vec<f64>,
    rc: Vec<f64>,
    ws: Workspace,
    /// Steps taken so far.
    taken: usize,
    rhs_evals: u64,
}

impl Multistep {
    /// Build `table` for `model` and the fixed step `h` (s).
    pub fn new(model: &Model, table: MultistepTable, h: f64) -> Result<Self> {
        let n = model.n();
        let k = table.order as usize;
        let a0 = table.alpha[0];
        let mut m = model.diffusion_operator().clone();
        m.scale(-h / a0);
        for i in 0..n {
            m[(i, i)] += 1.0;
        }
        let mut inverse = m.inverse()?;
        inverse.correct_weighted_column_sums(&model.grid.q_um, &model.grid.q_um);
        let st = super::imex_tableau(table.startup)
            .unwrap_or_else(|| panic!("startup scheme {} is registered", table.startup))?;
        let mut startup = ImexRk::new(model, st);
        startup.prepare(model, h)?;
        let z = || vec![vec![0.0; n]; k];
        Ok(Multistep {
            table,
            h,
            inverse,
            startup,
            hist_u: z(),
            hist_c: z(),
            hist_fu: z(),
            hist_fc: z(),
            ru: vec![0.0; n],
            rc: vec![0.0; n],
            ws: Workspace::new(n),
            taken: 0,
            rhs_evals: 0,
        })
    }

    /// The fixed step (s).
    pub fn dt(&self) -> f64 {
        self.h
    }

    /// Explicit evaluations so far (startup included).
    pub fn rhs_evals(&self) -> u64 {
        self.rhs_evals + self.startup.rhs_evals()
    }

    /// Advance by one step. Successive calls must continue one trajectory
    /// (the stepper keeps its history).
    pub fn step(&mut self, model: &Model, state: &mut State) -> Result<()> {
        let k = self.table.order as usize;
        let n = model.n();
        let h = self.h;
        // Record y_n and F_E(y_n) in slot n mod k.
        let slot = self.taken % k;
        self.hist_u[slot].copy_from_slice(&state.u_um);
        self.hist_c[slot].copy_from_slice(&state.c);
        model
            .explicit_rhs(
                &state.u_um,
                &state.c,
                &mut self.hist_fu[slot],
                &mut self.hist_fc[slot],
                &mut self.ws,
            )
            .map_err(|e| with_time(e, state.t_s))?;
        self.rhs_evals += 1;
        if self.taken + 1 < k {
            self.startup.step(model, state, h)?;
            self.taken += 1;
            return Ok(());
        }
        let (alpha, beta) = (&self.table.alpha, &self.table.beta);
        self.ru.iter_mut().for_each(|v| *v = 0.0);
        self.rc.iter_mut().for_each(|v| *v = 0.0);
        for j in 1..=k {
            // y_{n+1-j} lives in slot (n + 1 - j) mod k.
            let s = (self.taken + 1 + k - j) % k;
            let (a, b) = (-alpha[j], h * beta[j - 1]);
            for i in 0..n {
                self.ru[i] += a * self.hist_u[s][i] + b * self.hist_fu[s][i];
                self.rc[i] += a * self.hist_c[s][i] + b * self.hist_fc[s][i];
            }
        }
        let a0 = alpha[0];
        let c0 = model.params.c0;
        for i in 0..n {
            state.u_um[i] = self.ru[i] / a0;
            self.rc[i] = self.rc[i] / a0 - c0;
        }
        self.inverse.apply_into(&self.rc, &mut state.c);
        state.c.iter_mut().for_each(|v| *v += c0);
        state.t_s += h;
        self.taken += 1;
        Ok(())
    }
}
