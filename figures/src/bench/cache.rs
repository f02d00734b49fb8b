//! Re-use of the quick bench inside `porodrop figures`.
//!
//! Timings cannot be cached the way results can: a re-used timing is a past
//! measurement, not a new one. So `figures` re-uses the quick bench's files
//! only when nothing that shapes them has changed, and says so:
//!
//! - **Key**: SHA-256 of `porodrop bench cache v1`, the solver version and
//!   revision (the hash of the solver's sources), [`BENCH_SOURCE_HASH`] (the
//!   hash of the bench's own code and the compiler version, `build.rs`), the
//!   bench scene's canonical TOML (`figures/scenes/fig1.toml`), whether it is
//!   the quick plan, and [`machine_id`] (CPU model and logical CPU count):
//!   different code, scene, compiler or CPU re-measures.
//! - **Provenance**: every `summary.json` carries a `provenance` object
//!   (`key`, `measured_at_utc`, `machine`, `solver_revision`); `figures`
//!   prints it on a hit, and the report's "Speed against error" section
//!   states when and on what machine the timings were measured and that a
//!   later `figures` run re-used them rather than measuring again.
//! - **Hit**: `summary.json` readable with the matching `provenance.key`, and
//!   its Parquet and plot present; anything else re-runs the bench. `--force`
//!   always re-runs it.
//!
//! The load of the machine at measurement time is not part of the key (it
//! cannot be known in advance); the timings are of one run, as before.

use crate::figs::common::{bench_name, bench_plot_name, data_root, figure_dir, load_scene};
use sha2::{Digest, Sha256};
use std::path::PathBuf;
use std::time::{SystemTime, UNIX_EPOCH};

/// Hash of the bench's code (`figures/build.rs` lists what it covers).
pub const BENCH_SOURCE_HASH: &str = include_str!(concat!(env!("OUT_DIR"), "/bench_source_hash"));

/// The machine the timings belong to: CPU model name (from `/proc/cpuinfo`,
/// else the architecture) and the number of logical CPUs.
pub fn machine_id() -> String {
    let model = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|t| {
            t.lines()
                .find(|l| l.starts_with("model name"))
                .and_then(|l| l.split_once(':'))
                .map(|(_, v)| v.trim().to_string())
        })
        .unwrap_or_else(|| std::env::consts::ARCH.to_string());
    let cpus = std::thread::available_parallelism().map_or(1, |n| n.get());
    format!("{model}, {cpus} logical CPUs")
}

/// The cache key of the bench (`quick` or full) on this machine (module docs).
pub fn bench_key(quick: bool) -> Result<String, crate::error::FigError> {
    let scene = load_scene("fig1")?;
    let mut h = Sha256::new();
    h.update(b"porodrop bench cache v1\n");
    h.update(
        format!(
            "solver {} revision {}\nbench code {}\nquick {quick}\nmachine {}\n",
            solver::VERSION,
            solver::SOLVER_REVISION,
            BENCH_SOURCE_HASH,
            machine_id()
        )
        .as_bytes(),
    );
    h.update(scene.to_toml().as_bytes());
    Ok(h.finalize().iter().map(|b| format!("{b:02x}")).collect())
}

/// Seconds since the Unix epoch as `YYYY-MM-DDTHH:MM:SSZ` (proleptic
/// Gregorian, UTC; days to civil date after H. Hinnant's `civil_from_days`).
pub fn utc_text(secs: u64) -> String {
    let days = (secs / 86_400) as i64;
    let rem = secs % 86_400;
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + i64::from(m <= 2);
    format!(
        "{y:04}-{m:02}-{d:02}T{:02}:{:02}:{:02}Z",
        rem / 3600,
        (rem / 60) % 60,
        rem % 60
    )
}

/// The `provenance` object of a bench run measured now under `key`.
pub fn provenance(key: &str) -> serde_json::Value {
    let now = SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .map_or(0, |d| d.as_secs());
    serde_json::json!({
        "key": key,
        "measured_at_utc": utc_text(now),
        "machine": machine_id(),
        "solver_revision": solver::SOLVER_REVISION,
        "bench_source_hash": BENCH_SOURCE_HASH,
    })
}

/// The files of the bench in the default places: `summary.json`,
/// `work_precision.parquet` and the plot's PNG.
fn default_files(quick: bool) -> [PathBuf; 3] {
    let dir = data_root().join(bench_name(quick));
    [
        dir.join("summary.json"),
        dir.join("work_precision.parquet"),
        figure_dir().join(format!("{}.png", bench_plot_name(quick))),
    ]
}

/// The `provenance` of the bench's files in the default places if they are
/// a hit for `key` (module docs), else `None`.
pub fn hit(quick: bool, key: &str) -> Option<serde_json::Value> {
    let [summary, parquet, png] = default_files(quick);
    if !parquet.is_file() || !png.is_file() {
        return None;
    }
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(summary).ok()?).ok()?;
    let p = v.get("provenance")?;
    (p.get("key")?.as_str()? == key).then(|| p.clone())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn utc_text_known_instants() {
        assert_eq!(utc_text(0), "1970-01-01T00:00:00Z");
        // 2000-02-29 (a leap day of a century leap year) 12:34:56.
        assert_eq!(utc_text(951_827_696), "2000-02-29T12:34:56Z");
        // 2026-12-15 15:48:05 (the `date` of this change).
        assert_eq!(utc_text(1_797_349_685), "2026-12-15T15:48:05Z");
    }

    #[test]
    fn key_depends_on_plan() {
        let (q, f) = (bench_key(true).unwrap(), bench_key(false).unwrap());
        assert_eq!(q.len(), 64);
        assert_ne!(q, f);
        assert_eq!(q, bench_key(true).unwrap());
    }
}
