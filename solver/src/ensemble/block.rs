//! The operators of the reduced model shared by every column of an
//! ensemble, as faer matrices, and the explicit right-hand side of `B`
//! states at once.
//!
//! Every constant operator of [`Model`] depends on the grid and on the
//! parameters other than `Pe`; `Pe` enters only through `ξ = Pe D_c β` in the
//! active tension `T(c) = T_0 - ξ c / (1 + c)`, evaluated pointwise. So the
//! states of cells that differ only in `Pe` are the columns of `N × B`
//! blocks, and each operator is applied to all of them by one matrix–matrix
//! product (`faer::linalg::matmul::matmul`, `Par::Seq`, into a preallocated
//! block). The right-hand side is the same as [`Model::explicit_rhs`]
//! (`docs/model.md`): `w = [G E D2 | G D1] [u; T(c)] - γ J G1`,
//! `J = ρ_f <w_0> / (1 + γ ρ_f <G1>)`, `du = J - ρ_f w`, `dc = -D1 (w∘c)`;
//! only the summation order differs (bits, not accuracy).

use crate::model::Model;
use faer::linalg::matmul::matmul;
use faer::{Accum, Mat, Par};

/// Shared operators plus the per-column tension parameters.
#[derive(Debug, Clone)]
pub struct BlockModel {
    /// Nodes `N`.
    pub n: usize,
    /// `[G E D2 | G D1]`, `N × 2N` (1/s and µm²/(kg s) … as in [`Model`]).
    w_op: Mat<f64>,
    /// `-D1`, conservatively corrected (1/µm).
    advection: Mat<f64>,
    /// `G 1` (response to a unit uniform force).
    g_one: Vec<f64>,
    /// Clenshaw–Curtis weights divided by `L` (the mean is `Σ q_k/L f_k`).
    q_over_l: Vec<f64>,
    /// `ρ_f`.
    rho_f: f64,
    /// `γ` (kg/s).
    gamma: f64,
    /// `1 + γ ρ_f <G1>`.
    flux_denominator: f64,
    /// `T_0` (kg/(µm s²)).
    t0: f64,
    /// `ξ = Pe D_c β` of each column (kg/(µm s²)).
    pub xi: Vec<f64>,
}

/// Why a column failed inside the right-hand side (first failure only).
#[derive(Debug, Clone, PartialEq)]
pub struct ColumnFailure {
    /// Model time of the failing stage (s).
    pub t_s: f64,
    /// What went wrong.
    pub cause: String,
}

impl BlockModel {
    /// The shared operators of `model` and one column per `Pe` in `pes`
    /// (every other parameter is `model.params`).
    pub fn new(model: &Model, pes: &[f64]) -> Self {
        let n = model.n();
        let (wu, wt, g1, denom) = model.mechanics_operators();
        let w_op = Mat::from_fn(
            n,
            2 * n,
            |i, j| {
                if j < n {
                    wu[(i, j)]
                } else {
                    wt[(i, j - n)]
                }
            },
        );
        let p = &model.params;
        BlockModel {
            n,
            w_op,
            advection: model.advection_operator().to_faer(),
            g_one: g1.to_vec(),
            q_over_l: model
                .grid
                .q_um
                .iter()
                .map(|q| q / model.grid.length_um)
                .collect(),
            rho_f: p.rho_f(),
            gamma: p.gamma,
            flux_denominator: denom,
            t0: p.t0,
            xi: pes
                .iter()
                .map(|&pe| pe * p.diffusion_um2_s * p.beta)
                .collect(),
        }
    }

    /// Keep only the columns whose index is in `keep` (ascending).
    pub fn retain(&mut self, keep: &[usize]) {
        self.xi = keep.iter().map(|&k| self.xi[k]).collect();
    }

    /// Explicit right-hand side of every column.
    ///
    /// `stack` is `2N × B`: its top `N` rows hold the stage `u` (µm) on
    /// entry, its bottom `N` rows are overwritten with `T(c)`. `c` is the
    /// stage regulator (`N × B`). Writes `du` (µm/s) and `dc` (1/s), the
    /// flux `J` of each column into `flux` (µm/s; `U(0) = J` because `w`
    /// vanishes at the ends), and uses `w`, `wc` as scratch (`w` ends
    /// without the `- γ J G1` term, which is applied on the fly). A column with
    /// `c <= -1` or a NaN gets its failure recorded in `failed` (if it has
    /// none yet) and `T = T_0` in place of the singular value, so it stays
    /// finite and never touches the other columns (each output column of a
    /// product depends on its own input column only).
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    pub fn explicit_rhs(
        &self,
        stack: &mut Mat<f64>,
        c: &Mat<f64>,
        du: &mut Mat<f64>,
        dc: &mut Mat<f64>,
        w: &mut Mat<f64>,
        wc: &mut Mat<f64>,
        flux: &mut [f64],
        failed: &mut [Option<ColumnFailure>],
        t_s: f64,
    ) {
        let n = self.n;
        let b = c.ncols();
        let t0 = self.t0;
        for col in 0..b {
            let xi = self.xi[col];
            let cc = c.col_as_slice(col);
            let tcol = &mut stack.col_as_slice_mut(col)[n..];
            // Branch-free (vectorises): `!(c > -1)` is `c <= -1 or NaN`.
            let mut all_ok = true;
            for (t, &cj) in tcol.iter_mut().zip(cc) {
                let ok = cj > -1.0;
                all_ok &= ok;
                let v = t0 - xi * cj / (1.0 + cj);
                *t = if ok { v } else { t0 };
            }
            if !all_ok && failed[col].is_none() {
                let cj = cc
                    .iter()
                    .copied()
                    .find(|&v| v.is_nan() || v <= -1.0)
                    .unwrap_or(f64::NAN);
                failed[col] = Some(ColumnFailure {
                    t_s,
                    cause: format!("c = {cj} <= -1 (or NaN), where T(c) is singular"),
                });
            }
        }
        matmul(
            w.as_mut(),
            Accum::Replace,
            self.w_op.as_ref(),
            stack.as_ref(),
            1.0,
            Par::Seq,
        );
        let rf = self.rho_f;
        for col in 0..b {
            let wcol = w.col_as_slice(col);
            let mean: f64 = wcol.iter().zip(&self.q_over_l).map(|(a, q)| a * q).sum();
            let j = rf * mean / self.flux_denominator;
            let gj = self.gamma * j;
            flux[col] = j;
            // One pass: w - γ J G1 (not stored), du, w∘c.
            let cc = c.col_as_slice(col);
            let (dcol, xcol) = (du.col_as_slice_mut(col), wc.col_as_slice_mut(col));
            let it = dcol
                .iter_mut()
                .zip(xcol.iter_mut())
                .zip(wcol.iter().zip(cc));
            if gj != 0.0 {
                for (((d, x), (&wi, &ci)), &gi) in it.zip(&self.g_one) {
                    let wi = wi - gj * gi;
                    *d = j - rf * wi;
                    *x = wi * ci;
                }
            } else {
                for ((d, x), (&wi, &ci)) in it {
                    *d = j - rf * wi;
                    *x = wi * ci;
                }
            }
        }
        matmul(
            dc.as_mut(),
            Accum::Replace,
            self.advection.as_ref(),
            wc.as_ref(),
            1.0,
            Par::Seq,
        );
    }
}
