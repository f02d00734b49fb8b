//! The `porodrop` command line on bad input: one clear line naming what is
//! wrong, exit code != 0, no panic, no output file left behind.
//!
//! These tests live in the `figures` package (not `tests/`) so that cargo
//! builds the binary for them (`CARGO_BIN_EXE_porodrop`) with the same
//! features as the rest of the build: no nested cargo invocation.

use std::path::PathBuf;
use std::process::{Command, Output};

/// The `porodrop` binary, built by cargo for this package's integration tests.
fn porodrop() -> PathBuf {
    PathBuf::from(env!("CARGO_BIN_EXE_porodrop"))
}

fn run(args: &[&str]) -> Output {
    Command::new(porodrop()).args(args).output().unwrap()
}

/// The prefix of every error line of `porodrop` (`figures::cli::main`).
const PREFIX: &str = "porodrop: error: ";

/// Assert a clean failure of one of porodrop's own checks: exit code 2,
/// no panic, and stderr is exactly one line `porodrop: error: …` containing
/// `expected` — the full key in backticks with its value (e.g.
/// ``invalid parameter `n` = 4: ``), not a needle any message contains.
fn fails_with_line(out: &Output, expected: &str) {
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success(), "succeeded: {err}");
    assert!(!err.contains("panicked"), "panic: {err}");
    assert_eq!(out.status.code(), Some(2), "exit code: {err}");
    let lines: Vec<&str> = err.lines().collect();
    assert_eq!(lines.len(), 1, "not one line: {err}");
    assert!(lines[0].starts_with(PREFIX), "not `{PREFIX}…`: {err}");
    assert!(
        lines[0].contains(expected),
        "stderr lacks `{expected}`: {err}"
    );
}

#[test]
fn invalid_parameters_are_named_and_leave_no_file() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run.parquet");
    let o = out.to_str().unwrap();
    let cases: &[(&[&str], &str)] = &[
        (
            &["simulate", "--n", "4", "--out", o],
            "invalid parameter `n` = 4: ",
        ),
        (
            &["simulate", "--n", "5000", "--out", o],
            "invalid parameter `n` = 5000: ",
        ),
        (
            &["simulate", "--gamma", "-1e-5", "--out", o],
            "invalid parameter `gamma` = -0.00001: ",
        ),
        (
            &["simulate", "--pe", "-2", "--out", o],
            "invalid parameter `pe` = -2: ",
        ),
        (
            &["simulate", "--dt", "0", "--out", o],
            "invalid parameter `run.dt_s` = 0: ",
        ),
        (
            &["simulate", "--dt", "-0.1", "--out", o],
            "invalid parameter `run.dt_s` = -0.1: ",
        ),
        (
            &["simulate", "--t-end", "-5", "--out", o],
            "invalid parameter `run.t_end_s` = -5: ",
        ),
        (
            &["simulate", "--sample", "0", "--out", o],
            "invalid parameter `run.sample_s` = 0: ",
        ),
        (
            &["simulate", "--scheme", "rk99", "--out", o],
            "unknown scheme `rk99` (known: ",
        ),
        (
            &["simulate", "--noise", "0.9", "--out", o],
            "invalid parameter `initial.antisymmetric_amplitude` = 0.9: ",
        ),
        (
            &["simulate", "--out", "x.csv"],
            "--out x.csv: the output file must end in .parquet",
        ),
        (&["stability", "--n", "2"], "invalid parameter `n` = 2: "),
    ];
    for (args, expected) in cases {
        let r = run(args);
        fails_with_line(&r, expected);
        assert!(!out.exists(), "{args:?} left {}", out.display());
    }
}

/// A value the argument parser cannot read: exit code 2, no panic, the
/// flag and the value named. (The line count is clap's; see the CLI's own
/// usage-error handling.)
#[test]
fn unparsable_flag_values_name_flag_and_value() {
    for (args, flag, value) in [
        (&["simulate", "--pe", "six"][..], "--pe", "six"),
        (&["simulate", "--n", "4.5"][..], "--n", "4.5"),
        (&["stability", "--gamma", "x"][..], "--gamma", "x"),
    ] {
        let r = run(args);
        let err = String::from_utf8_lossy(&r.stderr);
        assert_eq!(r.status.code(), Some(2), "{args:?}: {err}");
        assert!(!err.contains("panicked"), "panic: {err}");
        assert!(
            err.contains(&format!("'{value}'")) && err.contains(flag),
            "{args:?}: stderr does not name {flag} and '{value}': {err}"
        );
    }
}

/// A scene file with a syntax error, an unknown key or an invalid value:
/// one line naming the file and the key in full.
#[test]
fn bad_config_files_are_rejected() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run.parquet");
    let cfg = dir.path().join("scene.toml");
    let cfg_s = cfg.to_str().unwrap().to_string();
    for (text, expected) in [
        (
            "[params\npe = 6",
            format!("{cfg_s}: invalid configuration: "),
        ),
        (
            "[params]\nviscosity = 1.0\n",
            "unknown field `viscosity`".into(),
        ),
        ("[params]\ndt_s = 0.01\n", "unknown field `dt_s`".into()),
        (
            "[params]\neta_g = -0.01\n",
            format!("{cfg_s}: invalid parameter `eta_g` = -0.01: "),
        ),
        (
            "[params]\nrho_g = 1.5\n",
            format!("{cfg_s}: invalid parameter `rho_g` = 1.5: "),
        ),
        (
            "[params]\ndiffusion_um2_s = 0.0\n",
            format!("{cfg_s}: invalid parameter `diffusion_um2_s` = 0: "),
        ),
    ] {
        std::fs::write(&cfg, text).unwrap();
        let r = run(&[
            "simulate",
            "--config",
            &cfg_s,
            "--out",
            out.to_str().unwrap(),
        ]);
        let err = String::from_utf8_lossy(&r.stderr);
        assert_eq!(r.status.code(), Some(2), "{text}: {err}");
        assert!(!err.contains("panicked"), "panic: {err}");
        assert!(err.starts_with(PREFIX), "{text}: {err}");
        assert!(
            err.contains(&expected),
            "{text}: stderr lacks `{expected}`: {err}"
        );
        assert!(err.contains(&cfg_s), "{text}: the file is not named: {err}");
        assert!(!out.exists());
    }
}

#[test]
fn a_step_that_blows_up_stops_with_time_and_cause() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run.parquet");
    let r = run(&[
        "simulate",
        "--pe",
        "12",
        "--n",
        "24",
        "--dt",
        "20",
        "--sample",
        "20",
        "--t-end",
        "2000",
        "--noise",
        "0.01",
        "--out",
        out.to_str().unwrap(),
    ]);
    let err = String::from_utf8_lossy(&r.stderr);
    assert_eq!(r.status.code(), Some(1), "{err}");
    assert!(!err.contains("panicked"), "panic: {err}");
    let lines: Vec<&str> = err.lines().collect();
    assert_eq!(lines.len(), 1, "not one line: {err}");
    assert!(
        lines[0].starts_with("porodrop: error: run blew up at t = "),
        "{err}"
    );
    // The time is a number within the run, and a cause follows it.
    let rest = &lines[0]["porodrop: error: run blew up at t = ".len()..];
    let (t, cause) = rest.split_once(" s: ").expect("`<t> s: <cause>`");
    let t: f64 = t.parse().unwrap_or_else(|e| panic!("time `{t}`: {e}"));
    assert!(t > 0.0 && t <= 2000.0, "{t}");
    assert!(!cause.trim().is_empty(), "no cause: {err}");
    assert!(!out.exists(), "a blown-up run wrote its output");
}

/// A good run writes both Parquet files and its summary as JSON on stdout;
/// `stability --json` gives the critical Péclet numbers. The JSON is parsed
/// and its numbers checked against what the run must have done.
#[test]
fn a_good_run_writes_parquet_and_json() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run.parquet");
    let r = run(&[
        "simulate",
        "--n",
        "24",
        "--t-end",
        "20",
        "--sample",
        "1",
        "--out",
        out.to_str().unwrap(),
        "--fields",
        "--json",
    ]);
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    assert!(out.exists());
    assert!(dir.path().join("run_fields.parquet").exists());
    let v: serde_json::Value = serde_json::from_slice(&r.stdout).unwrap_or_else(|e| {
        panic!(
            "stdout is not JSON ({e}): {}",
            String::from_utf8_lossy(&r.stdout)
        )
    });
    // The default step is 0.05 s (`solver::scene::RunSpec`): 20 s is 400 steps.
    assert_eq!(v["steps"].as_u64(), Some(400), "{v}");
    assert_eq!(v["dt_s"].as_f64(), Some(0.05), "{v}");
    let s = run(&["stability", "--n", "24", "--json"]);
    assert!(s.status.success(), "{}", String::from_utf8_lossy(&s.stderr));
    let v: serde_json::Value = serde_json::from_slice(&s.stdout).unwrap_or_else(|e| {
        panic!(
            "stdout is not JSON ({e}): {}",
            String::from_utf8_lossy(&s.stdout)
        )
    });
    let pe_cr = v["pe_cr"]
        .as_f64()
        .unwrap_or_else(|| panic!("no number `pe_cr`: {v}"));
    // The onset at γ = 1e-5 lies between 5 and 6 (Pe_cr = 5.16 at N 48; the
    // paper's 5.5), so a wrong sign or unit would fall outside.
    assert!(pe_cr > 5.0 && pe_cr < 6.0, "{v}");
}

/// `orbit` where the class has no branch at all (γ 1e-2: the HSS is stable
/// for every Pe, no symmetric Hopf point in [0, 40]): exit code 3, one line
/// naming both computations (the simulated approach and the Hopf search).
#[test]
fn orbit_without_a_branch_says_why_with_exit_code_3() {
    let out = run(&[
        "orbit",
        "--pe",
        "6",
        "--gamma",
        "1e-2",
        "--branch",
        "symmetric",
        "--t-max",
        "500",
    ]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(3), "exit code: {err}");
    assert!(!err.contains("panicked"), "panic: {err}");
    let lines: Vec<&str> = err.lines().collect();
    assert_eq!(lines.len(), 1, "not one line: {err}");
    assert!(lines[0].starts_with(PREFIX), "{err}");
    assert!(
        lines[0].contains("no stationary oscillation after 500 s"),
        "{err}"
    );
    assert!(lines[0].contains("no symmetric Hopf point"), "{err}");
}

/// `orbit` at a bistable cell (γ 1e-5, Pe 7: the simulated approach from the
/// HSS settles on the symmetric orbit) reaches the moving orbit by
/// continuation from its Hopf point: a converged orbit (residual, trivial
/// multipliers at 1) that the Floquet multipliers call stable, as the
/// attractor map finds that cell. N 32 keeps it short.
#[test]
fn orbit_reaches_a_moving_orbit_the_hss_does_not_attract_to() {
    let out = run(&[
        "orbit",
        "--pe",
        "7",
        "--gamma",
        "1e-5",
        "--n",
        "32",
        "--branch",
        "antisymmetric",
        "--t-max",
        "2000",
        "--json",
    ]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{err}");
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let route = v["route"].as_str().unwrap();
    assert!(
        route.starts_with("continued from the Hopf point"),
        "{route}"
    );
    assert_eq!(v["verdict"], "stable", "{v}");
    assert!(v["newton_residual"].as_f64().unwrap() < 1e-8, "{v}");
    assert!(
        v["trivial_multiplier_distance"].as_f64().unwrap() < 1e-6,
        "{v}"
    );
}

/// `--shard` names the targets it applies to and refuses an index out of
/// range; `--merge` is fig3's alone (the cached targets are assembled from
/// the cache by a plain run). Each refusal is one line and exit code 2,
/// before any computation.
#[test]
fn shards_are_refused_where_they_do_not_apply() {
    for (args, expected) in [
        (
            &["figure", "fig1", "--shard", "0/2"][..],
            "--shard applies to fig3, attractors and curves",
        ),
        (
            &["figure", "curves", "--shard", "2/2"][..],
            "--shard 2/2: need 0 <= I < N, got I = 2, N = 2",
        ),
        (
            &["figure", "attractors", "--shard", "0/2", "--merge", "2"][..],
            "--merge applies to fig3 only",
        ),
    ] {
        fails_with_line(&run(args), expected);
    }
}
