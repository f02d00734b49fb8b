//! The `attractors` target's pieces: the window stationarity test on
//! synthetic series (one that switches, two that do not), and the orbit
//! search on three cells of the γ = 1e-5 row at Fig. 3's resolution
//! (N 48, dt 0.1 s), whose verdicts the `bifurcation` target fixes
//! independently: there (N 32, dt 0.05 s) the symmetric orbit is stable for
//! 6.548703 < Pe < 7.39205 and the antisymmetric one over its whole computed
//! range 5.16–7.38, so Pe 6 and 6.5 must be `antisymmetric` and Pe 7 `both`.
//! The nearest boundary is 0.049 in Pe from Pe 6.5, where the symmetric
//! orbit's antisymmetric |μ| is 1.0157 (N 48): a margin of 1.6e-2 against a
//! discretisation effect on |μ| of ~4e-5 (third order in dt: ≤ 4e-6 from dt
//! 0.05 to 0.025, `orbit_floquet.rs`, so ≲ 8 · 4.6e-6 at dt 0.1) and of
//! ~1e-4 from N 32 to 48. The leading multipliers' error estimates (≤ 1e-6,
//! `mu_tol`) are far below that margin. The orbit test costs ~3 s (Newton–
//! Picard with leading multipliers, `figures/src/figs/attractors/orbits/`).

use figures::figs::attractors::orbits::{row_class, RowCell, Status};
use figures::figs::attractors::verdict::{verdict, Verdict};
use figures::figs::attractors::window::{stationarity, switch_time, Test};
use porodrop_tests::assert_numbers;
use solver::orbit::Branch;
use std::f64::consts::PI;

const TEST: Test = Test {
    sub_windows: 5,
    sigmas: 5.0,
    floor_amplitude_um: 1e-3,
    floor_speed_um_s: 1e-3,
};

/// `X(0, t)` and `U = dX/dt` sampled every second on `[0, 10000]` s.
fn series(x: impl Fn(f64) -> f64) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let t: Vec<f64> = (0..=10000).map(|k| k as f64).collect();
    let xs: Vec<f64> = t.iter().map(|&s| x(s)).collect();
    let h = 1e-3;
    let vs: Vec<f64> = t
        .iter()
        .map(|&s| (x(s + h) - x(s - h)) / (2.0 * h))
        .collect();
    (t, xs, vs)
}

#[test]
fn a_symmetric_to_antisymmetric_switch_at_6000_s_is_found_and_placed() {
    // Like γ = 0, Pe 6: 13 µm at the symmetric period 26.6 s, then 44 µm at
    // the antisymmetric period 98 s, switching over ~100 s around 6000 s.
    let x = |t: f64| {
        let s = 0.5 * (1.0 + ((t - 6000.0) / 50.0).tanh());
        (1.0 - s) * 13.0 * (2.0 * PI * t / 26.6).sin() + s * 44.0 * (2.0 * PI * t / 98.0).sin()
    };
    let (t, xs, vs) = series(x);
    let st = stationarity(&t, &xs, &vs, 5000.0, 10000.0, &TEST).unwrap();
    assert!(st.switching, "{st:?}");
    // The first sub-window [5000, 6000) holds the symmetric phase and the
    // first half of the blend (up to 13 + 44 / 2 µm), the last the saturated
    // 44 µm (sampled at 1 s: within max|U| Δt / 2 = 1.4 µm).
    assert!(st.amplitude_um[0] < 13.0 + 22.0, "{st:?}");
    assert!((st.amplitude_um[4] - 44.0).abs() < 1.5, "{st:?}");
    // The one switch time (window::switch_time, from the symmetric level
    // 13 µm, period 98 s): the sliding window (2 T = 196 s) reports its
    // centre, so the midpoint 28.5 µm is passed within one window length of
    // 6000 s.
    let ts = switch_time(&t, &xs, 13.0, 1000.0, 98.0, TEST.floor_amplitude_um).unwrap();
    assert!((ts - 6000.0).abs() <= 2.0 * 98.0, "{ts}");
    // A switch inside the window stays a switch.
    let mut st = st;
    st.switch_time_s = Some(ts);
    st.drifting_if_switched_before(5000.0);
    assert!(st.switching && !st.drifting, "{st:?}");
    // No switch without a factor-2 change of level.
    assert_eq!(switch_time(&t, &xs, 40.0, 1000.0, 98.0, 1e-3), None);
}

/// Like the irregular cell γ 3.16e-7, Pe 9: the run leaves the resting
/// level within the first 200 s, and its half-amplitude moves from 65 µm in
/// the window's first 1000 s to ~88 µm after. The statistics change beyond the fluctuation
/// level, but the switch time lies before the window: drifting, not
/// switching.
#[test]
fn a_window_drifting_after_an_early_switch_is_not_switching() {
    let x = |t: f64| {
        let on = 0.5 * (1.0 + ((t - 100.0) / 20.0).tanh());
        // 65 µm, then from 6000 s about 88 µm (±1.5 µm from period to period).
        let a = if t < 6000.0 {
            65.0
        } else {
            88.0 + 1.5 * (t / 737.0).sin()
        };
        on * a * (2.0 * PI * t / 60.0).sin()
    };
    let (t, xs, vs) = series(x);
    let mut st = stationarity(&t, &xs, &vs, 5000.0, 10000.0, &TEST).unwrap();
    assert!(
        st.switching,
        "the change is beyond the fluctuation level: {st:?}"
    );
    // From the symmetric orbit's level (~1e-10 µm at rest).
    st.switch_time_s = switch_time(&t, &xs, 1e-10, 1000.0, 60.0, TEST.floor_amplitude_um);
    let ts = st.switch_time_s.unwrap();
    assert!(ts < 300.0, "{ts}");
    st.drifting_if_switched_before(5000.0);
    assert!(st.drifting && !st.switching, "{st:?}");
}

#[test]
fn stationary_quasi_periodic_and_irregular_windows_are_not_switching() {
    // Quasi-periodic: two incommensurate periods.
    let q = |t: f64| {
        40.0 * (2.0 * PI * t / 98.0).sin() + 8.0 * (2.0 * PI * t / (98.0 * 2f64.sqrt())).sin()
    };
    let (t, xs, vs) = series(q);
    let st = stationarity(&t, &xs, &vs, 5000.0, 10000.0, &TEST).unwrap();
    assert!(!st.switching, "{st:?}");
    // Irregular: a new amplitude in [30, 50] µm every period (a fixed LCG),
    // stationary in distribution.
    let amps: Vec<f64> = {
        let mut s: u64 = 12345;
        (0..200)
            .map(|_| {
                s = s
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                30.0 + 20.0 * ((s >> 11) as f64 / (1u64 << 53) as f64)
            })
            .collect()
    };
    let irr = move |t: f64| {
        let k = (t / 60.0).floor() as usize;
        let f = t / 60.0 - k as f64;
        // Smooth blend between consecutive periods' amplitudes.
        let a = amps[k % 200] + (amps[(k + 1) % 200] - amps[k % 200]) * f * f * (3.0 - 2.0 * f);
        a * (2.0 * PI * t / 60.0).sin()
    };
    let (t, xs, vs) = series(irr);
    let st = stationarity(&t, &xs, &vs, 5000.0, 10000.0, &TEST).unwrap();
    assert!(!st.switching, "{st:?}");
    // At rest: round-off differences (1e-13 µm) are below the floor.
    let rest = |t: f64| 1e-13 * (t / 777.0).sin();
    let (t, xs, vs) = series(rest);
    let st = stationarity(&t, &xs, &vs, 5000.0, 10000.0, &TEST).unwrap();
    assert!(!st.switching, "{st:?}");
}

/// Cells of a row at Fig. 3's N 48 band (dt 0.1 s), HSS unstable.
fn row_at_n48(pes: &[f64]) -> Vec<RowCell> {
    pes.iter()
        .map(|&pe| RowCell {
            pe,
            n: 48,
            dt_s: 0.1,
            unstable: true,
            regular: false,
        })
        .collect()
}

/// About 3 s: each class's chain starts from a
/// simulated approach, then Newton–Picard with leading multipliers from the
/// neighbour.
#[test]
fn three_cells_at_gamma_1e_5_have_the_bifurcation_targets_verdicts() {
    let cells = row_at_n48(&[6.0, 6.5, 7.0]);
    // The committed scene's settings.
    let nw = figures::figs::attractors::Config::load().unwrap().orbit;
    let sym = row_class(1e-5, Branch::Symmetric, &cells, &nw);
    let anti = row_class(1e-5, Branch::Antisymmetric, &cells, &nw);
    for (k, want) in [
        Verdict::Antisymmetric,
        Verdict::Antisymmetric,
        Verdict::Both,
    ]
    .into_iter()
    .enumerate()
    {
        let (v, complete) = verdict(&sym[k], &anti[k]);
        assert!(complete, "Pe {}: {:?} {:?}", cells[k].pe, sym[k], anti[k]);
        assert_eq!(v, want, "Pe {}: {:?} {:?}", cells[k].pe, sym[k], anti[k]);
        for o in [&sym[k], &anti[k]] {
            assert!(o.residual.unwrap() <= nw.tol, "{o:?}");
        }
    }
    // The first cell starts its chain (a simulated approach, or the Hopf
    // continuation if that fails), the others come from their neighbours.
    for c in [&sym, &anti] {
        assert!(
            ["simulation", "hopf_continuation"].contains(&c[0].seed.as_str()),
            "{}",
            c[0].seed
        );
        for o in &c[1..] {
            assert!(
                ["extrapolated", "neighbour"].contains(&o.seed.as_str()),
                "{}",
                o.seed
            );
        }
    }
    // Pe 6: the symmetric orbit's antisymmetric exponent is Fig. 1's
    // transition exponent, the antisymmetric orbit Fig. 1's saturated motion
    // (references and tolerances in tests/expected/attractors.toml).
    let mut ours = std::collections::BTreeMap::new();
    let mut put = |k: &str, v: Option<f64>| {
        ours.insert(k.to_string(), v.unwrap_or(f64::NAN));
    };
    put(
        "pe6_symmetric_orbit_antisymmetric_exponent_1_s",
        sym[0].exponent_anti_1_s,
    );
    put("pe6_antisymmetric_orbit_period_s", anti[0].period_s);
    put(
        "pe6_antisymmetric_orbit_amplitude_um",
        anti[0].position_amplitude_um,
    );
    assert_eq!(assert_numbers("attractors", &ours), 3);
    assert_eq!(sym[1].status, Status::Unstable);
}

#[test]
fn rows_of_every_verdict_make_a_documented_table_and_a_figure() {
    use figures::figs::attractors::orbits::ClassOrbit;
    use figures::figs::attractors::{draw, table};
    use figures::figs::fig3::{CellResult, Class};
    let orbit = |status: Status| ClassOrbit {
        status,
        reason: String::new(),
        seed: "neighbour".into(),
        period_s: Some(30.0),
        mu_sym: Some(0.5),
        mu_anti: Some(1.2),
        exponent_sym_1_s: Some(-0.02),
        exponent_anti_1_s: Some(0.006),
        mean_speed_um_s: Some(1.5),
        position_amplitude_um: Some(40.0),
        c_amplitude: Some(0.3),
        residual: Some(1e-12),
        passes: Some(3),
        residual_floor: None,
        scaled_steps: Some(0),
        halvings: Some(1),
        unchecked_steps: Some(0),
        method: "leading".into(),
        mu_error: Some(1e-7),
        steps: None,
        x0: None,
        fold: (status == Status::BeyondFold).then_some((8.98, 8.5)),
    };
    let statuses = [
        (Status::NotComputed, Status::NotComputed),
        (Status::Stable, Status::Unstable),
        (Status::Unstable, Status::Stable),
        (Status::Stable, Status::Stable),
        (Status::Unstable, Status::NoBranch),
        (Status::Unstable, Status::NoConvergence),
        (Status::Unstable, Status::BeyondFold),
    ];
    let rows: Vec<table::Row> = statuses
        .iter()
        .enumerate()
        .map(|(k, (s, a))| {
            let (sym, anti) = (orbit(*s), orbit(*a));
            let (v, complete) = verdict(&sym, &anti);
            table::Row {
                cell: CellResult {
                    gamma_kg_s: if k < 3 { 1e-5 } else { 1e-4 },
                    pe: 6.0 + 0.5 * (k % 3) as f64,
                    beyond_paper: false,
                    class: if k == 0 { Class::Hss } else { Class::Regular },
                    k_modes: Some(1),
                    mean_speed_um_s: Some(1.0),
                    amplitude_um: Some(40.0),
                    dominant_period_s: Some(98.0),
                    transient_cut_s: Some(5000.0),
                    hss_growth_rate_1_s: 0.01,
                    n: 48,
                    dt_s: 0.1,
                    cache_key: None,
                },
                verdict: v,
                complete,
                sym,
                anti,
                window: None,
            }
        })
        .collect();
    let got: Vec<Verdict> = rows.iter().map(|r| r.verdict).collect();
    assert_eq!(
        got,
        [
            Verdict::Hss,
            Verdict::Symmetric,
            Verdict::Antisymmetric,
            Verdict::Both,
            Verdict::Neither,
            Verdict::NotFound,
            Verdict::Neither
        ]
    );
    // The cell beyond a fold is settled (complete) and listed with its fold.
    assert!(rows[6].complete && !rows[5].complete);
    let folds = table::folds(&rows);
    assert_eq!(folds.as_array().map(|a| a.len()), Some(1));
    assert_eq!(folds[0]["fold_pe"], 8.98);
    assert_eq!(folds[0]["cells_beyond"][0]["pe"], rows[6].cell.pe);
    let df = table::frame(&rows).unwrap();
    assert_eq!(df.height(), rows.len());
    let readme = std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../data/README.md"),
    )
    .unwrap();
    for name in df.get_column_names() {
        assert!(
            readme.contains(&format!("- `{name}` —")),
            "column {name} not documented in data/README.md"
        );
    }
    let ct = table::cross_table(&rows);
    assert_eq!(ct["both"]["regular"], 1);
    assert_eq!(ct["hss"]["HSS"], 1);
    let dir = tempfile::tempdir().unwrap();
    let stem = dir.path().join("attractors");
    draw::plot(&rows, &stem).unwrap();
    for ext in ["png", "svg"] {
        let n = std::fs::metadata(stem.with_extension(ext)).unwrap().len();
        assert!(n > 1000, "{ext}: {n} bytes");
    }
}

/// The antisymmetric branch at γ 0 (N 48, dt 0.1 s, the Fig. 3 cells'
/// resolution) ends at a fold between Pe 8.5 and 9: Newton–Picard follows
/// it to Pe 8.5 and fails at Pe 9, where the row's cell is `beyond_fold`.
/// What makes it a fold (a saddle-node of periodic orbits), checked on the
/// continuation itself: the branch turns back in Pe (points on both sides
/// of the turn at nearly the same Pe, different orbits), and across the
/// turn exactly one real multiplier passes +1 (the orbit after it has one
/// more unstable multiplier than the last one before it, and the
/// nearest-to-1 multiplier there is real and positive). Where the fold
/// lies, against a finer continuation with the vertices' error estimates.
#[test]
fn the_antisymmetric_branch_at_gamma_0_ends_at_a_fold_below_pe_9() {
    use solver::orbit::continuation::{continue_from, ContinuationOptions, Known};
    use solver::orbit::shooting::ShootingOptions;
    // The row from its first cell above the Hopf point (the chain starts
    // there by a simulated approach).
    let cells = row_at_n48(&[5.5, 6.0, 6.5, 7.0, 7.5, 8.0, 8.5, 9.0]);
    let nw = figures::figs::attractors::Config::load().unwrap().orbit;
    let anti = row_class(0.0, Branch::Antisymmetric, &cells, &nw);
    for o in &anti[5..7] {
        assert_eq!(o.status, Status::Stable, "{:?}", o.reason);
    }
    assert_eq!(anti[7].status, Status::BeyondFold, "{}", anti[7].reason);
    let (fold_pe, from) = anti[7].fold.unwrap();
    assert!(fold_pe > 8.5 && fold_pe < 9.0, "fold at {fold_pe}");
    assert_eq!(from, 8.5);
    // The continuation the verdict rests on, re-run and read.
    let known = |o: &figures::figs::attractors::orbits::ClassOrbit, pe: f64| {
        (pe, o.x0.clone().unwrap(), o.period_s.unwrap())
    };
    let (a, b) = (known(&anti[5], 8.0), known(&anti[6], 8.5));
    let opts = ContinuationOptions {
        shooting: ShootingOptions {
            max_iterations: 20,
            ..nw.shooting(0.1)
        },
        ds0: 0.0,
        ds_max: f64::INFINITY,
        ds_min: 1e-3,
        max_points: 40,
        growth: 1.5,
    };
    let base = solver::Params {
        gamma: 0.0,
        pe: 8.5,
        n: 48,
        ..solver::Params::default()
    };
    let run = continue_from(
        &base,
        Branch::Antisymmetric,
        Known {
            pe: a.0,
            x0: &a.1,
            period_s: a.2,
        },
        Known {
            pe: b.0,
            x0: &b.1,
            period_s: b.2,
        },
        8.0,
        9.0,
        &opts,
        true,
    )
    .unwrap();
    assert_eq!(run.folds.len(), 1, "{}", run.stop);
    assert!((run.folds[0].pe - fold_pe).abs() < 1e-12);
    // The last three points: rising, the extreme (at the turn, on either
    // side of the fold), falling.
    let pts = &run.points;
    let k = pts.len();
    assert!(k >= 4, "{}", run.stop);
    let (before, top, after) = (&pts[k - 3], &pts[k - 2], &pts[k - 1]);
    // The fold lies between the last two points (the tangent's Pe component
    // changes sign there), above both in Pe, and the branch rose before it.
    let coarse = &run.folds[0];
    assert!(before.pe < top.pe, "a rise in Pe before the turn");
    assert!(
        coarse.pe + coarse.pe_error >= top.pe.max(after.pe),
        "fold {} ± {} below the points around it ({}, {})",
        coarse.pe,
        coarse.pe_error,
        top.pe,
        after.pe
    );
    // At the fold the non-trivial real multiplier closest to +1 is positive.
    assert_eq!(coarse.multiplier_argument_rad, 0.0, "{coarse:?}");
    // The fold against a second, independent location: the same branch
    // continued from the two points before the turn with a quarter of the
    // coarse run's last step. Both locate the root of the same test function
    // of the same discrete problem, so they differ by the root finder's and
    // the corrector's errors only: each Fold::pe_error (the final bracket's
    // Pe spread plus the Newton estimate of the point's Pe error) bounds its
    // own, and the two agree within the sum. The step does not enter that
    // estimate, so the fine one need not be smaller.
    let h = after.s - top.s;
    let fine_opts = ContinuationOptions {
        ds_max: 0.25 * h,
        max_points: 60,
        ..opts.clone()
    };
    let (a2, b2) = (&pts[k - 4], before);
    let fine = continue_from(
        &base,
        Branch::Antisymmetric,
        Known {
            pe: a2.pe,
            x0: &a2.orbit.x0,
            period_s: a2.orbit.period_s,
        },
        Known {
            pe: b2.pe,
            x0: &b2.orbit.x0,
            period_s: b2.orbit.period_s,
        },
        8.0,
        9.0,
        &fine_opts,
        true,
    )
    .unwrap();
    assert_eq!(fine.folds.len(), 1, "{}", fine.stop);
    let f = &fine.folds[0];
    let (ec, ef) = (coarse.pe_error, f.pe_error);
    eprintln!(
        "fold: coarse {:.7} ± {ec:.2e} (step {h:.3e}), fine {:.7} ± {ef:.2e} ({} points); difference {:.2e}",
        coarse.pe,
        f.pe,
        fine.points.len(),
        (coarse.pe - f.pe).abs()
    );
    assert!(
        (coarse.pe - f.pe).abs() <= ec + ef,
        "coarse fold {} ± {ec}, fine {} ± {ef}",
        coarse.pe,
        f.pe
    );
    let unstable = |o: &solver::orbit::Orbit| {
        o.floquet
            .multipliers
            .iter()
            .filter(|m| m.trivial.is_none() && m.modulus > 1.0)
            .count()
    };
    assert_eq!(
        unstable(&after.orbit),
        unstable(&before.orbit) + 1,
        "before {:?}\nafter {:?}",
        before
            .orbit
            .floquet
            .multipliers
            .iter()
            .filter(|m| m.modulus > 0.5)
            .collect::<Vec<_>>(),
        after
            .orbit
            .floquet
            .multipliers
            .iter()
            .filter(|m| m.modulus > 0.5)
            .collect::<Vec<_>>()
    );
    let nearest = after
        .orbit
        .floquet
        .multipliers
        .iter()
        .filter(|m| m.trivial.is_none())
        .min_by(|p, q| {
            (p.modulus - 1.0)
                .abs()
                .partial_cmp(&(q.modulus - 1.0).abs())
                .unwrap()
        })
        .unwrap();
    assert!(nearest.im == 0.0 && nearest.re > 0.0, "{nearest:?}");
}

/// The row's descent (`orbits/descend.rs`) at γ 1e-5 kg/s, Fig. 3's N 64 band
/// (dt 0.05 s): at Pe 11.5 (irregular in Fig. 3) the row has no chain from
/// below, and the restart there does not reach the fast moving orbit of the
/// upper regular band; at Pe 12 (regular) the simulated approach finds it,
/// and continued down it is a stable orbit at Pe 11.5 too (its torus point,
/// where it stops attracting, is at Pe 11.35 ± 0.04: the `curves` target's
/// fourth curve). So the cell's antisymmetric entry is that stable orbit,
/// found by the descent.
///
/// Checked independently of its multipliers: a run seeded on the orbit,
/// its deviation from the HSS scaled by 1 + ε (ε 1e-2, as the `[persistence]`
/// probe), returns to it. The half-amplitude of `X(0, t)` over the last
/// period-long window after 2000 s is within ε/10 of the orbit's, where the
/// leading multiplier predicts a relative deviation of about ε e^{-2000/τ}
/// (τ = T / (-ln|μ_1|), below 1e2 s at |μ_1| ≤ 0.8: ε · 2e-9); an unstable
/// orbit's deviation would grow from ε instead. About 20 s.
#[test]
fn a_restart_continued_down_the_row_finds_the_fast_orbit_the_chain_misses() {
    use solver::orbit::period_map::FlowMap;
    use solver::scheme::tableau::ars443;
    let gamma = 1e-5;
    let cells: Vec<RowCell> = [(11.5, false), (12.0, true)]
        .iter()
        .map(|&(pe, regular)| RowCell {
            pe,
            n: 64,
            dt_s: 0.05,
            unstable: true,
            regular,
        })
        .collect();
    let nw = figures::figs::attractors::Config::load().unwrap().orbit;
    let anti = row_class(gamma, Branch::Antisymmetric, &cells, &nw);
    assert_eq!(anti[1].status, Status::Stable, "{}", anti[1].reason);
    assert_eq!(anti[1].seed, "simulation");
    let o = &anti[0];
    assert_eq!(o.status, Status::Stable, "{}", o.reason);
    assert!(
        o.reason
            .starts_with("continued down from the orbit at Pe 12 (simulation)"),
        "{}",
        o.reason
    );
    // The fast orbit: period about 27 s, not the slow moving orbit's ~48 s.
    let t = o.period_s.unwrap();
    assert!((25.0..30.0).contains(&t), "period {t}");
    let mu1 = o.mu_sym.unwrap().max(o.mu_anti.unwrap());
    let tau = t / -mu1.ln();
    assert!(tau < 2000.0 / 15.0, "τ {tau} s (|μ_1| {mu1})");
    // The seeded run.
    let eps = 1e-2;
    let model = solver::Model::new(solver::Params {
        gamma,
        pe: 11.5,
        n: 64,
        ..solver::Params::default()
    })
    .unwrap();
    let (n, c0) = (model.n(), model.params.c0);
    let mut x: Vec<f64> =
        o.x0.as_ref()
            .unwrap()
            .iter()
            .enumerate()
            .map(|(i, v)| {
                let base = if i < n { 0.0 } else { c0 };
                base + (1.0 + eps) * (v - base)
            })
            .collect();
    let dt = 0.05;
    let mut map = FlowMap::new(&model, ars443()).unwrap();
    map.advance(&mut x, dt, (2000.0 / dt) as usize, None, |_, _| {})
        .unwrap();
    let (mut lo, mut hi) = (x[0], x[0]);
    map.advance(&mut x, dt, (t / dt).ceil() as usize, None, |_, s| {
        lo = lo.min(s[0]);
        hi = hi.max(s[0]);
    })
    .unwrap();
    let a_orbit = o.position_amplitude_um.unwrap();
    let dev = (0.5 * (hi - lo) - a_orbit).abs() / a_orbit;
    assert!(
        dev < eps / 10.0,
        "seeded run's half-amplitude {} µm against the orbit's {a_orbit} µm",
        0.5 * (hi - lo)
    );
}
