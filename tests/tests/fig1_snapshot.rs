//! Fig. 1's key numbers as an insta snapshot, rounded to what they mean
//! physically (periods to 0.1 s, lengths to 0.1 µm, speeds to 0.01 µm/s,
//! the transition to 10 s), so a real numerical drift fails and round-off
//! does not. Runs the committed scene `figures/scenes/fig1.toml` (about 3 s).

use figures::figs::common::load_scene;
use figures::figs::fig1;
use solver::record::simulate;

#[test]
fn fig1_key_numbers() {
    let scene = load_scene(fig1::ID).unwrap();
    let rec = simulate(&scene).unwrap();
    let k = fig1::key_numbers(&rec).unwrap();
    // Identities first: these are not rounded, they are bounds.
    assert!(
        k["com_speed_max_um_s"] < 1e-12,
        "{}",
        k["com_speed_max_um_s"]
    );
    // The standard (1e-10); sbdf4 (the scene's scheme) drifts
    // 1.1e-11 over the 5000 s, ars443 1e-12: SBDF's history combination
    // (sum |alpha_j| ~ 10) adds more round-off per step.
    assert!(
        k["regulator_drift_rel"] < 1e-10,
        "{}",
        k["regulator_drift_rel"]
    );
    let text = format!(
        "symmetric_period_s: {:.1}\nantisymmetric_period_s: {:.1}\nposition_amplitude_um: {:.1}\n\
         position_peak_to_peak_um: {:.1}\nmax_speed_um_s: {:.2}\ntransition_time_s: {:.0}\n\
         com_speed_max_um_s: < 1e-12\nregulator_drift_rel: < 1e-10\n",
        k["symmetric_period_s"],
        k["antisymmetric_period_s"],
        k["position_amplitude_um"],
        k["position_peak_to_peak_um"],
        k["max_speed_um_s"],
        (k["transition_time_s"] / 10.0).round() * 10.0,
    );
    insta::assert_snapshot!("fig1_key_numbers", text);
}
