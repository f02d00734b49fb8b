//! Exponential time differencing: ETDRK4 of Cox & Matthews, J. Comput. Phys.
//! 176 (2002) 430–455, eqs. (26)–(29), for `y' = L y + N(y)`.
//!
//! Split: `L = [0; D L_N]` — the linear diffusion of `c` (acting on
//! `c - c_0`, which it shares the null space of) is integrated exactly; the
//! mechanics `U` and the advection `-D1 (w∘c)` form `N`, evaluated at the
//! stage's own `(u, c)`. On `u` (where `L = 0`) every φ-function is the
//! scalar `1/k!`, so the `u` update is the Cox–Matthews combination with
//! weights `h/6 (1, 2, 2, 1)`. In φ notation (Hochbruck & Ostermann, Acta
//! Numerica 19 (2010) 209–286, §2.3, `z = hL`):
//!
//! ```text
//!   a = e^{z/2} y + (h/2) φ1(z/2) N(y)
//!   b = e^{z/2} y + (h/2) φ1(z/2) N(a)
//!   c = e^{z/2} a + (h/2) φ1(z/2) (2 N(b) - N(y))
//!   y+ = e^{z} y + h [ (φ1 - 3φ2 + 4φ3) N(y) + 2(φ2 - 2φ3)(N(a) + N(b))
//!                      + (4φ3 - φ2) N(c) ]
//! ```
//!
//! The dense matrices `φ_k(hL)` (`k = 0..3`) are computed once per
//! `(params, h)` by [`phi_functions`] (scaling and *modified* squaring,
//! Skaflestad & Wright, Appl. Numer. Math. 59 (2009) 783–799), never by an
//! eigendecomposition (`D L_N` is non-normal). Each is then corrected so
//! that `q^T φ_k = q^T / k!` (exact for `q^T L = 0`): the total regulator is
//! conserved to round-off. The step allocates nothing.

use crate::error::Result;
use crate::linalg::Dense;
use crate::model::{with_time, Model, State, Workspace};

/// Taylor degree of the φ-functions of the scaled matrix (`‖B‖_1 ≤ 1/2`):
/// truncation `≤ 0.5^17 / 17! ≈ 2e-20` relative to `φ_k(0) = 1/k!`.
const TAYLOR_DEGREE: usize = 16;

fn norm1(a: &Dense) -> f64 {
    (0..a.cols)
        .map(|j| (0..a.rows).map(|i| a[(i, j)].abs()).sum::<f64>())
        .fold(0.0, f64::max)
}

fn axpy(dst: &mut Dense, s: f64, x: &Dense) {
    for (d, v) in dst.data.iter_mut().zip(&x.data) {
        *d += s * v;
    }
}

/// `[φ0(A), φ1(A), φ2(A), φ3(A)]` with `φ0 = e^z`, `φ_{k+1}(z) = (φ_k(z) -
/// 1/k!) / z`, for a square matrix `A`, by scaling and modified squaring:
/// `B = A / 2^s` with `‖B‖_1 ≤ 1/2`, Taylor series `φ_k(B) = Σ_j B^j/(j+k)!`
/// to degree 16, then `s` times the doubling identities (Skaflestad & Wright
/// 2009, eq. (2.7))
///
/// ```text
///   φ_k(2z) = 2^{-k} [ φ_0(z) φ_k(z) + Σ_{j=1..k} φ_j(z) / (k-j)! ].
/// ```
///
/// Cost `16 + 4 s` matrix products of size `n`.
pub fn phi_functions(a: &Dense) -> [Dense; 4] {
    assert_eq!(a.rows, a.cols, "phi_functions of a non-square matrix");
    let n = a.rows;
    let nrm = norm1(a);
    let s = if nrm > 0.5 {
        (nrm / 0.5).log2().ceil() as i32
    } else {
        0
    };
    let mut b = a.clone();
    b.scale(0.5f64.powi(s));
    let mut fact = [1.0f64; TAYLOR_DEGREE + 5];
    for k in 1..fact.len() {
        fact[k] = fact[k - 1] * k as f64;
    }
    let mut phi: [Dense; 4] = std::array::from_fn(|_| Dense::zeros(n, n));
    let mut power = Dense::identity(n);
    for j in 0..=TAYLOR_DEGREE {
        if j > 0 {
            power = power.matmul(&b);
        }
        for (k, p) in phi.iter_mut().enumerate() {
            axpy(p, 1.0 / fact[j + k], &power);
        }
    }
    for _ in 0..s {
        let [p0, p1, p2, p3] = &phi;
        let mut n0 = p0.matmul(p0);
        let mut n1 = p0.matmul(p1);
        axpy(&mut n1, 1.0, p1);
        n1.scale(0.5);
        let mut n2 = p0.matmul(p2);
        axpy(&mut n2, 1.0, p1);
        axpy(&mut n2, 1.0, p2);
        n2.scale(0.25);
        let mut n3 = p0.matmul(p3);
        axpy(&mut n3, 0.5, p1);
        axpy(&mut n3, 1.0, p2);
        axpy(&mut n3, 1.0, p3);
        n3.scale(0.125);
        std::mem::swap(&mut n0, &mut phi[0]);
        phi[1] = n1;
        phi[2] = n2;
        phi[3] = n3;
    }
    phi
}

/// The same four functions by an independent route: the plain exponential
/// (scaling and squaring of its Taylor series) of the augmented matrix
/// `[[A, I, 0, 0], [0, 0, I, 0], [0, 0, 0, I], [0, 0, 0, 0]]`, whose first
/// block row is `[φ0(A), φ1(A), φ2(A), φ3(A)]` (Sidje, ACM TOMS 24 (1998),
/// Theorem 1). Four times the size: for tests only.
pub fn phi_functions_augmented(a: &Dense) -> [Dense; 4] {
    let n = a.rows;
    let mut m = Dense::zeros(4 * n, 4 * n);
    for i in 0..n {
        for j in 0..n {
            m[(i, j)] = a[(i, j)];
        }
        for blk in 0..3 {
            m[(blk * n + i, (blk + 1) * n + i)] = 1.0;
        }
    }
    let e = &phi_functions(&m)[0];
    std::array::from_fn(|k| {
        let mut out = Dense::zeros(n, n);
        for i in 0..n {
            for j in 0..n {
                out[(i, j)] = e[(i, k * n + j)];
            }
        }
        out
    })
}

/// ETDRK4 for one model and one fixed step: the six constant matrices and
/// every buffer.
pub struct Etdrk4 {
    h: f64,
    /// `e^{hL}`, `e^{hL/2}`.
    e_full: Dense,
    e_half: Dense,
    /// `(h/2) φ1(hL/2)`.
    q_half: Dense,
    /// `h (φ1 - 3φ2 + 4φ3)`, `2h (φ2 - 2φ3)`, `h (4φ3 - φ2)` at `hL`.
    f1: Dense,
    f2: Dense,
    f3: Dense,
    nu: [Vec<f64>; 4],
    nc: [Vec<f64>; 4],
    su: Vec<f64>,
    sc: Vec<f64>,
    au: Vec<f64>,
    ac: Vec<f64>,
    e2c: Vec<f64>,
    tmp: Vec<f64>,
    tmp2: Vec<f64>,
    ws: Workspace,
    rhs_evals: u64,
}

impl Etdrk4 {
    /// Build the matrices for `model` and the step `h` (s).
    pub fn new(model: &Model, h: f64) -> Result<Self> {
        let n = model.n();
        let q = &model.grid.q_um;
        let scaled = |f: f64| {
            let mut m = model.diffusion_operator().clone();
            m.scale(f);
            m
        };
        let full = phi_functions(&scaled(h));
        let half = phi_functions(&scaled(0.5 * h));
        let combo = |w: [f64; 3], s: f64| {
            let mut m = Dense::zeros(n, n);
            for (k, wk) in w.iter().enumerate() {
                axpy(&mut m, s * wk, &full[k + 1]);
            }
            m
        };
        let conserve = |mut m: Dense, t: f64| {
            let target: Vec<f64> = q.iter().map(|v| v * t).collect();
            m.correct_weighted_column_sums(q, &target);
            m
        };
        let mut e_full = full[0].clone();
        let mut e_half = half[0].clone();
        let mut q_half = half[1].clone();
        q_half.scale(0.5 * h);
        e_full = conserve(e_full, 1.0);
        e_half = conserve(e_half, 1.0);
        q_half = conserve(q_half, 0.5 * h);
        let f1 = conserve(combo([1.0, -3.0, 4.0], h), h / 6.0);
        let f2 = conserve(combo([0.0, 2.0, -4.0], h), h / 3.0);
        let f3 = conserve(combo([0.0, -1.0, 4.0], h), h / 6.0);
        if [&e_full, &e_half, &q_half, &f1, &f2, &f3]
            .iter()
            .any(|m| m.data.iter().any(|v| !v.is_finite()))
        {
            return Err(crate::Error::LinearAlgebra(format!(
                "phi-functions of h D L_N are not finite at h = {h}"
            )));
        }
        let z = || vec![0.0; n];
        Ok(Etdrk4 {
            h,
            e_full,
            e_half,
            q_half,
            f1,
            f2,
            f3,
            nu: [z(), z(), z(), z()],
            nc: [z(), z(), z(), z()],
            su: z(),
            sc: z(),
            au: z(),
            ac: z(),
            e2c: z(),
            tmp: z(),
            tmp2: z(),
            ws: Workspace::new(n),
            rhs_evals: 0,
        })
    }

    /// The step this stepper was built for (s).
    pub fn dt(&self) -> f64 {
        self.h
    }

    /// Explicit right-hand-side evaluations so far (four per step).
    pub fn rhs_evals(&self) -> u64 {
        self.rhs_evals
    }

    /// `N` of the stage `(su, sc)` into slot `k`.
    fn eval(&mut self, model: &Model, k: usize, t: f64) -> Result<()> {
        model
            .explicit_rhs(
                &self.su,
                &self.sc,
                &mut self.nu[k],
                &mut self.nc[k],
                &mut self.ws,
            )
            .map_err(|e| with_time(e, t))?;
        self.rhs_evals += 1;
        Ok(())
    }

    /// Advance `state` by the step `h` given to [`Etdrk4::new`].
    pub fn step(&mut self, model: &Model, state: &mut State) -> Result<()> {
        let h = self.h;
        let n = model.n();
        let c0 = model.params.c0;
        let t = state.t_s;
        // N(y)
        self.su.copy_from_slice(&state.u_um);
        self.sc.copy_from_slice(&state.c);
        self.eval(model, 0, t)?;
        // e^{z/2} (c - c0), kept for stage b
        for (d, &v) in self.tmp.iter_mut().zip(&state.c) {
            *d = v - c0;
        }
        self.e_half.apply_into(&self.tmp, &mut self.e2c);
        // a
        self.q_half.apply_into(&self.nc[0], &mut self.tmp);
        for k in 0..n {
            self.au[k] = state.u_um[k] + 0.5 * h * self.nu[0][k];
            self.ac[k] = c0 + self.e2c[k] + self.tmp[k];
        }
        self.su.copy_from_slice(&self.au);
        self.sc.copy_from_slice(&self.ac);
        self.eval(model, 1, t + 0.5 * h)?;
        // b
        self.q_half.apply_into(&self.nc[1], &mut self.tmp);
        for k in 0..n {
            self.su[k] = state.u_um[k] + 0.5 * h * self.nu[1][k];
            self.sc[k] = c0 + self.e2c[k] + self.tmp[k];
        }
        self.eval(model, 2, t + 0.5 * h)?;
        // c = e^{z/2} a + (h/2) φ1(z/2) (2 N(b) - N(y))
        for k in 0..n {
            self.tmp[k] = self.ac[k] - c0;
            self.tmp2[k] = 2.0 * self.nc[2][k] - self.nc[0][k];
        }
        self.e_half.apply_into(&self.tmp, &mut self.sc);
        self.q_half.apply_add(1.0, &self.tmp2, &mut self.sc);
        for k in 0..n {
            self.sc[k] += c0;
            self.su[k] = self.au[k] + 0.5 * h * (2.0 * self.nu[2][k] - self.nu[0][k]);
        }
        self.eval(model, 3, t + h)?;
        // y+
        for k in 0..n {
            self.tmp[k] = state.c[k] - c0;
            self.tmp2[k] = self.nc[1][k] + self.nc[2][k];
        }
        self.e_full.apply_into(&self.tmp, &mut self.sc);
        self.f1.apply_add(1.0, &self.nc[0], &mut self.sc);
        self.f2.apply_add(1.0, &self.tmp2, &mut self.sc);
        self.f3.apply_add(1.0, &self.nc[3], &mut self.sc);
        for k in 0..n {
            state.c[k] = c0 + self.sc[k];
            state.u_um[k] +=
                h / 6.0 * (self.nu[0][k] + 2.0 * (self.nu[1][k] + self.nu[2][k]) + self.nu[3][k]);
        }
        state.t_s += h;
        Ok(())
    }
}
