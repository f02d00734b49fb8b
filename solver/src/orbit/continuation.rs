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
//! the multipliers) plus a few plain maps. The antisymmetric branch closes
//! the reflected half-period map ([`super::Branch::map_kind`]). `Δs` grows
//! by `growth` (default 1.5) after an easy corrector (the reused Jacobian
//! sufficed within 10 iterations, or a fresh one within 3) and halves after
//! a failure.

use super::floquet::Multiplier;
use super::period_map::FlowMap;
use super::shooting::{
    close, evaluate, hss_origin, norm, shoot_with, state_at, steps_for, Converged, MapKind,
    ShootingOptions, Shot,
};
use super::symmetry::Basis;
use super::{Branch, Orbit};
use crate::error::{Error, Result};
use crate::linalg::{Dense, Lu};
use crate::model::Model;
use crate::params::Params;
use crate::scheme::tableau::ars443;
use crate::stability::{critical_pe, jacobian, Symmetry};
use faer::Par;
use serde::Serialize;

/// Settings of a continuation run.
#[derive(Debug, Clone, PartialEq)]
pub struct ContinuationOptions {
    /// Shooting settings (step, tolerance, iterations per corrector).
    pub shooting: ShootingOptions,
    /// First arclength step.
    pub ds0: f64,
    /// Largest arclength step.
    pub ds_max: f64,
    /// Smallest arclength step before giving up.
    pub ds_min: f64,
    /// Most points.
    pub max_points: usize,
    /// Factor `Δs` grows by after an easy corrector (module docs).
    pub growth: f64,
}

impl Default for ContinuationOptions {
    fn default() -> Self {
        ContinuationOptions {
            shooting: ShootingOptions::default(),
            ds0: 0.02,
            ds_max: 0.5,
            ds_min: 1e-4,
            max_points: 60,
            growth: 1.5,
        }
    }
}

/// One point of a branch.
#[derive(Debug, Clone, Serialize)]
pub struct BranchPoint {
    /// Péclet number.
    pub pe: f64,
    /// The orbit there.
    pub orbit: Orbit,
}

/// Where a multiplier leaves the unit circle.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Crossing {
    /// Pe of the crossing (secant on `|μ| - 1`).
    pub pe: f64,
    /// `fold_or_pitchfork` (μ → +1), `period_doubling` (μ → -1) or `torus` (complex pair).
    pub kind: &'static str,
    /// Class of the crossing multiplier.
    pub class: Symmetry,
    /// The multiplier at the located point.
    pub modulus: f64,
    /// Its argument (rad).
    pub argument_rad: f64,
    /// Period there (s).
    pub period_s: f64,
}

/// A computed branch.
#[derive(Debug, Clone, Serialize)]
pub struct BranchRun {
    /// Branch.
    pub branch: Branch,
    /// The Hopf point it starts from.
    pub pe_hopf: f64,
    /// `2π/ω` at the Hopf point (s).
    pub hopf_period_s: f64,
    /// Points in arclength order.
    pub points: Vec<BranchPoint>,
    /// Multipliers leaving the unit circle.
    pub crossings: Vec<Crossing>,
    /// Why the continuation stopped.
    pub stop: String,
}

/// The Hopf eigenvector of `class` at `model`: `(Re v, Im v, ω)` with
/// `|v| = 1`, `Re v ⊥ Im v`.
pub fn hopf_mode(model: &Model, class: Symmetry) -> Result<(Vec<f64>, Vec<f64>, f64)> {
    let n = model.n();
    faer::set_global_parallelism(Par::Seq);
    let eig = jacobian(model)
        .to_faer()
        .eigen()
        .map_err(|e| Error::LinearAlgebra(format!("HSS eigen-decomposition: {e:?}")))?;
    let (s, u) = (eig.S(), eig.U());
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

struct Corrected {
    y: Vec<f64>,
    tau: f64,
    pe: f64,
    shot: Shot,
    /// The Jacobian parts at the converged point, for the next corrector.
    jac: Jac,
}

/// The parts of the bordered Jacobian that a neighbouring point can reuse
/// (chord): `Bᵀ (DP) B` of the map closed and `Q_Wᵀ ∂P/∂Pe`.
struct Jac {
    mb: Dense,
    dp: Vec<f64>,
}

/// The pseudo-arclength corrector from the predictor `(y, tau, pe)`.
#[allow(clippy::too_many_arguments)]
fn correct(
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
) -> Result<Corrected> {
    let m = basis.w_dim();
    let n = basis.n;
    let xc = hss_origin(n, base.c0);
    let steps = steps_for(z.1 * t_h, opts.dt_s);
    let mut lu: Option<Lu> = None;
    let mut jac = reuse.map(|j| Jac {
        mb: j.mb.clone(),
        dp: j.dp.clone(),
    });
    let mut prev_res = f64::INFINITY;
    let mut tangent_maps = 0;
    for it in 0..opts.max_iterations {
        let (y, tau, pe) = (&z.0, z.1, z.2);
        let model = Model::new(Params { pe, ..base.clone() })?;
        let mut map = FlowMap::new(&model, ars443())?;
        let x = state_at(basis, &xc, y);
        let period = tau * t_h;
        // Chord: a fresh tangent only without a Jacobian to reuse.
        let want = jac.is_none();
        let ev = evaluate(&mut map, basis, &x, period, steps, want, kind)?;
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
        if res <= opts.tol && ph.abs() < 1e-8 && ar.abs() < 1e-8 {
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
        for (yi, d) in z.0.iter_mut().zip(&rhs[..m]) {
            *yi += d;
        }
        z.1 += rhs[m];
        z.2 += rhs[m + 1];
        if !(z.1.is_finite() && z.1 > 0.0 && z.2.is_finite()) {
            return Err(Error::Invalid("corrector diverged".into()));
        }
    }
    Err(Error::Invalid(format!(
        "corrector did not converge (residual {prev_res:.2e})"
    )))
}

fn unit(v: &mut [f64]) {
    let s = norm(v);
    v.iter_mut().for_each(|a| *a /= s);
}

/// Non-trivial multipliers outside the unit circle, per class `[sym, anti]`.
fn unstable_counts(o: &Orbit) -> [usize; 2] {
    let mut c = [0, 0];
    for m in o.floquet.multipliers.iter().filter(|m| m.trivial.is_none()) {
        if m.modulus > 1.0 {
            c[(m.class == Symmetry::Antisymmetric) as usize] += 1;
        }
    }
    c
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
    let mut prev = (vec![0.0; m], 1.0, pe_h);
    let mut tangent = (t_y, 0.0, 0.0);
    let mut ds = opts.ds0;
    let mut points: Vec<BranchPoint> = Vec::new();
    let mut crossings = Vec::new();
    // The last point's Jacobian, reused by the next corrector (chord).
    let mut last_jac: Option<Jac> = None;
    let mut stop = format!("{} points", opts.max_points);
    while points.len() < opts.max_points {
        let z: (Vec<f64>, f64, f64) = (
            prev.0
                .iter()
                .zip(&tangent.0)
                .map(|(a, b)| a + ds * b)
                .collect(),
            prev.1 + ds * tangent.1,
            prev.2 + ds * tangent.2,
        );
        let res = correct(
            base,
            &basis,
            t_h,
            (&prev.0, prev.1, prev.2),
            (&tangent.0, tangent.1, tangent.2),
            &n_phase,
            ds,
            z,
            &opts.shooting,
            branch.map_kind(),
            last_jac.as_ref(),
        );
        let c = match res {
            Ok(c) => c,
            Err(e) => {
                ds *= 0.5;
                if ds < opts.ds_min {
                    stop = format!("step below {} at Pe = {:.4}: {e}", opts.ds_min, prev.2);
                    break;
                }
                continue;
            }
        };
        let model = Model::new(Params {
            pe: c.pe,
            ..base.clone()
        })?;
        let iters = c.shot.iterations;
        // Jacobians formed in this corrector besides the closing monodromy.
        let refreshed = c.shot.tangent_maps.saturating_sub(1);
        last_jac = Some(c.jac);
        let orbit = Orbit::from_shot(&model, &basis, branch, c.shot, "ars443")?;
        // Secant tangent.
        let mut t: (Vec<f64>, f64, f64) = (
            c.y.iter().zip(&prev.0).map(|(a, b)| a - b).collect(),
            c.tau - prev.1,
            c.pe - prev.2,
        );
        let s = (norm(&t.0).powi(2) + t.1 * t.1 + t.2 * t.2).sqrt();
        t.0.iter_mut().for_each(|v| *v /= s);
        t.1 /= s;
        t.2 /= s;
        tangent = t;
        let mut f = {
            let mut map = FlowMap::new(&model, ars443())?;
            basis.w_coords(&map.rhs(&orbit.x0)?)
        };
        unit(&mut f);
        n_phase = f;
        if let Some(last) = points.last() {
            let (a, b) = (unstable_counts(&last.orbit), unstable_counts(&orbit));
            for cls in 0..2 {
                if a[cls] != b[cls] {
                    let class = if cls == 0 {
                        Symmetry::Symmetric
                    } else {
                        Symmetry::Antisymmetric
                    };
                    crossings.push(locate(
                        base,
                        &basis,
                        branch,
                        last,
                        &orbit,
                        c.pe,
                        class,
                        &opts.shooting,
                    )?);
                }
            }
        }
        if std::env::var_os("PORODROP_ORBIT_DEBUG").is_some() {
            let l = |cl| {
                orbit
                    .floquet
                    .leading(cl)
                    .map_or(f64::NAN, |m: &Multiplier| m.modulus)
            };
            eprintln!(
                "branch {:?} pe {:.5} T {:.4} ampX {:.4} ampc {:.4} ds {ds:.3} it {iters} sym {:.5} anti {:.5} triv {:.1e}",
                branch,
                c.pe,
                orbit.period_s,
                orbit.position_amplitude_um,
                orbit.c_amplitude,
                l(Symmetry::Symmetric),
                l(Symmetry::Antisymmetric),
                orbit.floquet.trivial_distance
            );
        }
        prev = (c.y, c.tau, c.pe);
        points.push(BranchPoint { pe: c.pe, orbit });
        if c.pe > pe_max || c.pe < pe_min {
            stop = format!("Pe = {:.4} left [{pe_min}, {pe_max}]", c.pe);
            break;
        }
        // Easy corrector: the reused Jacobian sufficed (chord, linear
        // convergence) within 10 iterations, or a fresh one within 3.
        if (refreshed == 0 && iters <= 10) || iters <= 3 {
            ds = (ds * opts.growth).min(opts.ds_max);
        }
    }
    Ok(BranchRun {
        branch,
        pe_hopf: pe_h,
        hopf_period_s: crit.onset_period_s.unwrap_or(t_h),
        points,
        crossings,
        stop,
    })
}

/// The leading non-trivial multiplier of `class`.
fn lead(o: &Orbit, class: Symmetry) -> Option<&Multiplier> {
    o.floquet.leading(class)
}

/// Locate a crossing of `|μ| = 1` in `class` between two branch points by
/// secant steps on `|μ_lead| - 1` in Pe, each a shooting at fixed Pe from
/// the linear interpolation of the two end orbits.
#[allow(clippy::too_many_arguments)]
fn locate(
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
    for _ in 0..4 {
        let pe = if (g1 - g0).abs() > 0.0 {
            p1 - g1 * (p1 - p0) / (g1 - g0)
        } else {
            0.5 * (p0 + p1)
        };
        let lo = a.pe.min(pe_b);
        let hi = a.pe.max(pe_b);
        let pe = pe.clamp(lo, hi);
        let model = Model::new(Params { pe, ..base.clone() })?;
        let (x, t) = interp(pe);
        let mut map = FlowMap::new(&model, ars443())?;
        let shot = shoot_with(&mut map, basis, &x, t, opts, branch.map_kind())?;
        let o = Orbit::from_shot(&model, basis, branch, shot, "ars443")?;
        let gv = g(&o);
        (p0, g0) = (p1, g1);
        (p1, g1) = (pe, gv);
        let done = (p1 - p0).abs() < 1e-5;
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
    })
}
