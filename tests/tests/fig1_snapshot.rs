//! Fig. 1's key numbers against `tests/expected/fig1.toml`, each within a
//! tolerance from its own error estimate (the file states each basis), and
//! the two identities of the run as bounds from a round-off analysis. Runs
//! the committed scene `figures/scenes/fig1.toml` (about 3 s).

use figures::figs::common::load_scene;
use figures::figs::fig1;
use porodrop_tests::{assert_numbers, regulator_drift_bound, round_off_units_per_step};
use solver::record::simulate;

#[test]
fn fig1_key_numbers() {
    let scene = load_scene(fig1::ID).unwrap();
    let rec = simulate(&scene).unwrap();
    let k = fig1::key_numbers(&rec).unwrap();
    // No net motion: <U> is a Clenshaw–Curtis sum of N terms of size |U|,
    // zero in exact arithmetic, so |<U>| <= N ε max|U| (recursive summation).
    let n = scene.params.n;
    let u_max = rec
        .series
        .iter()
        .map(|o| o.boundary_velocity_um_s.abs())
        .fold(0.0, f64::max);
    let com_bound = n as f64 * f64::EPSILON * u_max;
    assert!(
        k["com_speed_max_um_s"] <= com_bound,
        "|<U>| = {:e} > N eps max|U(0,t)| = {com_bound:e}",
        k["com_speed_max_um_s"]
    );
    // Regulator: worst-case linear accumulation of the per-step round-off
    // of the scene's scheme (porodrop_tests::round_off_units_per_step), with
    // max|c| / c0 from the run itself.
    let c_ratio = rec
        .series
        .iter()
        .flat_map(|o| [o.c_left, o.c_centre, o.c_right])
        .chain(rec.fields.iter().flat_map(|f| f.c.iter().copied()))
        .fold(0.0f64, |a, c| a.max(c.abs()))
        / scene.params.c0;
    let bound = regulator_drift_bound(&scene.run.scheme, n, rec.stats.steps, c_ratio);
    println!(
        "{} N {n}, {} steps: regulator drift {:.2e}, bound {bound:.2e} ({} eps per step × max|c|/c0 {c_ratio:.2}); \
         |<U>| {:.2e}, bound {com_bound:.2e}",
        scene.run.scheme,
        rec.stats.steps,
        k["regulator_drift_rel"],
        round_off_units_per_step(&scene.run.scheme, n),
        k["com_speed_max_um_s"],
    );
    assert!(
        k["regulator_drift_rel"] <= bound,
        "regulator drift {:e} > worst-case round-off {bound:e}",
        k["regulator_drift_rel"]
    );
    let checked = assert_numbers("fig1", &k);
    assert!(checked >= 6, "{checked}");
}
