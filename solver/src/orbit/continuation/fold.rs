//! A fold of a branch located as the root of its test function
//! `ψ(s) = t_Pe(s)`, the Pe component of the exact unit tangent
//! ([`super::tangent`]): between two points where `ψ` has opposite signs,
//! Illinois regula falsi ([`crate::root::Illinois`], guarded) on the
//! arclength `s` along their secant, each iterate a pseudo-arclength
//! correction from the first point (its chord Jacobian reused, with the
//! steps per period the fold's period gives), until the bracket in `s` or
//! the step between iterates is below `1e-7` of the secant's length.

use super::corrector::{correct, Jac};
use super::tangent::exact_tangent;
use super::types::{Fold, Seed, Tracked};
use crate::error::Result;
use crate::model::Model;
use crate::orbit::shooting::{norm, steps_for, ShootingOptions};
use crate::orbit::symmetry::Basis;
use crate::orbit::{Branch, Orbit};
use crate::params::Params;
use crate::root::Illinois;

/// A unit tangent `(t_y, t_τ, t_Pe)`.
type Direction = (Vec<f64>, f64, f64);

/// Relative tolerance of the root in `s` (of the bracket's length).
pub const FOLD_S_TOL: f64 = 1e-7;

/// Most corrections of one fold location.
const MAX_EVALS: usize = 24;

/// One end of a fold's bracket: a point `(y, τ, Pe)` of the branch with its
/// test-function value.
pub(super) struct End<'a> {
    /// Coordinates of the orbit in the basis.
    pub(super) y: &'a [f64],
    /// `T / T_ref`.
    pub(super) tau: f64,
    /// Péclet number.
    pub(super) pe: f64,
    /// `ψ`, the Pe component of the exact unit tangent there.
    pub(super) psi: f64,
}

/// What the corrections from the first end need: the phase vector it was
/// corrected with, its chord Jacobian, the second end's steps per period
/// (the first guess of the fold's).
pub(super) struct Setting<'a> {
    /// The basis the orbits are sought in.
    pub(super) basis: &'a Basis,
    /// Branch.
    pub(super) branch: Branch,
    /// The period scale `T_ref` (s).
    pub(super) t_h: f64,
    /// Phase vector of the corrections.
    pub(super) n_phase: &'a [f64],
    /// The first end's chord Jacobian, if any.
    pub(super) jac: Option<&'a Jac>,
    /// Steps per period of the corrections.
    pub(super) steps: usize,
    /// Shooting settings.
    pub(super) opts: &'a ShootingOptions,
}

/// The non-trivial real multiplier closest to +1: `(modulus, argument)`
/// (argument 0 or π rad); NaN without a real one.
pub fn real_multiplier_nearest_one(o: &Orbit) -> (f64, f64) {
    o.floquet
        .multipliers
        .iter()
        .filter(|m| m.trivial.is_none() && m.im.abs() <= 1e-12 * m.modulus.max(1.0))
        .min_by(|a, b| (a.re - 1.0).abs().total_cmp(&(b.re - 1.0).abs()))
        .map_or((f64::NAN, f64::NAN), |m| (m.modulus, m.argument_rad))
}

/// Locate the fold between `a` and `b` (`ψ_a ψ_b < 0`) (module docs). The
/// fold's `pe_error` is the spread of Pe over the final bracket's ends and
/// the returned point plus that point's Newton estimate of its Pe error.
///
/// The discrete problem is the period map with a fixed number of steps; the
/// fold is that of the map with the steps the target step gives at the
/// fold's own period (`steps_for(T_fold, dt)`), so that the located fold
/// does not depend on the points around it: located first with `b`'s steps
/// and once more if the fold's period asks for others.
pub(super) fn locate_fold(base: &Params, set: &Setting, a: &End, b: &End) -> Result<Fold> {
    let f = root(base, set, a, b, set.steps)?;
    let want = steps_for(f.period_s, set.opts.dt_s);
    if want == set.steps {
        return Ok(f);
    }
    let g = root(base, set, a, b, want)?;
    Ok(Fold {
        evaluations: f.evaluations + g.evaluations,
        ..g
    })
}

/// The root of `ψ` between `a` and `b` with `steps` steps per period.
fn root(base: &Params, set: &Setting, a: &End, b: &End, steps: usize) -> Result<Fold> {
    let kind = set.branch.map_kind();
    let mut d: (Vec<f64>, f64, f64) = (
        b.y.iter().zip(a.y).map(|(p, q)| p - q).collect(),
        b.tau - a.tau,
        b.pe - a.pe,
    );
    let sb = (norm(&d.0).powi(2) + d.1 * d.1 + d.2 * d.2).sqrt();
    d.0.iter_mut().for_each(|v| *v /= sb);
    d.1 /= sb;
    d.2 /= sb;
    let tol = FOLD_S_TOL * sb;
    let mut it = Illinois::new(0.0, a.psi, sb, b.psi).guarded(tol);
    let (mut pe_a, mut pe_b) = (a.pe, b.pe);
    // The iterate with the smallest |ψ|: |ψ|, Pe, the Newton Pe error, the
    // orbit and its exact tangent.
    let mut best: Option<(f64, f64, f64, Orbit, Direction)> = None;
    let mut last_s = f64::NAN;
    let mut evaluations = 0;
    while it.b - it.a > tol && evaluations < MAX_EVALS {
        let s = it.propose();
        let z = (
            a.y.iter().zip(&d.0).map(|(p, q)| p + s * q).collect(),
            a.tau + s * d.1,
            a.pe + s * d.2,
        );
        let c = correct(
            base,
            set.basis,
            set.t_h,
            (a.y, a.tau, a.pe),
            (&d.0, d.1, d.2),
            set.n_phase,
            s,
            z,
            set.opts,
            kind,
            set.jac,
            Some(steps),
        )?;
        let t = exact_tangent(base, set.basis, set.t_h, &c, (&d.0, d.1, d.2), kind)?;
        evaluations += 1;
        let psi = t.v.2;
        let replaces_b = psi.signum() == it.gb.signum();
        it.update(s, psi, replaces_b);
        if replaces_b {
            pe_b = c.pe;
        } else {
            pe_a = c.pe;
        }
        if best.as_ref().is_none_or(|bst| psi.abs() < bst.0) {
            let model = Model::new(Params {
                pe: c.pe,
                ..base.clone()
            })?;
            let o = Orbit::from_shot(&model, set.basis, set.branch, c.shot, "ars443")?;
            best = Some((psi.abs(), c.pe, t.pe_newton, o, t.v));
        }
        let step = (s - last_s).abs();
        last_s = s;
        if psi == 0.0 || step <= tol {
            break;
        }
    }
    let Some((_, pe, pe_newton, orbit, v)) = best else {
        return Err(crate::error::Error::Invalid(
            "fold: the bracket is already below its tolerance".into(),
        ));
    };
    let lo = pe_a.min(pe_b).min(pe);
    let hi = pe_a.max(pe_b).max(pe);
    let (modulus, arg) = real_multiplier_nearest_one(&orbit);
    Ok(Fold {
        pe,
        pe_error: (hi - lo) + pe_newton,
        period_s: orbit.period_s,
        multiplier_modulus: modulus,
        multiplier_argument_rad: arg,
        evaluations,
        maximum: a.psi > 0.0,
        seed: Some(Seed::at(
            Tracked::Fold {
                maximum: a.psi > 0.0,
            },
            pe,
            &orbit,
            v,
            set.t_h,
        )),
    })
}
