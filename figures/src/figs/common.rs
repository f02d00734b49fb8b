//! What every figure target shares: how it is run ([`Ctx`]), what it reports
//! back ([`Outcome`]), and the summary file. The paths ([`super::paths`]),
//! the Parquet frames ([`super::frames`]) and the error type are re-exported
//! here, so a target imports one module.

pub use super::frames::*;
pub use super::paths::*;
pub use crate::error::FigError;

use crate::io::write_atomic;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// How a target is run: from the command line (`--force`, `--jobs`, `-v`).
#[derive(Debug, Clone)]
pub struct Ctx {
    /// The run cache (`<data root>/cache`).
    pub cache: super::cache::Cache,
    /// Re-run every simulation even if cached.
    pub force: bool,
    /// Worker threads for independent runs of one target (≥ 1).
    pub jobs: usize,
    /// Print cache decisions and files written.
    pub verbose: bool,
    /// Only this share of the target's jobs, computed into the cache
    /// (targets with cached jobs; [`super::shard`]).
    pub shard: Option<super::shard::Shard>,
}

impl Ctx {
    /// The default context: cache under [`data_root`], one job.
    pub fn new(force: bool, jobs: usize, verbose: bool) -> Self {
        Ctx {
            cache: super::cache::Cache::new(data_root().join("cache")),
            force,
            jobs: jobs.max(1),
            verbose,
            shard: None,
        }
    }
}

/// What a target reports back to `figures`: its key numbers, the runs it
/// used (cache key and whether it was a hit) and the files it wrote.
#[derive(Debug, Clone, Default)]
pub struct Outcome {
    /// Key numbers, as in `summary.json`.
    pub numbers: BTreeMap<String, f64>,
    /// `(cache key, hit)` of every run the target used.
    pub runs: Vec<(String, bool)>,
    /// Files written.
    pub paths: Vec<PathBuf>,
}

impl Outcome {
    /// What a share of target `id` reports (`super::shard`): the runs it
    /// computed or found in the cache (`runs`, of `total` jobs, each a
    /// `what`), no numbers and no files; one line on stderr says how the
    /// target is then written.
    pub fn of_share(
        id: &str,
        shard: super::shard::Shard,
        runs: Vec<(String, bool)>,
        total: usize,
        what: &str,
    ) -> Outcome {
        eprintln!(
            "{id}: share {}/{}: {} of {total} {what} in the cache; `porodrop figure {id}` writes the target from it",
            shard.index,
            shard.count,
            runs.len(),
        );
        Outcome {
            numbers: BTreeMap::new(),
            runs,
            paths: Vec::new(),
        }
    }

    /// Whether every run came from the cache (true for a target without runs).
    pub fn all_hits(&self) -> bool {
        self.runs.iter().all(|(_, h)| *h)
    }
}

/// Times `t` at which `t >= t_a && t <= t_b`, and the index range of them.
pub fn index_window(t: &[f64], t_a: f64, t_b: f64) -> std::ops::Range<usize> {
    let a = t.iter().position(|&v| v >= t_a).unwrap_or(t.len());
    let b = t.iter().rposition(|&v| v <= t_b).map_or(a, |i| i + 1);
    a..b.max(a)
}

/// A figure's key numbers as the start of its `summary.json` map.
pub fn summary_of(numbers: &BTreeMap<String, f64>) -> BTreeMap<String, serde_json::Value> {
    numbers
        .iter()
        .map(|(k, v)| (k.clone(), serde_json::json!(v)))
        .collect()
}

/// Write `summary.json` (sorted keys, so the bytes are deterministic).
pub fn write_summary(
    path: &Path,
    summary: &BTreeMap<String, serde_json::Value>,
) -> Result<(), FigError> {
    let text = serde_json::to_string_pretty(summary).map_err(|e| FigError::Other(e.to_string()))?;
    write_atomic(path, format!("{text}\n").as_bytes())?;
    Ok(())
}
