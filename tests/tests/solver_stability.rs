//! Linear stability of the HSS against simulation: growth rate and period of
//! the leading mode of each symmetry class, measured on runs started a tiny
//! distance from the HSS.

use porodrop_tests::{growth_and_period, model, samples, window};
use solver::initial::Perturbation;
use solver::stability::{leading, modes, Mode, Symmetry};
use solver::{Model, State};

const PE: f64 = 6.0;
const GAMMA: f64 = 1e-5;
const N: usize = 32;
const SAMPLE: f64 = 0.5;

fn predicted(model: &Model, symmetry: Symmetry) -> Mode {
    let ms = modes(model).unwrap();
    let m = leading(&ms, symmetry).unwrap().clone();
    assert!(
        m.growth_rate_1_s > 0.0,
        "{symmetry:?} is not unstable at Pe = {PE}"
    );
    assert!(
        m.angular_frequency_rad_s > 0.0,
        "{symmetry:?} is not oscillatory"
    );
    m
}

fn compare(what: &str, mode: &Mode, measured: (f64, f64)) {
    let (sigma, period) = measured;
    let e_sigma = (sigma - mode.growth_rate_1_s) / mode.growth_rate_1_s;
    let e_period = (period - mode.period_s) / mode.period_s;
    println!(
        "{what}: growth rate measured {sigma:.6} 1/s vs predicted {:.6} 1/s (rel. {e_sigma:+.2e}); \
         period measured {period:.4} s vs predicted {:.4} s (rel. {e_period:+.2e})",
        mode.growth_rate_1_s,
        mode.period_s
    );
    assert!(
        e_sigma.abs() < 0.05,
        "{what}: growth rate off by {e_sigma:+e}"
    );
    assert!(e_period.abs() < 0.02, "{what}: period off by {e_period:+e}");
}

fn trajectory(model: &Model, p: Perturbation, t_end: f64) -> Vec<State> {
    let mut s = p.state(model);
    samples(model, &mut s, "ars443", 0.05, t_end, SAMPLE).unwrap()
}

#[test]
fn symmetric_mode_growth_and_period_match_linear_stability() {
    let model = model(N, PE, GAMMA);
    let mode = predicted(&model, Symmetry::Symmetric);
    let traj = trajectory(
        &model,
        Perturbation {
            symmetric_amplitude: 1e-7,
            antisymmetric_amplitude: 0.0,
            seed: 1,
        },
        150.0,
    );
    let c0 = model.params.c0;
    let l = model.params.length_um;
    let t: Vec<f64> = traj.iter().map(|s| s.t_s).collect();
    let y: Vec<f64> = traj
        .iter()
        .map(|s| model.grid.interpolate(&s.c, 0.5 * l) - c0)
        .collect();
    // Skip the first 40 s: the next symmetric mode decays at 0.2 1/s
    // (factor e^-8 by then), so the leading mode is alone afterwards.
    let (tw, yw) = window(&t, &y, 40.0, 150.0);
    let measured = growth_and_period(&tw, &yw).expect("an oscillation");
    compare("symmetric, c(L/2) - c0", &mode, measured);
    // Still linear: the amplitude stayed tiny.
    let amp = yw.iter().map(|v| v.abs()).fold(0.0, f64::max);
    assert!(amp < 1e-5, "{amp}");
}

#[test]
fn antisymmetric_mode_growth_and_period_match_linear_stability() {
    let model = model(N, PE, GAMMA);
    let mode = predicted(&model, Symmetry::Antisymmetric);
    // The antisymmetric period is ~100 s: run 500 s for several cycles.
    let traj = trajectory(
        &model,
        Perturbation {
            symmetric_amplitude: 0.0,
            antisymmetric_amplitude: 1e-7,
            seed: 1,
        },
        500.0,
    );
    // Position u(0, t) carries a constant offset (the projection of the
    // initial state on the rigid-shift zero mode); its sample-to-sample
    // difference removes it exactly and is again `A e^{σt} cos(ωt + φ)`.
    let t: Vec<f64> = traj
        .windows(2)
        .map(|w| 0.5 * (w[0].t_s + w[1].t_s))
        .collect();
    let y: Vec<f64> = traj
        .windows(2)
        .map(|w| w[1].u_um[0] - w[0].u_um[0])
        .collect();
    // Skip 150 s: the next antisymmetric mode (σ ≈ -0.034 1/s) has fallen by
    // e^-7 relative to the leading one by then.
    let (tw, yw) = window(&t, &y, 150.0, 500.0);
    let measured = growth_and_period(&tw, &yw).expect("an oscillation");
    compare("antisymmetric, Δu(0)", &mode, measured);
    let x0: Vec<f64> = traj.iter().map(|s| s.u_um[0].abs()).collect();
    let amp = x0.iter().cloned().fold(0.0, f64::max);
    assert!(amp > 0.0 && amp < 1e-3, "position amplitude {amp} µm");
}
