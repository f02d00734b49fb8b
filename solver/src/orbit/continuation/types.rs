//! What a continuation run takes and gives: its settings, the known orbits
//! it can start from, and the branch it computes (points, multipliers
//! leaving the unit circle, folds).

use crate::orbit::shooting::ShootingOptions;
use crate::orbit::{Branch, Orbit};
use crate::stability::Symmetry;
use serde::Serialize;

/// Settings of a continuation run.
#[derive(Debug, Clone, PartialEq)]
pub struct ContinuationOptions {
    /// Shooting settings (step, tolerance, iterations per corrector).
    pub shooting: ShootingOptions,
    /// First arclength step.
    pub ds0: f64,
    /// Largest arclength step.
    pub ds_max: f64,
    /// Smallest arclength step before giving up.
    pub ds_min: f64,
    /// Most points.
    pub max_points: usize,
    /// Factor `Δs` grows by after an easy corrector (module docs).
    pub growth: f64,
}

impl Default for ContinuationOptions {
    fn default() -> Self {
        ContinuationOptions {
            shooting: ShootingOptions::default(),
            ds0: 0.02,
            ds_max: 0.5,
            ds_min: 1e-4,
            max_points: 60,
            growth: 1.5,
        }
    }
}

/// One point of a branch.
#[derive(Debug, Clone, Serialize)]
pub struct BranchPoint {
    /// Arclength position along the run (in the continuation's metric:
    /// the state's coordinates, `T / T_ref` and Pe; 0 at the start).
    pub s: f64,
    /// Péclet number.
    pub pe: f64,
    /// The orbit there.
    pub orbit: Orbit,
}

/// Where a multiplier leaves the unit circle.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Crossing {
    /// Pe of the crossing (secant on `|μ| - 1`).
    pub pe: f64,
    /// `fold_or_pitchfork` (μ → +1), `period_doubling` (μ → -1) or `torus` (complex pair).
    pub kind: &'static str,
    /// Class of the crossing multiplier.
    pub class: Symmetry,
    /// The multiplier at the located point.
    pub modulus: f64,
    /// Its argument (rad).
    pub argument_rad: f64,
    /// Period there (s).
    pub period_s: f64,
    /// The located Pe's error estimate in the discrete problem: the width
    /// of the closed Illinois bracket on `|μ| − 1` (at most
    /// `CROSSING_TOL_PE`, 2e-6), or the Pe step between the two branch
    /// points where `|μ| − 1` has the same sign at both ends.
    pub pe_error: f64,
    /// The orbit at the located point and the branch's tangent there, from
    /// which the crossing is tracked to a neighbouring parameter
    /// ([`super::track_event`]).
    #[serde(skip)]
    pub seed: Option<Seed>,
}

impl Seed {
    /// The seed of `event` at `orbit` (Pe `pe`) with the branch's unit
    /// tangent `(t_y, t_τ, t_Pe)` in the metric with `τ = T / t_ref`,
    /// rescaled to the orbit's own period.
    pub(super) fn at(
        event: Tracked,
        pe: f64,
        orbit: &Orbit,
        tangent: (Vec<f64>, f64, f64),
        t_ref: f64,
    ) -> Self {
        Seed {
            event,
            pe,
            x0: orbit.x0.clone(),
            period_s: orbit.period_s,
            tangent: (tangent.0, tangent.1 * t_ref / orbit.period_s, tangent.2),
        }
    }
}

/// Which event a [`Seed`] is of, with what its test function does along
/// the seed's tangent: so that a tracking start can tell on which side of
/// the event it lies.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Tracked {
    /// A fold (the root of `ψ = t_Pe`).
    Fold {
        /// Whether Pe is a local maximum there ([`Fold::maximum`]): `ψ`
        /// falls through zero along the tangent (positive before).
        maximum: bool,
    },
    /// A crossing of the unit circle by a multiplier of `class`.
    Crossing {
        /// Class of the crossing multiplier.
        class: Symmetry,
        /// Multipliers of the class outside the circle on both sides: the
        /// crossing one is ranked `rank + 1` in modulus.
        rank: usize,
        /// Whether it leaves the circle along the tangent (`|μ| − 1`
        /// negative before).
        gaining: bool,
    },
}

/// A located event of a branch (a crossing or a fold) as the start of its
/// tracking to a neighbouring parameter ([`super::track_event`]): the orbit
/// there and the branch's unit tangent there.
#[derive(Debug, Clone, PartialEq)]
pub struct Seed {
    /// The event, and its test function's direction along `tangent`.
    pub event: Tracked,
    /// Péclet number.
    pub pe: f64,
    /// State on the orbit `[u (µm); c]`.
    pub x0: Vec<f64>,
    /// Period (s).
    pub period_s: f64,
    /// The branch's unit tangent in the continuation's metric: the state's
    /// coordinates in the reflection basis, `dT/ds` in units of `period_s`,
    /// and `dPe/ds`; oriented along the direction of travel.
    pub tangent: (Vec<f64>, f64, f64),
}

/// A computed branch.
#[derive(Debug, Clone, Serialize)]
pub struct BranchRun {
    /// Branch.
    pub branch: Branch,
    /// The Hopf point it starts from.
    pub pe_hopf: f64,
    /// `2π/ω` at the Hopf point (s).
    pub hopf_period_s: f64,
    /// Points in arclength order.
    pub points: Vec<BranchPoint>,
    /// Multipliers leaving the unit circle.
    pub crossings: Vec<Crossing>,
    /// Where the branch turned in Pe.
    pub folds: Vec<Fold>,
    /// Why the continuation stopped.
    pub stop: String,
    /// Multipliers seen leaving the unit circle between two points whose
    /// crossing could not be located, each with its bracket and the cause.
    pub unlocated: Vec<String>,
}

impl BranchRun {
    /// A run that did not start from a Hopf point (`pe_hopf` and
    /// `hopf_period_s` NaN) from what its march gave.
    pub(super) fn without_hopf(
        branch: Branch,
        (points, crossings, folds, stop, unlocated): (
            Vec<BranchPoint>,
            Vec<Crossing>,
            Vec<Fold>,
            String,
            Vec<String>,
        ),
    ) -> Self {
        BranchRun {
            branch,
            pe_hopf: f64::NAN,
            hopf_period_s: f64::NAN,
            points,
            crossings,
            folds,
            stop,
            unlocated,
        }
    }
}

/// A known orbit to continue from: its Pe, state `[u (µm); c]` and period (s).
#[derive(Debug, Clone, Copy)]
pub struct Known<'a> {
    /// Péclet number.
    pub pe: f64,
    /// State on the orbit.
    pub x0: &'a [f64],
    /// Period (s).
    pub period_s: f64,
}

/// Where a branch turns in Pe: the root of the test function `ψ = t_Pe`,
/// the Pe component of the exact unit tangent (`continuation::fold`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Fold {
    /// Pe of the turning point.
    pub pe: f64,
    /// Estimate of the located Pe's error: the spread of Pe over the root
    /// finder's final bracket (and the returned point) plus the Newton
    /// correction's Pe component at the returned point (its error to first
    /// order in the corrector's residual). The error of the discrete
    /// problem's fold, not of the model's (that is `N` and `dt` refinement).
    pub pe_error: f64,
    /// Period there (s).
    pub period_s: f64,
    /// Modulus of the non-trivial real multiplier closest to +1 there (NaN
    /// without a real one).
    pub multiplier_modulus: f64,
    /// Its argument (rad; 0 for a positive multiplier).
    pub multiplier_argument_rad: f64,
    /// Corrections spent locating it.
    pub evaluations: usize,
    /// Whether Pe is a local maximum along the branch there (`ψ` changes
    /// from positive to negative in the direction of travel); folds of a
    /// snaking branch alternate between maxima and minima.
    pub maximum: bool,
    /// The orbit at the fold and the branch's exact tangent there, from
    /// which the fold is tracked to a neighbouring parameter
    /// ([`super::track_event`]); `None` where the root could not be located.
    #[serde(skip)]
    pub seed: Option<Seed>,
}

/// What a continuation run watches for and when it stops.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Watch {
    /// Locate crossings of the unit circle by multipliers of these classes
    /// `[symmetric, antisymmetric]`.
    pub classes: [bool; 2],
    /// Locate folds (the exact tangent at every point, two plain maps and
    /// one LU; without, the test function is the secant's Pe component and
    /// no fold is located).
    pub folds: bool,
    /// Stop after the first fold.
    pub stop_at_fold: bool,
    /// Stop after the first located crossing.
    pub stop_at_crossing: bool,
}

impl Watch {
    /// A whole branch: crossings of both classes and folds, stopping at the
    /// first fold only if asked.
    pub fn branch(stop_at_fold: bool) -> Self {
        Watch {
            classes: [true, true],
            folds: true,
            stop_at_fold,
            stop_at_crossing: false,
        }
    }
}
