//! The pseudo-arclength corrector: a chord iteration on the bordered
//! system (periodicity, phase condition, arclength) that reuses the previous
//! point's Jacobian and forms a fresh one only when a step fails to halve
//! the residual.
//!
//! A correction whose map leaves the admissible states (`c <= -1` inside
//! the period, where `T(c)` is singular: the run blows up) is halved, at
//! most [`MAX_HALVINGS`] times, as Newton–Picard's step control does
//! (`crate::orbit::step_control`); a blow-up at the predictor itself, before
//! any correction, is the caller's to answer (a shorter arclength step).

use crate::error::{Error, Result};
use crate::linalg::{Dense, Lu};
use crate::model::Model;
use crate::orbit::period_map::FlowMap;
use crate::orbit::shooting::{
    close, evaluate, hss_origin, norm, state_at, steps_for, Converged, MapKind, ShootingOptions,
    Shot,
};
use crate::orbit::step_control::{at_floor, floor_estimate, MAX_HALVINGS};
use crate::orbit::symmetry::Basis;
use crate::params::Params;
use crate::scheme::tableau::ars443;

/// A converged corrector: the point `(y, τ, Pe)` and its shot.
pub(super) struct Corrected {
    pub(super) y: Vec<f64>,
    pub(super) tau: f64,
    pub(super) pe: f64,
    pub(super) shot: Shot,
    /// The Jacobian parts at the converged point, for the next corrector.
    pub(super) jac: Jac,
}

/// The parts of the bordered Jacobian that a neighbouring point can reuse
/// (chord): `Bᵀ (DP) B` of the map closed and `Q_Wᵀ ∂P/∂Pe`.
#[derive(Clone)]
pub(super) struct Jac {
    mb: Dense,
    dp: Vec<f64>,
}

/// The pseudo-arclength corrector from the predictor `(y, tau, pe)`, with
/// `steps` steps per period (by default from the predictor's period and the
/// target step).
#[allow(clippy::too_many_arguments)]
pub(super) fn correct(
    base: &Params,
    basis: &Basis,
    t_h: f64,
    prev: (&[f64], f64, f64),
    tangent: (&[f64], f64, f64),
    n_phase: &[f64],
    ds: f64,
    mut z: (Vec<f64>, f64, f64),
    opts: &ShootingOptions,
    kind: MapKind,
    reuse: Option<&Jac>,
    steps: Option<usize>,
) -> Result<Corrected> {
    let m = basis.w_dim();
    let n = basis.n;
    let xc = hss_origin(n, base.c0);
    let steps = steps.unwrap_or_else(|| steps_for(z.1 * t_h, opts.dt_s));
    let mut lu: Option<Lu> = None;
    let mut jac = reuse.map(|j| Jac {
        mb: j.mb.clone(),
        dp: j.dp.clone(),
    });
    let mut prev_res = f64::INFINITY;
    let mut tangent_maps = 0;
    // The last correction: the point it started from, the full correction
    // and the fraction of it taken; and how often it was halved.
    let mut last: Option<(Point, Vec<f64>, f64)> = None;
    let mut halvings = 0;
    for it in 0..opts.max_iterations {
        let (y, tau, pe) = (&z.0, z.1, z.2);
        let model = Model::new(Params { pe, ..base.clone() })?;
        let mut map = FlowMap::new(&model, ars443())?;
        let x = state_at(basis, &xc, y);
        let period = tau * t_h;
        // Chord: a fresh tangent only without a Jacobian to reuse.
        let want = jac.is_none();
        let ev = match evaluate(&mut map, basis, &x, period, steps, want, kind) {
            Ok(ev) => ev,
            Err(Error::BlowUp { t_s, cause }) => match last.as_mut() {
                Some((from, d, alpha)) if halvings < MAX_HALVINGS => {
                    *alpha *= 0.5;
                    halvings += 1;
                    z = step_from(from, d, *alpha);
                    continue;
                }
                _ => return Err(Error::BlowUp { t_s, cause }),
            },
            Err(e) => return Err(e),
        };
        halvings = 0;
        if ev.mb.is_some() {
            tangent_maps += 1;
        }
        let diff: Vec<f64> = ev.end.iter().zip(&x).map(|(a, b)| a - b).collect();
        let r = basis.w_coords(&diff);
        let ph: f64 = n_phase
            .iter()
            .zip(y.iter().zip(prev.0))
            .map(|(a, (b, c))| a * (b - c))
            .sum();
        let ar: f64 = tangent
            .0
            .iter()
            .zip(y.iter().zip(prev.0))
            .map(|(a, (b, c))| a * (b - c))
            .sum::<f64>()
            + tangent.1 * (tau - prev.1)
            + tangent.2 * (pe - prev.2)
            - ds;
        let res = norm(&r) / norm(y).max(f64::MIN_POSITIVE);
        // Near the tolerance, a step that did not halve the residual may
        // have met its round-off floor (at N 64 the period's round-off alone
        // moves it by ~1e-9): `step_control::at_floor`, once the phase and
        // arclength rows hold.
        let borders = ph.abs() < 1e-8 && ar.abs() < 1e-8;
        let floor = borders
            && at_floor(res, prev_res, opts.tol, || {
                floor_estimate(&mut map, basis, &x, period, steps, kind, norm(y))
            })?;
        if (res <= opts.tol || floor) && borders {
            let c = Converged {
                x,
                period,
                steps,
                residual: res,
                iterations: it,
                tangent_maps,
                kind,
            };
            let shot = close(&mut map, basis, c, ev)?;
            let mb = shot
                .half_monodromy
                .clone()
                .unwrap_or_else(|| shot.monodromy.clone());
            let dp = jac.map(|j| j.dp).unwrap_or_default();
            return Ok(Corrected {
                y: z.0.clone(),
                tau,
                pe,
                shot,
                jac: Jac { mb, dp },
            });
        }
        // A chord step that did not halve the residual: a fresh Jacobian
        // here. (A plain map costs a small fraction of a tangent map, so a
        // slowly contracting chord is still cheaper than a refresh.)
        if ev.mb.is_none() && res > 0.5 * prev_res {
            prev_res = f64::INFINITY;
            lu = None;
            jac = None;
            continue;
        }
        prev_res = res;
        if let Some(mb) = ev.mb.clone() {
            // ∂Φ/∂Pe by a forward difference.
            let dpe = 1e-7 * pe.abs().max(1.0);
            let model2 = Model::new(Params {
                pe: pe + dpe,
                ..base.clone()
            })?;
            let mut map2 = FlowMap::new(&model2, ars443())?;
            let ev2 = evaluate(&mut map2, basis, &x, period, steps, false, kind)?;
            let dp: Vec<f64> = ev2
                .end
                .iter()
                .zip(&ev.end)
                .map(|(a, b)| (a - b) / dpe)
                .collect();
            jac = Some(Jac {
                mb,
                dp: basis.w_coords(&dp),
            });
            lu = None;
        }
        if lu.is_none() {
            let Some(j) = jac.as_ref() else {
                return Err(Error::Invalid("corrector: no Jacobian".into()));
            };
            let f_end = basis.w_coords(&map.rhs(&ev.end)?);
            let k = m + 2;
            let mut a = Dense::zeros(k, k);
            for i in 0..m {
                for jj in 0..m {
                    a[(i, jj)] = j.mb[(i, jj)] - if i == jj { 1.0 } else { 0.0 };
                }
                a[(i, m)] = f_end[i] * t_h * kind.fraction();
                a[(i, m + 1)] = j.dp[i];
                a[(m, i)] = n_phase[i];
                a[(m + 1, i)] = tangent.0[i];
            }
            a[(m + 1, m)] = tangent.1;
            a[(m + 1, m + 1)] = tangent.2;
            lu = Some(Lu::new(&a)?);
        }
        let mut rhs: Vec<f64> = r.iter().map(|v| -v).collect();
        rhs.push(-ph);
        rhs.push(-ar);
        lu.as_ref().unwrap().solve_in_place(&mut rhs)?;
        let from = z.clone();
        z = step_from(&from, &rhs, 1.0);
        last = Some((from, rhs, 1.0));
        if !(z.1.is_finite() && z.1 > 0.0 && z.2.is_finite()) {
            return Err(Error::Invalid("corrector diverged".into()));
        }
    }
    Err(Error::Invalid(format!(
        "corrector did not converge (residual {prev_res:.2e})"
    )))
}

/// A point `(y, τ, Pe)` of the bordered system.
type Point = (Vec<f64>, f64, f64);

/// The point `from + alpha d` (`d` the correction of `y`, then `τ` and Pe).
fn step_from(from: &Point, d: &[f64], alpha: f64) -> Point {
    let m = from.0.len();
    (
        from.0
            .iter()
            .zip(&d[..m])
            .map(|(y, e)| y + alpha * e)
            .collect(),
        from.1 + alpha * d[m],
        from.2 + alpha * d[m + 1],
    )
}
