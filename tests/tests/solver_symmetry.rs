//! Mirror symmetry `x -> L - x` of symmetric initial data, and blow-up
//! reporting of absurd steps.

use porodrop_tests::{max_abs, model, samples};
use solver::driver::{run, RunConfig};
use solver::initial::Perturbation;
use solver::Error;

#[test]
fn symmetric_initial_data_stay_symmetric() {
    let n = 32;
    let model = model(n, 6.0, 1e-5);
    let mut s = Perturbation {
        symmetric_amplitude: 1e-2,
        antisymmetric_amplitude: 0.0,
        seed: 1,
    }
    .state(&model);
    // Exactly mirror-symmetric at the start (the Perturbation evaluates
    // each mirror pair once).
    for j in 0..n {
        assert_eq!(s.c[j], s.c[n - 1 - j]);
    }
    let traj = samples(&model, &mut s, "ars443", 0.05, 300.0, 10.0).unwrap();
    let (mut worst_c, mut worst_u) = (0.0f64, 0.0f64);
    for st in &traj {
        for j in 0..n / 2 {
            let jm = n - 1 - j;
            worst_c = worst_c.max((st.c[j] - st.c[jm]).abs());
            // u is odd about the centre: u_j = -u_{N-1-j}.
            worst_u = worst_u.max((st.u_um[j] + st.u_um[jm]).abs());
        }
    }
    let last = traj.last().unwrap();
    let dev: Vec<f64> = last.c.iter().map(|c| c - 1.0).collect();
    let (cdev, umax) = (max_abs(&dev), max_abs(&last.u_um));
    println!(
        "300 s, Pe 6: max |c_j - c_(N-1-j)| = {worst_c:.2e}, max |u_j + u_(N-1-j)| = {worst_u:.2e} µm \
         (final max|c - c0| = {cdev:.3}, max|u| = {umax:.3} µm)"
    );
    // The symmetric oscillation has grown to a nonlinear amplitude...
    assert!(cdev > 0.1 && umax > 0.1, "state stayed near the HSS");
    // ...while the antisymmetric part, seeded only by round-off (eps ~ 1e-16
    // per step) and amplified by the unstable antisymmetric mode (growth
    // 0.0127 1/s, e^3.8 ≈ 45 over 300 s), stays at round-off level.
    assert!(worst_c <= 1e-10, "{worst_c:e}");
    assert!(worst_u <= 1e-10 * umax.max(1.0), "{worst_u:e}");
}

#[test]
fn absurd_step_reports_a_blow_up_with_its_time() {
    let model = model(32, 12.0, 1e-5);
    let mut s = Perturbation::default().state(&model);
    let cfg = RunConfig::new("ars443", 50.0, 50_000.0, 50.0);
    let mut last_ok = f64::NAN;
    let result = run(&model, &mut s, &cfg, |_, st| {
        // Every state handed to the observer must be usable.
        assert!(st.u_um.iter().chain(&st.c).all(|v| v.is_finite()));
        assert!(st.c.iter().all(|&c| c > -1.0));
        last_ok = st.t_s;
        Ok(())
    });
    let err = result.expect_err("dt = 50 s must blow up, not return garbage");
    let msg = err.to_string();
    println!("dt = 50 s at Pe 12: {msg} (last sample delivered at t = {last_ok} s)");
    match &err {
        Error::BlowUp { t_s, .. } => {
            assert!(
                t_s.is_finite() && *t_s > 0.0 && *t_s <= cfg.t_end_s,
                "t = {t_s}"
            );
            assert!(
                *t_s >= last_ok,
                "blow-up at {t_s} before the last good sample {last_ok}"
            );
            assert!(msg.contains(&format!("t = {t_s} s")), "{msg}");
        }
        other => panic!("expected a blow-up, got {other:?}"),
    }
}
