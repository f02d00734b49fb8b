//! The orbit search's inputs and outputs: a row's cells, the Newton
//! settings, and what was found for one class at one cell.

use serde::{Deserialize, Serialize};
use solver::orbit::leading::LeadingOptions;
use solver::orbit::shooting::ShootingOptions;
use solver::Params;

/// What was found for one class at one cell.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Status {
    /// The HSS is stable: not computed.
    NotComputed,
    /// Below the class's Hopf point (or no Hopf point in `[0, 40]`).
    NoBranch,
    /// Newton did not converge from any guess.
    NoConvergence,
    /// The branch followed along the row turns back at a fold (a
    /// saddle-node of periodic orbits) below the cell's Pe, computed by
    /// pseudo-arclength continuation: this branch has no orbit here.
    BeyondFold,
    /// Found, some non-trivial `|μ| >= 1`.
    Unstable,
    /// Found, every non-trivial `|μ| < 1`.
    Stable,
}

impl Status {
    /// The label in the Parquet file.
    pub fn label(self) -> &'static str {
        match self {
            Status::NotComputed => "not_computed",
            Status::NoBranch => "no_branch",
            Status::NoConvergence => "no_convergence",
            Status::BeyondFold => "beyond_fold",
            Status::Unstable => "unstable",
            Status::Stable => "stable",
        }
    }
}

/// One class's orbit at one cell (numbers `None` unless found).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ClassOrbit {
    /// What was found.
    pub status: Status,
    /// Why not found (empty when found; for a stable orbit kept over the
    /// row's unstable one, that one's period; for an orbit the row's descent
    /// found, where it was continued down from and what the chain from below
    /// had; for a stable orbit beside another, the other's period).
    pub reason: String,
    /// The guess Newton converged from: `extrapolated`, `neighbour`,
    /// `regridded`, `bridged`, `simulation`, `arclength`, `hopf_continuation`.
    pub seed: String,
    /// What decided the stability: `leading` (Ritz values with their
    /// estimates) or `dense` (the full spectrum, where the leading one was
    /// undecided).
    pub method: String,
    /// Period (s).
    pub period_s: Option<f64>,
    /// Leading non-trivial `|μ|` of symmetric perturbations.
    pub mu_sym: Option<f64>,
    /// Leading non-trivial `|μ|` of antisymmetric perturbations.
    pub mu_anti: Option<f64>,
    /// Largest error estimate of the two leading `|μ|` (0 for `dense`).
    pub mu_error: Option<f64>,
    /// `ln|μ_sym| / T` (1/s).
    pub exponent_sym_1_s: Option<f64>,
    /// `ln|μ_anti| / T` (1/s).
    pub exponent_anti_1_s: Option<f64>,
    /// Mean `|U(0, t)|` over one period (µm/s): total variation of `X(0, t)` over `T`.
    pub mean_speed_um_s: Option<f64>,
    /// Half peak-to-peak of `X(0, t)` (µm).
    pub position_amplitude_um: Option<f64>,
    /// Half peak-to-peak of `c(0, t)`.
    pub c_amplitude: Option<f64>,
    /// Newton residual `|Q_Wᵀ(P(x_0) - x_0)| / |y|`.
    pub residual: Option<f64>,
    /// Map passes (with `k` tangent columns) of the final Newton–Picard.
    pub passes: Option<usize>,
    /// The estimated round-off floor of the residual where the orbit was
    /// accepted at it (the residual stalled above `tol`:
    /// `solver::orbit::step_control`); `None` when the residual met `tol`.
    #[serde(default)]
    pub residual_floor: Option<f64>,
    /// Newton–Picard steps of the final solve shortened to stay admissible
    /// (`c > -1`).
    #[serde(default)]
    pub scaled_steps: Option<usize>,
    /// Step halvings of the final solve (no residual decrease, or the map
    /// left the admissible states).
    #[serde(default)]
    pub halvings: Option<usize>,
    /// Steps of the final solve taken without passing the monotonicity
    /// test (no fraction passed: the largest admissible one).
    #[serde(default)]
    pub unchecked_steps: Option<usize>,
    /// Steps per period of the orbit's map (not in the Parquet file).
    #[serde(default)]
    pub steps: Option<usize>,
    /// The state `[u (µm); c]` on the orbit (for seeded runs; not in the Parquet file).
    #[serde(default)]
    pub x0: Option<Vec<f64>>,
    /// `beyond_fold`: the fold's Pe and the Pe of the orbit the continuation
    /// started from (not in the Parquet file; the summary lists them).
    #[serde(default)]
    pub fold: Option<(f64, f64)>,
}

impl ClassOrbit {
    /// Nothing found, with `status` and why.
    pub(super) fn missing(status: Status, reason: String) -> Self {
        ClassOrbit {
            status,
            reason,
            seed: String::new(),
            method: String::new(),
            period_s: None,
            mu_sym: None,
            mu_anti: None,
            mu_error: None,
            exponent_sym_1_s: None,
            exponent_anti_1_s: None,
            mean_speed_um_s: None,
            position_amplitude_um: None,
            c_amplitude: None,
            residual: None,
            passes: None,
            residual_floor: None,
            scaled_steps: None,
            halvings: None,
            unchecked_steps: None,
            steps: None,
            x0: None,
            fold: None,
        }
    }

    /// Whether found and stable.
    pub fn stable(&self) -> bool {
        self.status == Status::Stable
    }
}

/// One cell of a row as the orbit search sees it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RowCell {
    /// Péclet number.
    pub pe: f64,
    /// Nodes.
    pub n: usize,
    /// Step of the cell's run (s).
    pub dt_s: f64,
    /// Whether the HSS is unstable (else nothing is computed).
    pub unstable: bool,
    /// Whether Fig. 3 classes the cell regular: its run settles on a
    /// periodic back-and-forth motion, which the antisymmetric class's
    /// simulated approach (the same dynamics at half the step) then finds;
    /// there it is tried outside the per-band budget.
    pub regular: bool,
}

/// Newton settings of the orbit search (`[orbit]` of `figures/scenes/attractors.toml`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Newton {
    /// Converged when the relative residual is at most this.
    pub tol: f64,
    /// Most Newton iterations per shot (Newton–Picard: plus `max_passes`).
    pub max_iterations: usize,
    /// Tangent columns per symmetry class of the subspace iteration.
    pub per_class: usize,
    /// Most extra passes for the leading multipliers to converge.
    pub max_passes: usize,
    /// Error estimate `ρ` the leading multiplier of each class must meet.
    pub mu_tol: f64,
    /// Longest simulated approach of the `simulation` guess (s).
    pub sim_t_max_s: f64,
}

impl Newton {
    /// Shooting options at target step `dt_s`.
    pub fn shooting(&self, dt_s: f64) -> ShootingOptions {
        ShootingOptions {
            dt_s,
            tol: self.tol,
            max_iterations: self.max_iterations,
        }
    }

    /// Settings of the subspace iteration for the leading multipliers.
    pub(super) fn leading(&self) -> LeadingOptions {
        LeadingOptions {
            per_class: self.per_class,
            max_passes: self.max_passes,
            tol: self.mu_tol,
        }
    }
}

/// The paper's parameters with friction `gamma` (kg/s), `pe` and `n` nodes.
pub(super) fn params(gamma: f64, pe: f64, n: usize) -> Params {
    Params {
        gamma,
        pe,
        n,
        ..Params::default()
    }
}
