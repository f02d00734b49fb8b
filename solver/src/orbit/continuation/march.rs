//! The predictor–corrector march along a branch: secant predictor, the
//! corrector, step control in the arclength, and the events recorded on the
//! way (multipliers leaving the unit circle, folds).

use super::corrector::{correct, Jac};
use super::events::{locate, unstable_counts};
use super::fold::{locate_fold, real_multiplier_nearest_one, End, Setting};
use super::tangent::{exact_tangent, unit};
use super::types::{BranchPoint, ContinuationOptions, Crossing, Fold, Watch};
use crate::error::Result;
use crate::model::Model;
use crate::orbit::floquet::Multiplier;
use crate::orbit::period_map::FlowMap;
use crate::orbit::shooting::norm;
use crate::orbit::symmetry::Basis;
use crate::orbit::{Branch, Orbit};
use crate::params::Params;
use crate::scheme::tableau::ars443;
use crate::stability::Symmetry;

/// Largest angle (rad) the branch's secant may turn over one step: the
/// step grows only while the last turn, scaled to the next step, stays
/// below it (module docs of [`super`]).
pub const MAX_TURN_RAD: f64 = 0.2;

/// The start of a [`march`]: the previous point `(y, τ, Pe)` with `τ = T /
/// T_ref`, the unit tangent there, the phase vector and the first step.
pub(super) struct ArcStart<'a> {
    /// The basis the orbits are sought in.
    pub(super) basis: &'a Basis,
    /// The test function `ψ` (the tangent's Pe component) at `prev`: 0 at a
    /// Hopf point (no fold before the first point), the first secant's Pe
    /// component from two known orbits.
    pub(super) psi0: f64,
    /// The period scale `T_ref` (s).
    pub(super) t_ref: f64,
    /// The previous point `(y, τ, Pe)`.
    pub(super) prev: (Vec<f64>, f64, f64),
    /// The unit tangent there.
    pub(super) tangent: (Vec<f64>, f64, f64),
    /// The phase vector.
    pub(super) n_phase: Vec<f64>,
    /// The first arclength step.
    pub(super) ds: f64,
    /// `prev` as a branch point with its chord Jacobian, where it is an
    /// orbit (not the Hopf point): the first point of the march, so that a
    /// crossing between it and the next point is seen.
    pub(super) first: Option<(BranchPoint, Jac)>,
}

/// The march's points, crossings, folds, why it stopped, and the crossings
/// that could not be located.
pub(super) type Marched = (
    Vec<BranchPoint>,
    Vec<Crossing>,
    Vec<Fold>,
    String,
    Vec<String>,
);

/// The predictor–corrector loop shared by [`super::continue_branch`] and
/// [`super::continue_from`] (module docs of [`super`]).
pub(super) fn march(
    base: &Params,
    branch: Branch,
    start: ArcStart,
    pe_min: f64,
    pe_max: f64,
    opts: &ContinuationOptions,
    watch: Watch,
) -> Result<Marched> {
    let ArcStart {
        basis,
        psi0,
        t_ref: t_h,
        mut prev,
        mut tangent,
        mut n_phase,
        mut ds,
        first,
    } = start;
    let mut points: Vec<BranchPoint> = Vec::new();
    // The last point's Jacobian, reused by the next corrector (chord).
    let mut last_jac: Option<Jac> = None;
    if let Some((p, j)) = first {
        points.push(p);
        last_jac = Some(j);
    }
    let first_points = points.len();
    let mut crossings = Vec::new();
    let mut folds = Vec::new();
    let mut unlocated = Vec::new();
    // The test function at `prev` and the arclength position of `prev`.
    let mut psi_prev = psi0;
    let mut s_now = 0.0;
    let mut stop = format!("{} points", opts.max_points);
    while points.len() - first_points < opts.max_points {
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
            basis,
            t_h,
            (&prev.0, prev.1, prev.2),
            (&tangent.0, tangent.1, tangent.2),
            &n_phase,
            ds,
            z,
            &opts.shooting,
            branch.map_kind(),
            last_jac.as_ref(),
            None,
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
        // The angle between the two secants (rad).
        let cos = tangent.0.iter().zip(&t.0).map(|(a, b)| a * b).sum::<f64>()
            + tangent.1 * t.1
            + tangent.2 * t.2;
        let turn = cos.clamp(-1.0, 1.0).acos();
        // The test function: the exact tangent's Pe component, the tangent
        // oriented along the direction of travel (the secant from `prev`);
        // the secant's where the exact one cannot be formed (a singular
        // bordered matrix).
        // Without folds watched, the secant's (no exact tangent formed).
        let psi = if watch.folds {
            exact_tangent(base, basis, t_h, &c, (&t.0, t.1, t.2), branch.map_kind())
                .map_or(t.2, |e| e.v.2)
        } else {
            t.2
        };
        // A fold: ψ changed sign between `prev` and the new point.
        let fold = if watch.folds && psi_prev * psi < 0.0 {
            let set = Setting {
                basis,
                branch,
                t_h,
                n_phase: &n_phase,
                jac: last_jac.as_ref(),
                steps: c.shot.steps,
                opts: &opts.shooting,
            };
            let a = End {
                y: &prev.0,
                tau: prev.1,
                pe: prev.2,
                psi: psi_prev,
            };
            let b = End {
                y: &c.y,
                tau: c.tau,
                pe: c.pe,
                psi,
            };
            Some(locate_fold(base, &set, &a, &b))
        } else {
            None
        };
        psi_prev = psi;
        tangent = t;
        last_jac = Some(c.jac);
        let orbit = Orbit::from_shot(&model, basis, branch, c.shot, "ars443")?;
        // A fold that could not be located by its test function: the
        // extreme of the two points around it, their Pe difference its
        // error.
        let fold = fold.map(|f| {
            f.unwrap_or_else(|_| {
                let (modulus, arg) = real_multiplier_nearest_one(&orbit);
                Fold {
                    pe: if psi > 0.0 {
                        prev.2.min(c.pe)
                    } else {
                        prev.2.max(c.pe)
                    },
                    pe_error: (c.pe - prev.2).abs(),
                    period_s: orbit.period_s,
                    multiplier_modulus: modulus,
                    multiplier_argument_rad: arg,
                    evaluations: 0,
                    maximum: psi < 0.0,
                    seed: None,
                }
            })
        });
        let mut f = {
            let mut map = FlowMap::new(&model, ars443())?;
            basis.w_coords(&map.rhs(&orbit.x0)?)
        };
        unit(&mut f);
        n_phase = f;
        let located_before = crossings.len();
        if let Some(last) = points.last() {
            let (a, b) = (unstable_counts(&last.orbit), unstable_counts(&orbit));
            for cls in 0..2 {
                if watch.classes[cls] && a[cls] != b[cls] {
                    let class = if cls == 0 {
                        Symmetry::Symmetric
                    } else {
                        Symmetry::Antisymmetric
                    };
                    let at = locate(
                        base,
                        basis,
                        branch,
                        last,
                        &orbit,
                        c.pe,
                        class,
                        &opts.shooting,
                        (&tangent.0, tangent.1, tangent.2),
                        t_h,
                    );
                    match at {
                        Ok(x) => crossings.push(x),
                        // A crossing that cannot be located (its shooting at
                        // fixed Pe fails) is left out of the crossings and
                        // named with its bracket; the branch goes on.
                        Err(e) => unlocated.push(format!(
                            "a {class:?} multiplier left the unit circle between Pe {:.6} and {:.6} (not located: {e})",
                            last.pe,
                            c.pe
                        )),
                    }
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
        s_now += ds;
        prev = (c.y, c.tau, c.pe);
        points.push(BranchPoint {
            s: s_now,
            pe: c.pe,
            orbit,
        });
        if let Some(f) = fold {
            let pe = f.pe;
            folds.push(f);
            if watch.stop_at_fold {
                stop = format!("fold at Pe = {pe:.5}");
                break;
            }
        }
        if watch.stop_at_crossing && crossings.len() > located_before {
            stop = format!("crossing at Pe = {:.5}", crossings[located_before].pe);
            break;
        }
        if c.pe > pe_max || c.pe < pe_min {
            stop = format!("Pe = {:.4} left [{pe_min}, {pe_max}]", c.pe);
            break;
        }
        // Step control: grow by `growth` after a corrector that needed no
        // fresh Jacobian (or converged within 3 iterations with one), but
        // never so far that the branch would turn by more than
        // `MAX_TURN_RAD` over the next step (the secant predictor's error is
        // about half the turn times the step).
        let easy = refreshed == 0 || iters <= 3;
        let grown = if easy { ds * opts.growth } else { ds };
        let capped = if turn > 0.0 {
            grown.min(ds * MAX_TURN_RAD / turn).max(0.5 * ds)
        } else {
            grown
        };
        ds = capped.min(opts.ds_max);
    }
    Ok((points, crossings, folds, stop, unlocated))
}
