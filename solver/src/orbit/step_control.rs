//! Step control of the Newton–Picard iteration ([`super::picard`]): keep a
//! step inside the admissible states, backtrack it while the residual does
//! not decrease, and recognise the round-off floor of the residual.
//!
//! - **Admissibility.** The regulator must stay `c > -1`, where
//!   `T(c) = T_0 - ξ c/(1+c)` is singular. A step `x → x + α Δx` is first
//!   shortened so that no node covers more than [`TO_BOUNDARY`] of its
//!   distance to `c = -1` (the fraction-to-boundary rule of interior-point
//!   methods): `α ≤ TO_BOUNDARY (1 + c_j) / (-Δc_j)` for every `Δc_j < 0`.
//! - **Backtracking.** The step is accepted when it passes the natural
//!   monotonicity test of Deuflhard (affine invariant, unlike a test on
//!   `|r|`, which Newton–Picard's approximate Jacobian and the ill-conditioned
//!   `M - I` of a strongly unstable orbit make a poor merit function; an
//!   Armijo test on `|r|` stops far guesses that converge: 15 of 31 cells of
//!   the γ = 0 row fail with it): the *simplified
//!   correction* at the trial, `Δ̄ = -J⁻¹ r(α)` with this pass's subspace,
//!   tangent and phase row (no new pass), must meet
//!   `|Δ̄| ≤ (1 - MONOTONICITY α) |Δ|` (norm over `Δy` and `δT |F|`); else,
//!   or when the map from the new point leaves the admissible states
//!   (`c <= -1` inside the period), `α` is halved, at most [`MAX_HALVINGS`]
//!   times. Trial points cost one map pass of the state alone (no tangent
//!   columns).
//! - **Round-off floor.** The residual of a map evaluated in floating point
//!   cannot fall below the variation its round-off gives it. That floor is
//!   estimated as the largest change of the residual vector between the map
//!   at `(x, T)` and at two copies of `x` perturbed in every component by
//!   one unit of round-off (`±ε |x_i|`, two fixed sign patterns), and at
//!   `T (1 ± ε)`, relative to `|y|`. The period samples matter: the period
//!   enters the map only through the step `h = T / n`, and every new `h`
//!   re-forms the explicit inverses of the implicit stages `(I - h a_ii L)`
//!   (`period_map::FlowMap::prepare`), whose round-off (about `ε κ`, `κ`
//!   their condition number) is drawn afresh. Measured on the antisymmetric
//!   orbit at γ 0, Pe 11.5, N 64, dt 0.05 s
//!   (`solver/examples/crossing_probe.rs`): the `x` samples move the
//!   relative residual by 7.2e-13, one unit of round-off in `T` by
//!   1.5e-9, and Newton–Picard (and dense Newton with a fresh Jacobian at
//!   every iteration) stall at 0.5–2.3e-9, above the tolerance 1e-10; at
//!   dt 0.025 s dense Newton reaches 9.6e-11. Where the residual stalls (no halving in [`STALL`] passes, or no
//!   step fraction passes the test) above the tolerance, the orbit is
//!   accepted only if the residual is at most [`FLOOR_FACTOR`] times that
//!   estimate, or the correction is itself round-off ([`round_off_step`]),
//!   and the residual at most [`FLOOR_CEILING`] times the tolerance, and it is reported with
//!   the estimate ([`super::LeadingOrbit::floor`]); never a silently looser
//!   tolerance.

use super::closing::{close_map, norm, MapKind};
use super::period_map::FlowMap;
use super::symmetry::Basis;
use crate::error::{Error, Result};

/// Largest fraction of a node's distance to `c = -1` one step may cover.
pub const TO_BOUNDARY: f64 = 0.9;
/// Most halvings of one step.
pub const MAX_HALVINGS: usize = 8;
/// The restricted monotonicity test `|Δ̄(α)| ≤ (1 - α/4) |Δ|` (Deuflhard,
/// *Newton Methods for Nonlinear Problems*, 2004, NLEQ-ERR).
pub const MONOTONICITY: f64 = 0.25;
/// A correction `|Δy| ≤ LOCAL_STEP |y|` is taken without trial: in this
/// local regime Newton–Picard contracts, and the test at a residual near
/// the tolerance sees round-off (measured: with a trial at every step, up to
/// 55 halvings per orbit at N 64 near the tolerance, and the row jobs took
/// several times longer).
pub const LOCAL_STEP: f64 = 1e-6;
/// A correction below this times `ε |y|` is round-off itself.
pub const ROUND_OFF_STEP: f64 = 1e3;
/// Passes without halving the best residual that make a stall.
pub const STALL: usize = 3;
/// A stalled residual is at the round-off floor if at most this times the
/// floor estimate: two independent round-off samples differ by about √2
/// times one, so a residual of pure round-off is ≈ 0.7 of the estimate;
/// 4 leaves room for the spread of a two-sample estimate.
pub const FLOOR_FACTOR: f64 = 4.0;
/// Nor above this times the shooting tolerance: at the tolerance 1e-10 of
/// the `attractors` target a floor accepted at 1e-8 still leaves the orbit
/// three decades below the discretisation error of its period (~1e-5).
pub const FLOOR_CEILING: f64 = 100.0;

/// Largest `α ∈ (0, 1]` such that `c + α Δc` covers at most [`TO_BOUNDARY`]
/// of every node's distance to `c = -1` (`x`, `dx` full states `[u; c]`,
/// `n` nodes).
pub fn to_boundary(x: &[f64], dx: &[f64], n: usize) -> f64 {
    x[n..]
        .iter()
        .zip(&dx[n..])
        .filter(|(_, d)| **d < 0.0)
        .map(|(c, d)| TO_BOUNDARY * (1.0 + c) / -d)
        .fold(1.0, f64::min)
}

/// The residual vector `Q_Wᵀ(P(x) - x)` of the map alone (no tangent).
pub fn residual_vector(
    map: &mut FlowMap,
    basis: &Basis,
    x: &[f64],
    period_s: f64,
    steps: usize,
    kind: MapKind,
) -> Result<Vec<f64>> {
    let mut end = x.to_vec();
    close_map(map, &mut end, period_s, steps, kind, None, |_, _| {})?;
    let diff: Vec<f64> = end.iter().zip(x).map(|(a, b)| a - b).collect();
    Ok(basis.w_coords(&diff))
}

/// The trial's residual vector, or `None` where the map from it leaves
/// the admissible states (or is not finite); other errors pass.
pub fn trial_residual(
    map: &mut FlowMap,
    basis: &Basis,
    x: &[f64],
    period_s: f64,
    steps: usize,
    kind: MapKind,
) -> Result<Option<Vec<f64>>> {
    if x[x.len() / 2..].iter().any(|&c| c.is_nan() || c <= -1.0) {
        return Ok(None);
    }
    match residual_vector(map, basis, x, period_s, steps, kind) {
        Ok(r) => Ok(Some(r)),
        Err(Error::BlowUp { .. }) => Ok(None),
        Err(e) => Err(e),
    }
}

/// Whether the correction `dy` is at round-off: `|dy| ≤ ROUND_OFF_STEP ε |y|`.
pub fn round_off_step(dy: &[f64], y_norm: f64) -> bool {
    norm(dy) <= ROUND_OFF_STEP * f64::EPSILON * y_norm
}

/// The round-off floor of the relative residual at `x` (module docs).
pub fn floor_estimate(
    map: &mut FlowMap,
    basis: &Basis,
    x: &[f64],
    period_s: f64,
    steps: usize,
    kind: MapKind,
    y_norm: f64,
) -> Result<f64> {
    let r0 = residual_vector(map, basis, x, period_s, steps, kind)?;
    let mut floor: f64 = 0.0;
    let mut sample = |map: &mut FlowMap, xp: &[f64], t: f64| -> Result<()> {
        let r = residual_vector(map, basis, xp, t, steps, kind)?;
        let d: Vec<f64> = r.iter().zip(&r0).map(|(a, b)| a - b).collect();
        floor = floor.max(norm(&d));
        Ok(())
    };
    for pattern in [1usize, 2] {
        let xp: Vec<f64> = x
            .iter()
            .enumerate()
            .map(|(i, v)| {
                let s = if (i / pattern) % 2 == 0 { 1.0 } else { -1.0 };
                v + s * f64::EPSILON * v.abs()
            })
            .collect();
        sample(map, &xp, period_s)?;
    }
    // The period, the other unknown, by one unit of round-off each way: it
    // enters the map through the step h = T / n, and a new h re-forms the
    // implicit stages' inverses with new round-off (module docs).
    for s in [1.0, -1.0] {
        sample(map, x, period_s * (1.0 + s * f64::EPSILON))?;
    }
    Ok(floor / y_norm.max(f64::MIN_POSITIVE))
}

/// Whether a relative residual `res` that did not halve since `prev_res`
/// is accepted at its round-off floor: above the tolerance `tol` but at most
/// [`FLOOR_CEILING`] times it, and at most [`FLOOR_FACTOR`] times the floor
/// estimate `floor()` (module docs; evaluated only when the other tests
/// pass, it costs four plain maps). Shared by dense Newton shooting and the
/// continuation's corrector.
pub fn at_floor(
    res: f64,
    prev_res: f64,
    tol: f64,
    floor: impl FnOnce() -> Result<f64>,
) -> Result<bool> {
    if !(res > tol && res <= FLOOR_CEILING * tol && res > 0.5 * prev_res) {
        return Ok(false);
    }
    Ok(res <= FLOOR_FACTOR * floor()?)
}

/// Whether the residual history (one entry per pass, at accepted points)
/// has stalled: none of the last [`STALL`] is below half the best before.
pub fn stalled(history: &[f64]) -> bool {
    if history.len() <= STALL {
        return false;
    }
    let (before, last) = history.split_at(history.len() - STALL);
    let best = before.iter().copied().fold(f64::INFINITY, f64::min);
    last.iter().all(|&r| r > 0.5 * best)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn to_boundary_stops_short_of_c_minus_one() {
        // n = 2: u = [0, 0], c = [0, -0.5]; Δc = [-2, -1] would reach -2, -1.5.
        let x = [0.0, 0.0, 0.0, -0.5];
        let dx = [5.0, 5.0, -2.0, -1.0];
        let a = to_boundary(&x, &dx, 2);
        // Node 2: 0.9 · 1 / 2 = 0.45; node 3: 0.9 · 0.5 / 1 = 0.45.
        assert!((a - 0.45).abs() < 1e-15, "{a}");
        for (c, d) in x[2..].iter().zip(&dx[2..]) {
            let to = c + a * d;
            assert!(to > -1.0 && (to - c) <= 0.9 * (1.0 + c) + 1e-15);
        }
        // Steps away from the boundary are not shortened.
        assert_eq!(to_boundary(&x, &[0.0, 0.0, 1.0, 3.0], 2), 1.0);
    }

    #[test]
    fn a_stall_needs_three_passes_without_halving() {
        assert!(!stalled(&[1e-3, 1e-6, 1e-9]));
        assert!(!stalled(&[1e-3, 1e-6, 1e-9, 2e-9, 1e-9, 4e-10]));
        assert!(stalled(&[1e-3, 1e-6, 1e-9, 2e-9, 1e-9, 6e-10]));
    }
}
