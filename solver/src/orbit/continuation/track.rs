//! An event of a branch (a fold, or a crossing of the unit circle by a
//! class's multipliers) tracked from one friction γ to a neighbouring one:
//! the curve of the event in (γ, Pe) one point at a time, without
//! continuing the whole branch from its Hopf point at every γ.
//!
//! From the event's [`Seed`] at the previous γ (the orbit there and the
//! branch's unit tangent `t`), the point `z₀ = (y, 1, Pe + ΔPe)` (`ΔPe`
//! the caller's prediction of the event's shift, e.g. a secant in ln γ) is
//! corrected at the new γ onto the branch with the pseudo-arclength
//! condition `tᵀ(z − z₀) = −h`: a branch point `A` behind the event by about
//! `h` in the arclength. From `A` the branch is marched forward along `t`
//! by the shared predictor–corrector ([`super::march`]), first step `h`
//! (or back along `−t`, where the event's test function at `A` shows that
//! `A` lies past the event: a maximum of Pe is approached rising, a
//! multiplier that leaves the circle is inside before), watching only what
//! is tracked (the fold's test function `ψ = t_Pe`, or
//! the unstable count of the class), and stops at the first such event,
//! which is located as on a whole branch (the root of `ψ`, or the Illinois
//! bracket on `|μ| − 1`). So a tracked event is located by the same test
//! function and to the same tolerance as on a whole branch; what tracking
//! saves is the branch from the Hopf point to the event.
//!
//! An event that is not met within `max_points` steps, or within
//! `pe_window` of `z₀`'s Pe, or a fold of the other orientation met first
//! (a neighbouring turn of a snaking branch), is an error: the event has
//! moved by more than the march covers, or has ended between the two values
//! of γ (a codimension-two point: two folds meeting in a cusp, a crossing
//! meeting a fold). The caller decides, by a whole branch at that γ.

use super::corrector::correct;
use super::events::ranked;
use super::march::{march, ArcStart};
use super::tangent::{exact_tangent, phase_vector, unit_direction};
use super::types::{BranchPoint, BranchRun, ContinuationOptions, Seed, Tracked, Watch};
use crate::error::{Error, Result};
use crate::model::Model;
use crate::orbit::shooting::hss_origin;
use crate::orbit::symmetry::Basis;
use crate::orbit::{Branch, Orbit};
use crate::params::Params;
use crate::stability::Symmetry;

/// How far a tracking marches.
#[derive(Debug, Clone, PartialEq)]
pub struct TrackOptions {
    /// Continuation settings of the march (shooting, step limits, growth);
    /// `max_points` bounds its steps past `A`.
    pub continuation: ContinuationOptions,
    /// Arclength `h` of `A` behind the predicted point, and the first step.
    pub h: f64,
    /// The march stops where Pe leaves `[Pe₀ − w, Pe₀ + w]` (`Pe₀` the
    /// predicted Pe).
    pub pe_window: f64,
}

/// Track the event of `branch` that `seed` is of ([`Seed::event`],
/// located at another γ, same `N`) to `base`'s γ (its `pe` is ignored),
/// with the predicted Pe shift `pe_shift` (module docs). The run's
/// `crossings` or `folds` hold the event (with its own seed for the next
/// γ); `pe_hopf` is NaN.
pub fn track_event(
    base: &Params,
    branch: Branch,
    seed: &Seed,
    pe_shift: f64,
    opts: &TrackOptions,
) -> Result<BranchRun> {
    let what = seed.event;
    let pe0 = seed.pe + pe_shift;
    let model = Model::new(Params {
        pe: pe0,
        ..base.clone()
    })?;
    let basis = Basis::new(&model);
    if seed.x0.len() != 2 * basis.n || seed.tangent.0.len() != basis.w_dim() {
        return Err(Error::Invalid(format!(
            "track_event: the seed has {} states and a {}-dimensional tangent; N {} needs {} and {}",
            seed.x0.len(),
            seed.tangent.0.len(),
            basis.n,
            2 * basis.n,
            basis.w_dim()
        )));
    }
    let xc = hss_origin(basis.n, base.c0);
    let d: Vec<f64> = seed.x0.iter().zip(&xc).map(|(p, q)| p - q).collect();
    let y0 = basis.w_coords(&d);
    let t_ref = seed.period_s;
    let mut t = seed.tangent.clone();
    if unit_direction(&mut t).is_none() {
        return Err(Error::Invalid(
            "track_event: the seed's tangent is zero".into(),
        ));
    }
    let n_phase = phase_vector(&model, &basis, &xc, &y0)?;
    let kind = branch.map_kind();
    let copts = &opts.continuation;
    let z: (Vec<f64>, f64, f64) = (
        y0.iter().zip(&t.0).map(|(a, b)| a - opts.h * b).collect(),
        1.0 - opts.h * t.1,
        pe0 - opts.h * t.2,
    );
    let a = correct(
        base,
        &basis,
        t_ref,
        (&y0, 1.0, pe0),
        (&t.0, t.1, t.2),
        &n_phase,
        -opts.h,
        z,
        &copts.shooting,
        kind,
        None,
        None,
    )
    .map_err(|e| {
        Error::Invalid(format!(
            "track_event: no branch point near Pe {pe0:.6} at gamma = {}: {e}",
            base.gamma
        ))
    })?;
    // The fold's test function at `A` (a march that locates no folds uses
    // the secant's Pe component instead: no exact tangent).
    let mut psi0 = match what {
        Tracked::Fold { .. } => {
            exact_tangent(base, &basis, t_ref, &a, (&t.0, t.1, t.2), kind).map_or(t.2, |e| e.v.2)
        }
        Tracked::Crossing { .. } => t.2,
    };
    let model_a = Model::new(Params {
        pe: a.pe,
        ..base.clone()
    })?;
    let n_a = phase_vector(&model_a, &basis, &xc, &a.y)?;
    let (ya, tau_a, pe_a, jac) = (a.y.clone(), a.tau, a.pe, a.jac);
    let orbit = Orbit::from_shot(&model_a, &basis, branch, a.shot, "ars443")?;
    // Which side of the event `A` lies on, by the sign of the event's test
    // function there: before a maximum of Pe the branch rises (ψ > 0 along
    // the travel), before a minimum it falls; before a multiplier leaves
    // the circle it is inside. Where `A` shows the sign of after, it lies
    // past the event on the new γ's branch (the event moved against the
    // prediction), and the march goes back along `−t`.
    let past = match what {
        Tracked::Fold { maximum } => (psi0 > 0.0) != maximum,
        Tracked::Crossing {
            class,
            rank,
            gaining,
        } => ranked(&orbit, class, rank).is_some_and(|m| (m.modulus > 1.0) == gaining),
    };
    if past {
        t.0.iter_mut().for_each(|v| *v = -*v);
        (t.1, t.2, psi0) = (-t.1, -t.2, -psi0);
    }
    let start = ArcStart {
        basis: &basis,
        psi0,
        t_ref,
        prev: (ya, tau_a, pe_a),
        tangent: t,
        n_phase: n_a,
        ds: opts.h,
        first: Some((
            BranchPoint {
                s: 0.0,
                pe: pe_a,
                orbit,
            },
            jac,
        )),
    };
    let watch = match what {
        Tracked::Fold { .. } => Watch {
            classes: [false, false],
            folds: true,
            stop_at_fold: true,
            stop_at_crossing: false,
        },
        Tracked::Crossing { class: c, .. } => Watch {
            classes: [c == Symmetry::Symmetric, c == Symmetry::Antisymmetric],
            folds: false,
            stop_at_fold: false,
            stop_at_crossing: true,
        },
    };
    let (points, crossings, folds, stop, unlocated) = march(
        base,
        branch,
        start,
        pe0 - opts.pe_window,
        pe0 + opts.pe_window,
        copts,
        watch,
    )?;
    let found = match what {
        Tracked::Fold { .. } => !folds.is_empty(),
        Tracked::Crossing { .. } => !crossings.is_empty(),
    };
    if !found {
        return Err(Error::Invalid(format!(
            "track_event: no {what:?} of the {} branch within {} steps of Pe {pe0:.6} at gamma = {} (stopped: {stop}{})",
            branch.name(),
            points.len().saturating_sub(1),
            base.gamma,
            if unlocated.is_empty() {
                String::new()
            } else {
                format!("; {}", unlocated.join("; "))
            }
        )));
    }
    if let (Tracked::Fold { maximum }, Some(f)) = (what, folds.first()) {
        if f.maximum != maximum {
            return Err(Error::Invalid(format!(
                "track_event: the first fold met (Pe {:.6}) turns the other way: a neighbouring turn of the branch",
                f.pe
            )));
        }
    }
    Ok(BranchRun::without_hopf(
        branch,
        (points, crossings, folds, stop, unlocated),
    ))
}
