//! The two starts of a branch: from its Hopf point (the Hopf eigenvector as
//! the first tangent, its imaginary part as the phase vector) and from two
//! known orbits (their secant as the first tangent).

use super::march::{march, ArcStart};
use super::tangent::{phase_vector, unit, unit_direction};
use super::types::{BranchRun, ContinuationOptions, Known, Watch};
use crate::error::{Error, Result};
use crate::model::Model;
use crate::orbit::shooting::hss_origin;
use crate::orbit::symmetry::Basis;
use crate::orbit::Branch;
use crate::params::Params;
use crate::stability::{critical_pe, jacobian, Symmetry};

/// The Hopf eigenvector of `class` at `model`: `(Re v, Im v, ω)` with
/// `|v| = 1`, `Re v ⊥ Im v`.
pub fn hopf_mode(model: &Model, class: Symmetry) -> Result<(Vec<f64>, Vec<f64>, f64)> {
    let n = model.n();
    let eig = jacobian(model)
        .eigen()
        .map_err(|e| Error::LinearAlgebra(format!("HSS eigen-decomposition: {e:?}")))?;
    let (s, u) = (&eig.values, eig.vectors.as_ref());
    let mut best: Option<(f64, usize)> = None;
    for k in 0..2 * n {
        if s[k].im <= 1e-9 {
            continue;
        }
        let (mut even, mut odd) = (0.0, 0.0);
        for j in 0..n {
            let (a, b) = (u[(n + j, k)], u[(2 * n - 1 - j, k)]);
            even += (a.re + b.re).powi(2) + (a.im + b.im).powi(2);
            odd += (a.re - b.re).powi(2) + (a.im - b.im).powi(2);
        }
        let c = if even >= odd {
            Symmetry::Symmetric
        } else {
            Symmetry::Antisymmetric
        };
        if c == class && best.is_none_or(|(re, _)| s[k].re > re) {
            best = Some((s[k].re, k));
        }
    }
    let (_, k) =
        best.ok_or_else(|| Error::Invalid(format!("no oscillatory HSS mode of class {class:?}")))?;
    let a: Vec<f64> = (0..2 * n).map(|i| u[(i, k)].re).collect();
    let b: Vec<f64> = (0..2 * n).map(|i| u[(i, k)].im).collect();
    let dot = |x: &[f64], y: &[f64]| x.iter().zip(y).map(|(p, q)| p * q).sum::<f64>();
    let phi = 0.5 * (-2.0 * dot(&a, &b)).atan2(dot(&a, &a) - dot(&b, &b));
    let (cp, sp) = (phi.cos(), phi.sin());
    let mut re: Vec<f64> = a.iter().zip(&b).map(|(x, y)| x * cp - y * sp).collect();
    let mut im: Vec<f64> = a.iter().zip(&b).map(|(x, y)| x * sp + y * cp).collect();
    let nrm = (dot(&re, &re) + dot(&im, &im)).sqrt();
    re.iter_mut().for_each(|v| *v /= nrm);
    im.iter_mut().for_each(|v| *v /= nrm);
    Ok((re, im, s[k].im))
}

/// Continue `branch` for `base` (its `pe` is ignored) from its Hopf point
/// until Pe leaves `[pe_min, pe_max]`.
pub fn continue_branch(
    base: &Params,
    branch: Branch,
    pe_min: f64,
    pe_max: f64,
    opts: &ContinuationOptions,
) -> Result<BranchRun> {
    continue_branch_until(base, branch, pe_min, pe_max, opts, false)
}

/// [`continue_branch`], and with `stop_at_fold` stopping at the first fold
/// (as [`continue_from`]).
pub fn continue_branch_until(
    base: &Params,
    branch: Branch,
    pe_min: f64,
    pe_max: f64,
    opts: &ContinuationOptions,
    stop_at_fold: bool,
) -> Result<BranchRun> {
    continue_branch_watching(
        base,
        branch,
        pe_min,
        pe_max,
        opts,
        Watch::branch(stop_at_fold),
    )
}

/// [`continue_branch`] watching only what `watch` asks for (a fold curve
/// needs no crossings, a crossing curve no folds).
pub fn continue_branch_watching(
    base: &Params,
    branch: Branch,
    pe_min: f64,
    pe_max: f64,
    opts: &ContinuationOptions,
    watch: Watch,
) -> Result<BranchRun> {
    let crit = critical_pe(base, branch.class(), 0.0, 40.0, 0.5, 1e-9)?;
    let pe_h = crit.pe_cr.ok_or_else(|| {
        Error::Invalid(format!(
            "no {} Hopf point for Pe in [0, 40] at gamma = {}: the branch does not exist",
            branch.name(),
            base.gamma
        ))
    })?;
    let model_h = Model::new(Params {
        pe: pe_h,
        ..base.clone()
    })?;
    let basis = Basis::new(&model_h);
    let (re, im, omega) = hopf_mode(&model_h, branch.class())?;
    let t_h = 2.0 * std::f64::consts::PI / omega;
    let mut t_y = basis.w_coords(&re);
    unit(&mut t_y);
    let mut n_phase = basis.w_coords(&im);
    unit(&mut n_phase);
    let m = basis.w_dim();
    let start = ArcStart {
        basis: &basis,
        psi0: 0.0,
        t_ref: t_h,
        prev: (vec![0.0; m], 1.0, pe_h),
        tangent: (t_y, 0.0, 0.0),
        n_phase,
        ds: opts.ds0,
        first: None,
    };
    let (points, crossings, folds, stop, unlocated) =
        march(base, branch, start, pe_min, pe_max, opts, watch)?;
    Ok(BranchRun {
        branch,
        pe_hopf: pe_h,
        hopf_period_s: crit.onset_period_s.unwrap_or(t_h),
        points,
        crossings,
        folds,
        stop,
        unlocated,
    })
}

/// Continue `branch` for `base` (its `pe` is ignored) from two known orbits
/// `a`, `b` of it (same `N` and step; consecutive, with a common phase),
/// in the direction from `a` to `b`, until Pe leaves `[pe_min, pe_max]` or,
/// with `stop_at_fold`, the branch turns in Pe (a fold of the branch: a
/// saddle-node of periodic orbits, where a multiplier passes +1 and the
/// branch goes on *back* in Pe, so that beyond the fold's Pe this branch has
/// no orbit). The first tangent is the secant from `a` to `b`, the first
/// step a quarter of their distance; the period scale `T_ref` is `b`'s period.
/// `pe_hopf` and `hopf_period_s` of the result are NaN (not from a Hopf point).
#[allow(clippy::too_many_arguments)]
pub fn continue_from(
    base: &Params,
    branch: Branch,
    a: Known,
    b: Known,
    pe_min: f64,
    pe_max: f64,
    opts: &ContinuationOptions,
    stop_at_fold: bool,
) -> Result<BranchRun> {
    let watch = Watch::branch(stop_at_fold);
    continue_from_watching(base, branch, a, b, pe_min, pe_max, opts, watch)
}

/// [`continue_from`] watching only what `watch` asks for (the crossings of
/// some classes, folds or not) and stopping where it says.
#[allow(clippy::too_many_arguments)]
pub fn continue_from_watching(
    base: &Params,
    branch: Branch,
    a: Known,
    b: Known,
    pe_min: f64,
    pe_max: f64,
    opts: &ContinuationOptions,
    watch: Watch,
) -> Result<BranchRun> {
    let model_b = Model::new(Params {
        pe: b.pe,
        ..base.clone()
    })?;
    let basis = Basis::new(&model_b);
    let xc = hss_origin(basis.n, base.c0);
    let coords = |x: &[f64]| {
        let d: Vec<f64> = x.iter().zip(&xc).map(|(p, q)| p - q).collect();
        basis.w_coords(&d)
    };
    let (ya, yb) = (coords(a.x0), coords(b.x0));
    let t_ref = b.period_s;
    let mut t: (Vec<f64>, f64, f64) = (
        yb.iter().zip(&ya).map(|(p, q)| p - q).collect(),
        (b.period_s - a.period_s) / t_ref,
        b.pe - a.pe,
    );
    let Some(dist) = unit_direction(&mut t) else {
        return Err(Error::Invalid(
            "continue_from: the two known orbits coincide".into(),
        ));
    };
    let n_phase = phase_vector(&model_b, &basis, &xc, &yb)?;
    let start = ArcStart {
        basis: &basis,
        psi0: t.2,
        t_ref,
        prev: (yb, 1.0, b.pe),
        tangent: t,
        n_phase,
        ds: (0.25 * dist).min(opts.ds_max),
        first: None,
    };
    Ok(BranchRun::without_hopf(
        branch,
        march(base, branch, start, pe_min, pe_max, opts, watch)?,
    ))
}
