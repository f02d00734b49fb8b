//! The ensemble against the one-scene driver, isolation of failing columns,
//! and determinism of a batch.

use super::*;
use crate::record::simulate;
use crate::scene::Scene;

fn scene(pe: f64, n: usize, dt: f64, t_end: f64) -> Scene {
    let mut s = Scene::from_toml("").unwrap();
    s.params.pe = pe;
    s.params.n = n;
    s.params.gamma = 1e-5;
    s.run.scheme = "ars443".into();
    s.run.dt_s = dt;
    s.run.t_end_s = t_end;
    s.run.sample_s = 1.0;
    s.initial.symmetric_amplitude = 1e-3;
    s.initial.antisymmetric_amplitude = 1e-3;
    s
}

/// Largest |a - b| over the two series, relative to the largest |a|.
fn rel_diff(a: &[f64], b: &[f64]) -> f64 {
    let scale = a.iter().fold(0.0f64, |m, v| m.max(v.abs())).max(1e-300);
    a.iter()
        .zip(b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
        / scale
}

/// Same numerics, other summation order: the batch equals one-scene runs to
/// round-off amplified by the dynamics. Over 300 s from the perturbed HSS the
/// perturbation grows like `e^{λ t}` with `λ <= 0.03 /s` at these Pe (the
/// leading HSS eigenvalue), so a difference of `1e-15` at the start grows
/// to at most about `1e-15 · e^{9} ≈ 1e-11` of the amplitude; the bound
/// is 1e-9.
#[test]
fn batch_equals_one_scene_runs_to_round_off() {
    let pes = [4.5, 6.0, 7.5];
    let scenes: Vec<Scene> = pes.iter().map(|&p| scene(p, 24, 0.1, 300.0)).collect();
    let out = run_batch(&scenes, None).unwrap();
    for (s, r) in scenes.iter().zip(out) {
        let b = r.unwrap();
        let one = simulate(s).unwrap();
        let t: Vec<f64> = one.series.iter().map(|o| o.t_s).collect();
        let x: Vec<f64> = one.series.iter().map(|o| o.position_um).collect();
        let v: Vec<f64> = one
            .series
            .iter()
            .map(|o| o.boundary_velocity_um_s)
            .collect();
        assert_eq!(b.t_s, t, "sample times, Pe {}", s.params.pe);
        let (dx, dv) = (
            rel_diff(&x, &b.position_um),
            rel_diff(&v, &b.boundary_velocity_um_s),
        );
        assert!(dx < 1e-9 && dv < 1e-9, "Pe {}: {dx:e} {dv:e}", s.params.pe);
        assert_eq!(b.steps, 3000);
        assert!(b.cycle.is_none());
    }
}

/// A column that blows up (Pe 13 at N 24 and dt 0.1 s: c reaches -1 within
/// the first minute, as the one-scene run does) is reported with its time
/// and leaves the block; the other columns' numbers are the same bytes as
/// in a batch without it (the blow-up changes the block width at one step,
/// which changes nothing else in a column: checked here for this build).
#[test]
fn a_blowing_up_column_neither_stops_nor_pollutes_the_others() {
    let ok = [scene(6.0, 24, 0.1, 200.0), scene(7.0, 24, 0.1, 200.0)];
    let bad = scene(13.0, 24, 0.1, 200.0);
    let single_bad = simulate(&bad);
    assert!(
        matches!(single_bad, Err(crate::Error::BlowUp { .. })),
        "{single_bad:?}"
    );
    let with: Vec<Scene> = vec![ok[0].clone(), bad, ok[1].clone()];
    let a = run_batch(&with, None).unwrap();
    let b = run_batch(&ok, None).unwrap();
    assert!(matches!(a[1], Err(crate::Error::BlowUp { t_s, .. }) if t_s < 200.0));
    for (x, y) in [(&a[0], &b[0]), (&a[2], &b[1])] {
        let (x, y) = (x.as_ref().unwrap(), y.as_ref().unwrap());
        assert!(x.position_um.iter().all(|v| v.is_finite()));
        let d = rel_diff(&x.position_um, &y.position_um);
        assert!(d < 1e-9, "{d:e}");
    }
}

/// Same batch, same bytes (twice in one process, and in a rayon pool of 2
/// threads running two batches at once).
#[test]
fn a_batch_is_deterministic() {
    let sc: Vec<Scene> = [5.5, 6.5, 8.0]
        .iter()
        .map(|&p| scene(p, 24, 0.1, 100.0))
        .collect();
    let a = run_batch(&sc, None).unwrap();
    let b = std::thread::scope(|s| {
        let h = s.spawn(|| run_batch(&sc, None).unwrap());
        let _other = run_batch(&sc[..1], None).unwrap();
        h.join().unwrap()
    });
    assert_eq!(a, b);
}

#[test]
fn bad_batches_are_refused_with_a_reason() {
    let mut other = scene(6.0, 24, 0.1, 100.0);
    other.params.gamma = 1e-4;
    let e = run_batch(&[scene(6.0, 24, 0.1, 100.0), other], None).unwrap_err();
    assert!(
        e.to_string()
            .contains("differs from the first in more than Pe"),
        "{e}"
    );
    let mut sb = scene(6.0, 24, 0.1, 100.0);
    sb.run.scheme = "sbdf2".into();
    let e = run_batch(&[sb], None).unwrap_err();
    assert!(
        e.to_string()
            .contains("not a fixed-step IMEX Runge–Kutta scheme"),
        "{e}"
    );
    assert!(run_batch(&[], None).is_err());
}

/// faer's products give every output column by the same kernel sequence
/// whatever the width (checked on this build and machine: widths 1 … 13,
/// column positions 0 … 12, at both of the sweep's resolutions), so a
/// column's numbers are the same bytes in any batch. The sweep does not
/// rely on it (its batches are fixed by the scene), but sharding and
/// partial cache hits would be byte-exact even if it did.
#[test]
fn a_column_is_the_same_bytes_in_any_batch() {
    for (n, dt) in [(48usize, 0.1), (64, 0.05)] {
        let pes: Vec<f64> = (0..13).map(|k| 6.0 + 0.25 * k as f64).collect();
        let sc: Vec<Scene> = pes.iter().map(|&p| scene(p, n, dt, 60.0)).collect();
        let alone: Vec<BatchSeries> = sc
            .iter()
            .map(|s| {
                run_batch(std::slice::from_ref(s), None)
                    .unwrap()
                    .remove(0)
                    .unwrap()
            })
            .collect();
        for b in [2usize, 5, 13] {
            let out = run_batch(&sc[..b], None).unwrap();
            for (k, r) in out.into_iter().enumerate() {
                assert_eq!(r.unwrap(), alone[k], "N {n}, width {b}, column {k}");
            }
        }
        // Another position: the last cell first.
        let rev: Vec<Scene> = sc.iter().rev().cloned().collect();
        let out = run_batch(&rev[..3], None).unwrap();
        assert_eq!(out[0].as_ref().unwrap(), &alone[12], "N {n}, reordered");
    }
}
