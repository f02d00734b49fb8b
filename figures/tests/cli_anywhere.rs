//! The `porodrop` binary outside the repository, and its usage errors.
//!
//! - `simulate` and `stability` need no repository: run from an empty
//!   temporary directory they succeed (nothing is baked in at compile time).
//! - Figure targets outside a repository, or with a bad `--root`, fail with
//!   one line that says what was looked for, exit code 2.
//! - Every usage error of clap is one line `porodrop: error: …` naming the
//!   offending argument, exit code 2; `--help` still prints help, exit 0.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn porodrop() -> PathBuf {
    PathBuf::from(env!("CARGO_BIN_EXE_porodrop"))
}

fn run_in(dir: &Path, args: &[&str]) -> Output {
    Command::new(porodrop())
        .args(args)
        .current_dir(dir)
        .env_remove("PORODROP_DATA_DIR")
        .output()
        .unwrap()
}

/// Exit code 2 and exactly one stderr line, starting `porodrop: error: ` and
/// naming `needle`.
fn one_line_error(o: &Output, needle: &str) {
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "exit code: {err}");
    let lines: Vec<&str> = err.lines().collect();
    assert_eq!(lines.len(), 1, "not one line: {err:?}");
    assert!(lines[0].starts_with("porodrop: error: "), "{err}");
    assert!(lines[0].contains(needle), "does not name `{needle}`: {err}");
}

#[test]
fn simulate_and_stability_work_outside_the_repository() {
    let dir = tempfile::tempdir().unwrap();
    let o = run_in(dir.path(), &["simulate", "--t-end", "20", "--json"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!(v["steps"].as_u64().unwrap() > 0);
    let o = run_in(dir.path(), &["stability", "--pe", "6", "--json"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!(v["leading_antisymmetric"].is_object(), "{v}");
    // Nothing was written where it ran.
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
}

#[test]
fn figure_targets_say_in_one_line_when_there_is_no_repository() {
    let dir = tempfile::tempdir().unwrap();
    for args in [
        &["figure", "fig1"][..],
        &["figures"][..],
        &["bench", "--quick"][..],
        &["publish"][..],
    ] {
        one_line_error(&run_in(dir.path(), args), "--root");
    }
    let bad = dir.path().join("nowhere");
    let o = run_in(
        dir.path(),
        &["figure", "fig1", "--root", bad.to_str().unwrap()],
    );
    one_line_error(&o, "not a porodrop repository");
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
}

#[test]
fn usage_errors_are_one_line_naming_the_argument() {
    let dir = tempfile::tempdir().unwrap();
    let cases: &[(&[&str], &str)] = &[
        (&[], "missing command"),
        (&["simulat"], "simulat"),
        (&["simulate", "--bogus"], "--bogus"),
        (&["simulate", "--pe", "six"], "six"),
        (&["simulate", "--n"], "--n"),
        (&["figure"], "<ID>"),
        (&["figure", "fig1", "--jobs", "0"], "--jobs"),
        (&["bench", "--force"], "--force"),
        (&["bench", "--jobs", "2"], "--jobs"),
        (&["bench", "-v"], "-v"),
    ];
    for (args, needle) in cases {
        one_line_error(&run_in(dir.path(), args), needle);
    }
}

#[test]
fn help_and_version_still_succeed() {
    let dir = tempfile::tempdir().unwrap();
    for args in [
        &["--help"][..],
        &["simulate", "--help"][..],
        &["--version"][..],
    ] {
        let o = run_in(dir.path(), args);
        assert!(o.status.success(), "{args:?}");
        assert!(!o.stdout.is_empty());
    }
}
