//! Events along a branch: a Floquet multiplier leaving the unit circle
//! (counted per class, located by secant steps in Pe). Folds, where the
//! branch turns back in Pe, are located in `fold`.

use super::types::{BranchPoint, Crossing};
use crate::error::Result;
use crate::model::Model;
use crate::orbit::floquet::Multiplier;
use crate::orbit::period_map::FlowMap;
use crate::orbit::shooting::{shoot_with, ShootingOptions};
use crate::orbit::symmetry::Basis;
use crate::orbit::{Branch, Orbit};
use crate::params::Params;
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

/// The leading non-trivial multiplier of `class`.
fn lead(o: &Orbit, class: Symmetry) -> Option<&Multiplier> {
    o.floquet.leading(class)
}

/// Locate a crossing of `|μ| = 1` in `class` between two branch points by
/// secant steps on `|μ_lead| - 1` in Pe, each a shooting at fixed Pe from
/// the linear interpolation of the two end orbits.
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
) -> Result<Crossing> {
    let g = |o: &Orbit| lead(o, class).map_or(-1.0, |m| m.modulus - 1.0);
    let (mut p0, mut g0) = (a.pe, g(&a.orbit));
    let (mut p1, mut g1) = (pe_b, g(b));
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
    let mut best: Option<(f64, Orbit)> = None;
    let mut last_step = f64::INFINITY;
    for _ in 0..4 {
        let pe = if (g1 - g0).abs() > 0.0 {
            p1 - g1 * (p1 - p0) / (g1 - g0)
        } else {
            0.5 * (p0 + p1)
        };
        let lo = a.pe.min(pe_b);
        let hi = a.pe.max(pe_b);
        let pe = pe.clamp(lo, hi);
        // An iterate clamped to an end of the bracket locates nothing
        // inside it: its error is the bracket's width.
        let clamped = pe == lo || pe == hi;
        let model = Model::new(Params { pe, ..base.clone() })?;
        let (x, t) = interp(pe);
        let mut map = FlowMap::new(&model, ars443())?;
        let shot = shoot_with(&mut map, basis, &x, t, opts, branch.map_kind())?;
        let o = Orbit::from_shot(&model, basis, branch, shot, "ars443")?;
        let gv = g(&o);
        (p0, g0) = (p1, g1);
        (p1, g1) = (pe, gv);
        let step = (p1 - p0).abs();
        last_step = if clamped { hi - lo } else { step };
        let done = step < 1e-5;
        best = Some((pe, o));
        if done {
            break;
        }
    }
    let (pe, o) = best.unwrap();
    let mu = lead(&o, class).cloned();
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
        pe_error: last_step,
    })
}
