//! The flow map of the semi-discretisation by a fixed-step IMEX Runge–Kutta
//! scheme, with its exact derivative (the variational equations of the
//! *discrete* map) stepped together with the state as one `2N × m` block.
//!
//! The state is stepped exactly as [`crate::scheme::imex_rk`] steps it
//! (diffusion `D L_N` implicit by the stage inverse `(I - h aI_ii D L_N)^{-1}`,
//! the rest explicit at the stage's own `(u, c)`). Differentiating every
//! stage gives the tangent recursion, for a block `Δ` of `m` columns:
//!
//! ```text
//!   ΔY_i = Δy_n + h Σ_{j<i} aE_ij J_E(Y_j) ΔY_j + h Σ_{j<=i} aI_ij [0; D L_N ΔC_j]
//! ```
//!
//! with `J_E = J - [0 0; 0 D L_N]` the Jacobian of the explicit part and `J`
//! the analytic Jacobian of the whole right-hand side (the formulas of
//! [`crate::scheme::linearised`]). `J_E` is never formed: with
//! `Δ = [ΔU; ΔC]` and `Δ' = [ΔU; T'(c)∘ΔC]`,
//!
//! ```text
//!   J_E Δ = [ [Q W_u | Q W_T] Δ' ;  A ( c ∘ ([P W_u | P W_T] Δ') + w ∘ ΔC ) ]
//! ```
//!
//! (the two `N × 2N` blocks stacked into one `2N × 2N` matrix `K`, so a stage
//! costs the products `K Δ'` and `A V`: `5 N² m` multiply-adds instead of
//! assembling `J_E` (`2 N³`) and multiplying it (`4 N² m`); with few columns
//! `m ≪ 2N` the tangent is as cheap as a few state steps). So the product
//! of the step derivatives is the derivative of the discrete `n`-step map to
//! round-off (no truncation error of its own): Newton on it converges
//! quadratically, and its eigenvalues are the Floquet multipliers of the
//! discrete map, which differ from the semi-discretisation's by the scheme's
//! truncation error `O(h^p)`.
//!
//! Products with the block use faer's matmul with `Par::Seq`.
//! Layout: a vector of the full state is `[u (µm); c]` (length `2N`); a
//! block is column-major `2N × m`.

use crate::error::{Error, Result};
use crate::linalg::Dense;
use crate::model::{with_time, Model, Workspace};
use crate::scheme::linearised::{Coupling, LinearisedImex};
use crate::scheme::tableau::ImexTableau;
use faer::linalg::matmul::matmul;
use faer::{Accum, MatMut, MatRef, Par};

/// A fixed-step IMEX RK flow map with an optional tangent block.
pub struct FlowMap<'m> {
    model: &'m Model,
    tableau: ImexTableau,
    n: usize,
    /// Step the stage inverses were built for, and the inverses per stage
    /// (`None` for an explicit stage).
    h: f64,
    inverses: Vec<Option<Dense>>,
    /// `K = [Q W_u | Q W_T ; P W_u | P W_T]` (`2N × 2N`, row-major).
    mech: Dense,
    /// `T(c)`, `T'(c)` and the advection velocity `w` at the current stage.
    tension: Vec<f64>,
    slope: Vec<f64>,
    w: Vec<f64>,
    ke: Vec<Vec<f64>>,
    ki: Vec<Vec<f64>>,
    stage: Vec<f64>,
    rhs: Vec<f64>,
    scratch: Vec<f64>,
    ws: Workspace,
    /// Tangent buffers: `J_E ΔY_i` (`2N × m`) and `D L_N ΔC_i` (`N × m`) per stage.
    dke: Vec<Vec<f64>>,
    dki: Vec<Vec<f64>>,
    dstage: Vec<f64>,
    drhs: Vec<f64>,
    /// `Δ'` (`2N × m`) and `V` (`N × m`) of the matrix-free `J_E` product.
    dprime: Vec<f64>,
    dv: Vec<f64>,
    /// Steps taken so far (diagnostics).
    pub steps: u64,
}

impl<'m> FlowMap<'m> {
    /// A flow map of `model` with `tableau` (explicit first stage required).
    pub fn new(model: &'m Model, tableau: ImexTableau) -> Result<Self> {
        let tableau = tableau.checked()?;
        if tableau.aij(0, 0) != 0.0 {
            return Err(Error::Invalid(format!(
                "{}: the flow map needs an explicit first stage",
                tableau.name
            )));
        }
        let n = model.n();
        let s = tableau.stages;
        // Any tableau with one implicit diagonal serves for the operators.
        let jac = LinearisedImex::new(
            model,
            crate::scheme::tableau::ars443().checked()?,
            Coupling::Full,
        )?;
        let (pw, qw) = jac.mechanics_blocks();
        let mut mech = Dense::zeros(2 * n, 2 * n);
        mech.data[..2 * n * n].copy_from_slice(&qw.data);
        mech.data[2 * n * n..].copy_from_slice(&pw.data);
        Ok(FlowMap {
            model,
            tableau,
            n,
            h: f64::NAN,
            inverses: vec![None; s],
            mech,
            tension: vec![0.0; n],
            slope: vec![0.0; n],
            w: vec![0.0; n],
            ke: vec![vec![0.0; 2 * n]; s],
            ki: vec![vec![0.0; n]; s],
            stage: vec![0.0; 2 * n],
            rhs: vec![0.0; n],
            scratch: vec![0.0; n],
            ws: Workspace::new(n),
            dke: vec![Vec::new(); s],
            dki: vec![Vec::new(); s],
            dstage: Vec::new(),
            drhs: Vec::new(),
            dprime: Vec::new(),
            dv: Vec::new(),
            steps: 0,
        })
    }

    /// The model.
    pub fn model(&self) -> &Model {
        self.model
    }

    /// The tableau's name.
    pub fn scheme(&self) -> &'static str {
        self.tableau.name
    }

    fn prepare(&mut self, h: f64) -> Result<()> {
        if self.h == h {
            return Ok(());
        }
        let n = self.n;
        for i in 0..self.tableau.stages {
            let a = self.tableau.aij(i, i);
            self.inverses[i] = if a == 0.0 {
                None
            } else if let Some(k) = (0..i).find(|&k| self.tableau.aij(k, k) == a) {
                self.inverses[k].clone()
            } else {
                let mut m = self.model.diffusion_operator().clone();
                m.scale(-h * a);
                for d in 0..n {
                    m[(d, d)] += 1.0;
                }
                let mut inv = m.inverse()?;
                let q = &self.model.grid.q_um;
                inv.correct_weighted_column_sums(q, q);
                Some(inv)
            };
        }
        self.h = h;
        Ok(())
    }

    /// The full right-hand side `F(x)` (µm/s; 1/s) of a state `x = [u; c]`.
    pub fn rhs(&mut self, x: &[f64]) -> Result<Vec<f64>> {
        let n = self.n;
        let mut f = vec![0.0; 2 * n];
        let (fu, fc) = f.split_at_mut(n);
        self.model
            .rhs(&x[..n], &x[n..], fu, fc, &mut self.ws)
            .map_err(|e| with_time(e, f64::NAN))?;
        Ok(f)
    }

    /// Advance `x` by `steps` steps of size `h` (s). With `tangent =
    /// Some((block, m))` also advance the column-major `2N × m` block by the
    /// step derivatives. `observe(k, x)` is called after every step `k`
    /// (1-based) and once before the first (`k = 0`). A blow-up reports its
    /// time `k h` counted from the start of this call.
    pub fn advance<F>(
        &mut self,
        x: &mut [f64],
        h: f64,
        steps: usize,
        mut tangent: Option<(&mut [f64], usize)>,
        mut observe: F,
    ) -> Result<()>
    where
        F: FnMut(usize, &[f64]),
    {
        self.prepare(h)?;
        if let Some((_, m)) = &tangent {
            let m = *m;
            let big = 2 * self.n * m;
            for b in self.dke.iter_mut() {
                b.resize(big, 0.0);
            }
            for b in self.dki.iter_mut() {
                b.resize(self.n * m, 0.0);
            }
            self.dstage.resize(big, 0.0);
            self.drhs.resize(self.n * m, 0.0);
            self.dprime.resize(big, 0.0);
            self.dv.resize(self.n * m, 0.0);
        }
        observe(0, x);
        for k in 1..=steps {
            let t = k as f64 * h;
            let stepped = match tangent.as_mut() {
                Some((d, m)) => self.step(x, h, Some((&mut **d, *m))),
                None => self.step(x, h, None),
            };
            // A stage that meets `c <= -1` knows no time: it is this step's.
            if let Err(Error::BlowUp { t_s, cause }) = stepped {
                return Err(Error::BlowUp {
                    t_s: if t_s.is_nan() { t } else { t_s },
                    cause,
                });
            }
            stepped?;
            if let Some(j) = x.iter().position(|v| !v.is_finite()) {
                return Err(Error::BlowUp {
                    t_s: t,
                    cause: format!("state not finite at component {j}"),
                });
            }
            if let Some(j) = x[self.n..].iter().position(|&v| v <= -1.0) {
                return Err(Error::BlowUp {
                    t_s: t,
                    cause: format!("c <= -1 at node {j}"),
                });
            }
            observe(k, x);
        }
        Ok(())
    }

    /// One step of the state (and the tangent block).
    fn step(
        &mut self,
        x: &mut [f64],
        h: f64,
        mut tangent: Option<(&mut [f64], usize)>,
    ) -> Result<()> {
        let n = self.n;
        let s = self.tableau.stages;
        let c0 = self.model.params.c0;
        let stiffly = self.tableau.stiffly_accurate();
        for i in 0..s {
            // State stage: u part explicit, c part through the stage inverse.
            self.stage.copy_from_slice(x);
            for j in 0..i {
                let (ae, ai) = (h * self.tableau.aej(i, j), h * self.tableau.aij(i, j));
                if ae != 0.0 {
                    for (y, k) in self.stage.iter_mut().zip(&self.ke[j]) {
                        *y += ae * k;
                    }
                }
                if ai != 0.0 {
                    for (y, k) in self.stage[n..].iter_mut().zip(&self.ki[j]) {
                        *y += ai * k;
                    }
                }
            }
            if let Some(inv) = &self.inverses[i] {
                for (r, y) in self.rhs.iter_mut().zip(&self.stage[n..]) {
                    *r = y - c0;
                }
                inv.apply_into(&self.rhs, &mut self.stage[n..]);
                self.stage[n..].iter_mut().for_each(|v| *v += c0);
            }
            // Tangent stage.
            if let Some((d, m)) = tangent.as_mut() {
                let m = *m;
                self.dstage.copy_from_slice(d);
                for j in 0..i {
                    let (ae, ai) = (h * self.tableau.aej(i, j), h * self.tableau.aij(i, j));
                    if ae != 0.0 {
                        for (y, k) in self.dstage.iter_mut().zip(&self.dke[j]) {
                            *y += ae * k;
                        }
                    }
                    if ai != 0.0 {
                        for col in 0..m {
                            let ys = &mut self.dstage[col * 2 * n + n..(col + 1) * 2 * n];
                            let ks = &self.dki[j][col * n..(col + 1) * n];
                            for (y, k) in ys.iter_mut().zip(ks) {
                                *y += ai * k;
                            }
                        }
                    }
                }
                if let Some(inv) = &self.inverses[i] {
                    for col in 0..m {
                        self.drhs[col * n..(col + 1) * n]
                            .copy_from_slice(&self.dstage[col * 2 * n + n..(col + 1) * 2 * n]);
                    }
                    let a = MatRef::from_row_major_slice(&inv.data, n, n);
                    let rhs = MatRef::from_column_major_slice(&self.drhs, n, m);
                    let dst = MatMut::from_column_major_slice_with_stride_mut(
                        &mut self.dstage[n..],
                        n,
                        m,
                        2 * n,
                    );
                    matmul(dst, Accum::Replace, a, rhs, 1.0, Par::Seq);
                }
            }
            if stiffly && i == s - 1 {
                break;
            }
            let (su, sc) = self.stage.split_at(n);
            {
                let (ku, kc) = self.ke[i].split_at_mut(n);
                self.model
                    .explicit_rhs(su, sc, ku, kc, &mut self.ws)
                    .map_err(|e| with_time(e, f64::NAN))?;
            }
            self.model
                .implicit_rhs(sc, &mut self.ki[i], &mut self.scratch);
            if let Some((_, m)) = tangent.as_ref() {
                let m = *m;
                self.explicit_tangent(i, m)?;
                let dl = self.model.diffusion_operator();
                let a = MatRef::from_row_major_slice(&dl.data, n, n);
                let dc =
                    MatRef::from_column_major_slice_with_stride(&self.dstage[n..], n, m, 2 * n);
                let dst = MatMut::from_column_major_slice_mut(&mut self.dki[i], n, m);
                matmul(dst, Accum::Replace, a, dc, 1.0, Par::Seq);
            }
        }
        if stiffly {
            x.copy_from_slice(&self.stage);
            if let Some((d, _)) = tangent.as_mut() {
                d.copy_from_slice(&self.dstage);
            }
        } else {
            for j in 0..s {
                let (be, bi) = (h * self.tableau.be[j], h * self.tableau.bi[j]);
                for (y, k) in x.iter_mut().zip(&self.ke[j]) {
                    *y += be * k;
                }
                for (y, k) in x[n..].iter_mut().zip(&self.ki[j]) {
                    *y += bi * k;
                }
                if let Some((d, m)) = tangent.as_mut() {
                    for (y, k) in d.iter_mut().zip(&self.dke[j]) {
                        *y += be * k;
                    }
                    for col in 0..*m {
                        let ys = &mut d[col * 2 * n + n..(col + 1) * 2 * n];
                        for (y, k) in ys.iter_mut().zip(&self.dki[j][col * n..(col + 1) * n]) {
                            *y += bi * k;
                        }
                    }
                }
            }
        }
        self.steps += 1;
        Ok(())
    }

    /// `dke[stage] = J_E(Y_i) ΔY_i` for the `m` columns of `dstage`,
    /// matrix-free (module docs).
    fn explicit_tangent(&mut self, stage: usize, m: usize) -> Result<()> {
        let n = self.n;
        let (su, sc) = self.stage.split_at(n);
        self.model
            .advection_velocity_into(su, sc, &mut self.tension, &mut self.w)
            .map_err(|e| with_time(e, f64::NAN))?;
        let xi = self.model.params.xi();
        for (t, &cj) in self.slope.iter_mut().zip(sc) {
            *t = -xi / ((1.0 + cj) * (1.0 + cj));
        }
        // Δ' = [ΔU; T'(c) ∘ ΔC].
        for col in 0..m {
            let (src, dst) = (
                &self.dstage[col * 2 * n..(col + 1) * 2 * n],
                &mut self.dprime[col * 2 * n..(col + 1) * 2 * n],
            );
            dst[..n].copy_from_slice(&src[..n]);
            for ((d, s), t) in dst[n..].iter_mut().zip(&src[n..]).zip(&self.slope) {
                *d = s * t;
            }
        }
        // dke = K Δ' (u rows final; c rows hold [P W] Δ').
        let k = MatRef::from_row_major_slice(&self.mech.data, 2 * n, 2 * n);
        let dp = MatRef::from_column_major_slice(&self.dprime, 2 * n, m);
        let dst = MatMut::from_column_major_slice_mut(&mut self.dke[stage], 2 * n, m);
        matmul(dst, Accum::Replace, k, dp, 1.0, Par::Seq);
        // V = c ∘ ([P W] Δ') + w ∘ ΔC; c rows = A V.
        for col in 0..m {
            let pwd = &self.dke[stage][col * 2 * n + n..(col + 1) * 2 * n];
            let dc = &self.dstage[col * 2 * n + n..(col + 1) * 2 * n];
            let v = &mut self.dv[col * n..(col + 1) * n];
            for j in 0..n {
                v[j] = sc[j] * pwd[j] + self.w[j] * dc[j];
            }
        }
        let a = self.model.advection_operator();
        let a = MatRef::from_row_major_slice(&a.data, n, n);
        let v = MatRef::from_column_major_slice(&self.dv, n, m);
        let dst =
            MatMut::from_column_major_slice_with_stride_mut(&mut self.dke[stage][n..], n, m, 2 * n);
        matmul(dst, Accum::Replace, a, v, 1.0, Par::Seq);
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::initial::Perturbation;
    use crate::params::Params;
    use crate::scheme::tableau::ars443;

    /// The tangent block equals central differences of the 40-step map
    /// (Pe 6, N 16, h 0.05 s, from a perturbed HSS). Central differences
    /// with ε = 1e-5 have truncation error ≈ ε² |Φ'''| / 6 and round-off
    /// ≈ eps |Φ| / ε ≈ 1e-11; the bound 1e-7 relative to the column's
    /// largest entry leaves room for `|Φ'''|` up to ~1e3.
    #[test]
    fn tangent_block_matches_central_differences() {
        let p = Params {
            pe: 6.0,
            n: 16,
            ..Params::default()
        };
        let model = Model::new(p).unwrap();
        let s = Perturbation {
            symmetric_amplitude: 0.05,
            antisymmetric_amplitude: 0.03,
            seed: 3,
        }
        .state(&model);
        let x0 = [s.u_um, s.c].concat();
        let n2 = x0.len();
        let mut map = FlowMap::new(&model, ars443()).unwrap();
        let mut block = vec![0.0; n2 * n2];
        for j in 0..n2 {
            block[j * n2 + j] = 1.0;
        }
        let mut x = x0.clone();
        map.advance(&mut x, 0.05, 40, Some((&mut block, n2)), |_, _| {})
            .unwrap();
        let eps = 1e-5;
        for col in [0usize, 5, 15, 16, 20, 31] {
            let run = |sign: f64, map: &mut FlowMap| {
                let mut y = x0.clone();
                y[col] += sign * eps;
                map.advance(&mut y, 0.05, 40, None, |_, _| {}).unwrap();
                y
            };
            let (a, b) = (run(1.0, &mut map), run(-1.0, &mut map));
            let scale = (0..n2)
                .map(|i| block[col * n2 + i].abs())
                .fold(1e-300, f64::max);
            for i in 0..n2 {
                let fd = (a[i] - b[i]) / (2.0 * eps);
                let d = (fd - block[col * n2 + i]).abs();
                assert!(
                    d < 1e-7 * scale,
                    "({i},{col}): fd {fd} vs {}",
                    block[col * n2 + i]
                );
            }
        }
    }
}
