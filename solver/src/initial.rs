//! Initial states: the weakly perturbed homogeneous steady state.
//!
//! The perturbation is a smooth function of `x`, independent of the grid, so
//! that runs at different `N` start from the same continuous state:
//!
//! ```text
//!   c(x, 0) = c_0 + A_s cos(2 π x / L) + A_a Σ_{k=1..4} r_k cos((2k - 1) π x / L)
//!   u(x, 0) = 0
//! ```
//!
//! `cos(2πx/L)` is symmetric under `x -> L - x`; each `cos((2k-1)πx/L)` is
//! antisymmetric. Both have zero mean, so `<c> = c_0`. The `r_k` are drawn
//! uniformly from `[-1, 1]` by a SplitMix64 generator seeded with `seed`
//! (no platform dependence).

use crate::model::{Model, State};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// The perturbation of the homogeneous steady state.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Perturbation {
    /// Amplitude `A_s` of the symmetric mode `cos(2πx/L)`.
    pub symmetric_amplitude: f64,
    /// Amplitude `A_a` of the seeded antisymmetric modes ("noise").
    pub antisymmetric_amplitude: f64,
    /// Seed of the antisymmetric mode coefficients.
    pub seed: u64,
}

impl Default for Perturbation {
    fn default() -> Self {
        Perturbation {
            symmetric_amplitude: 1e-3,
            antisymmetric_amplitude: 1e-6,
            seed: 1,
        }
    }
}

/// SplitMix64 (Steele, Lea, Flood 2014): a tiny, portable, seeded generator.
pub fn splitmix64(state: &mut u64) -> u64 {
    *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// A uniform number in `[-1, 1]` from the generator.
pub fn uniform_pm1(state: &mut u64) -> f64 {
    let bits = splitmix64(state) >> 11; // 53 bits
    2.0 * (bits as f64 / (1u64 << 53) as f64) - 1.0
}

impl Perturbation {
    /// The antisymmetric mode coefficients `r_1..r_4`.
    pub fn coefficients(&self) -> [f64; 4] {
        let mut s = self.seed;
        [
            uniform_pm1(&mut s),
            uniform_pm1(&mut s),
            uniform_pm1(&mut s),
            uniform_pm1(&mut s),
        ]
    }

    /// `c(x, 0) - c_0` at position `x` (µm) on a droplet of length `l` (µm).
    pub fn delta_c(&self, x: f64, l: f64) -> f64 {
        let r = self.coefficients();
        let mut v = self.symmetric_amplitude * (2.0 * PI * x / l).cos();
        for (k, rk) in r.iter().enumerate() {
            v += self.antisymmetric_amplitude * rk * ((2 * k + 1) as f64 * PI * x / l).cos();
        }
        v
    }

    /// The perturbed homogeneous state on the model's grid, at `t = 0`.
    pub fn state(&self, model: &Model) -> State {
        let mut s = State::homogeneous(model);
        let l = model.params.length_um;
        let x = &model.grid.x_um;
        let n = x.len();
        for j in 0..n.div_ceil(2) {
            // Evaluate the symmetric and antisymmetric parts once per mirror
            // pair so that the symmetry is exact in floating point.
            let jm = n - 1 - j;
            let sym = self.symmetric_amplitude * (2.0 * PI * x[j] / l).cos();
            let mut anti = 0.0;
            for (k, rk) in self.coefficients().iter().enumerate() {
                anti +=
                    self.antisymmetric_amplitude * rk * ((2 * k + 1) as f64 * PI * x[j] / l).cos();
            }
            if j == jm {
                s.c[j] += sym; // the centre node (odd N): antisymmetric part is 0
            } else {
                s.c[j] += sym + anti;
                s.c[jm] += sym - anti;
            }
        }
        s
    }
}
