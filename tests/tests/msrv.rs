//! The declared minimum supported Rust version (`rust-version` of the
//! workspace `Cargo.toml`) is the true one: the highest `rust-version` of
//! every package the locked build compiles for this host, or of porodrop's
//! own code, whichever is higher.
//!
//! Building with the toolchain at that version is the direct check, but CI
//! has one toolchain (the current stable) and no network for another, so
//! this test checks the two inputs instead:
//! - the dependencies: `cargo metadata` (read-only, from `Cargo.lock`, no
//!   build) lists each package's declared `rust-version`; cargo itself
//!   refuses to build a package on an older toolchain than it declares;
//! - porodrop's own code: [`OWN_CODE_MSRV`], the newest standard-library API
//!   it uses. Clippy's `incompatible_msrv` lint (on in `cargo clippy`, part
//!   of CI) reports any use of an API newer than the declared version.

use std::process::Command;

/// The newest API porodrop's own code uses: `u64::is_multiple_of` /
/// `usize::is_multiple_of` (stable since 1.87; `solver/src/grid.rs`,
/// `solver/src/record.rs`).
const OWN_CODE_MSRV: (u64, u64) = (1, 87);

fn parse_version(v: &str) -> (u64, u64) {
    let mut it = v.trim().split('.').map(|x| x.parse::<u64>().unwrap_or(0));
    (it.next().unwrap_or(0), it.next().unwrap_or(0))
}

fn declared() -> (u64, u64) {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let text = std::fs::read_to_string(root.join("Cargo.toml")).unwrap();
    let v: toml::Value = toml::from_str(&text).unwrap();
    parse_version(
        v["workspace"]["package"]["rust-version"]
            .as_str()
            .expect("workspace.package.rust-version"),
    )
}

fn host() -> String {
    let out = Command::new("rustc")
        .arg("-vV")
        .output()
        .expect("rustc -vV");
    String::from_utf8_lossy(&out.stdout)
        .lines()
        .find_map(|l| l.strip_prefix("host: "))
        .expect("rustc -vV names the host")
        .to_string()
}

#[test]
fn declared_msrv_is_the_highest_rust_version_of_the_build() {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| env!("CARGO").to_string());
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let out = Command::new(cargo)
        .current_dir(&root)
        .args([
            "metadata",
            "--format-version",
            "1",
            "--locked",
            "--offline",
            "--filter-platform",
            &host(),
        ])
        .output()
        .expect("cargo metadata");
    assert!(
        out.status.success(),
        "cargo metadata: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let meta: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let resolved: std::collections::BTreeSet<&str> = meta["resolve"]["nodes"]
        .as_array()
        .unwrap()
        .iter()
        .filter_map(|n| n["id"].as_str())
        .collect();
    let mut highest = ((0, 0), String::from("(none)"));
    for p in meta["packages"].as_array().unwrap() {
        if !p["id"].as_str().is_some_and(|id| resolved.contains(id)) {
            continue;
        }
        if p["source"].is_null() {
            continue; // a workspace member: its rust-version is the declared one
        }
        if let Some(v) = p["rust_version"].as_str() {
            let v2 = parse_version(v);
            if v2 > highest.0 {
                highest = (
                    v2,
                    format!("{} {}", p["name"].as_str().unwrap_or("?"), p["version"]),
                );
            }
        }
    }
    let truth = highest.0.max(OWN_CODE_MSRV);
    println!(
        "declared rust-version {:?}; highest of the dependencies {:?} ({}); own code {:?}",
        declared(),
        highest.0,
        highest.1,
        OWN_CODE_MSRV
    );
    assert_eq!(
        declared(),
        truth,
        "rust-version must be {}.{} (dependencies: {} needs {}.{}; own code {}.{})",
        truth.0,
        truth.1,
        highest.1,
        highest.0 .0,
        highest.0 .1,
        OWN_CODE_MSRV.0,
        OWN_CODE_MSRV.1
    );
}
