//! Near its Hopf point the symmetric branch (γ 1e-5 kg/s) starts at the
//! linear onset period and its amplitude grows like `(Pe − Pe_cr)^½`.
//!
//! Error estimate: a supercritical Hopf branch has `A² = a Δ (1 + β Δ)` and
//! `T = T_H + τ Δ + O(Δ²)` with `Δ = Pe − Pe_cr`. Between the second and the
//! last of the first points (`Δ ≲ 3e-4`) the local exponent
//! `d ln A / d ln Δ = ½ + O(βΔ)` (measured `|β| ≈ 20`: `≲ 6e-3`), bound
//! 0.02. The period extrapolated linearly to `Δ = 0` from two points differs
//! from `T_H` by `O(Δ²)` and by the map's truncation error (ars443 at
//! 0.05 s: 2e-5 s on the period, 8e-7 relative); bound 1e-5 relative.

use solver::orbit::continuation::{continue_branch, ContinuationOptions};
use solver::orbit::Branch;
use solver::Params;

#[test]
fn symmetric_branch_leaves_its_hopf_point_with_the_onset_period_and_square_root_amplitude() {
    let base = Params {
        gamma: 1e-5,
        n: 32,
        ..Params::default()
    };
    let opts = ContinuationOptions {
        max_points: 6,
        ..ContinuationOptions::default()
    };
    let run = continue_branch(&base, Branch::Symmetric, 0.0, 40.0, &opts).unwrap();
    let p = &run.points;
    assert!(p.len() >= 5, "{} points: {}", p.len(), run.stop);
    let d: Vec<f64> = p.iter().map(|x| x.pe - run.pe_hopf).collect();
    let a: Vec<f64> = p.iter().map(|x| x.orbit.c_amplitude).collect();
    let t: Vec<f64> = p.iter().map(|x| x.orbit.period_s).collect();
    for x in p {
        assert!(x.orbit.floquet.trivial_distance < 1e-6);
    }
    let (i, j) = (1, p.len() - 1);
    assert!(d[i] > 0.0 && d[j] > d[i], "Δ = {d:?}");
    let slope = (a[j] / a[i]).ln() / (d[j] / d[i]).ln();
    assert!(
        (slope - 0.5).abs() < 0.02,
        "amplitude exponent {slope}; Δ {d:?}, A {a:?}"
    );
    let t0 = t[i] - d[i] * (t[j] - t[i]) / (d[j] - d[i]);
    let rel = (t0 - run.hopf_period_s).abs() / run.hopf_period_s;
    assert!(
        rel < 1e-5,
        "extrapolated {t0} vs onset {} ({rel:e})",
        run.hopf_period_s
    );
}
