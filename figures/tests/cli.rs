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

/// Assert a clean failure: exit code != 0, stderr names `needle`, no panic.
fn fails_naming(out: &Output, needle: &str) {
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success(), "succeeded: {err}");
    assert!(!err.contains("panicked"), "panic: {err}");
    assert!(
        err.contains(needle),
        "stderr does not name `{needle}`: {err}"
    );
}

#[test]
fn invalid_parameters_are_named_and_leave_no_file() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run.parquet");
    let o = out.to_str().unwrap();
    let cases: &[(&[&str], &str)] = &[
        (&["simulate", "--n", "4", "--out", o], "n"),
        (&["simulate", "--gamma", "-1e-5", "--out", o], "gamma"),
        (&["simulate", "--pe", "-2", "--out", o], "pe"),
        (&["simulate", "--dt", "0", "--out", o], "dt_s"),
        (&["simulate", "--dt", "-0.1", "--out", o], "dt_s"),
        (&["simulate", "--t-end", "-5", "--out", o], "t_end_s"),
        (&["simulate", "--scheme", "rk99", "--out", o], "rk99"),
        (
            &["simulate", "--noise", "0.9", "--out", o],
            "antisymmetric_amplitude",
        ),
        (&["simulate", "--out", "x.csv"], ".parquet"),
        (&["simulate", "--pe", "six"], "six"),
        (&["stability", "--n", "2"], "n"),
    ];
    for (args, needle) in cases {
        let r = run(args);
        fails_naming(&r, needle);
        assert!(!out.exists(), "{args:?} left {}", out.display());
    }
}

#[test]
fn bad_config_files_are_rejected() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run.parquet");
    for (text, needle) in [
        ("[params\npe = 6", "TOML"),
        ("[params]\nviscosity = 1.0\n", "viscosity"),
        ("[params]\neta_g = -0.01\n", "eta_g"),
        ("[params]\nrho_g = 1.5\n", "rho_g"),
        ("[params]\ndiffusion_um2_s = 0.0\n", "diffusion_um2_s"),
    ] {
        let cfg = dir.path().join("scene.toml");
        std::fs::write(&cfg, text).unwrap();
        let r = run(&[
            "simulate",
            "--config",
            cfg.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ]);
        let needle = if needle == "TOML" {
            "scene.toml"
        } else {
            needle
        };
        fails_naming(&r, needle);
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
    fails_naming(&r, "blew up at t =");
    assert_eq!(r.status.code(), Some(1));
    assert!(!out.exists(), "a blown-up run wrote its output");
}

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
    let v: serde_json_value::Value = serde_json_value::from_slice(&r.stdout);
    assert!(v.contains("\"steps\":400"), "{}", v.0);
    let s = run(&["stability", "--n", "24", "--json"]);
    assert!(s.status.success());
    let text = String::from_utf8_lossy(&s.stdout);
    assert!(text.contains("\"pe_cr\""), "{text}");
}

/// Minimal JSON check without another dependency: the raw text.
mod serde_json_value {
    pub struct Value(pub String);
    impl Value {
        pub fn contains(&self, s: &str) -> bool {
            self.0.contains(s)
        }
    }
    pub fn from_slice(b: &[u8]) -> Value {
        Value(String::from_utf8_lossy(b).to_string())
    }
}
