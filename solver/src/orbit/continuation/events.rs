//! Events along a branch: a Floquet multiplier leaving the unit circle
//! (counted per class, located by secant steps in Pe) and a fold, where the
//! branch turns back in Pe (the vertex of the parabola `Pe(s)`).

use super::types::{BranchPoint, Crossing, Fold};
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

/// The fold from the last three `(s, Pe, T)` points of `p` (three or
/// four), whose middle one has the extreme Pe: the vertex of the parabola
/// through them (Pe at the middle point if the parabola is degenerate), and
/// with a fourth point before them the vertex's error estimate
/// ([`Fold::pe_error`]).
pub(super) fn fold_of(p: &[(f64, f64, f64)]) -> Fold {
    let k = p.len();
    let [(s0, p0, _), (s1, p1, t1), (s2, p2, _)] = [p[k - 3], p[k - 2], p[k - 1]];
    // Divided differences: Pe(s) = p0 + d1 (s - s0) + d2 (s - s0)(s - s1).
    let d01 = (p1 - p0) / (s1 - s0);
    let d12 = (p2 - p1) / (s2 - s1);
    let d2 = (d12 - d01) / (s2 - s0);
    let pe = if d2.abs() > 0.0 && d2.is_finite() {
        // dPe/ds = d01 + d2 (2 s - s0 - s1) = 0.
        let sv = 0.5 * (s0 + s1) - 0.5 * d01 / d2;
        p0 + d01 * (sv - s0) + d2 * (sv - s0) * (sv - s1)
    } else {
        p1
    };
    let pe_error = (k >= 4).then(|| {
        let (sm, pm, _) = p[k - 4];
        let dm0 = (p0 - pm) / (s0 - sm);
        let dm1 = (d01 - dm0) / (s1 - sm);
        let d3 = (d2 - dm1) / (s2 - sm);
        d3.abs() * max_abs_node_product(s0, s1, s2)
    });
    Fold {
        pe,
        pe_error,
        pe_max_point: p1,
        period_s: t1,
    }
}

/// `max |(s - a)(s - b)(s - c)|` over `s` between the smallest and the
/// largest node: at a root of the derivative inside that span.
fn max_abs_node_product(a: f64, b: f64, c: f64) -> f64 {
    let w = |s: f64| ((s - a) * (s - b) * (s - c)).abs();
    // ω'(s) = 3 s² - 2 (a + b + c) s + (ab + bc + ca).
    let (sum, pair) = (a + b + c, a * b + b * c + c * a);
    let disc = (sum * sum - 3.0 * pair).max(0.0).sqrt();
    let (lo, hi) = (a.min(b).min(c), a.max(b).max(c));
    [(sum - disc) / 3.0, (sum + disc) / 3.0]
        .into_iter()
        .filter(|s| (lo..=hi).contains(s))
        .map(w)
        .fold(0.0, f64::max)
}

/// The leading non-trivial multiplier of `class`.
fn lead(o: &Orbit, class: Symmetry) -> Option<&Multiplier> {
    o.floquet.leading(class)
}

/// Bracket width in Pe to which a crossing is located ([`locate`]).
pub const CROSSING_TOL_PE: f64 = 2e-6;

/// Most shootings spent locating one crossing ([`locate`]).
pub const CROSSING_MAX_EVALS: usize = 16;

/// Locate a crossing of `|μ| = 1` in `class` between two branch points: the
/// root of `g(Pe) = |μ_lead| − 1` by the guarded Illinois iteration
/// ([`Illinois`]) on the bracket the two points give, to a width of
/// [`CROSSING_TOL_PE`] (at most [`CROSSING_MAX_EVALS`] shootings). Each
/// evaluation is a shooting at fixed Pe from the linear interpolation of
/// the two end orbits. Where `g` has the same sign at both ends (a
/// multiplier of the class crossed twice, or two crossed in opposite
/// directions, between the points), the crossing is reported at the end
/// where `|g|` is smaller. The crossing's Pe, multiplier and period are
/// those of the last shooting, which lies in the closed bracket, within
/// [`CROSSING_TOL_PE`] of the root of the discrete `g`.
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
    }
    if best.is_none() {
        best = Some(if ga.abs() <= gb.abs() {
            (a.pe, a.orbit.clone())
        } else {
            (pe_b, b.clone())
        });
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
    })
}

#[cfg(test)]
mod tests {
    use super::fold_of;

    #[test]
    fn fold_is_the_parabola_vertex() {
        // Pe(s) = 9 - (s - 1.3)^2 sampled at s = 0.5, 1.2, 2.0.
        let pe = |s: f64| 9.0 - (s - 1.3f64).powi(2);
        let f = fold_of(&[
            (0.5, pe(0.5), 1.0),
            (1.2, pe(1.2), 2.0),
            (2.0, pe(2.0), 3.0),
        ]);
        assert!((f.pe - 9.0).abs() < 1e-12, "{}", f.pe);
        assert_eq!(f.pe_max_point, pe(1.2));
        assert_eq!(f.period_s, 2.0);
        assert_eq!(f.pe_error, None);
    }

    #[test]
    fn the_fold_error_estimate_bounds_a_cubic_and_vanishes_on_a_parabola() {
        let at = |f: &dyn Fn(f64) -> f64, s: [f64; 4]| s.map(|s| (s, f(s), 0.0));
        // A parabola: the third difference and the estimate vanish.
        let q = |s: f64| 9.0 - (s - 1.3f64).powi(2);
        let f = fold_of(&at(&q, [-0.3, 0.5, 1.2, 2.0]));
        assert!(f.pe_error.unwrap() < 1e-12);
        // A cubic with its maximum 9 at s = 1.3: the third difference is
        // its exact Pe''' / 6, and the estimate bounds the vertex's error.
        let c = |s: f64| 9.0 - (s - 1.3f64).powi(2) + 0.2 * (s - 1.3f64).powi(3);
        let f = fold_of(&at(&c, [-0.3, 0.5, 1.2, 2.0]));
        let (err, est) = ((f.pe - 9.0).abs(), f.pe_error.unwrap());
        assert!(err <= est, "error {err:e}, estimate {est:e}");
        // At half the spacing the estimate falls by 2³ = 8.
        let g = fold_of(&at(&c, [0.5, 0.9, 1.25, 1.65]));
        let ratio = est / g.pe_error.unwrap();
        assert!((ratio - 8.0).abs() < 1e-9, "{ratio}");
    }
}
