//! Small dense matrices: a row-major [`Dense`] type for the hot loop
//! (allocation-free, sequential, deterministic mat-vecs) and thin bridges to
//! faer for factorisations and eigenvalues (always with `Par::Seq`: at our
//! sizes, `2N ≈ 240`, threads cost more than they save and would blur
//! determinism).

use crate::error::{Error, Result};
use faer::{Mat, Par};
use std::ops::{Index, IndexMut};

/// Row-major dense matrix of `f64`.
#[derive(Debug, Clone, PartialEq)]
pub struct Dense {
    /// Number of rows.
    pub rows: usize,
    /// Number of columns.
    pub cols: usize,
    /// Entries, row after row.
    pub data: Vec<f64>,
}

impl Index<(usize, usize)> for Dense {
    type Output = f64;
    fn index(&self, (i, j): (usize, usize)) -> &f64 {
        &self.data[i * self.cols + j]
    }
}

impl IndexMut<(usize, usize)> for Dense {
    fn index_mut(&mut self, (i, j): (usize, usize)) -> &mut f64 {
        &mut self.data[i * self.cols + j]
    }
}

/// Dot product with four independent accumulators (vectorisable, and the
/// same summation order on every call: deterministic).
#[inline]
pub fn dot(a: &[f64], b: &[f64]) -> f64 {
    debug_assert_eq!(a.len(), b.len());
    let mut acc = [0.0f64; 4];
    let ca = a.chunks_exact(4);
    let cb = b.chunks_exact(4);
    let (ra, rb) = (ca.remainder(), cb.remainder());
    for (x, y) in ca.zip(cb) {
        acc[0] += x[0] * y[0];
        acc[1] += x[1] * y[1];
        acc[2] += x[2] * y[2];
        acc[3] += x[3] * y[3];
    }
    let mut tail = 0.0;
    for (x, y) in ra.iter().zip(rb) {
        tail += x * y;
    }
    (acc[0] + acc[1]) + (acc[2] + acc[3]) + tail
}

impl Dense {
    /// All-zero `rows × cols` matrix.
    pub fn zeros(rows: usize, cols: usize) -> Self {
        Dense {
            rows,
            cols,
            data: vec![0.0; rows * cols],
        }
    }

    /// Identity of size `n`.
    pub fn identity(n: usize) -> Self {
        let mut m = Self::zeros(n, n);
        for i in 0..n {
            m[(i, i)] = 1.0;
        }
        m
    }

    /// Row `i` as a slice.
    pub fn row(&self, i: usize) -> &[f64] {
        &self.data[i * self.cols..(i + 1) * self.cols]
    }

    /// Row `i` as a mutable slice.
    pub fn row_mut(&mut self, i: usize) -> &mut [f64] {
        let c = self.cols;
        &mut self.data[i * c..(i + 1) * c]
    }

    /// Multiply every entry by `s`.
    pub fn scale(&mut self, s: f64) {
        self.data.iter_mut().for_each(|v| *v *= s);
    }

    /// `y = A x` into a caller-provided buffer (no allocation).
    #[inline]
    pub fn apply_into(&self, x: &[f64], y: &mut [f64]) {
        assert_eq!(x.len(), self.cols, "apply_into: x has the wrong length");
        assert_eq!(y.len(), self.rows, "apply_into: y has the wrong length");
        for (i, yi) in y.iter_mut().enumerate() {
            *yi = dot(self.row(i), x);
        }
    }

    /// `y += s A x` (no allocation).
    #[inline]
    pub fn apply_add(&self, s: f64, x: &[f64], y: &mut [f64]) {
        assert_eq!(x.len(), self.cols);
        assert_eq!(y.len(), self.rows);
        for (i, yi) in y.iter_mut().enumerate() {
            *yi += s * dot(self.row(i), x);
        }
    }

    /// Allocating convenience wrapper of [`Dense::apply_into`].
    pub fn apply(&self, x: &[f64]) -> Vec<f64> {
        let mut y = vec![0.0; self.rows];
        self.apply_into(x, &mut y);
        y
    }

    /// Matrix product `self · other`.
    pub fn matmul(&self, other: &Dense) -> Dense {
        assert_eq!(self.cols, other.rows);
        let mut out = Dense::zeros(self.rows, other.cols);
        for i in 0..self.rows {
            for k in 0..self.cols {
                let a = self[(i, k)];
                if a == 0.0 {
                    continue;
                }
                let orow = other.row(k);
                let dst = out.row_mut(i);
                for (d, &b) in dst.iter_mut().zip(orow) {
                    *d += a * b;
                }
            }
        }
        out
    }

    /// Rank-one correction `A += 1 (t - q^T A) / (q^T 1)` so that the
    /// weighted column sums `q^T A` equal `target` to round-off of this
    /// computation (not to `eps · cond`). Used to make discrete conservation
    /// hold as tightly as floating point allows: the exact operators satisfy
    /// it, the computed ones only up to their construction error.
    pub fn correct_weighted_column_sums(&mut self, q: &[f64], target: &[f64]) {
        assert_eq!(q.len(), self.rows);
        assert_eq!(target.len(), self.cols);
        let total: f64 = q.iter().sum();
        for j in 0..self.cols {
            let s: f64 = (0..self.rows).map(|i| q[i] * self[(i, j)]).sum();
            let d = (target[j] - s) / total;
            for i in 0..self.rows {
                self[(i, j)] += d;
            }
        }
    }

    /// Copy into a faer matrix.
    pub fn to_faer(&self) -> Mat<f64> {
        Mat::from_fn(self.rows, self.cols, |i, j| self[(i, j)])
    }

    /// Copy from a faer matrix.
    pub fn from_faer(m: faer::MatRef<'_, f64>) -> Self {
        let mut d = Dense::zeros(m.nrows(), m.ncols());
        for i in 0..m.nrows() {
            for j in 0..m.ncols() {
                d[(i, j)] = m[(i, j)];
            }
        }
        d
    }

    /// Explicit inverse by LU with partial pivoting (faer, sequential).
    /// Used only for small, well-conditioned constant operators that are
    /// applied many times; fails if the result is not finite.
    pub fn inverse(&self) -> Result<Dense> {
        assert_eq!(self.rows, self.cols, "inverse of a non-square matrix");
        faer::set_global_parallelism(Par::Seq);
        let a = self.to_faer();
        let lu = a.partial_piv_lu();
        let inv = faer::linalg::solvers::DenseSolveCore::inverse(&lu);
        let out = Dense::from_faer(inv.as_ref());
        if out.data.iter().all(|v| v.is_finite()) {
            Ok(out)
        } else {
            Err(Error::LinearAlgebra("matrix is singular".into()))
        }
    }

    /// Singular values (faer SVD), descending.
    pub fn singular_values(&self) -> Result<Vec<f64>> {
        faer::set_global_parallelism(Par::Seq);
        let mut s = self
            .to_faer()
            .singular_values()
            .map_err(|e| Error::LinearAlgebra(format!("SVD failed: {e:?}")))?;
        s.sort_by(|a, b| b.total_cmp(a));
        Ok(s)
    }

    /// 2-norm condition number `sigma_max / sigma_min` (infinite if singular).
    pub fn condition_number(&self) -> Result<f64> {
        let s = self.singular_values()?;
        let (hi, lo) = (s[0], *s.last().unwrap());
        Ok(if lo == 0.0 { f64::INFINITY } else { hi / lo })
    }
}

/// A factored square matrix: solves `A x = b` many times (faer LU with
/// partial pivoting, sequential).
pub struct Lu {
    lu: faer::linalg::solvers::PartialPivLu<f64>,
    n: usize,
}

impl Lu {
    /// Factor `a`.
    pub fn new(a: &Dense) -> Result<Self> {
        assert_eq!(a.rows, a.cols);
        faer::set_global_parallelism(Par::Seq);
        let lu = a.to_faer().partial_piv_lu();
        Ok(Lu { lu, n: a.rows })
    }

    /// Solve in place: `b <- A^{-1} b`. Fails on a non-finite result.
    pub fn solve_in_place(&self, b: &mut [f64]) -> Result<()> {
        use faer::linalg::solvers::Solve;
        assert_eq!(b.len(), self.n);
        let col = faer::ColMut::from_slice_mut(b);
        self.lu.solve_in_place(col.as_mat_mut());
        if b.iter().all(|v| v.is_finite()) {
            Ok(())
        } else {
            Err(Error::LinearAlgebra("singular system".into()))
        }
    }
}

/// LU with partial pivoting of `I + s A`, in place and allocation-free
/// after [`LuInPlace::new`]: for the per-step matrices of the linearised
/// schemes (`N <= 2 · 128`), refactored every step, where faer's
/// allocating factorisation would put an allocation in the stepping loop.
/// Row-major, the elimination's inner loops run along contiguous rows.
#[derive(Debug, Clone)]
pub struct LuInPlace {
    n: usize,
    a: Vec<f64>,
    perm: Vec<usize>,
}

impl LuInPlace {
    /// Buffers for size `n`.
    pub fn new(n: usize) -> Self {
        LuInPlace {
            n,
            a: vec![0.0; n * n],
            perm: (0..n).collect(),
        }
    }

    /// Factor `I + s A`. Fails on a zero or non-finite pivot.
    pub fn factor_shifted(&mut self, a: &Dense, s: f64) -> Result<()> {
        let n = self.n;
        assert_eq!((a.rows, a.cols), (n, n), "factor_shifted: wrong size");
        for (d, v) in self.a.iter_mut().zip(&a.data) {
            *d = s * v;
        }
        for i in 0..n {
            self.a[i * n + i] += 1.0;
            self.perm[i] = i;
        }
        for k in 0..n {
            let mut p = k;
            let mut best = self.a[k * n + k].abs();
            for i in k + 1..n {
                let v = self.a[i * n + k].abs();
                if v > best {
                    best = v;
                    p = i;
                }
            }
            if !(best.is_finite() && best > 0.0) {
                return Err(Error::LinearAlgebra(format!(
                    "pivot {k} of {n} is {best} (singular or not finite)"
                )));
            }
            if p != k {
                for j in 0..n {
                    self.a.swap(k * n + j, p * n + j);
                }
                self.perm.swap(k, p);
            }
            let (top, rest) = self.a.split_at_mut((k + 1) * n);
            let prow = &top[k * n..];
            let piv = prow[k];
            for i in 0..n - k - 1 {
                let row = &mut rest[i * n..(i + 1) * n];
                let l = row[k] / piv;
                row[k] = l;
                if l != 0.0 {
                    for (x, &y) in row[k + 1..].iter_mut().zip(&prow[k + 1..]) {
                        *x -= l * y;
                    }
                }
            }
        }
        Ok(())
    }

    /// Solve in place, `b <- (I + s A)^{-1} b`, with the last factorisation.
    /// Fails on a non-finite result. Allocation-free.
    pub fn solve_in_place(&self, b: &mut [f64]) -> Result<()> {
        let n = self.n;
        assert_eq!(b.len(), n);
        // Forward substitution with the row permutation folded in: the
        // factor's row k is the original row perm[k].
        permute(b, &self.perm);
        for i in 1..n {
            let row = &self.a[i * n..i * n + i];
            b[i] -= dot(row, &b[..i]);
        }
        for i in (0..n).rev() {
            let row = &self.a[i * n..(i + 1) * n];
            let s = dot(&row[i + 1..], &b[i + 1..]);
            b[i] = (b[i] - s) / row[i];
        }
        if b.iter().all(|v| v.is_finite()) {
            Ok(())
        } else {
            Err(Error::LinearAlgebra("singular system".into()))
        }
    }
}

/// `b <- P b` with `(P b)_k = b_{perm[k]}`, in place: each cycle of `perm`
/// is rotated once, from its smallest index (no extra memory).
fn permute(b: &mut [f64], perm: &[usize]) {
    // Small n: an O(n^2) cycle-leader pass that needs no extra memory.
    let n = b.len();
    for start in 0..n {
        // Process each cycle once, from its smallest index.
        let mut k = perm[start];
        while k > start {
            k = perm[k];
        }
        if k < start {
            continue;
        }
        let first = b[start];
        let mut cur = start;
        loop {
            let next = perm[cur];
            if next == start {
                b[cur] = first;
                break;
            }
            b[cur] = b[next];
            cur = next;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inverse_and_lu_agree() {
        let n = 7;
        let mut a = Dense::zeros(n, n);
        for i in 0..n {
            for j in 0..n {
                a[(i, j)] =
                    1.0 / (1.0 + i as f64 + 2.0 * j as f64) + if i == j { 2.0 } else { 0.0 };
            }
        }
        let inv = a.inverse().unwrap();
        let prod = a.matmul(&inv);
        for i in 0..n {
            for j in 0..n {
                let e = if i == j { 1.0 } else { 0.0 };
                assert!((prod[(i, j)] - e).abs() < 1e-13);
            }
        }
        let b: Vec<f64> = (0..n).map(|i| i as f64 - 2.0).collect();
        let mut x = b.clone();
        Lu::new(&a).unwrap().solve_in_place(&mut x).unwrap();
        let y = inv.apply(&b);
        for i in 0..n {
            assert!((x[i] - y[i]).abs() < 1e-13);
        }
    }

    #[test]
    fn in_place_lu_matches_faer() {
        let n = 9;
        let mut a = Dense::zeros(n, n);
        for i in 0..n {
            for j in 0..n {
                a[(i, j)] = ((i * 7 + j * 3) % 11) as f64 - 5.0 + if i == j { 0.5 } else { 0.0 };
            }
        }
        let s = -0.37;
        let mut m = a.clone();
        m.scale(s);
        for i in 0..n {
            m[(i, i)] += 1.0;
        }
        let b: Vec<f64> = (0..n).map(|i| (i as f64).sin() + 0.1).collect();
        let mut x = b.clone();
        Lu::new(&m).unwrap().solve_in_place(&mut x).unwrap();
        let mut lu = LuInPlace::new(n);
        lu.factor_shifted(&a, s).unwrap();
        let mut y = b.clone();
        lu.solve_in_place(&mut y).unwrap();
        for i in 0..n {
            assert!(
                (x[i] - y[i]).abs() < 1e-12 * (1.0 + x[i].abs()),
                "{i}: {} vs {}",
                x[i],
                y[i]
            );
        }
        // A singular matrix is an error, not garbage.
        let mut z = Dense::zeros(n, n);
        for i in 0..n {
            z[(i, i)] = 1.0;
        }
        assert!(lu.factor_shifted(&z, -1.0).is_err());
    }

    #[test]
    fn permutation_in_place() {
        let perm = [2usize, 0, 3, 1, 4];
        let mut b = [10.0, 11.0, 12.0, 13.0, 14.0];
        permute(&mut b, &perm);
        assert_eq!(b, [12.0, 10.0, 13.0, 11.0, 14.0]);
    }

    #[test]
    fn dot_handles_remainders() {
        let a: Vec<f64> = (0..11).map(|i| i as f64).collect();
        assert_eq!(dot(&a, &a), (0..11).map(|i| (i * i) as f64).sum::<f64>());
    }
}
