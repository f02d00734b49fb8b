//! Build script: the hash of the code behind the benchmark's numbers
//! (`figures::bench::cache::BENCH_SOURCE_HASH`), part of the key under which
//! `porodrop figures` re-uses the quick bench's results instead of
//! re-measuring them (see `src/bench/cache.rs`).
//!
//! SHA-256 over every file under `src/bench/`, `src/io/`, `src/plot/`, and
//! `src/figs/common.rs`, `src/figs/paths.rs` (sorted by path; each as its
//! path, its length and its bytes), this script, `Cargo.toml`, and the
//! compiler's version line (`$RUSTC -V`: a new compiler may change the
//! timings), written to `$OUT_DIR/bench_source_hash`. The solver's own
//! sources are covered by `solver::SOLVER_REVISION`.

use sha2::{Digest, Sha256};
use std::path::{Path, PathBuf};

/// Folders and files of this crate whose code the bench's numbers depend on.
const BENCH_SOURCES: [&str; 5] = [
    "src/bench",
    "src/io",
    "src/plot",
    "src/figs/common.rs",
    "src/figs/paths.rs",
];

fn walk(p: &Path, out: &mut Vec<PathBuf>) {
    if p.is_file() {
        out.push(p.to_path_buf());
        return;
    }
    let Ok(rd) = std::fs::read_dir(p) else {
        return;
    };
    for e in rd.flatten() {
        walk(&e.path(), out);
    }
}

fn main() {
    let root = PathBuf::from(std::env::var("CARGO_MANIFEST_DIR").expect("cargo sets it"));
    let mut files = Vec::new();
    for s in BENCH_SOURCES {
        walk(&root.join(s), &mut files);
        println!("cargo:rerun-if-changed={s}");
    }
    files.sort();
    files.push(root.join("build.rs"));
    files.push(root.join("Cargo.toml"));
    let mut h = Sha256::new();
    for f in &files {
        let bytes = std::fs::read(f).unwrap_or_else(|e| panic!("{}: {e}", f.display()));
        let rel = f.strip_prefix(&root).unwrap_or(f);
        h.update(rel.to_string_lossy().as_bytes());
        h.update((bytes.len() as u64).to_le_bytes());
        h.update(&bytes);
    }
    let rustc = std::env::var("RUSTC").unwrap_or_else(|_| "rustc".into());
    let version = std::process::Command::new(rustc)
        .arg("-V")
        .output()
        .map(|o| String::from_utf8_lossy(&o.stdout).into_owned())
        .unwrap_or_default();
    h.update(version.as_bytes());
    let hex: String = h.finalize().iter().map(|b| format!("{b:02x}")).collect();
    let out = PathBuf::from(std::env::var("OUT_DIR").expect("cargo sets it"));
    std::fs::write(out.join("bench_source_hash"), hex).expect("write $OUT_DIR/bench_source_hash");
    println!("cargo:rerun-if-changed=build.rs");
    println!("cargo:rerun-if-changed=Cargo.toml");
}
