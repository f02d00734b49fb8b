//! Build script: the solver's source hash, which the run caches use as the
//! solver revision (`solver::SOLVER_REVISION`), so that a change to any
//! numerics invalidates cached runs without anyone bumping a number.
//!
//! SHA-256 over every file under `src/` (sorted by path; each as its path,
//! its length and its bytes; the scheme tableaux are source there), this
//! script, `Cargo.toml`, and the `Cargo.lock` entries of the numerical
//! dependencies (faer and its kernels), written to `$OUT_DIR/source_hash`.

use sha2::{Digest, Sha256};
use std::path::{Path, PathBuf};

/// Lock-file packages whose code computes solver numbers.
const NUMERIC_DEPS: [&str; 6] = [
    "faer",
    "gemm",
    "nano-gemm",
    "private-gemm",
    "pulp",
    "num-complex",
];

fn walk(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(rd) = std::fs::read_dir(dir) else {
        return;
    };
    for e in rd.flatten() {
        let p = e.path();
        if p.is_dir() {
            walk(&p, out);
        } else {
            out.push(p);
        }
    }
}

fn main() {
    let root = PathBuf::from(std::env::var("CARGO_MANIFEST_DIR").expect("cargo sets it"));
    let mut files = Vec::new();
    walk(&root.join("src"), &mut files);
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
    let lock = root.join("..").join("Cargo.lock");
    if let Ok(text) = std::fs::read_to_string(&lock) {
        for block in text.split("[[package]]") {
            let name = block
                .lines()
                .find_map(|l| l.strip_prefix("name = "))
                .map(|n| n.trim_matches('"'));
            if name.is_some_and(|n| NUMERIC_DEPS.iter().any(|d| n.starts_with(d))) {
                h.update(block.as_bytes());
            }
        }
        println!("cargo:rerun-if-changed={}", lock.display());
    }
    let hex: String = h.finalize().iter().map(|b| format!("{b:02x}")).collect();
    let out = PathBuf::from(std::env::var("OUT_DIR").expect("cargo sets it")).join("source_hash");
    std::fs::write(&out, hex).expect("write $OUT_DIR/source_hash");
    println!("cargo:rerun-if-changed=src");
    println!("cargo:rerun-if-changed=build.rs");
    println!("cargo:rerun-if-changed=Cargo.toml");
}
