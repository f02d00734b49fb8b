//! Events along a branch: a Floquet multiplier leaving the unit circle
//! (counted per class, located by an Illinois bracket in Pe). Folds, where the
//! branch turns back in Pe, are located in `fold`.

use super::types::{BranchPoint, Crossing, Seed, Tracked};
use crate::error::Result;
use crate::model::Model;
use crate::orbit::floquet::Multiplier;
use crate::orbit::period_map::FlowMap;
use crate::orbit::shooting::{shoot_with, ShootingOptions};
use crate::orbit::symmetry::Basis;
use crate::orbit::{Branch, Orbit};
use crate::params::Params;
use crate::root::Illinois;
use crate::scheme::tableau::ars443;
use crate::stability::Symmetry;

/// Non-trivial multipliers outside the unit circle, per class `[sym, anti]`.
pub(super) fn unstable_counts(o: &Orbit) -> [usize; 2] {
    let mut c = [0, 0];
    for m in o.floquet.multipliers.iter().filter(|m| m.trivial.is_none()) {
        if m.modulus > 1.0 {
            c[(m.class == Symmetry::Antisymmetric) as usize] += 1;
        }
    }
    c
}

/// The non-trivial multiplier of `class` that is `k`-th largest in modulus
/// (0: the leading one).
pub(super) fn ranked(o: &Orbit, class: Symmetry, k: usize) -> Option<&Multiplier> {
    let mut m: Vec<&Multiplier> = o
        .floquet
        .multipliers
        .iter()
        .filter(|m| m.trivial.is_none() && m.class == class)
        .collect();
    m.sort_by(|a, b| b.modulus.total_cmp(&a.modulus));
    m.get(k).copied()
}

/// Bracket width in Pe to which a crossing is located ([`locate`]).
pub const CROSSING_TOL_PE: f64 = 2e-6;

/// Most shootings spent locating one crossing ([`locate`]).
pub const CROSSING_MAX_EVALS: usize = 16;

/// Locate a crossing of `|μ| = 1` in `class` between two branch points: the
/// root of `g(Pe) = |μ_(k)| − 1`, `μ_(k)` the class's multiplier ranked
/// `k + 1` in modulus, `k` the number outside the unit circle at both ends
/// (so the one whose crossing changes the count, not a leading one that
/// is outside throughout), by the guarded Illinois iteration
/// ([`Illinois`]) on the bracket the two points give, to a width of
/// [`CROSSING_TOL_PE`] (at most [`CROSSING_MAX_EVALS`] shootings). Each
/// evaluation is a shooting at fixed Pe from the linear interpolation of
/// the two end orbits. Where `g` has the same sign at both ends (a
/// multiplier of the class crossed twice, or two crossed in opposite
/// directions, between the points), the crossing is reported at the end
/// where `|g|` is smaller. The crossing's Pe, multiplier and period are
/// those of the last shooting, which lies in the closed bracket, within
/// [`CROSSING_TOL_PE`] of the root of the discrete `g`. Its seed carries
/// that orbit and `tangent`, the branch's unit secant between the two points
/// (the state's coordinates, `dτ/ds` with `τ = T / t_ref`, `dPe/ds`).
#[allow(clippy::too_many_arguments)]
pub(super) fn locate(
    base: &Params,
    basis: &Basis,
    branch: Branch,
    a: &BranchPoint,
    b: &Orbit,
    pe_b: f64,
    class: Symmetry,
    opts: &ShootingOptions,
    tangent: (&[f64], f64, f64),
    t_ref: f64,
) -> Result<Crossing> {
    // The multiplier that crosses: the (k+1)-th largest in modulus of the
    // class, `k` the count outside the unit circle at both ends (the
    // leading one where none is outside at either).
    let ci = (class == Symmetry::Antisymmetric) as usize;
    let (na, nb) = (unstable_counts(&a.orbit)[ci], unstable_counts(b)[ci]);
    let k = na.min(nb);
    let g = |o: &Orbit| ranked(o, class, k).map_or(-1.0, |m| m.modulus - 1.0);
    let (ga, gb) = (g(&a.orbit), g(b));
    let interp = |pe: f64| {
        let w = if pe_b != a.pe {
            (pe - a.pe) / (pe_b - a.pe)
        } else {
            0.5
        };
        let x: Vec<f64> = a
            .orbit
            .x0
            .iter()
            .zip(&b.x0)
            .map(|(p, q)| p + w * (q - p))
            .collect();
        (x, a.orbit.period_s + w * (b.period_s - a.orbit.period_s))
    };
    let shoot = |pe: f64| -> Result<Orbit> {
        let model = Model::new(Params { pe, ..base.clone() })?;
        let (x, t) = interp(pe);
        let mut map = FlowMap::new(&model, ars443())?;
        let shot = shoot_with(&mut map, basis, &x, t, opts, branch.map_kind())?;
        Orbit::from_shot(&model, basis, branch, shot, "ars443")
    };
    let mut best: Option<(f64, Orbit)> = None;
    // Without a bracket the crossing's place is only known to the step.
    let mut pe_error = (pe_b - a.pe).abs();
    if ga * gb < 0.0 {
        // Orient the bracket so that g <= 0 at its lower end `a`.
        let (lo, hi) = if ga <= 0.0 {
            ((a.pe, ga), (pe_b, gb))
        } else {
            ((pe_b, gb), (a.pe, ga))
        };
        // Illinois works on an increasing bracket: in `u = ±Pe`.
        let sgn = if lo.0 < hi.0 { 1.0 } else { -1.0 };
        let mut it = Illinois::new(sgn * lo.0, lo.1, sgn * hi.0, hi.1).guarded(CROSSING_TOL_PE);
        it.try_close(
            |u| -> Result<f64> {
                let o = shoot(sgn * u)?;
                let gv = g(&o);
                best = Some((sgn * u, o));
                Ok(gv)
            },
            CROSSING_TOL_PE,
            CROSSING_MAX_EVALS,
        )?;
        pe_error = it.b - it.a;
    }
    if best.is_none() {
        best = Some(if ga.abs() <= gb.abs() {
            (a.pe, a.orbit.clone())
        } else {
            (pe_b, b.clone())
        });
    }
    let (pe, o) = best.unwrap();
    let mu = ranked(&o, class, k).cloned();
    let (modulus, arg) = mu.map_or((f64::NAN, f64::NAN), |m| (m.modulus, m.argument_rad));
    let kind = if arg.abs() < 0.05 {
        "fold_or_pitchfork"
    } else if (arg.abs() - std::f64::consts::PI).abs() < 0.05 {
        "period_doubling"
    } else {
        "torus"
    };
    Ok(Crossing {
        pe,
        kind,
        class,
        modulus,
        argument_rad: arg,
        period_s: o.period_s,
        pe_error,
        seed: Some(Seed::at(
            Tracked::Crossing {
                class,
                rank: k,
                gaining: nb > na,
            },
            pe,
            &o,
            (tangent.0.to_vec(), tangent.1, tangent.2),
            t_ref,
        )),
    })
}
