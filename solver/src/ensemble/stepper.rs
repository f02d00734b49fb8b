//! One fixed step of an IMEX Runge–Kutta tableau for `B` states at once
//! (the columns of `N × B` blocks), the same scheme as
//! [`crate::scheme::imex_rk`] with three products fewer per step:
//!
//! - a stage whose implicit term is never used (no later `aI_ij`, no `bI_j`:
//!   the explicit first stage of the ARS tableaux) does not compute it;
//! - the implicit term of a stage with `aI_ii != 0` is recovered from its
//!   solve, `D L_N (Y_i - c_0) = (Y_i - R_i) / (h aI_ii)` where
//!   `(I - h aI_ii D L_N)(Y_i - c_0) = R_i - c_0`, instead of a product
//!   (the difference loses at most `ε |c| / (h aI_ii)` absolutely, about
//!   `1e-14` at `h aI_ii = 0.025 s`, and enters the next stages multiplied
//!   by `h aI_ij`);
//! - `[G E D2 | G D1] [u; T]` is one `N × 2N` product ([`super::block`]).
//!
//! ars443 then costs 16 `N × N × B` products a step (4 explicit evaluations
//! of 3, 4 stage solves) instead of 20 mat-vecs per state.

use super::block::{BlockModel, ColumnFailure};
use crate::error::Result;
use crate::model::Model;
use crate::scheme::imex_rk::stage_inverse;
use crate::scheme::tableau::ImexTableau;
use faer::linalg::matmul::matmul;
use faer::{Accum, Mat, Par};

/// Stepper state: tableau, stage inverses, every block buffer.
pub struct BlockStepper {
    tableau: ImexTableau,
    h: f64,
    c0: f64,
    /// `(I - h aI_ii D L_N)^{-1}` per stage (None where `aI_ii = 0`).
    inverses: Vec<Option<Mat<f64>>>,
    /// `D L_N`, for implicit terms of explicit stages that are used.
    diffusion: Mat<f64>,
    /// Is stage `j`'s implicit term used later (by `aI_ij`, `i > j`, or `bI_j`)?
    ki_used: Vec<bool>,
    stack: Mat<f64>,
    stage_c: Mat<f64>,
    rhs_c: Mat<f64>,
    ke_u: Vec<Mat<f64>>,
    ke_c: Vec<Mat<f64>>,
    ki_c: Vec<Mat<f64>>,
    w: Mat<f64>,
    wc: Mat<f64>,
    scratch_flux: Vec<f64>,
    /// `J` (µm/s) of each column at the start of the last step (= `U(0)`).
    pub flux_start: Vec<f64>,
}

impl BlockStepper {
    /// A stepper for `tableau` with step `h` (s) on `b` columns of `model`'s grid.
    pub fn new(model: &Model, tableau: ImexTableau, h: f64, b: usize) -> Result<Self> {
        let n = model.n();
        let s = tableau.stages;
        let mut inverses = Vec::with_capacity(s);
        for i in 0..s {
            let a = tableau.aij(i, i);
            inverses.push(if a != 0.0 {
                Some(stage_inverse(model, h, a)?.to_faer())
            } else {
                None
            });
        }
        // The last stage of a stiffly accurate tableau is the new solution:
        // its implicit term is never formed.
        let last_is_solution = tableau.stiffly_accurate();
        let ki_used = (0..s)
            .map(|j| {
                let later = (j + 1..s).any(|i| tableau.aij(i, j) != 0.0);
                later || (tableau.bi[j] != 0.0 && !(last_is_solution && j == s - 1))
            })
            .collect();
        let z = |r: usize| Mat::<f64>::zeros(r, b);
        Ok(BlockStepper {
            h,
            c0: model.params.c0,
            inverses,
            diffusion: model.diffusion_operator().to_faer(),
            ki_used,
            stack: z(2 * n),
            stage_c: z(n),
            rhs_c: z(n),
            ke_u: (0..s).map(|_| z(n)).collect(),
            ke_c: (0..s).map(|_| z(n)).collect(),
            ki_c: (0..s).map(|_| z(n)).collect(),
            w: z(n),
            wc: z(n),
            scratch_flux: vec![0.0; b],
            flux_start: vec![0.0; b],
            tableau,
        })
    }

    /// Number of columns.
    pub fn width(&self) -> usize {
        self.w.ncols()
    }

    /// Resize every buffer to `b` columns (contents are scratch).
    pub fn set_width(&mut self, b: usize) {
        let n = self.w.nrows();
        let z = |r: usize| Mat::<f64>::zeros(r, b);
        self.stack = z(2 * n);
        self.stage_c = z(n);
        self.rhs_c = z(n);
        for v in [&mut self.ke_u, &mut self.ke_c, &mut self.ki_c] {
            v.iter_mut().for_each(|m| *m = z(n));
        }
        self.w = z(n);
        self.wc = z(n);
        self.scratch_flux = vec![0.0; b];
        self.flux_start = vec![0.0; b];
    }

    /// Evaluate only the explicit right-hand side at `(u, c)`: its flux
    /// `J = U(0)` of each column into [`Self::flux_start`].
    pub fn flux_at(
        &mut self,
        ops: &BlockModel,
        u: &Mat<f64>,
        c: &Mat<f64>,
        failed: &mut [Option<ColumnFailure>],
        t_s: f64,
    ) {
        let n = u.nrows();
        copy_top(&mut self.stack, u, n);
        ops.explicit_rhs(
            &mut self.stack,
            c,
            &mut self.ke_u[0],
            &mut self.ke_c[0],
            &mut self.w,
            &mut self.wc,
            &mut self.flux_start,
            failed,
            t_s,
        );
    }

    /// Advance `(u, c)` (`N × B`, µm and dimensionless) from `t_s` by one
    /// step; failures of columns are recorded in `failed` (their values
    /// are then meaningless but finite where possible, and isolated).
    ///
    /// The element-wise loops are compiled twice, for AVX2 (chosen at run
    /// time) and for the baseline; both do the same IEEE operations in the
    /// same order (no FMA contraction), so the bytes are the same either way.
    pub fn step(
        &mut self,
        ops: &BlockModel,
        u: &mut Mat<f64>,
        c: &mut Mat<f64>,
        failed: &mut [Option<ColumnFailure>],
        t_s: f64,
    ) {
        #[cfg(target_arch = "x86_64")]
        {
            if std::arch::is_x86_feature_detected!("avx2") {
                // SAFETY: the feature is present.
                unsafe { self.step_avx2(ops, u, c, failed, t_s) };
                return;
            }
        }
        self.step_impl(ops, u, c, failed, t_s);
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    unsafe fn step_avx2(
        &mut self,
        ops: &BlockModel,
        u: &mut Mat<f64>,
        c: &mut Mat<f64>,
        failed: &mut [Option<ColumnFailure>],
        t_s: f64,
    ) {
        self.step_impl(ops, u, c, failed, t_s);
    }

    #[inline(always)]
    fn step_impl(
        &mut self,
        ops: &BlockModel,
        u: &mut Mat<f64>,
        c: &mut Mat<f64>,
        failed: &mut [Option<ColumnFailure>],
        t_s: f64,
    ) {
        let s = self.tableau.stages;
        let h = self.h;
        let n = u.nrows();
        let b = u.ncols();
        let stiffly = self.tableau.stiffly_accurate();
        for i in 0..s {
            // Stage right-hand sides from the earlier stages, one pass for
            // the copy and the first term, then one a term; per element the
            // same sums in the same order as `u + Σ_j h aE_ij kE_j` and
            // `c + Σ_j (h aE_ij kE_j + h aI_ij kI_j) [- c_0]`.
            let (mut tu, mut tc) = ([(0.0, 0usize); 8], [(0.0, 0usize, false); 16]);
            let (mut nu, mut nc) = (0, 0);
            for j in 0..i {
                let (ae, ai) = (self.tableau.aej(i, j), self.tableau.aij(i, j));
                if ae != 0.0 {
                    tu[nu] = (h * ae, j);
                    nu += 1;
                    tc[nc] = (h * ae, j, false);
                    nc += 1;
                }
                if ai != 0.0 {
                    tc[nc] = (h * ai, j, true);
                    nc += 1;
                }
            }
            let aii = self.tableau.aij(i, i);
            let inv = self.inverses[i].as_ref();
            // The solve works on the deviation from c_0 (the inverse maps
            // constants to themselves): round-off scales with the perturbation.
            let shift = if inv.is_some() { self.c0 } else { 0.0 };
            for col in 0..b {
                let su = &mut self.stack.col_as_slice_mut(col)[..n];
                let uc = u.col_as_slice(col);
                match tu[..nu].split_first() {
                    None => su.copy_from_slice(uc),
                    Some((&(f, j), rest)) => {
                        axpy_into(su, uc, f, self.ke_u[j].col_as_slice(col));
                        for &(f, j) in rest {
                            axpy(su, f, self.ke_u[j].col_as_slice(col));
                        }
                    }
                }
                let rc = self.rhs_c.col_as_slice_mut(col);
                let cc = c.col_as_slice(col);
                let src = |&(f, j, imp): &(f64, usize, bool)| {
                    let m = if imp { &self.ki_c[j] } else { &self.ke_c[j] };
                    (f, m.col_as_slice(col))
                };
                match nc {
                    0 => rc.iter_mut().zip(cc).for_each(|(r, &v)| *r = v - shift),
                    1 => {
                        let (f, x) = src(&tc[0]);
                        for ((r, &v), &xi) in rc.iter_mut().zip(cc).zip(x) {
                            *r = (v + f * xi) - shift;
                        }
                    }
                    _ => {
                        let (f, x) = src(&tc[0]);
                        axpy_into(rc, cc, f, x);
                        for t in &tc[1..nc - 1] {
                            let (f, x) = src(t);
                            axpy(rc, f, x);
                        }
                        let (f, x) = src(&tc[nc - 1]);
                        for (r, &xi) in rc.iter_mut().zip(x) {
                            *r = (*r + f * xi) - shift;
                        }
                    }
                }
            }
            if let Some(inv) = inv {
                let c0 = self.c0;
                matmul(
                    self.stage_c.as_mut(),
                    Accum::Replace,
                    inv.as_ref(),
                    self.rhs_c.as_ref(),
                    1.0,
                    Par::Seq,
                );
                let used = self.ki_used[i];
                let f = 1.0 / (h * aii);
                for col in 0..b {
                    let sc = self.stage_c.col_as_slice_mut(col);
                    let rc = self.rhs_c.col_as_slice(col);
                    if used {
                        // Both hold deviations from c_0 here.
                        let ki = self.ki_c[i].col_as_slice_mut(col);
                        for ((k, y), &r) in ki.iter_mut().zip(sc.iter_mut()).zip(rc) {
                            *k = (*y - r) * f;
                            *y += c0;
                        }
                    } else {
                        sc.iter_mut().for_each(|v| *v += c0);
                    }
                }
            } else {
                // Every element of `rhs_c` is rewritten at the next stage.
                std::mem::swap(&mut self.stage_c, &mut self.rhs_c);
                if self.ki_used[i] {
                    let c0 = self.c0;
                    for col in 0..b {
                        self.wc
                            .col_as_slice_mut(col)
                            .iter_mut()
                            .zip(self.stage_c.col_as_slice(col))
                            .for_each(|(d, &v)| *d = v - c0);
                    }
                    matmul(
                        self.ki_c[i].as_mut(),
                        Accum::Replace,
                        self.diffusion.as_ref(),
                        self.wc.as_ref(),
                        1.0,
                        Par::Seq,
                    );
                }
            }
            if stiffly && i == s - 1 {
                break; // the last stage is the new solution
            }
            let flux = if i == 0 {
                &mut self.flux_start
            } else {
                &mut self.scratch_flux
            };
            ops.explicit_rhs(
                &mut self.stack,
                &self.stage_c,
                &mut self.ke_u[i],
                &mut self.ke_c[i],
                &mut self.w,
                &mut self.wc,
                flux,
                failed,
                t_s + self.tableau.c[i] * h,
            );
        }
        if stiffly {
            for col in 0..b {
                u.col_as_slice_mut(col)
                    .copy_from_slice(&self.stack.col_as_slice(col)[..n]);
            }
            // Every element of `stage_c` is rewritten at the next step.
            std::mem::swap(c, &mut self.stage_c);
        } else {
            for j in 0..s {
                let (be, bi) = (h * self.tableau.be[j], h * self.tableau.bi[j]);
                for col in 0..b {
                    if be != 0.0 {
                        axpy(u.col_as_slice_mut(col), be, self.ke_u[j].col_as_slice(col));
                        axpy(c.col_as_slice_mut(col), be, self.ke_c[j].col_as_slice(col));
                    }
                    if bi != 0.0 {
                        axpy(c.col_as_slice_mut(col), bi, self.ki_c[j].col_as_slice(col));
                    }
                }
            }
        }
    }
}

/// `y := z + a x`.
#[inline(always)]
fn axpy_into(y: &mut [f64], z: &[f64], a: f64, x: &[f64]) {
    for ((yi, &zi), &xi) in y.iter_mut().zip(z).zip(x) {
        *yi = zi + a * xi;
    }
}

/// `y += a x`.
#[inline(always)]
fn axpy(y: &mut [f64], a: f64, x: &[f64]) {
    for (yi, &xi) in y.iter_mut().zip(x) {
        *yi += a * xi;
    }
}

/// The top `n` rows of `stack` := `u`.
fn copy_top(stack: &mut Mat<f64>, u: &Mat<f64>, n: usize) {
    for col in 0..u.ncols() {
        stack.col_as_slice_mut(col)[..n].copy_from_slice(u.col_as_slice(col));
    }
}

/// An `N × b` block whose every column is `v`.
pub fn block_of(v: &[f64], b: usize) -> Mat<f64> {
    Mat::from_fn(v.len(), b, |i, _| v[i])
}
