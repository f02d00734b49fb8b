//! An orbit and its leading multipliers from a good guess, without the full
//! `2N`-column tangent: Newton–Picard (Lust, Roose, Spence, Champneys 1998)
//! on the subspace of [`super::leading`].
//!
//! Every iteration is one pass of the map (period map, or the reflected
//! half-period map of an antisymmetric orbit) with the `k` columns `V` of the
//! current subspace as tangent, giving the residual `r = Q_Wᵀ(P(x) - x)` and
//! `Z = M_W V`. The correction `Δy = V a + q` (`q ⊥ V`) solves
//!
//! ```text
//!   (Vᵀ Z - I) a + Vᵀ f_end δT       = -Vᵀ r             (Newton on span V)
//!   q = P_Q (r + Z a + f_end δT)                         (one Picard step on V^⊥)
//!   f_refᵀ (V a + q)                 = 0                 (phase)
//! ```
//!
//! (`P_Q = I - V Vᵀ`, `f_end = ∂P/∂T`, `f_ref = Q_Wᵀ F(x)`); the neglected
//! terms are `M_W q` on `V^⊥`, so the iteration converges linearly at about
//! the first multiplier left out of `V` (plus the coupling `Vᵀ M_W P_Q`),
//! not quadratically. After the Newton step, `V ← orth(Z)` (one step of
//! subspace iteration), and the Ritz values of `Vᵀ Z` are the leading
//! multipliers at the current point. It stops when the residual is below
//! the shooting tolerance *and* the leading Ritz pair of each class meets
//! [`super::leading::LeadingOptions::tol`] at that same point.
//!
//! **Step control** ([`super::step_control`]). The correction is a
//! direction, not a step: its period change is capped at `0.2 T`, it is
//! shortened so that no node covers more than 90 % of its distance to
//! `c = -1` (where `T(c)` is singular), and then halved while the map from
//! the trial point (one pass of the state alone) leaves `c > -1` or the
//! trial fails the natural monotonicity test, at most 8 times. A correction
//! below `1e-6 |y|` (the local regime, where Newton–Picard contracts and a
//! test would only see round-off) is taken without trial. Where no
//! fraction passes, the largest admissible one is taken (counted in
//! [`LeadingOrbit::unchecked_steps`]; the iteration cap bounds them); where
//! none is admissible, an error. Where the residual stalls above the
//! tolerance (three passes without halving it, one pass without halving it
//! within 100 times the tolerance, or no fraction passing) the
//! orbit is accepted only at the round-off floor of the residual (at most 4
//! times its estimate, or a correction below `1e3 ε |y|`; never above 100
//! times the tolerance), and [`LeadingOrbit::floor`] carries the estimate.
//!
//! The orbit found is the same fixed point of the same discrete map as
//! [`super::solve`]'s (same steps per period for the same guess); only the
//! Floquet spectrum is partial.

use super::leading::{pass, ritz_step, Leading, LeadingOptions, Ritz, Subspace};
use super::period_map::FlowMap;
use super::shooting::{hss_origin, norm, state_at, steps_for, ShootingOptions};
use super::step_control::{
    floor_estimate, round_off_step, stalled, to_boundary, trial_residual, FLOOR_CEILING,
    FLOOR_FACTOR, LOCAL_STEP, MAX_HALVINGS, MONOTONICITY,
};
use super::symmetry::Basis;
use super::{symmetrise, Branch};
use crate::error::{Error, Result};
use crate::linalg::{dot, Dense, Lu};
use crate::model::Model;
use crate::scheme::tableau::ars443;
use crate::stability::Symmetry;

/// An orbit with its leading multipliers (no full spectrum).
#[derive(Debug, Clone)]
pub struct LeadingOrbit {
    /// Branch.
    pub branch: Branch,
    /// Period `T` (s).
    pub period_s: f64,
    /// Steps per period.
    pub steps: usize,
    /// Step `T/n` (s).
    pub dt_s: f64,
    /// Residual `|Q_Wᵀ(P(x_0) - x_0)| / |y|` of the map `P` closed
    /// ([`Branch::map_kind`]).
    pub residual: f64,
    /// Passes of the map (each with `k` tangent columns).
    pub passes: usize,
    /// The leading multipliers at `x0`.
    pub leading: Leading,
    /// The initial state `[u (µm); c]` on the orbit.
    pub x0: Vec<f64>,
    /// The final subspace: a start for a neighbouring orbit.
    pub subspace: Subspace,
    /// `Some(estimate)` where the residual stalled above the tolerance and
    /// was accepted at its round-off floor ([`super::step_control`]): the
    /// estimated floor of the relative residual.
    pub floor: Option<f64>,
    /// Steps shortened to stay admissible (`c > -1`, fraction to boundary).
    pub scaled_steps: usize,
    /// Halvings of steps that did not decrease the residual or left the
    /// admissible states.
    pub halvings: usize,
    /// Steps taken without passing the monotonicity test (no fraction did;
    /// the largest admissible one was taken).
    pub unchecked_steps: usize,
}

impl LeadingOrbit {
    /// The leading non-trivial multiplier of `class`.
    pub fn lead(&self, class: Symmetry) -> Option<&Ritz> {
        self.leading.leading(class)
    }
}

/// Find the orbit of `branch` for `model` from a good guess `(x_guess,
/// t_guess)` (a neighbouring orbit's `x0` and period, or a simulated state
/// near the orbit) and its leading multiplier per class, by Newton–Picard
/// (module docs). `start`: a subspace from a neighbouring orbit
/// ([`LeadingOrbit::subspace`]), or `None` for a fresh one. Iterations are
/// capped by `opts.max_iterations + lopts.max_passes`.
pub fn solve_leading(
    model: &Model,
    branch: Branch,
    x_guess: &[f64],
    t_guess: f64,
    opts: &ShootingOptions,
    lopts: &LeadingOptions,
    start: Option<Subspace>,
) -> Result<LeadingOrbit> {
    if !(t_guess.is_finite() && t_guess > 0.0) {
        return Err(Error::Invalid(format!(
            "shooting needs a positive period guess, got {t_guess} s"
        )));
    }
    let basis = Basis::new(model);
    let mut map = FlowMap::new(model, ars443())?;
    let kind = branch.map_kind();
    let n = model.n();
    let xc = hss_origin(n, model.params.c0);
    let mut guess = x_guess.to_vec();
    if branch == Branch::Symmetric {
        symmetrise(&mut guess);
    }
    let dev: Vec<f64> = guess.iter().zip(&xc).map(|(a, b)| a - b).collect();
    let mut y = basis.w_coords(&dev);
    let mut period = t_guess;
    let steps = steps_for(t_guess, opts.dt_s);
    let split = branch == Branch::Symmetric;
    let mut sub = match start {
        Some(s) => s,
        None => {
            let f = basis.w_coords(&map.rhs(&guess)?);
            Subspace::start(&basis, &f, lopts.per_class, split)
        }
    };
    let cap = opts.max_iterations + lopts.max_passes;
    let mut ctl = Control::default();
    let mut history: Vec<f64> = Vec::new();
    let mut last_res = f64::INFINITY;
    for it in 1..=cap {
        let x = state_at(&basis, &xc, &y);
        let (end, z) = pass(&mut map, &basis, &x, period, steps, kind, &sub)?;
        let diff: Vec<f64> = end.iter().zip(&x).map(|(a, b)| a - b).collect();
        let r = basis.w_coords(&diff);
        let y_norm = norm(&y);
        let res = norm(&r) / y_norm.max(f64::MIN_POSITIVE);
        last_res = res;
        history.push(res);
        let f_ref = basis.w_coords(&map.rhs(&x)?);
        let newton = res > opts.tol;
        // The step and what its simplified corrections need (the old subspace).
        let step = if newton {
            let f_end: Vec<f64> = basis
                .w_coords(&map.rhs(&end)?)
                .iter()
                .map(|v| v * kind.fraction())
                .collect();
            let d = newton_picard_step(&sub, &z, &r, &f_end, &f_ref)?;
            Some((d, sub.clone(), z.clone(), f_end))
        } else {
            None
        };
        let (ritz, ok) = ritz_step(&mut sub, z, &basis, &f_ref, period, kind, lopts.tol)?;
        if std::env::var_os("PORODROP_ORBIT_DEBUG").is_some() {
            let l = ritz
                .iter()
                .find(|r| r.multiplier.trivial.is_none())
                .map_or((f64::NAN, f64::NAN), |r| (r.multiplier.modulus, r.error));
            eprintln!(
                "picard it {it}: T {period:.10} res {res:.3e} lead {:.8} err {:.1e}",
                l.0, l.1
            );
        }
        let period_now = period;
        let done = |floor: Option<f64>, ritz: Vec<Ritz>, sub: Subspace, ctl: &Control| {
            Ok(LeadingOrbit {
                branch,
                period_s: period_now,
                steps,
                dt_s: period_now / steps as f64,
                residual: res,
                passes: it,
                leading: Leading {
                    ritz,
                    passes: it,
                    columns: sub.len(),
                    converged: true,
                },
                x0: x.clone(),
                subspace: sub,
                floor,
                scaled_steps: ctl.scaled,
                halvings: ctl.halvings,
                unchecked_steps: ctl.unchecked,
            })
        };
        let Some(((dy, dt), sub0, z0, f_end)) = step else {
            if ok {
                return done(None, ritz, sub, &ctl);
            }
            continue;
        };
        // The round-off floor (step_control): only where the residual stalls.
        let at_floor = |map: &mut FlowMap| -> Result<Option<f64>> {
            if !ok || res > FLOOR_CEILING * opts.tol {
                return Ok(None);
            }
            let floor = floor_estimate(map, &basis, &x, period_now, steps, kind, y_norm)?;
            Ok((res <= FLOOR_FACTOR * floor || round_off_step(&dy, y_norm)).then_some(floor))
        };
        // A pass that did not halve the residual near the tolerance may be
        // at the floor already: the floor's noise makes a three-pass stall
        // ([`stalled`]) rare within the pass budget where it is large (the
        // period samples of `floor_estimate`).
        let no_progress = matches!(history.as_slice(), [.., a, b] if *b > 0.5 * *a);
        if stalled(&history) || no_progress {
            if let Some(floor) = at_floor(&mut map)? {
                return done(Some(floor), ritz, sub, &ctl);
            }
        }
        // The step: period change at most 0.2 T, admissible, backtracked.
        let x_full = state_at(
            &basis,
            &xc,
            &y.iter().zip(&dy).map(|(a, d)| a + d).collect::<Vec<_>>(),
        );
        let dx: Vec<f64> = x_full.iter().zip(&x).map(|(a, b)| a - b).collect();
        let damp = if dt.abs() > 0.2 * period {
            0.2 * period / dt.abs()
        } else {
            1.0
        };
        let adm = to_boundary(&x, &dx, n);
        if adm < damp {
            ctl.scaled += 1;
        }
        let mut alpha = damp.min(adm);
        // Natural monotonicity (Deuflhard): the simplified correction at the
        // trial, with this pass's subspace and tangent, must shrink.
        let f_norm = norm(&f_ref);
        let size = |d: &[f64], t: f64| (dot(d, d) + (t * f_norm).powi(2)).sqrt();
        let full = size(&dy, dt);
        let (mut first_admissible, mut left) = (None, 0);
        let mut accepted = false;
        // A small correction (the local regime) is taken without trial.
        let local = norm(&dy) <= LOCAL_STEP * y_norm;
        for h in 0..=MAX_HALVINGS {
            if local {
                accepted = true;
                break;
            }
            if h > 0 {
                alpha *= 0.5;
                ctl.halvings += 1;
            }
            let t_new = period + alpha * dt;
            if !(t_new.is_finite() && t_new > 0.0) {
                continue;
            }
            let xt: Vec<f64> = x.iter().zip(&dx).map(|(a, d)| a + alpha * d).collect();
            let Some(rt) = trial_residual(&mut map, &basis, &xt, t_new, steps, kind)? else {
                left += 1;
                continue;
            };
            first_admissible.get_or_insert(alpha);
            let (sy, st) = newton_picard_step(&sub0, &z0, &rt, &f_end, &f_ref)?;
            if size(&sy, st) <= (1.0 - MONOTONICITY * alpha) * full {
                accepted = true;
                break;
            }
        }
        if !accepted {
            if let Some(floor) = at_floor(&mut map)? {
                return done(Some(floor), ritz, sub, &ctl);
            }
            // No fraction passes: the largest admissible one (non-monotone).
            match first_admissible {
                Some(a) => {
                    alpha = a;
                    ctl.unchecked += 1;
                }
                None => {
                    return Err(Error::Invalid(format!(
                        "Newton-Picard step leaves the admissible states c > -1 at every fraction down to 2^-{MAX_HALVINGS} ({left} trials; residual {res:.2e} after {it} passes)"
                    )))
                }
            }
        }
        y.iter_mut().zip(&dy).for_each(|(a, d)| *a += alpha * d);
        period += alpha * dt;
    }
    Err(Error::Invalid(format!(
        "Newton-Picard did not converge in {cap} passes (last residual {last_res:.2e})"
    )))
}

/// Counts of the step control of one solve.
#[derive(Default)]
struct Control {
    scaled: usize,
    halvings: usize,
    unchecked: usize,
}

/// The Newton–Picard correction `(Δy, δT)` (module docs).
fn newton_picard_step(
    sub: &Subspace,
    z: &[Vec<f64>],
    r: &[f64],
    f_end: &[f64],
    f_ref: &[f64],
) -> Result<(Vec<f64>, f64)> {
    let v: Vec<&Vec<f64>> = sub.columns().collect();
    let k = v.len();
    let proj = |w: &[f64]| -> Vec<f64> {
        let mut out = w.to_vec();
        for q in &v {
            let d = dot(q, w);
            out.iter_mut().zip(q.iter()).for_each(|(a, b)| *a -= d * b);
        }
        out
    };
    let g = proj(f_ref);
    let mut a = Dense::zeros(k + 1, k + 1);
    let mut rhs = vec![0.0; k + 1];
    for i in 0..k {
        for j in 0..k {
            a[(i, j)] = dot(v[i], &z[j]) - if i == j { 1.0 } else { 0.0 };
        }
        a[(i, k)] = dot(v[i], f_end);
        rhs[i] = -dot(v[i], r);
    }
    for j in 0..k {
        a[(k, j)] = dot(f_ref, v[j]) + dot(&g, &z[j]);
    }
    a[(k, k)] = dot(&g, f_end);
    rhs[k] = -dot(&g, r);
    Lu::new(&a)?.solve_in_place(&mut rhs)?;
    let dt = rhs[k];
    let mut w: Vec<f64> = r.iter().zip(f_end).map(|(ri, fi)| ri + fi * dt).collect();
    for (j, zj) in z.iter().enumerate() {
        w.iter_mut().zip(zj).for_each(|(a, b)| *a += rhs[j] * b);
    }
    let mut dy = proj(&w);
    for (j, vj) in v.iter().enumerate() {
        dy.iter_mut()
            .zip(vj.iter())
            .for_each(|(a, b)| *a += rhs[j] * b);
    }
    Ok((dy, dt))
}
