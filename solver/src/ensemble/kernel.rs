//! `Y = A X` for a constant operator `A` (`m × k`) and a block `X`
//! (`k × B`), with a fixed arithmetic per output element: every
//! `y_ij = fma(a_i,k-1, x_k-1,j, … fma(a_i1, x_1j, fma(a_i0, x_0j, 0)))`,
//! the fused multiply–adds in the order `k = 0, 1, …` (issue 12).
//!
//! **Why a hand kernel.** The step profile (`solver/examples/step_profile.rs`,
//! `figures/scenes/fig3_sweep_speed.md`) showed faer's products at these
//! sizes (`48 × 96 × 16` …) near the core's peak in their microkernels but
//! spending about a quarter of their time packing the operator, which is
//! the same at every call. This kernel reads the operator in place (column
//! major, each column contiguous), keeps an `8 × 4` tile of `Y` in eight
//! AVX2 registers and walks `k` once; measured against faer in the same
//! stepper with `farm-bench` (the numbers are in the scene note).
//!
//! **Determinism.** Every element is the same fma chain whatever the block
//! width, the column's position in it, the row tile it falls in (12-, 4- or
//! scalar rows) and the instruction set: the AVX2+FMA path and the portable
//! path ([`f64::mul_add`], a correctly rounded fused multiply–add on any
//! CPU) give the same bits. So a column's numbers depend on its own input
//! column only, and shards run on CPUs with and without AVX2 agree bit for
//! bit (the portable path is slower, not different).

use faer::Mat;

/// A constant operator, column major with the rows padded to a multiple of
/// 4 (zeros), stored as 4-lane vectors aligned to 32 bytes.
#[derive(Debug, Clone)]
pub struct Operator {
    m: usize,
    k: usize,
    /// Vectors per column, `ceil(m / 4)`.
    mq: usize,
    a: Vec<[f64; 4]>,
    /// The same numbers as `a` (`a_v[q + mq j]` lanes = rows `4q … 4q+3`).
    #[cfg(target_arch = "x86_64")]
    a_v: Vec<std::arch::x86_64::__m256d>,
}

impl Operator {
    /// Copy of `mat`.
    pub fn new(mat: &Mat<f64>) -> Self {
        let (m, k) = (mat.nrows(), mat.ncols());
        let mq = m.div_ceil(4);
        let mut a = vec![[0.0; 4]; mq * k];
        for j in 0..k {
            for (i, v) in mat.col_as_slice(j).iter().enumerate() {
                a[j * mq + i / 4][i % 4] = *v;
            }
        }
        #[cfg(target_arch = "x86_64")]
        let a_v = a
            .iter()
            // SAFETY: `[f64; 4]` and `__m256d` have the same size; the
            // bits are copied, not reinterpreted in place.
            .map(|v| unsafe { std::mem::transmute::<[f64; 4], std::arch::x86_64::__m256d>(*v) })
            .collect();
        Operator {
            m,
            k,
            mq,
            a,
            #[cfg(target_arch = "x86_64")]
            a_v,
        }
    }

    /// Rows.
    pub fn nrows(&self) -> usize {
        self.m
    }

    /// `a_ik`.
    fn at(&self, i: usize, kk: usize) -> f64 {
        self.a[kk * self.mq + i / 4][i % 4]
    }

    /// `y := A x` (`y` is `m × B`, `x` is `k × B`, any `B`).
    pub fn apply(&self, y: &mut Mat<f64>, x: &Mat<f64>) {
        assert_eq!(x.nrows(), self.k, "operator: rows of x");
        assert_eq!(y.nrows(), self.m, "operator: rows of y");
        assert_eq!(x.ncols(), y.ncols(), "operator: columns");
        let b = x.ncols();
        let mut j = 0;
        #[cfg(target_arch = "x86_64")]
        {
            if std::arch::is_x86_feature_detected!("avx2")
                && std::arch::is_x86_feature_detected!("fma")
            {
                while j + 4 <= b {
                    let xs = [0, 1, 2, 3].map(|c| x.col_as_slice(j + c));
                    // SAFETY: the features are present.
                    unsafe { avx2::cols::<4>(self, xs, y, j) };
                    j += 4;
                }
                while j < b {
                    // SAFETY: as above.
                    unsafe { avx2::cols::<1>(self, [x.col_as_slice(j)], y, j) };
                    j += 1;
                }
                return;
            }
        }
        while j < b {
            let xc = x.col_as_slice(j);
            for i in 0..self.m {
                y[(i, j)] = self.row_dot(i, xc);
            }
            j += 1;
        }
    }

    /// `Σ_k a_ik x_k` as the fma chain `k = 0, 1, …` from 0.
    fn row_dot(&self, i: usize, xc: &[f64]) -> f64 {
        let mut s = 0.0f64;
        for (kk, &xv) in xc.iter().enumerate().take(self.k) {
            s = self.at(i, kk).mul_add(xv, s);
        }
        s
    }
}

#[cfg(target_arch = "x86_64")]
mod avx2 {
    use super::Operator;
    use faer::Mat;
    use std::arch::x86_64::*;

    /// Columns `j0 … j0 + C - 1` of `y = A x`: tiles of 8 rows (two
    /// registers a column: 8 accumulators, no spill), then of 4, then scalar rows.
    #[inline]
    #[target_feature(enable = "avx2,fma")]
    pub unsafe fn cols<const C: usize>(
        op: &Operator,
        xs: [&[f64]; C],
        y: &mut Mat<f64>,
        j0: usize,
    ) {
        let full = op.m / 4;
        let mut q = 0;
        while q + 2 <= full {
            let acc = tile::<2, C>(op, &xs, q);
            store(y, j0, q, &acc);
            q += 2;
        }
        while q < full {
            let acc = tile::<1, C>(op, &xs, q);
            store(y, j0, q, &acc);
            q += 1;
        }
        for i in 4 * full..op.m {
            for (c, xc) in xs.iter().enumerate() {
                y[(i, j0 + c)] = op.row_dot(i, xc);
            }
        }
    }

    #[inline]
    #[target_feature(enable = "avx2,fma")]
    fn tile<const R: usize, const C: usize>(
        op: &Operator,
        xs: &[&[f64]; C],
        q0: usize,
    ) -> [[__m256d; R]; C] {
        let mut acc = [[_mm256_setzero_pd(); R]; C];
        let k = op.k;
        let xs: [&[f64]; C] = xs.map(|x| &x[..k]);
        for (kk, colv) in op.a_v.chunks_exact(op.mq).enumerate().take(k) {
            let col = &colv[q0..q0 + R];
            for (c, row) in acc.iter_mut().enumerate() {
                let xb = _mm256_set1_pd(xs[c][kk]);
                for (r, s) in row.iter_mut().enumerate() {
                    *s = _mm256_fmadd_pd(col[r], xb, *s);
                }
            }
        }
        acc
    }

    #[inline]
    #[target_feature(enable = "avx2,fma")]
    fn store<const R: usize, const C: usize>(
        y: &mut Mat<f64>,
        j0: usize,
        q0: usize,
        acc: &[[__m256d; R]; C],
    ) {
        for (c, row) in acc.iter().enumerate() {
            let yc = y.col_as_slice_mut(j0 + c);
            for (r, s) in row.iter().enumerate() {
                // SAFETY: `[f64; 4]` and `__m256d` have the same size.
                let v: [f64; 4] = unsafe { std::mem::transmute::<__m256d, [f64; 4]>(*s) };
                yc[4 * (q0 + r)..4 * (q0 + r) + 4].copy_from_slice(&v);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use faer::linalg::matmul::matmul;
    use faer::{Accum, Par};

    fn pseudo(i: usize, j: usize, s: u64) -> f64 {
        let h =
            (i as u64 * 2654435761 + j as u64 * 40503 + s * 97).wrapping_mul(0x9E3779B97F4A7C15);
        (h >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    }

    /// Against faer's product: both are sums of `k` products in some order,
    /// each within `k ε Σ_l |a_il x_lj|` of the exact value (ε = 2^-53,
    /// first-order bound of recursive summation), so they differ by at most
    /// `2 k ε Σ_l |a_il x_lj|`.
    #[test]
    fn equals_faer_to_the_summation_bound_at_every_shape() {
        for (m, k) in [(48, 96), (48, 48), (64, 128), (64, 64), (7, 5), (13, 26)] {
            let a = Mat::from_fn(m, k, |i, j| pseudo(i, j, 1));
            let op = Operator::new(&a);
            for b in [1, 3, 4, 5, 16, 17] {
                let x = Mat::from_fn(k, b, |i, j| pseudo(i, j, 2));
                let mut y = Mat::zeros(m, b);
                op.apply(&mut y, &x);
                let mut z = Mat::zeros(m, b);
                matmul(
                    z.as_mut(),
                    Accum::Replace,
                    a.as_ref(),
                    x.as_ref(),
                    1.0,
                    Par::Seq,
                );
                for j in 0..b {
                    for i in 0..m {
                        let abs: f64 = (0..k).map(|l| (a[(i, l)] * x[(l, j)]).abs()).sum();
                        let bound = 2.0 * k as f64 * f64::EPSILON / 2.0 * abs;
                        let d = (y[(i, j)] - z[(i, j)]).abs();
                        assert!(
                            d <= bound,
                            "m {m} k {k} b {b} ({i}, {j}): {d:e} > {bound:e}"
                        );
                    }
                }
            }
        }
    }

    /// The fixed fma chain: a column is the same bits alone, at any position
    /// of any block, and on the portable path.
    #[test]
    fn a_column_is_the_same_bits_in_any_block_and_on_the_portable_path() {
        let (m, k) = (64, 128);
        let a = Mat::from_fn(m, k, |i, j| pseudo(i, j, 3));
        let op = Operator::new(&a);
        let x = Mat::from_fn(k, 11, |i, j| pseudo(i, j, 4));
        let mut y = Mat::zeros(m, 11);
        op.apply(&mut y, &x);
        for j in 0..11 {
            let one = Mat::from_fn(k, 1, |i, _| x[(i, j)]);
            let mut y1 = Mat::zeros(m, 1);
            op.apply(&mut y1, &one);
            for i in 0..m {
                assert_eq!(y1[(i, 0)].to_bits(), y[(i, j)].to_bits(), "({i}, {j})");
                let mut s = 0.0f64;
                for l in 0..k {
                    s = a[(i, l)].mul_add(x[(l, j)], s);
                }
                assert_eq!(s.to_bits(), y[(i, j)].to_bits(), "portable ({i}, {j})");
            }
        }
    }
}
