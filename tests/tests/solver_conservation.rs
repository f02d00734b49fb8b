//! Conservation along nonlinear runs: no net motion (`∫ U dx = 0`) and the
//! total regulator `∫ c dx`.

use porodrop_tests::{integrate, max_abs, model, samples};
use solver::initial::Perturbation;

#[test]
fn centre_of_mass_never_moves() {
    let n = 32;
    let model = model(n, 8.0, 1e-5);
    let mut s = Perturbation {
        symmetric_amplitude: 0.05,
        antisymmetric_amplitude: 0.02,
        seed: 1,
    }
    .state(&model);
    let traj = samples(&model, &mut s, "ars443", 0.05, 200.0, 1.0).unwrap();
    assert_eq!(traj.len(), 201);
    let g = &model.grid;
    let (mut worst, mut umax_seen) = (0.0f64, 0.0f64);
    for st in &traj[1..] {
        let mech = model.mechanics(st).unwrap();
        let gel = &mech.gel_velocity_um_s;
        let umax = max_abs(gel);
        umax_seen = umax_seen.max(umax);
        let rel = g.integrate(gel).abs() / (umax * g.length_um);
        worst = worst.max(rel);
        // A Clenshaw–Curtis sum of N terms of size ≤ max|U| q_j: round-off
        // ≤ N eps relative to max|U| L, with a margin of N for the
        // mechanics' own round-off (eps N² = 2.3e-13 at N = 32).
        let tol = f64::EPSILON * (n * n) as f64;
        assert!(rel < tol, "t = {}: ∫U/(max|U| L) = {rel:e}", st.t_s);
    }
    println!(
        "max over samples of |∫U dx| / (max|U| L) = {worst:.2e}; max|U| = {umax_seen:.3e} µm/s"
    );
    // The gel does move (the identity is not satisfied by U = 0).
    assert!(umax_seen > 1e-2, "max|U| = {umax_seen}");
}

#[test]
fn total_regulator_is_conserved_by_the_reduced_model() {
    let model = model(48, 6.0, 1e-5);
    let mut s = Perturbation {
        symmetric_amplitude: 0.05,
        ..Perturbation::default()
    }
    .state(&model);
    let traj = samples(&model, &mut s, "ars443", 0.05, 1000.0, 10.0).unwrap();
    let m0 = model.total_regulator(&traj[0].c);
    let drift = traj
        .iter()
        .map(|st| ((model.total_regulator(&st.c) - m0) / m0).abs())
        .fold(0.0, f64::max);
    let last = traj.last().unwrap();
    let spread = last.c.iter().cloned().fold(f64::NEG_INFINITY, f64::max)
        - last.c.iter().cloned().fold(f64::INFINITY, f64::min);
    println!(
        "reduced model, ars443 dt 0.05, 1000 s (20000 steps): max relative drift of ∫c dx = {drift:.2e}; \
         final max c - min c = {spread:.3}"
    );
    // Far from uniform: the test is about a nonlinear state.
    assert!(spread > 0.1, "state stayed near uniform: {spread}");
    assert!(drift <= 1e-12, "relative drift {drift:e}");
}

#[test]
fn paper_scheme_regulator_drift_is_reported() {
    // The paper's scheme imposes c' = 0 by replacing the boundary rows of the
    // advection–diffusion solve: not exactly conservative. Report its drift
    // from a strongly non-uniform state (the reduced model's state at 600 s).
    let model = model(48, 6.0, 1e-5);
    let mut start = Perturbation {
        symmetric_amplitude: 0.05,
        ..Perturbation::default()
    }
    .state(&model);
    integrate(&model, &mut start, "ars443", 0.05, 600.0).unwrap();
    let spread = max_abs(&start.c.iter().map(|c| c - 1.0).collect::<Vec<_>>());
    let m0 = model.total_regulator(&start.c);
    let mut s = start.clone();
    integrate(&model, &mut s, "paper", 0.01, 650.0).unwrap();
    let drift_paper = (model.total_regulator(&s.c) - m0) / m0;
    let mut r = start.clone();
    integrate(&model, &mut r, "ars443", 0.05, 650.0).unwrap();
    let drift_reduced = (model.total_regulator(&r.c) - m0) / m0;
    println!(
        "N = 48, 50 s from a state with max|c - c0| = {spread:.3}: relative drift of ∫c dx: \
         paper scheme (dt 0.01) {drift_paper:.2e}, reduced ars443 (dt 0.05) {drift_reduced:.2e}"
    );
    assert!(spread > 0.1, "state near uniform: {spread}");
    // Only sanity for the paper scheme: it stays a sensible approximation.
    assert!(drift_paper.abs() < 1e-2, "{drift_paper:e}");
    // The reduced model over the same window: round-off (2500 steps).
    assert!(drift_reduced.abs() < 1e-13, "{drift_reduced:e}");
}
