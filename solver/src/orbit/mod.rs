//! Periodic orbits of the semi-discretisation: Newton shooting, Floquet
//! multipliers split by the reflection `x -> L - x`, and continuation in Pe.
//!
//! - [`period_map`] — the fixed-step IMEX RK flow map with its exact
//!   derivative stepped as one `2N × 2N` tangent block (faer matmul);
//! - [`symmetry`] — reflection, neutral directions (shift, strain, total
//!   regulator) and the orthonormal basis the orbit is sought in;
//! - [`shooting`] — bordered Newton on `(y, T)` with a phase condition, on
//!   the period map (symmetric orbit) or the reflected half-period map
//!   `R Φ_{T/2}` (antisymmetric orbit, half the cost, `μ = ν²`);
//! - [`floquet`] — multipliers per symmetry class, trivial ones flagged;
//! - [`leading`] — cheap leading multipliers per class by subspace
//!   iteration with a few tangent columns, with residual error estimates;
//! - [`picard`] — [`solve_leading`]: orbit plus leading multipliers from a
//!   good guess by Newton–Picard on that subspace (no `2N`-column tangent);
//! - [`step_control`] — its admissible, backtracked steps and the
//!   round-off floor of its residual;
//! - [`guess`] — starting guesses from a simulated approach to the orbit;
//! - [`continuation`] — a branch in Pe from its Hopf point (the Hopf
//!   eigenvector and period `2π/ω`) with step control and detection of
//!   multipliers leaving the unit circle.
//!
//! The orbit found is a periodic orbit of the *discrete* map (the scheme at
//! step `T/n`); its period and multipliers differ from the
//! semi-discretisation's by the scheme's truncation error (ars443, third
//! order: at Pe 6 the period moves by 1.8e-5 s and the leading multipliers
//! by ≤ 4e-6 from step 0.05 s to 0.025 s; see `tests/tests/orbit_floquet.rs`).

mod closing;
pub mod continuation;
pub mod floquet;
pub mod guess;
pub mod leading;
pub mod period_map;
pub mod picard;
pub mod shooting;
pub mod step_control;
pub mod symmetry;

use crate::error::{Error, Result};
use crate::model::Model;
use crate::stability::Symmetry;
use floquet::Floquet;
use serde::Serialize;
use shooting::{MapKind, ShootingOptions, Shot};
use symmetry::{reflect, Basis};

pub use picard::{solve_leading, LeadingOrbit};

/// The two orbit branches born at the HSS's Hopf points.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Branch {
    /// Reflection-symmetric oscillation (`c` even, `u` odd): the droplet does not move.
    Symmetric,
    /// The reflection maps the orbit onto itself shifted by half a period:
    /// back-and-forth motion.
    Antisymmetric,
}

impl Branch {
    /// Parse `symmetric` / `antisymmetric`.
    pub fn parse(s: &str) -> Result<Self> {
        match s {
            "symmetric" => Ok(Branch::Symmetric),
            "antisymmetric" => Ok(Branch::Antisymmetric),
            other => Err(Error::Invalid(format!(
                "unknown branch `{other}` (known: symmetric, antisymmetric)"
            ))),
        }
    }

    /// The name.
    pub fn name(self) -> &'static str {
        match self {
            Branch::Symmetric => "symmetric",
            Branch::Antisymmetric => "antisymmetric",
        }
    }

    /// The map the shooting closes: the period map for the symmetric
    /// branch, the reflected half-period map `R Φ_{T/2}` for the
    /// antisymmetric one (half the cost; multipliers `μ = ν²`, see
    /// [`shooting`]).
    pub fn map_kind(self) -> MapKind {
        match self {
            Branch::Symmetric => MapKind::Period,
            Branch::Antisymmetric => MapKind::HalfReflected,
        }
    }

    /// The symmetry class of the Hopf mode this branch is born from.
    pub fn class(self) -> Symmetry {
        match self {
            Branch::Symmetric => Symmetry::Symmetric,
            Branch::Antisymmetric => Symmetry::Antisymmetric,
        }
    }
}

/// A periodic orbit with its Floquet spectrum and diagnostics.
#[derive(Debug, Clone, Serialize)]
pub struct Orbit {
    /// Branch.
    pub branch: Branch,
    /// Period `T` (s).
    pub period_s: f64,
    /// Steps per period and step `T/n` (s).
    pub steps: usize,
    /// Step (s).
    pub dt_s: f64,
    /// Scheme of the flow map.
    pub scheme: &'static str,
    /// Half peak-to-peak of the position `X(0, t) = u(0, t)` over one period (µm).
    pub position_amplitude_um: f64,
    /// Half peak-to-peak of `c(0, t)` over one period.
    pub c_amplitude: f64,
    /// `u(0, T) - u(0, 0)` (µm): net displacement per period (0 for both branches).
    pub drift_um: f64,
    /// Newton residual `|Q_Wᵀ(Φ_T(x_0) - x_0)| / |y|`.
    pub residual: f64,
    /// Newton iterations and period maps with tangents.
    pub iterations: usize,
    /// Tangent-block maps computed (half-period maps for the antisymmetric
    /// branch, see [`Branch::map_kind`]).
    pub tangent_maps: usize,
    /// Symmetry defect: for the symmetric branch `|Q_aᵀ x_0| / |Q_Wᵀ x_0|`;
    /// for the antisymmetric branch `|Q_Wᵀ(R Φ_{T/2}(x_0) - x_0)| / |Q_Wᵀ x_0|`
    /// (the half-period reflection symmetry).
    pub symmetry_defect: f64,
    /// Floquet multipliers.
    pub floquet: Floquet,
    /// The initial state `[u (µm); c]` on the orbit.
    #[serde(skip)]
    pub x0: Vec<f64>,
}

impl Orbit {
    /// Assemble an orbit from a converged shot.
    pub fn from_shot(
        model: &Model,
        basis: &Basis,
        branch: Branch,
        shot: Shot,
        scheme: &'static str,
    ) -> Result<Self> {
        let n = model.n();
        let c0 = model.params.c0;
        let half_pp = |v: &[f64]| {
            let (lo, hi) = v
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
                    (a.min(x), b.max(x))
                });
            0.5 * (hi - lo)
        };
        let mut dev = shot.x0.clone();
        dev[n..].iter_mut().for_each(|v| *v -= c0);
        let yw = basis.w_coords(&dev);
        let ynorm = yw.iter().map(|a| a * a).sum::<f64>().sqrt();
        let symmetry_defect = match branch {
            Branch::Symmetric => {
                let ya: f64 = yw[basis.sym.len()..]
                    .iter()
                    .map(|a| a * a)
                    .sum::<f64>()
                    .sqrt();
                ya / ynorm
            }
            Branch::Antisymmetric => {
                let r = reflect(&shot.x_half);
                let d: Vec<f64> = r.iter().zip(&shot.x0).map(|(a, b)| a - b).collect();
                let dw = basis.w_coords(&d);
                dw.iter().map(|a| a * a).sum::<f64>().sqrt() / ynorm
            }
        };
        let floquet = match &shot.half_monodromy {
            None => floquet::analyse(
                &shot.monodromy,
                basis.sym.len(),
                basis.anti.len(),
                shot.period_s,
                branch == Branch::Symmetric,
            )?,
            Some(mh) => {
                floquet::analyse_half_period(mh, basis.sym.len(), basis.anti.len(), shot.period_s)?
            }
        };
        let last = *shot.position_um.last().unwrap_or(&0.0);
        Ok(Orbit {
            branch,
            period_s: shot.period_s,
            steps: shot.steps,
            dt_s: shot.period_s / shot.steps as f64,
            scheme,
            position_amplitude_um: half_pp(&shot.position_um),
            c_amplitude: half_pp(&shot.c_left),
            drift_um: last - shot.position_um[0],
            residual: shot.residual,
            iterations: shot.iterations,
            tangent_maps: shot.tangent_maps,
            symmetry_defect,
            floquet,
            x0: shot.x0,
        })
    }
}

/// Find the orbit of `branch` for `model` from a guess: Newton shooting,
/// then its Floquet spectrum.
pub fn solve(
    model: &Model,
    branch: Branch,
    x_guess: &[f64],
    t_guess: f64,
    opts: &ShootingOptions,
) -> Result<Orbit> {
    let basis = Basis::new(model);
    let mut map = period_map::FlowMap::new(model, crate::scheme::tableau::ars443())?;
    let mut guess = x_guess.to_vec();
    if branch == Branch::Symmetric {
        symmetrise(&mut guess);
    }
    let shot = shooting::shoot_with(&mut map, &basis, &guess, t_guess, opts, branch.map_kind())?;
    Orbit::from_shot(model, &basis, branch, shot, map.scheme())
}

/// `x <- (x + R x) / 2`: the symmetric part of a state.
pub fn symmetrise(x: &mut [f64]) {
    let r = reflect(x);
    for (a, b) in x.iter_mut().zip(r) {
        *a = 0.5 * (*a + b);
    }
}
