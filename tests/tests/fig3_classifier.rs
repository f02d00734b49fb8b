//! The Fourier-mode classifier `solver::spectrum::excited_modes` on
//! synthetic signals whose spectra are known, with the default (a-priori)
//! criteria: 10 000 s sampled every 1 s, transient cut at 5 000 s, as in
//! the Fig. 3 sweep.

use solver::spectrum::{excited_modes, excited_modes_after, Criteria, Motion};
use std::f64::consts::PI;

const SAMPLE_S: f64 = 1.0;

fn times() -> Vec<f64> {
    (0..=10_000).map(|k| k as f64 * SAMPLE_S).collect()
}

/// `K` of `f(t)` over `t >= 5000 s`.
fn k_of(mut f: impl FnMut(f64) -> f64) -> usize {
    let t = times();
    let y: Vec<f64> = t.iter().map(|&s| f(s)).collect();
    excited_modes_after(&t, &y, 5000.0, &Criteria::default())
        .unwrap()
        .k
}

#[test]
fn pure_tone_is_one_mode_with_its_period() {
    // 98 s: not on a bin centre (5001 samples), so leakage is exercised.
    let t = times();
    let y: Vec<f64> = t
        .iter()
        .map(|&s| 40.0 * (2.0 * PI * s / 98.0).sin())
        .collect();
    let m = excited_modes_after(&t, &y, 5000.0, &Criteria::default()).unwrap();
    assert_eq!(m.k, 1, "{:?}", m.peaks);
    assert_eq!(m.motion(), Motion::Regular);
    let p = m.dominant_period_s.unwrap();
    assert!((p - 98.0).abs() < 0.1, "period {p}");
    // Sampled every 1 s, the extrema miss the peak by up to 40 (1 - cos(π/98)) ≈ 0.02 µm.
    assert!((m.amplitude_um - 40.0).abs() < 0.05, "{}", m.amplitude_um);
}

#[test]
fn tone_with_two_harmonics_is_three_modes() {
    let k = k_of(|s| {
        let w = 2.0 * PI * s / 94.0;
        30.0 * w.sin() + 6.0 * (2.0 * w + 0.3).sin() + 2.0 * (3.0 * w + 1.0).sin()
    });
    assert_eq!(k, 3);
}

#[test]
fn two_incommensurate_tones_are_two_modes() {
    let k = k_of(|s| {
        20.0 * (2.0 * PI * s / 98.0).sin() + 8.0 * (2.0 * PI * s / (98.0 / 2f64.sqrt())).sin()
    });
    assert_eq!(k, 2);
}

#[test]
fn broadband_noise_is_irregular() {
    // SplitMix64 white noise plus a weak tone: broadband, K >= 5.
    let mut st = 7u64;
    let k =
        k_of(|s| 5.0 * solver::initial::uniform_pm1(&mut st) + 1.0 * (2.0 * PI * s / 50.0).sin());
    assert!(k >= 5, "K = {k}");
    assert_eq!(Motion::of_k(k), Motion::Irregular);
}

#[test]
fn chaotic_map_is_irregular() {
    // Logistic map at r = 3.9 (broadband, deterministic), 10 µm scale.
    let mut x = 0.3;
    let k = k_of(|_| {
        x = 3.9 * x * (1.0 - x);
        10.0 * x
    });
    assert!(k >= 5, "K = {k}");
}

#[test]
fn decaying_transient_is_at_rest_after_the_cut() {
    // 40 µm decaying with a 200 s time constant: ~1e-9 µm at 5000 s.
    let t = times();
    let y: Vec<f64> = t
        .iter()
        .map(|&s| 40.0 * (-s / 200.0).exp() * (2.0 * PI * s / 98.0).sin())
        .collect();
    let whole = excited_modes(&y, SAMPLE_S, &Criteria::default()).unwrap();
    assert!(whole.moving && whole.k >= 1, "the whole signal moves");
    let after = excited_modes_after(&t, &y, 5000.0, &Criteria::default()).unwrap();
    assert_eq!(after.k, 0);
    assert!(!after.moving);
    assert_eq!(after.motion(), Motion::Rest);
    assert!(after.dominant_period_s.is_none());
}

#[test]
fn constant_is_zero_modes() {
    assert_eq!(k_of(|_| 3.0), 0);
    assert_eq!(k_of(|_| 0.0), 0);
}

#[test]
fn the_rest_threshold_is_absolute() {
    // A tone of amplitude 5e-4 µm is at rest; 5e-3 µm moves.
    assert_eq!(k_of(|s| 5e-4 * (2.0 * PI * s / 98.0).sin()), 0);
    assert_eq!(k_of(|s| 5e-3 * (2.0 * PI * s / 98.0).sin()), 1);
}

#[test]
fn unresolved_tones_merge_and_bad_input_is_refused() {
    // Two tones one bin apart (window 5001 s: 1 bin = 2e-4 Hz) are one mode.
    let f0 = 0.01;
    let k = k_of(|s| (2.0 * PI * f0 * s).sin() + (2.0 * PI * (f0 + 1.0 / 5001.0) * s).sin());
    assert_eq!(k, 1);
    assert!(excited_modes(&[1.0; 4], 1.0, &Criteria::default()).is_err());
    let t = [0.0, 1.0, 2.5, 3.0];
    assert!(excited_modes_after(&t, &[0.0; 4], 0.0, &Criteria::default()).is_err());
}
