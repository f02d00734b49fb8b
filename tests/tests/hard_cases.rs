//! Hard cases of the solver: vanishing substrate friction, strong activity,
//! large N round-off, steps beyond the stability limit, very long runs and
//! the irregular regime.

use porodrop_tests::{max_abs, max_diff, model, regulator_drift_bound};
use solver::driver::{run, RunConfig};
use solver::grid::Grid;
use solver::initial::Perturbation;
use solver::scheme::paper::{monolithic_matrix, Closure};
use solver::{Error, State};

/// γ ∈ {0, 1e-9, 1e-2} kg/s: the reduced model runs cleanly (no
/// factorisation trouble: with γ = 0 the rigid translation is fixed by
/// `J = ρ_f <w>`, i.e. `∫U = 0`), the centre of mass stays at rest to
/// round-off, and the paper scheme's monolithic matrix (with the `∫U = 0`
/// closure row) keeps full rank, its condition number printed.
#[test]
fn vanishing_and_large_substrate_friction() {
    for gamma in [0.0, 1e-9, 1e-2] {
        let m = model(32, 7.0, gamma);
        let mut s = Perturbation {
            symmetric_amplitude: 0.05,
            antisymmetric_amplitude: 0.01,
            seed: 1,
        }
        .state(&m);
        let mut com: f64 = 0.0;
        let mut umax: f64 = 0.0;
        let cfg = RunConfig::new("ars443", 0.05, 50.0, 0.5);
        run(&m, &mut s, &cfg, |m, st| {
            let mech = m.mechanics(st)?;
            com = com.max(m.grid.mean(&mech.gel_velocity_um_s).abs());
            umax = umax.max(max_abs(&mech.gel_velocity_um_s));
            Ok(())
        })
        .unwrap_or_else(|e| panic!("gamma = {gamma}: {e}"));
        let cond = monolithic_matrix(&m, 1e-3, Closure::GlobalForceBalance)
            .condition_number()
            .unwrap();
        println!(
            "gamma = {gamma:e}: max |<U>| = {com:.2e} um/s (max |U| {umax:.2e}); \
             paper monolithic cond (N 32, dt 1e-3) = {cond:.3e}"
        );
        // <U> is a weighted sum of N terms of size |U|: round-off eps N |U|.
        assert!(com <= 32.0 * 32.0 * f64::EPSILON * umax, "{com:e}");
        assert!(
            cond.is_finite() && cond < 1e8,
            "gamma {gamma}: cond {cond:e}"
        );
    }
}

/// Pe = 13 (far above onset, the top row of Fig. 3) from a strong
/// perturbation (0.05 symmetric, 0.01 antisymmetric): a steep regulator
/// front forms near t ≈ 7 s, where the exact solution comes close to
/// `c = 0` (min c ≈ 0.006 over the samples at N 64).
///
/// What must hold, and what this test asserts:
/// - Resolved (N 64, the resolution Fig. 3 uses for Pe > 10): the adaptive
///   scheme completes 10 s at every tolerance, `c > 0` in every delivered
///   state (the continuum equation preserves positivity), and its error
///   against a tight reference (rtol 1e-8) follows the tolerance: at least
///   5× smaller per tenfold tighter rtol (an order-4 embedded pair predicts
///   6.3–10×; measured 11×). The error at 10 s is several hundred rtol
///   (measured 530–580; 50–80 at 12 s), so a plain bound like "≤ 50 rtol"
///   does not hold: the global error is local error accumulated through the
///   front's growth, and only proportionality is a property of the
///   controller.
/// - Under-resolved (N 32): the semi-discretisation itself loses
///   positivity at the front and reaches the singularity `c = -1` of
///   `T(c)` at t* ≈ 6.9773 s; that is the expected outcome, so it is
///   asserted: every tolerance stops with a `BlowUp` whose cause is
///   `c <= -1` (not a step-size collapse, not NaN), never delivering such a
///   state, and the stop times converge with the tolerance (differences
///   shrinking ≥ 3× per decade; measured ≈ 10×) — the scheme finds the
///   ODE's own singularity, not one of its making.
#[test]
fn strong_activity_keeps_tolerance_when_resolved_and_finds_the_singularity_when_not() {
    let setup = |n: usize| {
        let m = model(n, 13.0, 1e-5);
        let s0 = Perturbation {
            symmetric_amplitude: 0.05,
            antisymmetric_amplitude: 0.01,
            seed: 1,
        }
        .state(&m);
        (m, s0)
    };
    let go = |m: &solver::Model, s0: &State, rtol: f64, t_end: f64| {
        let mut s = s0.clone();
        let cfg = RunConfig {
            rtol,
            atol: 1e-2 * rtol,
            ..RunConfig::new("ark436l2sa", 0.05, t_end, 0.5)
        };
        let mut cmin = f64::INFINITY;
        let r = run(m, &mut s, &cfg, |_, st| {
            assert!(st.c.iter().all(|&c| c > -1.0 && c.is_finite()));
            cmin = cmin.min(st.c.iter().cloned().fold(f64::INFINITY, f64::min));
            Ok(())
        });
        (r, s, cmin)
    };
    // Resolved.
    let (m, s0) = setup(64);
    let (r, reference, _) = go(&m, &s0, 1e-8, 10.0);
    r.expect("N 64, rtol 1e-8 must complete");
    let err = |s: &State| {
        max_diff(&s.c, &reference.c)
            .max(max_diff(&s.u_um, &reference.u_um) / max_abs(&reference.u_um))
    };
    let mut errors = Vec::new();
    for rtol in [1e-5, 1e-6] {
        let (r, s, cmin) = go(&m, &s0, rtol, 10.0);
        let st = r.unwrap_or_else(|e| panic!("N 64 at rtol {rtol:e} must complete: {e}"));
        let e = err(&s);
        println!(
            "Pe 13, N 64, rtol {rtol:e}: error {e:.2e} ({:.0} rtol), {} steps, {} rejected, min c {cmin:.4}",
            e / rtol,
            st.steps,
            st.rejected_steps
        );
        assert!(cmin > 0.0, "rtol {rtol:e}: positivity lost, min c {cmin}");
        errors.push(e);
    }
    assert!(
        errors[1] * 5.0 <= errors[0],
        "error does not follow the tolerance: {errors:?}"
    );
    // Under-resolved: the semi-discrete singularity.
    let (m, s0) = setup(32);
    let mut stops = Vec::new();
    for rtol in [1e-5, 1e-6, 1e-7] {
        let (r, _, _) = go(&m, &s0, rtol, 30.0);
        match r {
            Err(Error::BlowUp { t_s, cause }) => {
                println!("Pe 13, N 32, rtol {rtol:e}: stopped at t = {t_s:.9} s: {cause}");
                assert!(
                    cause.starts_with("c = -1") && cause.contains("<= -1"),
                    "rtol {rtol:e}: {cause}"
                );
                stops.push(t_s);
            }
            other => panic!("N 32 at rtol {rtol:e}: expected the c = -1 blow-up, got {other:?}"),
        }
    }
    let (d1, d2) = ((stops[0] - stops[1]).abs(), (stops[1] - stops[2]).abs());
    assert!(
        (6.9..7.1).contains(&stops[2]) && d2 * 3.0 <= d1,
        "stop times do not converge: {stops:?}"
    );
}

/// Differentiation round-off up to N = 256 on a smooth function: the error
/// of `D1 f` grows no faster than `eps N² ‖f‖ (2/L)` and that of `D2 f` no
/// faster than `eps N⁴ ‖f‖ (2/L)²` (the norms of the Chebyshev
/// differentiation matrices), with a constant of 6 (measured ratios are
/// printed: ≤ 1.4 for D1 and ≤ 0.6 for D2 for N = 32 ... 256).
#[test]
fn differentiation_round_off_is_bounded_at_large_n() {
    let l = 125.0;
    let k = 3.0 * std::f64::consts::PI / l;
    for n in [32, 64, 128, 256] {
        let g = Grid::new(n, l).unwrap();
        let f: Vec<f64> = g.x_um.iter().map(|&x| (k * x).sin() + 0.5).collect();
        let d1: Vec<f64> = g.x_um.iter().map(|&x| k * (k * x).cos()).collect();
        let d2: Vec<f64> = g.x_um.iter().map(|&x| -k * k * (k * x).sin()).collect();
        let e1 = max_diff(&g.d1.apply(&f), &d1);
        let e2 = max_diff(&g.d2.apply(&f), &d2);
        let nn = n as f64;
        let b1 = 6.0 * f64::EPSILON * nn * nn * 1.5 * (2.0 / l);
        let b2 = 6.0 * f64::EPSILON * nn.powi(4) * 1.5 * (2.0 / l) * (2.0 / l);
        println!(
            "N {n}: |D1 f - f'| = {e1:.2e} (ratio to eps N^2 |f| 2/L: {:.2}), \
             |D2 f - f''| = {e2:.2e} (ratio to eps N^4 |f| (2/L)^2: {:.2})",
            6.0 * e1 / b1,
            6.0 * e2 / b2
        );
        assert!(e1 <= b1, "N {n}: D1 error {e1:e} > {b1:e}");
        assert!(e2 <= b2, "N {n}: D2 error {e2:e} > {b2:e}");
    }
}

/// Fixed-step schemes beyond their stability limit stop with a clean
/// `BlowUp` naming the time, and never hand a non-finite or `c ≤ -1` state
/// to the observer.
#[test]
fn beyond_the_stability_limit_is_a_clean_error() {
    for (scheme, dt) in [("sbdf4", 0.5), ("sbdf3", 1.0), ("etdrk4", 10.0)] {
        let m = model(32, 6.0, 1e-5);
        let mut s = Perturbation::default().state(&m);
        let cfg = RunConfig::new(scheme, dt, 4000.0, 10.0);
        let r = run(&m, &mut s, &cfg, |_, st| {
            assert!(st.u_um.iter().chain(&st.c).all(|v| v.is_finite()));
            assert!(st.c.iter().all(|&c| c > -1.0));
            Ok(())
        });
        let e = r.expect_err(&format!("{scheme} at dt {dt} must blow up"));
        println!("{scheme} dt {dt}: {e}");
        assert!(matches!(e, Error::BlowUp { t_s, .. } if t_s.is_finite() && t_s > 0.0));
    }
}

/// 1e5 s of model time (N 32, etdrk4 at dt 0.5 s, stable for the Fig. 1
/// parameters; 2e5 steps), with an observer that keeps O(1) memory: the
/// relative drift of the total regulator stays within the worst-case
/// accumulation of per-step round-off for this scheme and N
/// (`porodrop_tests::regulator_drift_bound`: steps × ε × the scheme's
/// rounded terms per step × max|c|/c0), and the run reaches the
/// oscillating state.
#[test]
fn long_run_conserves_the_regulator() {
    let m = model(32, 6.0, 1e-5);
    let mut s = Perturbation::default().state(&m);
    let q0 = m.total_regulator(&s.c);
    let mut drift: f64 = 0.0;
    let mut xmax: f64 = 0.0;
    let mut cmax: f64 = 0.0;
    let cfg = RunConfig::new("etdrk4", 0.5, 1e5, 10.0);
    let t = std::time::Instant::now();
    let st = run(&m, &mut s, &cfg, |m, st| {
        drift = drift.max(((m.total_regulator(&st.c) - q0) / q0).abs());
        xmax = xmax.max(st.u_um[0].abs());
        cmax = cmax.max(max_abs(&st.c));
        Ok(())
    })
    .unwrap();
    let bound = regulator_drift_bound("etdrk4", 32, st.steps, cmax / m.params.c0);
    println!(
        "1e5 s: {} steps in {:.2} s, max relative regulator drift {drift:.2e} \
         (worst-case round-off bound {bound:.2e}), max |X| {xmax:.2} um",
        st.steps,
        t.elapsed().as_secs_f64()
    );
    assert!(drift <= bound, "{drift:e} > {bound:e}");
    assert!(xmax > 0.1, "the run must reach the oscillating state");
}

/// Irregular regime, Pe 9.5 (past its Lyapunov time of ~30 s trajectories
/// are not comparable): the statistics are. Over `[2000, 6000] s`, after the
/// transient, every variant — step halved, tolerance instead of a step, N
/// raised, another scheme family — must (i) be classified irregular by the
/// Fig. 3 classifier (`K >= 5` excited modes, `solver::spectrum`), and
/// (ii) give the mean boundary speed `<|U(0, t)|>` of the baseline within
/// 10 %. The settings sit inside each scheme's measured stable range at
/// Pe 9.5 (`solver/examples/stiff_probe.rs`).
#[test]
fn irregular_statistics_are_stable() {
    use solver::spectrum::{excited_modes_after, Criteria, Motion};
    let mut means = Vec::new();
    for (n, scheme, dt, rtol) in [
        (48, "ars443", 0.1, 0.0),
        (48, "ars443", 0.05, 0.0),
        (64, "ars443", 0.1, 0.0),
        (48, "ark436l2sa", 0.05, 1e-4),
        (48, "etdrk4", 0.1, 0.0),
    ] {
        let m = model(n, 9.5, 1e-5);
        let mut s: State = Perturbation {
            symmetric_amplitude: 1e-3,
            antisymmetric_amplitude: 1e-3,
            seed: 1,
        }
        .state(&m);
        let cfg = RunConfig {
            rtol: if rtol > 0.0 { rtol } else { 1e-6 },
            atol: if rtol > 0.0 { rtol } else { 1e-8 },
            ..RunConfig::new(scheme, dt, 6000.0, 1.0)
        };
        let (mut t, mut x, mut sum, mut k) = (Vec::new(), Vec::new(), 0.0, 0u64);
        run(&m, &mut s, &cfg, |m, st| {
            if st.t_s >= 2000.0 {
                let mech = m.mechanics(st)?;
                sum += mech.gel_velocity_um_s[0].abs();
                k += 1;
                t.push(st.t_s);
                x.push(st.u_um[0]);
            }
            Ok(())
        })
        .unwrap();
        let mean = sum / k as f64;
        let modes = excited_modes_after(&t, &x, 2000.0, &Criteria::default()).unwrap();
        println!(
            "Pe 9.5 {scheme} N {n} dt {dt} rtol {rtol:e}: mean |U(0)| {mean:.4} um/s, K = {}",
            modes.k
        );
        assert_eq!(
            modes.motion(),
            Motion::Irregular,
            "{scheme} N {n}: K = {}",
            modes.k
        );
        means.push(mean);
    }
    let m0 = means[0];
    for m in &means {
        assert!((m - m0).abs() <= 0.1 * m0, "{m} vs {m0}");
    }
}
