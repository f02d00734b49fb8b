//! `porodrop curve` (figures::curve_cmd): its points against independent
//! computations, and its refusal of bad input.

use figures::curve_cmd::{curve_cmd, points_at, validate, CurveArgs, CurveKind, CurveSpec};
use solver::orbit::Branch;
use solver::stability::{modes, Symmetry};
use solver::{Model, Params};

/// The flags of a curve at γ in `[1e-5, 1e-4]` (defaults otherwise).
fn args(kind: &str, orbit: &str, out: &std::path::Path) -> CurveArgs {
    CurveArgs {
        kind: kind.into(),
        orbit: orbit.into(),
        gamma_min: 1e-5,
        gamma_max: 1e-4,
        per_decade: 4,
        include_zero: false,
        pe_min: 4.0,
        pe_max: 13.0,
        n: 32,
        dt: 0.05,
        refine: false,
        first_fold: false,
        from_pe: None,
        jobs: Some(1),
        out: out.to_path_buf(),
    }
}

fn spec(kind: &str, orbit: &str, pe_max: f64) -> CurveSpec {
    let mut a = args(kind, orbit, std::path::Path::new("unused.parquet"));
    a.pe_max = pe_max;
    validate(&a).unwrap()
}

/// The leading growth rate (1/s) of `class` at `pe` from the full `2N`
/// spectrum of the HSS Jacobian (`stability::modes`), not the class block.
fn growth(gamma: f64, class: Symmetry, pe: f64) -> f64 {
    let model = Model::new(Params {
        gamma,
        pe,
        n: 32,
        ..Params::default()
    })
    .unwrap();
    modes(&model)
        .unwrap()
        .iter()
        .find(|m| m.symmetry == class)
        .map(|m| m.growth_rate_1_s)
        .unwrap()
}

/// The Hopf curve at γ 1e-5 and 1e-4 (both classes) against plain
/// bisection to 1e-12 on the leading growth rate of the class, taken from
/// the full spectrum of the HSS Jacobian. The same eigenvalue problem (the
/// class block there, the whole Jacobian here) with a different root search
/// (Illinois regula falsi on a scan's bracket there, bisection here); the
/// two agree within the curve's `pe_error` plus the bisection's half-width.
#[test]
fn hopf_points_match_bisection_of_the_full_spectrum() {
    let s = spec("hopf", "hss", 13.0);
    for gamma in [1e-5, 1e-4] {
        let (rows, notes) = points_at(&s, gamma, 32, 0.05);
        assert_eq!(rows.len(), 2, "{notes:?}");
        for r in &rows {
            assert_eq!(r.kind, "hopf");
            let class = r.class;
            let (mut lo, mut hi) = (r.pe - 0.05, r.pe + 0.05);
            assert!(growth(gamma, class, lo) < 0.0 && growth(gamma, class, hi) > 0.0);
            while hi - lo > 1e-12 {
                let mid = 0.5 * (lo + hi);
                if growth(gamma, class, mid) > 0.0 {
                    hi = mid;
                } else {
                    lo = mid;
                }
            }
            let pe = 0.5 * (lo + hi);
            let tol = r.pe_error + 0.5 * (hi - lo);
            assert!(
                (r.pe - pe).abs() <= tol,
                "γ {gamma:e} {class:?}: curve {} ± {}, bisection {pe}",
                r.pe,
                r.pe_error
            );
        }
    }
}

/// The torus point of the symmetric curve at γ 1e-5 (N 32) against the
/// crossing of the `bifurcation` target's own continuation (its settings,
/// `figures::figs::bifurcation::options()`, N 32): the two continuations
/// take different steps and so bracket the crossing differently; each
/// locates it by secant steps on `|μ| - 1` with its last step as its error
/// estimate, and the two agree within the sum. The located multiplier is a
/// complex pair on the unit circle.
#[test]
fn the_torus_point_at_gamma_1e5_matches_the_bifurcation_target() {
    let pe_max = 7.0;
    let s = spec("torus", "symmetric", pe_max);
    let (rows, notes) = points_at(&s, 1e-5, 32, 0.05);
    assert_eq!(rows.len(), 1, "{rows:?} {notes:?}");
    let r = &rows[0];
    let p = Params {
        gamma: 1e-5,
        n: figures::figs::bifurcation::N,
        ..Params::default()
    };
    let run = solver::orbit::continuation::continue_branch(
        &p,
        Branch::Symmetric,
        0.0,
        pe_max,
        &figures::figs::bifurcation::options(),
    )
    .unwrap();
    let c = run
        .crossings
        .iter()
        .find(|c| figures::curve_cmd::crossing_kind(c) == Some(CurveKind::Torus))
        .unwrap_or_else(|| panic!("{:?}", run.crossings));
    assert_eq!(c.class, r.class);
    eprintln!(
        "torus: curve {:.8} ± {:.1e}, bifurcation {:.8} ± {:.1e}",
        r.pe, r.pe_error, c.pe, c.pe_error
    );
    assert!(
        (r.pe - c.pe).abs() <= r.pe_error + c.pe_error,
        "curve {} ± {}, bifurcation {} ± {}",
        r.pe,
        r.pe_error,
        c.pe,
        c.pe_error
    );
    let arg = r.multiplier_argument_rad.abs();
    assert!(arg > 0.0 && arg < std::f64::consts::PI, "{r:?}");
}

/// The first fold of the antisymmetric branch at γ 1e-6 (N 32, Pe ≈ 9.008),
/// located as the root of the tangent's Pe component by the curve's own
/// continuation (`curve_options`), against a second location: the branch
/// continued from the two points before the fold with a quarter of the
/// coarse run's last step. Both locate the root of the same test function
/// of the same discrete problem (the steps per period the fold's period
/// gives), so they differ by the root finder's and the corrector's errors,
/// which each `Fold::pe_error` estimates: they agree within the sum. At the
/// fold the real multiplier nearest +1 is positive.
#[test]
fn a_fold_matches_a_quarter_step_continuation() {
    use solver::orbit::continuation::{
        continue_branch_until, continue_from, ContinuationOptions, Known,
    };
    let p = Params {
        gamma: 1e-6,
        n: 32,
        ..Params::default()
    };
    let opts = figures::curve_cmd::curve_options(0.05);
    let run = continue_branch_until(&p, Branch::Antisymmetric, 0.0, 9.5, &opts, true).unwrap();
    let coarse = run.folds.first().unwrap_or_else(|| panic!("{}", run.stop));
    let pts = &run.points;
    // The run stops at the fold, which lies between its last two points;
    // the fine run starts from the two before the fold.
    let j = pts.len() - 1;
    assert!(j >= 2, "{}", run.stop);
    let (a, b) = (&pts[j - 2], &pts[j - 1]);
    let h = pts[j].s - pts[j - 1].s;
    let fine_opts = ContinuationOptions {
        ds_max: 0.25 * h,
        ..opts.clone()
    };
    let known =
        |q: &solver::orbit::continuation::BranchPoint| (q.pe, q.orbit.x0.clone(), q.orbit.period_s);
    let (ka, kb) = (known(a), known(b));
    let fine = continue_from(
        &p,
        Branch::Antisymmetric,
        Known {
            pe: ka.0,
            x0: &ka.1,
            period_s: ka.2,
        },
        Known {
            pe: kb.0,
            x0: &kb.1,
            period_s: kb.2,
        },
        0.0,
        9.5,
        &fine_opts,
        true,
    )
    .unwrap();
    let f = fine
        .folds
        .first()
        .unwrap_or_else(|| panic!("{}", fine.stop));
    eprintln!(
        "fold: coarse {:.10} ± {:.1e} (step {h:.3}), fine {:.10} ± {:.1e} ({} points, {} + {} corrections); difference {:.1e}",
        coarse.pe,
        coarse.pe_error,
        f.pe,
        f.pe_error,
        fine.points.len(),
        coarse.evaluations,
        f.evaluations,
        (coarse.pe - f.pe).abs()
    );
    assert!(
        (coarse.pe - f.pe).abs() <= coarse.pe_error + f.pe_error,
        "coarse {} ± {}, fine {} ± {}",
        coarse.pe,
        coarse.pe_error,
        f.pe,
        f.pe_error
    );
    assert_eq!(coarse.multiplier_argument_rad, 0.0, "{coarse:?}");
}

/// Bad input is refused by the validation, before any computation, with one
/// error naming the flag (the binary prints it and exits with code 2, as
/// for every `FigError::Other`), and `curve` writes no file.
#[test]
fn bad_input_is_refused_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("curve.parquet");
    let cases: Vec<(CurveArgs, &str)> = vec![
        (
            CurveArgs {
                gamma_min: 1e-4,
                gamma_max: 1e-5,
                ..args("hopf", "hss", &out)
            },
            "gamma-min",
        ),
        (args("saddle", "symmetric", &out), "--kind saddle"),
        (
            args("hopf", "symmetric", &out),
            "--kind hopf --orbit symmetric",
        ),
        (args("torus", "hss", &out), "--kind torus --orbit hss"),
        (args("fold", "sideways", &out), "--orbit sideways"),
        (
            args("torus,fold", "symmetric", &out),
            "--kind torus,fold: hopf and fold each make a curve alone",
        ),
        (args("torus,saddle", "symmetric", &out), "--kind saddle"),
        (
            CurveArgs {
                from_pe: Some(13.0),
                ..args("hopf", "hss", &out)
            },
            "--from-pe 13: needs an orbit branch",
        ),
        (
            CurveArgs {
                from_pe: Some(3.0),
                ..args("torus", "antisymmetric", &out)
            },
            "--from-pe 3: needs an orbit branch and a Pe in (pe-min, pe-max]",
        ),
        (
            args("torus,period_doubling", "hss", &out),
            "--kind torus,period_doubling --orbit hss",
        ),
        (
            CurveArgs {
                per_decade: 0,
                ..args("hopf", "hss", &out)
            },
            "--per-decade 0",
        ),
        (
            CurveArgs {
                per_decade: -3,
                ..args("fold", "antisymmetric", &out)
            },
            "--per-decade -3",
        ),
        (
            CurveArgs {
                gamma_min: 0.0,
                ..args("hopf", "hss", &out)
            },
            "gamma-min > 0",
        ),
    ];
    for (a, needle) in cases {
        let e = validate(&a).unwrap_err().to_string();
        assert!(e.contains(needle), "`{e}` does not name `{needle}`");
        let r = curve_cmd(a);
        assert!(
            matches!(r, Err(figures::figs::common::FigError::Other(_))),
            "{r:?}"
        );
        assert!(!out.exists());
    }
    // Two crossing kinds make one curve of the branch's crossings.
    let s = spec("torus, period_doubling,torus", "symmetric", 13.0);
    assert_eq!(s.kinds, [CurveKind::Torus, CurveKind::PeriodDoubling]);
    assert_eq!(s.name(), "torus+period_doubling");
    // The grid: K points a decade, both ends included, whole decades exact.
    let s = spec("hopf", "hss", 13.0);
    assert_eq!(s.gammas.len(), 5);
    assert_eq!(s.gammas[0], 1e-5);
    assert_eq!(s.gammas[4], 1e-4);
}

/// How far two locations of one event at step `dt` (s) may differ because
/// each takes its steps per period, `round(T / dt)`, from its own
/// predictor's period: by one step where `T / dt` is near a half-integer.
/// ars443 is of order `p` = 3, so the truncation error of the event's Pe at
/// `dt` is `E ≈ 2^p |Pe(dt) − Pe(dt / 2)| / (2^p − 1)`, and one step more or
/// less (a relative change `dt / T` of the step) changes it by
/// `p (dt / T) E`.
fn one_step_jitter(pe_dt: f64, pe_half_dt: f64, period_s: f64, dt: f64) -> f64 {
    3.0 * 8.0 * (pe_half_dt - pe_dt).abs() / 7.0 * dt / period_s
}

/// An event tracked from one γ to the next (`track_event`, from the event's
/// orbit) against the same event located on the whole branch continued
/// from its Hopf point at the new γ: two computations of one root of the
/// test function of the same discretisation, so they agree to the sum of
/// their error estimates (each the located root's: the crossing's bracket
/// width, the fold's bracket spread plus Newton step) plus the jitter of
/// the steps per period ([`one_step_jitter`], from the event tracked at
/// half the step too).
fn tracked_agrees_with_whole(kind: &str, orbit: &str, first_fold: bool, g0: f64, g1: f64) {
    tracked_below(kind, orbit, first_fold, g0, g1, 13.0)
}

/// [`tracked_agrees_with_whole`] with the branches continued up to
/// `pe_max`.
fn tracked_below(kind: &str, orbit: &str, first_fold: bool, g0: f64, g1: f64, pe_max: f64) {
    use figures::figs::curves::chain::track_options;
    use solver::orbit::continuation::{track_event, Tracked};
    let mut s = spec(kind, orbit, pe_max);
    s.first_fold = first_fold;
    let (r0, n0) = points_at(&s, g0, 32, 0.05);
    let a = r0
        .first()
        .unwrap_or_else(|| panic!("no {kind} at γ {g0}: {n0:?}"));
    let seed = a.seed.as_ref().expect("a seed");
    let base = Params {
        gamma: g1,
        n: 32,
        ..Params::default()
    };
    let tracked = |dt: f64| {
        let run = track_event(&base, s.branch.unwrap(), seed, 0.0, &track_options(dt)).unwrap();
        match seed.event {
            Tracked::Fold { .. } => (
                run.folds[0].pe,
                run.folds[0].pe_error,
                run.folds[0].period_s,
            ),
            Tracked::Crossing { .. } => (
                run.crossings[0].pe,
                run.crossings[0].pe_error,
                run.crossings[0].period_s,
            ),
        }
    };
    let (t_pe, t_err, period) = tracked(0.05);
    let jitter = one_step_jitter(t_pe, tracked(0.025).0, period, 0.05);
    let (r1, n1) = points_at(&s, g1, 32, 0.05);
    let b = r1
        .first()
        .unwrap_or_else(|| panic!("no {kind} at γ {g1}: {n1:?}"));
    eprintln!(
        "{kind} at γ {g1}: tracked {t_pe:.10} ± {t_err:.1e}, whole branch {:.10} ± {:.1e}, step jitter {jitter:.1e}",
        b.pe, b.pe_error
    );
    assert!(
        (t_pe - b.pe).abs() <= t_err + b.pe_error + jitter,
        "{kind} at γ {g1}: tracked {t_pe} ± {t_err}, whole branch {} ± {}, step jitter {jitter}",
        b.pe,
        b.pe_error
    );
    // The event moved: tracking did not return its start.
    assert!(
        (t_pe - a.pe).abs() > 10.0 * (t_err + a.pe_error),
        "{t_pe} vs {}",
        a.pe
    );
}

#[test]
fn a_tracked_torus_point_is_the_whole_branch_s() {
    tracked_agrees_with_whole("torus", "symmetric", false, 5.623413251903e-6, 1e-5);
}

/// γ = 0 is the tracing's last step, from the smallest positive γ of
/// Fig. 3's rows (`chain::at_zero`, without a predicted shift).
#[test]
fn a_torus_point_tracked_to_zero_friction_is_the_whole_branch_s() {
    tracked_below("torus", "symmetric", false, 1e-9, 0.0, 7.0);
}

#[test]
fn a_tracked_first_fold_is_the_whole_branch_s() {
    tracked_agrees_with_whole("fold", "antisymmetric", true, 1e-9, 3.162277660168e-9);
}

/// A point refined where it is (`refine_point`: its seed carried from N 28,
/// dt 0.1 s to N 32, dt 0.05 s, by interpolation, and the event followed at
/// the same γ) against the same event on the whole branch continued from
/// its Hopf point at N 32, dt 0.05 s: two locations of one root of the same
/// discrete test function, so they agree to the sum of their error
/// estimates (each the located root's). The refinement moved the event by
/// more than those estimates: it did not return the coarse point.
fn refined_agrees_with_whole(kind: &str, orbit: &str, first_fold: bool, g: f64, pe_max: f64) {
    use figures::figs::curves::chain::refine_point;
    let mut s = spec(kind, orbit, pe_max);
    s.first_fold = first_fold;
    let (coarse, nc) = points_at(&s, g, 28, 0.1);
    let a = coarse
        .first()
        .unwrap_or_else(|| panic!("no {kind} at N 28: {nc:?}"));
    let f = refine_point(&s, a, 32, 0.05).unwrap();
    let (whole, nw) = points_at(&s, g, 32, 0.05);
    let b = whole
        .first()
        .unwrap_or_else(|| panic!("no {kind} at N 32: {nw:?}"));
    eprintln!(
        "{kind} at γ {g}: N 28, dt 0.1 {:.8} ± {:.1e}; refined to N 32, dt 0.05 {:.8} ± {:.1e}; whole branch there {:.8} ± {:.1e}",
        a.pe, a.pe_error, f.pe, f.pe_error, b.pe, b.pe_error
    );
    assert_eq!((f.n, f.class, f.maximum), (32, a.class, a.maximum));
    assert!(
        (f.pe - b.pe).abs() <= f.pe_error + b.pe_error,
        "refined {} ± {}, whole branch {} ± {}",
        f.pe,
        f.pe_error,
        b.pe,
        b.pe_error
    );
    assert!(
        (f.pe - a.pe).abs() > 10.0 * (f.pe_error + a.pe_error),
        "{} vs {}",
        f.pe,
        a.pe
    );
}

#[test]
fn a_refined_torus_point_is_the_refined_whole_branch_s() {
    refined_agrees_with_whole("torus", "symmetric", false, 1e-5, 7.0);
}

#[test]
fn a_refined_first_fold_is_the_refined_whole_branch_s() {
    refined_agrees_with_whole("fold", "antisymmetric", true, 1e-6, 13.0);
}

/// The first fold tracked from γ 1e-6 to 3.16e-6, where it moves by 0.07 in
/// Pe and the point `A` behind the old fold lies past the new one (the test
/// function's sign there is a falling branch before a maximum): the march
/// goes back along the tangent and finds the same fold as the whole branch.
#[test]
fn a_first_fold_passed_by_its_start_is_tracked_back() {
    tracked_agrees_with_whole("fold", "antisymmetric", true, 1e-6, 3.162277660168e-6);
}

/// The fast moving orbit's branch, continued down in Pe from the orbit a
/// simulation from the HSS reaches at Pe 13 (γ 1e-5 kg/s, N 64: Fig. 3's
/// resolution there), loses stability at a torus point. Its location (the
/// Illinois bracket on `|μ| − 1` of the dense monodromy's multipliers) is
/// checked against an independent computation of the multiplier: the
/// leading antisymmetric Ritz value of Newton–Picard's subspace iteration
/// at the orbit 0.02 above and below, which must lie inside and outside the
/// unit circle (the modulus changes by about 0.03 over 0.02 in Pe, against
/// the Ritz tolerance 1e-6 and the point's error 1e-6).
#[test]
fn the_fast_orbit_loses_stability_at_its_torus_point() {
    use solver::orbit::leading::LeadingOptions;
    use solver::orbit::shooting::ShootingOptions;
    use solver::orbit::solve_leading;
    let mut s = spec("torus,period_doubling", "antisymmetric", 13.0);
    s.from_pe = Some(13.0);
    let (rows, notes) = points_at(&s, 1e-5, 64, 0.05);
    let r = rows
        .first()
        .unwrap_or_else(|| panic!("no point: {notes:?}"));
    assert_eq!(
        (r.kind, r.class),
        ("torus", Symmetry::Antisymmetric),
        "{r:?}"
    );
    assert!(r.pe > 11.0 && r.pe < 12.0, "{r:?}");
    let seed = r.seed.as_ref().expect("a seed");
    for (dpe, outside) in [(0.02, false), (-0.02, true)] {
        let model = Model::new(Params {
            gamma: 1e-5,
            n: 64,
            pe: r.pe + dpe,
            ..Params::default()
        })
        .unwrap();
        let o = solve_leading(
            &model,
            Branch::Antisymmetric,
            &seed.x0,
            seed.period_s,
            &ShootingOptions::default(),
            &LeadingOptions::default(),
            None,
        )
        .unwrap();
        let mu = o.lead(Symmetry::Antisymmetric).unwrap().multiplier.modulus;
        eprintln!("Pe {:.6}: leading antisymmetric |μ| {mu:.6}", r.pe + dpe);
        assert_eq!(mu > 1.0, outside, "Pe {}: |μ| {mu}", r.pe + dpe);
    }
}

/// Where the symmetric orbit's torus curve ends (`figures::figs::curves::ends`):
/// traced from γ 3.16e-5 to 5.62e-5 kg/s (N 32, dt 0.05 s), its torus
/// point is not tracked past about 3.55e-5 and the whole branch at 5.62e-5
/// has none, so the end is bracketed by bisection and named a 1:2
/// resonance (the pair's argument tends to π inside the bracket). Checked
/// against whole branches from the Hopf point on either side, independent
/// of the tracking: at 3.5e-5 the branch has a torus point whose pair's
/// argument is above 2.9 rad (π − 0.24; at 1e-5 it is 1.93), at 3.6e-5 it
/// has none; the estimate lies between the two. Refined (the same bisection
/// at N 48, dt 0.025 s), it moves by less than the width of that
/// independent bracket, 1e-6 kg/s: N 32 resolves where the curve ends.
/// About 60 s.
#[test]
fn the_symmetric_orbits_torus_curve_ends_at_a_1_2_resonance() {
    use figures::figs::curves::chain::refined_trace;
    use figures::figs::curves::ends::CODIM2_NOTE;
    use figures::figs::curves::points::CurveRow;
    let mut a = args(
        "torus,period_doubling",
        "symmetric",
        std::path::Path::new("unused.parquet"),
    );
    a.gamma_min = 10f64.powf(-4.5);
    a.gamma_max = 10f64.powf(-4.25);
    a.pe_max = 9.5;
    a.refine = true;
    let spec = validate(&a).unwrap();
    let t = refined_trace(&spec, 6);
    assert_eq!(t.resonances.len(), 1, "{:?}", t.notes);
    let z = &t.resonances[0];
    let note = t
        .notes
        .iter()
        .find(|n| n.starts_with(CODIM2_NOTE))
        .unwrap_or_else(|| panic!("{:?}", t.notes));
    assert!(note.contains("at N 48, dt 0.025 s: γ ≈"), "{note}");
    let torus = |g: f64| -> Option<f64> {
        let (rows, _): (Vec<CurveRow>, _) = points_at(&spec, g, 32, 0.05);
        rows.iter()
            .find(|r| r.kind == "torus")
            .map(|r| r.multiplier_argument_rad.abs())
    };
    let below = torus(3.5e-5);
    assert!(below.is_some_and(|t| t > 2.9), "{below:?}");
    assert_eq!(torus(3.6e-5), None);
    assert!((3.5e-5..3.6e-5).contains(&z.gamma_kg_s), "{z:?}");
    assert!(z.gamma_error_kg_s.is_some_and(|e| e < 1e-6), "{z:?}");
}
