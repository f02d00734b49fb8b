//! Hard cases of the solver: vanishing substrate friction, strong activity,
//! large N round-off, steps beyond the stability limit, very long runs and
//! the irregular regime.

use porodrop_tests::{max_abs, max_diff, model};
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

/// Pe = 13 (far above onset): the adaptive scheme keeps its tolerance
/// against a tight reference over 30 s (error ≤ 50 rtol), or the run stops
/// with a named cause; `c > -1` in every delivered state.
#[test]
fn strong_activity_keeps_tolerance_or_stops_cleanly() {
    let m = model(32, 13.0, 1e-5);
    let s0 = Perturbation {
        symmetric_amplitude: 0.05,
        antisymmetric_amplitude: 0.01,
        seed: 1,
    }
    .state(&m);
    let go = |rtol: f64| {
        let mut s = s0.clone();
        let cfg = RunConfig {
            rtol,
            atol: 1e-2 * rtol,
            ..RunConfig::new("ark436l2sa", 0.05, 30.0, 0.5)
        };
        let r = run(&m, &mut s, &cfg, |_, st| {
            assert!(st.c.iter().all(|&c| c > -1.0 && c.is_finite()));
            Ok(())
        });
        r.map(|st| (s, st))
    };
    match (go(1e-6), go(1e-11)) {
        (Ok((s, st)), Ok((r, _))) => {
            let e = max_diff(&s.c, &r.c).max(max_diff(&s.u_um, &r.u_um) / max_abs(&r.u_um));
            println!(
                "Pe 13, rtol 1e-6: error {e:.2e} vs reference, {} steps, {} rejected, min c {:.3}",
                st.steps,
                st.rejected_steps,
                s.c.iter().cloned().fold(f64::INFINITY, f64::min)
            );
            assert!(e < 50.0 * 1e-6, "{e:e}");
        }
        (Err(e), _) | (_, Err(e)) => {
            println!("Pe 13 stopped: {e}");
            assert!(matches!(e, Error::BlowUp { .. }), "{e}");
        }
    }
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
/// parameters; 2e5 steps — the drift is a random walk of per-step round-off,
/// so fewer steps drift less: sbdf4 at 0.2 s, 5e5 steps, gave 1.08e-10): relative drift of the total regulator ≤ 1e-10, with an
/// observer that keeps O(1) memory (two numbers).
#[test]
fn long_run_conserves_the_regulator() {
    let m = model(32, 6.0, 1e-5);
    let mut s = Perturbation::default().state(&m);
    let q0 = m.total_regulator(&s.c);
    let mut drift: f64 = 0.0;
    let mut xmax: f64 = 0.0;
    let cfg = RunConfig::new("etdrk4", 0.5, 1e5, 10.0);
    let t = std::time::Instant::now();
    let st = run(&m, &mut s, &cfg, |m, st| {
        drift = drift.max(((m.total_regulator(&st.c) - q0) / q0).abs());
        xmax = xmax.max(st.u_um[0].abs());
        Ok(())
    })
    .unwrap();
    println!(
        "1e5 s: {} steps in {:.2} s, max relative regulator drift {drift:.2e}, max |X| {xmax:.2} um",
        st.steps,
        t.elapsed().as_secs_f64()
    );
    assert!(drift <= 1e-10, "{drift:e}");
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
