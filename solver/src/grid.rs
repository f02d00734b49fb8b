//! Chebyshev–Lobatto grid on `[0, L]`.
//!
//! Convention (stated once): nodes **ascend**, `x_0 = 0`, `x_{N-1} = L`,
//! `x_j = L/2 (1 - cos(pi j / n))` with `n = N - 1`, computed with the sine
//! formula `x_j = L/2 (1 + sin(pi (2j - n) / (2n)))` so that the grid is
//! exactly symmetric, `x_j + x_{n-j} = L` (as chebfun's `chebpts`).
//! The map `[-1, 1] -> [0, L]` (factor `2/L` for derivatives, `L/2` for
//! weights) is applied in exactly one place, [`Grid::new`].
//!
//! References: L. N. Trefethen, *Spectral Methods in MATLAB* (SIAM 2000),
//! `cheb.m` and `clencurt.m`; J.-P. Berrut and L. N. Trefethen, *Barycentric
//! Lagrange interpolation*, SIAM Review 46 (2004); R. Baltensperger and
//! M. R. Trummer, *Spectral differencing with a twist*, SIAM J. Sci. Comput.
//! 24 (2003) for the negative-sum trick and the second-derivative formula.

use crate::error::{Error, Result};
use crate::linalg::Dense;
use std::f64::consts::PI;

/// Smallest number of nodes we accept: below this the model's boundary
/// rows leave no interior.
pub const MIN_NODES: usize = 8;

/// Chebyshev–Lobatto grid with differentiation matrices, Clenshaw–Curtis
/// weights and barycentric weights, all on `[0, L]` (µm).
#[derive(Debug, Clone)]
pub struct Grid {
    /// Number of nodes `N`.
    pub n: usize,
    /// Domain length `L` (µm).
    pub length_um: f64,
    /// Nodes `x_j` (µm), ascending.
    pub x_um: Vec<f64>,
    /// First-derivative matrix (1/µm).
    pub d1: Dense,
    /// Second-derivative matrix (1/µm²).
    pub d2: Dense,
    /// Clenshaw–Curtis quadrature weights (µm): `sum_j q_j f(x_j) ≈ ∫_0^L f dx`.
    pub q_um: Vec<f64>,
    /// Barycentric weights (dimensionless, up to a common factor).
    pub bary: Vec<f64>,
}

/// Reference angle `theta_j = pi j / n` of node `j`, so that the reference
/// node is `t_j = -cos(theta_j)` (ascending in `j`).
fn theta(j: usize, n: usize) -> f64 {
    PI * j as f64 / n as f64
}

/// Reference nodes `t_j = -cos(pi j/n)` on `[-1, 1]`, ascending, by the sine
/// formula (exactly antisymmetric: `t_j = -t_{n-j}`).
pub fn reference_nodes(npts: usize) -> Vec<f64> {
    let n = npts - 1;
    (0..npts)
        .map(|j| {
            let k = 2.0 * j as f64 - n as f64;
            (PI * k / (2.0 * n as f64)).sin()
        })
        .collect()
}

/// Barycentric weights of the Lobatto nodes: `(-1)^j`, halved at the ends
/// (Berrut & Trefethen 2004, eq. 5.4; common factor dropped).
pub fn barycentric_weights(npts: usize) -> Vec<f64> {
    let n = npts - 1;
    (0..npts)
        .map(|j| {
            let s = if j % 2 == 0 { 1.0 } else { -1.0 };
            if j == 0 || j == n {
                0.5 * s
            } else {
                s
            }
        })
        .collect()
}

/// Difference of reference nodes `t_i - t_j = cos(theta_j) - cos(theta_i)`
/// computed as `2 sin((theta_i + theta_j)/2) sin((theta_i - theta_j)/2)`,
/// which has full relative accuracy even for neighbouring nodes.
fn node_difference(i: usize, j: usize, n: usize) -> f64 {
    let (ti, tj) = (theta(i, n), theta(j, n));
    2.0 * (0.5 * (ti + tj)).sin() * (0.5 * (ti - tj)).sin()
}

/// First and second differentiation matrices on the reference interval
/// `[-1, 1]` (ascending nodes).
///
/// Off-diagonals `D_ij = (w_j / w_i) / (t_i - t_j)`; second derivative
/// `D2_ij = 2 D_ij (D_ii - 1/(t_i - t_j))` (Baltensperger & Trummer 2003);
/// diagonals by the negative row sum, so that constants differentiate to
/// zero to round-off.
pub fn reference_differentiation(npts: usize) -> (Dense, Dense) {
    let n = npts - 1;
    let w = barycentric_weights(npts);
    let mut d1 = Dense::zeros(npts, npts);
    for i in 0..npts {
        let mut sum = 0.0;
        for j in 0..npts {
            if i != j {
                let v = (w[j] / w[i]) / node_difference(i, j, n);
                d1[(i, j)] = v;
                sum += v;
            }
        }
        d1[(i, i)] = -sum;
    }
    let mut d2 = Dense::zeros(npts, npts);
    for i in 0..npts {
        let mut sum = 0.0;
        for j in 0..npts {
            if i != j {
                let v = 2.0 * d1[(i, j)] * (d1[(i, i)] - 1.0 / node_difference(i, j, n));
                d2[(i, j)] = v;
                sum += v;
            }
        }
        d2[(i, i)] = -sum;
    }
    (d1, d2)
}

/// Clenshaw–Curtis weights on `[-1, 1]` for the Lobatto nodes
/// (Trefethen, `clencurt.m`; symmetric in `j`, summing to 2).
pub fn clenshaw_curtis_weights(npts: usize) -> Vec<f64> {
    let n = npts - 1;
    let mut q = vec![0.0; npts];
    let nf = n as f64;
    if n.is_multiple_of(2) {
        q[0] = 1.0 / (nf * nf - 1.0);
    } else {
        q[0] = 1.0 / (nf * nf);
    }
    q[n] = q[0];
    for (j, qj) in q.iter_mut().enumerate().take(n).skip(1) {
        let th = theta(j, n);
        let mut v = 1.0;
        if n.is_multiple_of(2) {
            v -= (nf * th).cos() / (nf * nf - 1.0);
            for k in 1..n / 2 {
                v -= 2.0 * (2.0 * k as f64 * th).cos() / (4.0 * (k * k) as f64 - 1.0);
            }
        } else {
            for k in 1..=(n - 1) / 2 {
                v -= 2.0 * (2.0 * k as f64 * th).cos() / (4.0 * (k * k) as f64 - 1.0);
            }
        }
        *qj = 2.0 * v / nf;
    }
    // Enforce the exact mirror symmetry of the weights.
    for j in 0..npts / 2 {
        let m = 0.5 * (q[j] + q[n - j]);
        q[j] = m;
        q[n - j] = m;
    }
    q
}

impl Grid {
    /// Build the grid of `npts` Lobatto nodes on `[0, length_um]`.
    pub fn new(npts: usize, length_um: f64) -> Result<Self> {
        if npts < MIN_NODES {
            return Err(Error::InvalidParameter {
                field: "n",
                value: npts.to_string(),
                reason: "need at least 8 Chebyshev nodes",
            });
        }
        if !(length_um.is_finite() && length_um > 0.0) {
            return Err(Error::InvalidParameter {
                field: "length_um",
                value: length_um.to_string(),
                reason: "must be positive and finite",
            });
        }
        let half = 0.5 * length_um;
        let t = reference_nodes(npts);
        let mut x_um = vec![0.0; npts];
        // Right half from the formula, left half by exact reflection
        // (`L - x` is exact for `x` in `[L/2, L]`), so `x_j + x_{n-j} = L`.
        for j in (npts - 1) / 2..npts {
            x_um[j] = half * (1.0 + t[j]);
        }
        for j in 0..npts / 2 {
            x_um[j] = length_um - x_um[npts - 1 - j];
        }
        if npts % 2 == 1 {
            x_um[npts / 2] = half;
        }
        let (mut d1, mut d2) = reference_differentiation(npts);
        // The one place where the map [-1,1] -> [0,L] is applied.
        d1.scale(1.0 / half);
        d2.scale(1.0 / (half * half));
        let q_um = clenshaw_curtis_weights(npts)
            .into_iter()
            .map(|w| w * half)
            .collect();
        Ok(Grid {
            n: npts,
            length_um,
            x_um,
            d1,
            d2,
            q_um,
            bary: barycentric_weights(npts),
        })
    }

    /// Clenshaw–Curtis integral `∫_0^L f dx` of nodal values `f` (units of f · µm).
    pub fn integrate(&self, f: &[f64]) -> f64 {
        f.iter().zip(&self.q_um).map(|(a, b)| a * b).sum()
    }

    /// Mean `<f> = (1/L) ∫_0^L f dx`.
    pub fn mean(&self, f: &[f64]) -> f64 {
        self.integrate(f) / self.length_um
    }

    /// Barycentric interpolation (second form) of nodal values `f` at `x`
    /// (µm). Exact at the nodes.
    pub fn interpolate(&self, f: &[f64], x: f64) -> f64 {
        let mut num = 0.0;
        let mut den = 0.0;
        for j in 0..self.n {
            let dx = x - self.x_um[j];
            if dx == 0.0 {
                return f[j];
            }
            let t = self.bary[j] / dx;
            num += t * f[j];
            den += t;
        }
        num / den
    }

    /// Interpolation matrix from the nodes to the points `xs` (µm): row `i`
    /// holds the Lagrange cardinal functions evaluated at `xs[i]`.
    pub fn interpolation_matrix(&self, xs: &[f64]) -> Dense {
        let mut m = Dense::zeros(xs.len(), self.n);
        for (i, &x) in xs.iter().enumerate() {
            if let Some(j) = self.x_um.iter().position(|&xj| xj == x) {
                m[(i, j)] = 1.0;
                continue;
            }
            let mut den = 0.0;
            for j in 0..self.n {
                let t = self.bary[j] / (x - self.x_um[j]);
                m[(i, j)] = t;
                den += t;
            }
            for j in 0..self.n {
                m[(i, j)] /= den;
            }
        }
        m
    }

    /// Index of the mirror node of `j` under `x -> L - x`.
    pub fn mirror(&self, j: usize) -> usize {
        self.n - 1 - j
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `T_k` and its first two derivatives at the ascending reference node
    /// `t_j = cos(φ_j)`, `φ_j = π (n - j) / n`, from the angle alone: the
    /// multiple `k φ_j` is reduced modulo `2π` in integers first, so every
    /// value has a relative error of a few ulp whatever `k` (evaluating
    /// `t_j^k` or `cos(k φ_j)` in floating point would add an input error
    /// growing like `k`).
    fn chebyshev_t(k: usize, j: usize, n: usize) -> (f64, f64, f64) {
        let m = (k * (n - j)) % (2 * n);
        let (kphi, phi) = (PI * m as f64 / n as f64, PI * (n - j) as f64 / n as f64);
        let kf = k as f64;
        let t = kphi.cos();
        if j == 0 || j == n {
            // T_k'(±1) = (±1)^{k+1} k², T_k''(±1) = (±1)^k k² (k² - 1) / 3.
            let s = if j == n || k.is_multiple_of(2) {
                1.0
            } else {
                -1.0
            };
            let s1 = if j == n || !k.is_multiple_of(2) {
                1.0
            } else {
                -1.0
            };
            return (t, s1 * kf * kf, s * kf * kf * (kf * kf - 1.0) / 3.0);
        }
        let (x, sin_phi) = (phi.cos(), phi.sin());
        let d1 = kf * kphi.sin() / sin_phi;
        // Chebyshev's equation (1 - x²) T'' = x T' - k² T, with 1 - x² = sin²φ.
        let d2 = (x * d1 - kf * kf * t) / (sin_phi * sin_phi);
        (t, d1, d2)
    }

    /// Round-off of Chebyshev differentiation on every polynomial the grid
    /// represents, degrees 0 … N-1 (the basis `T_k`, `‖T_k‖∞ = 1`), up to
    /// N = 257.
    ///
    /// Error model. With trigonometric node differences and negative-sum
    /// diagonals (Baltensperger & Trummer 2003) every entry of `D1` is
    /// accurate to a few ulp, the diagonal to the rounding of its row sum,
    /// `≤ γ_N Σ_j |D_ij|` (`γ_N = N ε`, recursive summation), and `D2`'s
    /// entries, `D2_ij = 2 D_ij (D_ii - 1/(t_i - t_j))`, carry the absolute
    /// error of `D_ii` into every entry of the row. The product `D f` adds
    /// `γ_N Σ_j |D_ij| |f_j|`. So, per node `i` (`|D1|_i = Σ_j |D1_ij|`),
    ///
    /// `|fl(D1 f)_i - f'(x_i)| ≤ K ε Σ_j |D1_ij| (|f_j| + |f_i|)`,
    /// `|fl(D2 f)_i - f''(x_i)| ≤ K ε [Σ_j |D2_ij| (|f_j| + |f_i|) + 2 |D1|_i Σ_j |D1_ij| |f_j|]`,
    ///
    /// with `K = 2N + 8` (the two `γ_N` and a few ulp per entry);
    /// a bound of size `ε N ‖D‖∞ ‖f‖∞` with `‖D1‖∞ = n²` and
    /// `‖D2‖∞ → n⁴/3` on `[-1, 1]` (`n = N - 1`; both asserted below): the
    /// known `ε n²` / `ε n⁴` growth of Chebyshev differentiation (Don &
    /// Solomonoff 1995) times the summation factor `N`. That factor is real
    /// for the worst degree: at the ends `T_k` alternates in sign like the
    /// row of `D`, every term of the sum has one sign, and the measured
    /// worst error grows like `ε N n²` (printed: worst error / (ε n²) up to
    /// 0.3 N–0.7 N for even n, and at most 30 % of the bound `K` per node).
    /// For a smooth function the terms cancel and the error stays
    /// `O(ε n²)` (`tests/tests/hard_cases.rs`, differentiation at large N).
    /// A matrix built without the two devices has entry errors up to
    /// `ε n²` relative (neighbouring nodes `1 - cos θ`), which this bound
    /// rejects. The test can fail the other way too: degree N (which the
    /// grid aliases to N - 2) is far outside the bound.
    #[test]
    fn differentiation_round_off_follows_the_known_growth_for_every_degree() {
        let eps = f64::EPSILON;
        for &npts in &[8usize, 9, 17, 32, 33, 64, 128, 257] {
            let g = Grid::new(npts, 2.0).unwrap();
            let n = npts - 1;
            let nf = n as f64;
            let k_sum = 2.0 * npts as f64 + 8.0;
            let row = |d: &Dense| {
                (0..npts)
                    .map(|i| (0..npts).map(|j| d[(i, j)].abs()).sum::<f64>())
                    .fold(0.0, f64::max)
            };
            let (r1, r2) = (row(&g.d1), row(&g.d2));
            assert!(
                (r1 - nf * nf).abs() <= 1e-9 * nf * nf,
                "N {npts}: ‖D1‖∞ = {r1:e}"
            );
            assert!(
                r2 <= nf.powi(4) / 3.0 * (1.0 + 1e-9),
                "N {npts}: ‖D2‖∞ = {r2:e}"
            );
            let (mut w1, mut w2, mut u1, mut u2) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
            for k in 0..npts {
                let vals: Vec<(f64, f64, f64)> = (0..npts).map(|j| chebyshev_t(k, j, n)).collect();
                let f: Vec<f64> = vals.iter().map(|v| v.0).collect();
                let d1 = g.d1.apply(&f);
                let d2 = g.d2.apply(&f);
                for i in 0..npts {
                    let scale = |d: &Dense| {
                        (0..npts)
                            .map(|j| d[(i, j)].abs() * (f[j].abs() + f[i].abs()))
                            .sum::<f64>()
                    };
                    // D2_ij = 2 D_ij (D_ii - 1/(t_i - t_j)) carries the absolute
                    // error of D_ii (≤ γ_N Σ_j |D_ij|) into every entry of the row.
                    let d1_row: f64 = (0..npts).map(|j| g.d1[(i, j)].abs()).sum();
                    let d1_f: f64 = (0..npts).map(|j| g.d1[(i, j)].abs() * f[j].abs()).sum();
                    let (s1, s2) = (scale(&g.d1), scale(&g.d2) + 2.0 * d1_row * d1_f);
                    let (e1, e2) = ((d1[i] - vals[i].1).abs(), (d2[i] - vals[i].2).abs());
                    w1 = w1.max(e1 / (eps * nf * nf));
                    w2 = w2.max(e2 / (eps * nf.powi(4)));
                    u1 = u1.max(e1 / (eps * s1));
                    u2 = u2.max(e2 / (eps * s2));
                    assert!(
                        e1 <= k_sum * eps * s1,
                        "D1 N {npts} T_{k} node {i}: {e1:e} > {:e}",
                        k_sum * eps * s1
                    );
                    assert!(
                        e2 <= k_sum * eps * s2,
                        "D2 N {npts} T_{k} node {i}: {e2:e} > {:e}",
                        k_sum * eps * s2
                    );
                }
            }
            println!(
                "N {npts}: ‖D1‖∞/n² {:.3}, ‖D2‖∞/n⁴ {:.3}; worst error / (ε n²) D1 {w1:.2}, \
                 / (ε n⁴) D2 {w2:.2}; worst error / (ε Σ|D||f|) D1 {u1:.2}, D2 {u2:.2} \
                 (bound {k_sum})",
                r1 / (nf * nf),
                r2 / nf.powi(4)
            );
            // Degree N is not represented: its derivative is missed by O(n²).
            let f: Vec<f64> = (0..npts).map(|j| chebyshev_t(npts, j, n).0).collect();
            let d1 = g.d1.apply(&f);
            let miss = (0..npts)
                .map(|j| (d1[j] - chebyshev_t(npts, j, n).1).abs())
                .fold(0.0, f64::max);
            assert!(
                miss > 1e6 * k_sum * eps * r1,
                "N {npts}: degree N passes ({miss:e})"
            );
        }
    }

    #[test]
    fn constants_differentiate_to_zero_and_grid_is_symmetric() {
        let g = Grid::new(121, 125.0).unwrap();
        let ones = vec![1.0; g.n];
        for v in g.d1.apply(&ones).iter().chain(g.d2.apply(&ones).iter()) {
            assert!(v.abs() < 1e-10, "{v}");
        }
        for j in 0..g.n {
            assert_eq!(g.x_um[j] + g.x_um[g.mirror(j)], 125.0);
            assert_eq!(g.q_um[j], g.q_um[g.mirror(j)]);
        }
        assert_eq!(g.x_um[0], 0.0);
        assert_eq!(g.x_um[g.n - 1], 125.0);
        assert!((g.q_um.iter().sum::<f64>() - 125.0).abs() < 1e-12);
    }

    #[test]
    fn quadrature_is_exact_to_its_degree() {
        for &npts in &[8usize, 9, 30, 31] {
            let g = Grid::new(npts, 2.0).unwrap();
            // Clenshaw–Curtis with N nodes is exact for degree <= N-1
            for deg in 0..npts {
                let f: Vec<f64> = g.x_um.iter().map(|&x| (x - 1.0).powi(deg as i32)).collect();
                let exact = if deg % 2 == 1 {
                    0.0
                } else {
                    2.0 / (deg as f64 + 1.0)
                };
                let err = (g.integrate(&f) - exact).abs();
                assert!(err < 1e-13, "N={npts} deg={deg} err={err}");
            }
            // ...and not exact far beyond it (the test can fail).
            let deg = 2 * npts + 2;
            let f: Vec<f64> = g.x_um.iter().map(|&x| (x - 1.0).powi(deg as i32)).collect();
            let exact = 2.0 / (deg as f64 + 1.0);
            assert!((g.integrate(&f) - exact).abs() > 1e-8, "N={npts}");
        }
    }

    #[test]
    fn interpolation_reproduces_nodes_and_converges_spectrally() {
        let f = |x: f64| (0.05 * x).sin() + 1.0 / (1.0 + 0.001 * (x - 40.0).powi(2));
        let probe: Vec<f64> = (0..97).map(|i| 125.0 * i as f64 / 96.0 + 0.0123).collect();
        let mut errs = Vec::new();
        for &npts in &[8usize, 16, 32, 64] {
            let g = Grid::new(npts, 125.0).unwrap();
            let vals: Vec<f64> = g.x_um.iter().map(|&x| f(x)).collect();
            for j in 0..npts {
                assert_eq!(g.interpolate(&vals, g.x_um[j]), vals[j]);
            }
            let e = probe
                .iter()
                .filter(|&&x| x <= 125.0)
                .map(|&x| (g.interpolate(&vals, x) - f(x)).abs())
                .fold(0.0, f64::max);
            errs.push(e);
        }
        // Spectral decay: each doubling gains far more than a fixed power.
        assert!(errs[1] < errs[0] / 10.0, "{errs:?}");
        assert!(errs[2] < errs[1] / 100.0, "{errs:?}");
        assert!(errs[3] < 1e-12, "{errs:?}");
    }

    #[test]
    fn interpolation_matrix_matches_pointwise_formula() {
        let g = Grid::new(20, 125.0).unwrap();
        let vals: Vec<f64> = g.x_um.iter().map(|&x| (x / 30.0).cos()).collect();
        let xs = [0.0, 3.3, 62.5, 100.0, 125.0];
        let m = g.interpolation_matrix(&xs);
        let y = m.apply(&vals);
        for (i, &x) in xs.iter().enumerate() {
            assert!((y[i] - g.interpolate(&vals, x)).abs() < 1e-14);
        }
    }

    #[test]
    fn too_few_nodes_is_an_error() {
        assert!(Grid::new(4, 125.0).is_err());
        assert!(Grid::new(16, -1.0).is_err());
    }
}
