//! Pseudo-arclength continuation of an orbit branch in Pe from its Hopf
//! point, with step control, and location of the points where a Floquet
//! multiplier leaves the unit circle.
//!
//! Unknowns `z = (y, τ, Pe)` with `τ = T / T_H` (`T_H = 2π/ω` the Hopf
//! period, so that all three parts are of order one in the arclength).
//! Equations: periodicity `Q_Wᵀ(Φ_T(x_c + Q_W y; Pe) - x_0) = 0`, the phase
//! condition `n_φᵀ (y - y_prev) = 0` (`n_φ` the vector field at the previous
//! point; at the Hopf point `Im v` of the Hopf eigenvector `v` normalised so
//! that `Re v ⊥ Im v`), and the arclength `t_prevᵀ (z - z_prev) = Δs`. The
//! branch leaves the HSS along `(Re v, 0, 0)`: that is the first tangent, so
//! the trivial solution `y = 0` is excluded by the arclength equation.
//! `∂Φ/∂Pe` is a forward difference of the period map (relative step 1e-7:
//! error ≈ 1e-7 relative, enough for Newton; it does not move the solution).
//! Later tangents are secants. The corrector is a chord iteration: it
//! reuses the previous point's Jacobian (its closing monodromy and
//! `∂Φ/∂Pe`, with the new border rows) and forms a fresh one (one tangent
//! map plus one map at `Pe + δ`) only when a step fails to halve the
//! residual; so a point costs one tangent map (its monodromy, for
//! the multipliers) plus a few plain maps. A correction whose map blows up
//! (`c <= -1` inside the period) is halved, at most 8 times, as
//! Newton–Picard's step control halves one (`crate::orbit::step_control`).
//! The antisymmetric branch closes
//! the reflected half-period map ([`super::Branch::map_kind`]). Step
//! control: `Δs` grows by `growth` (default 1.5) after an easy corrector
//! (the reused Jacobian sufficed, or a fresh one within 3 iterations), but
//! at most to the step over which the branch, turning as much per unit
//! arclength as over the last step, would turn by `MAX_TURN_RAD` (0.2 rad:
//! the secant predictor's error is about half the turn times the step),
//! and halves after a failure. So the step grows geometrically where the
//! branch is straight (near a Hopf point, where only the amplitude grows)
//! and follows the curvature where it bends. A multiplier leaving the unit
//! circle between two points is located by an Illinois bracket on
//! `|μ| − 1` in Pe ([`events`]).
//!
//! [`continue_from`] starts the same predictor–corrector ([`march`]) from
//! two known orbits of a branch instead of its Hopf point (first tangent
//! their secant) and can stop at the first fold: where the tangent's Pe
//! component changes sign, the branch has turned back in Pe (a saddle-node
//! of periodic orbits). Every point carries the test function `ψ = t_Pe`,
//! the Pe component of its exact unit tangent (the null vector of the
//! bordered Jacobian without the arclength row; two plain maps and one LU
//! a point); where `ψ` changes sign between two points the fold is located
//! as its root by Illinois regula falsi in the arclength ([`Fold`]; every
//! run records its folds). [`continue_branch_until`] stops the same way
//! from a Hopf point. A multiplier that leaves the unit circle between two
//! points but whose crossing cannot be located (its shooting at fixed Pe
//! fails) is named in [`BranchRun::unlocated`], and the branch goes on.
//!
//! [`track_event`] follows one located event (a fold or a crossing, with
//! its [`Seed`]) to a neighbouring value of another parameter (γ): from a
//! branch point just behind the seed, the same march, watching only that
//! event and stopping at it.
//!
//! Parts: `start` (the two starts, from the Hopf point and from two known
//! orbits), `march` (the predictor–corrector loop and its step control),
//! `corrector` (the chord corrector on the bordered system), `tangent` (the
//! exact tangent), `fold` (the fold as the root of `ψ`), `events`
//! (multipliers leaving the unit circle), `track` (an event followed to a
//! neighbouring γ) and `types` (settings and results).

mod corrector;
mod events;
mod fold;
mod march;
mod resample;
mod start;
mod tangent;
mod track;
mod types;

pub use events::CROSSING_TOL_PE;
pub use fold::{real_multiplier_nearest_one, FOLD_S_TOL};
pub use start::{
    continue_branch, continue_branch_until, continue_branch_watching, continue_from,
    continue_from_watching, hopf_mode,
};
pub use track::{track_event, TrackOptions};
pub use types::{
    BranchPoint, BranchRun, ContinuationOptions, Crossing, Fold, Known, Seed, Tracked, Watch,
};
