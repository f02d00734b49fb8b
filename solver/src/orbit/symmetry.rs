//! The reflection `x -> L - x`, the neutral directions, and the orthonormal
//! basis in which orbits are sought and monodromy matrices are split.
//!
//! **Neutral directions.** The right-hand side depends on `u` only through
//! `D2 u`, whose kernel on the Chebyshev grid is exactly the affine
//! functions: the rigid shift `δu = 1` and the uniform strain `δu = x - L/2`
//! are exact symmetries (every linearisation maps them to zero, so the
//! monodromy fixes them). The total regulator `qᵀc` is conserved, so the
//! hyperplane `qᵀδc = 0` is invariant. Let `E = span{[1; 0], [x - L/2; 0]}`
//! and `q̂ = [0; q]/|q|`. Orbits are sought in the affine space
//! `x_c + W` with `x_c` the homogeneous steady state (so `∫c` is that of the
//! HSS) and `W = (E + span q̂)^⊥`: the affine part of `u` is pinned to zero
//! (the two `u` symmetries) and the total regulator fixed. Because `E` and
//! `q̂^⊥` are invariant, the quotient map on `W` is `Q_Wᵀ M Q_W` for an
//! orthonormal basis `Q_W` of `W`; in the full orthonormal basis
//! `B = [Q_W | ê_shift | ê_strain | q̂]` the monodromy is block triangular,
//! and its diagonal entries at the three neutral vectors are exactly the
//! trivial multipliers of the shift, the strain and the regulator.
//!
//! **Reflection.** `R [u; c] = [-u(L - x); c(L - x)]` (the node `j` maps to
//! `N - 1 - j`). The *symmetric* class (`R v = v`) has `c` even and `u` odd;
//! the *antisymmetric* class (`R v = -v`) `c` odd and `u` even. The strain
//! and `q̂` are symmetric, the shift antisymmetric, so `W` splits into
//! `W_s` (dimension `N - 2`) and `W_a` (dimension `N - 1`), each given an
//! orthonormal basis built from mirror-pair vectors and one Householder
//! reflection per constrained block.

use crate::model::Model;

/// `R x` for a full state `x = [u; c]` of `2N` entries.
pub fn reflect(x: &[f64]) -> Vec<f64> {
    let n = x.len() / 2;
    let mut y = vec![0.0; 2 * n];
    for j in 0..n {
        y[j] = -x[n - 1 - j];
        y[n + j] = x[2 * n - 1 - j];
    }
    y
}

/// The orthonormal basis `B = [Q_s | Q_a | ê_shift | ê_strain | q̂]` of `R^{2N}`.
#[derive(Debug, Clone)]
pub struct Basis {
    /// Nodes `N`.
    pub n: usize,
    /// Columns spanning `W_s` (symmetric class), each of length `2N`.
    pub sym: Vec<Vec<f64>>,
    /// Columns spanning `W_a` (antisymmetric class).
    pub anti: Vec<Vec<f64>>,
    /// `ê_shift`, `ê_strain`, `q̂` (unit vectors).
    pub neutral: [Vec<f64>; 3],
}

/// Names of the neutral directions, in [`Basis::neutral`] order.
pub const NEUTRAL_NAMES: [&str; 3] = ["translation", "strain", "total_regulator"];

fn normalised(mut v: Vec<f64>) -> Vec<f64> {
    let s = v.iter().map(|a| a * a).sum::<f64>().sqrt();
    v.iter_mut().for_each(|a| *a /= s);
    v
}

/// Orthonormal basis of the orthogonal complement of the unit vector `v`
/// in `R^k` (`k - 1` vectors), by one Householder reflection; the whole of
/// `R^k` (unit vectors) when `v` is `None`.
fn complement(k: usize, v: Option<&[f64]>) -> Vec<Vec<f64>> {
    let Some(v) = v else {
        return (0..k)
            .map(|i| {
                let mut e = vec![0.0; k];
                e[i] = 1.0;
                e
            })
            .collect();
    };
    // w = v + sign(v_0) e_0; H = I - 2 w wᵀ / |w|²; H e_0 = -sign(v_0) v,
    // so columns 1..k of H are orthonormal and orthogonal to v.
    let mut w = v.to_vec();
    let sg = if v[0] >= 0.0 { 1.0 } else { -1.0 };
    w[0] += sg;
    let ww: f64 = w.iter().map(|a| a * a).sum();
    (1..k)
        .map(|col| {
            (0..k)
                .map(|i| {
                    let id = if i == col { 1.0 } else { 0.0 };
                    id - 2.0 * w[i] * w[col] / ww
                })
                .collect()
        })
        .collect()
}

/// Mirror-pair vectors of one block (length `n`) of parity `even`:
/// `(e_j ± e_{n-1-j})/√2` for `j < n-1-j`, and `e_mid` for an even parity
/// when `n` is odd.
fn pair_vectors(n: usize, even: bool) -> Vec<Vec<f64>> {
    let r = std::f64::consts::FRAC_1_SQRT_2;
    let mut out = Vec::new();
    for j in 0..n / 2 {
        let mut v = vec![0.0; n];
        v[j] = r;
        v[n - 1 - j] = if even { r } else { -r };
        out.push(v);
    }
    if even && n % 2 == 1 {
        let mut v = vec![0.0; n];
        v[n / 2] = 1.0;
        out.push(v);
    }
    out
}

/// Orthonormal basis of a block's parity class orthogonal to `constraint`
/// (a vector of that class), as vectors of length `n`.
fn block_basis(n: usize, even: bool, constraint: Option<&[f64]>) -> Vec<Vec<f64>> {
    let pairs = pair_vectors(n, even);
    let k = pairs.len();
    let coords = constraint.map(|c| {
        normalised(
            pairs
                .iter()
                .map(|p| p.iter().zip(c).map(|(a, b)| a * b).sum())
                .collect(),
        )
    });
    complement(k, coords.as_deref())
        .into_iter()
        .map(|a| {
            let mut v = vec![0.0; n];
            for (ai, p) in a.iter().zip(&pairs) {
                for (vi, pi) in v.iter_mut().zip(p) {
                    *vi += ai * pi;
                }
            }
            v
        })
        .collect()
}

fn embed(n: usize, v: &[f64], in_c: bool) -> Vec<f64> {
    let mut out = vec![0.0; 2 * n];
    let off = if in_c { n } else { 0 };
    out[off..off + n].copy_from_slice(v);
    out
}

impl Basis {
    /// The basis for `model`'s grid.
    pub fn new(model: &Model) -> Self {
        let n = model.n();
        let x = &model.grid.x_um;
        let l = model.params.length_um;
        let shift = normalised(vec![1.0; n]);
        let strain = normalised(x.iter().map(|&xi| xi - 0.5 * l).collect());
        let q = normalised(model.grid.q_um.clone());
        let mut sym: Vec<Vec<f64>> = block_basis(n, false, Some(&strain))
            .iter()
            .map(|v| embed(n, v, false))
            .collect();
        sym.extend(
            block_basis(n, true, Some(&q))
                .iter()
                .map(|v| embed(n, v, true)),
        );
        let mut anti: Vec<Vec<f64>> = block_basis(n, true, Some(&shift))
            .iter()
            .map(|v| embed(n, v, false))
            .collect();
        anti.extend(
            block_basis(n, false, None)
                .iter()
                .map(|v| embed(n, v, true)),
        );
        Basis {
            n,
            sym,
            anti,
            neutral: [
                embed(n, &shift, false),
                embed(n, &strain, false),
                embed(n, &q, true),
            ],
        }
    }

    /// Dimension of `W` (`2N - 3`).
    pub fn w_dim(&self) -> usize {
        self.sym.len() + self.anti.len()
    }

    /// The columns of `B` in order: `Q_s`, `Q_a`, then the three neutral ones.
    pub fn columns(&self) -> impl Iterator<Item = &Vec<f64>> {
        self.sym.iter().chain(&self.anti).chain(self.neutral.iter())
    }

    /// `B` as one column-major `2N × 2N` block.
    pub fn block(&self) -> Vec<f64> {
        self.columns().flatten().copied().collect()
    }

    /// `Q_Wᵀ v` (coordinates in `W`, length `2N - 3`).
    pub fn w_coords(&self, v: &[f64]) -> Vec<f64> {
        self.sym
            .iter()
            .chain(&self.anti)
            .map(|b| b.iter().zip(v).map(|(a, c)| a * c).sum())
            .collect()
    }

    /// `Q_W y` (a full vector from `W` coordinates).
    pub fn from_w(&self, y: &[f64]) -> Vec<f64> {
        let mut v = vec![0.0; 2 * self.n];
        for (yi, b) in y.iter().zip(self.sym.iter().chain(&self.anti)) {
            for (vi, bi) in v.iter_mut().zip(b) {
                *vi += yi * bi;
            }
        }
        v
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::Params;

    #[test]
    fn basis_is_orthonormal_and_classes_are_reflection_eigenspaces() {
        for n in [15usize, 16] {
            let mut p = Params::default();
            p.n = n;
            let model = Model::new(p).unwrap();
            let b = Basis::new(&model);
            assert_eq!(b.sym.len(), n - 2);
            assert_eq!(b.anti.len(), n - 1);
            let cols: Vec<&Vec<f64>> = b.columns().collect();
            assert_eq!(cols.len(), 2 * n);
            for (i, a) in cols.iter().enumerate() {
                for (j, c) in cols.iter().enumerate() {
                    let d: f64 = a.iter().zip(c.iter()).map(|(x, y)| x * y).sum();
                    let e = if i == j { 1.0 } else { 0.0 };
                    // Householder and pair vectors: a few ulps per entry.
                    assert!((d - e).abs() < 1e-13, "n {n}: <{i},{j}> = {d}");
                }
            }
            for v in &b.sym {
                let r = reflect(v);
                assert!(r.iter().zip(v).all(|(a, c)| (a - c).abs() < 1e-15));
            }
            for v in &b.anti {
                let r = reflect(v);
                assert!(r.iter().zip(v).all(|(a, c)| (a + c).abs() < 1e-15));
            }
        }
    }
}
