//! What every figure target shares: locating scene files and output folders,
//! provenance metadata, turning a [`Record`] into Parquet frames, and the
//! summary file.

use crate::io::{write_atomic, write_parquet_atomic};
use polars::prelude::*;
use solver::diagnostics::Observables;
use solver::record::{FieldSnapshot, Record};
use solver::Scene;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// Errors of a figure target, each naming what went wrong.
#[derive(Debug, thiserror::Error)]
pub enum FigError {
    /// The solver refused or failed.
    #[error(transparent)]
    Solver(#[from] solver::Error),
    /// Reading or writing a file failed.
    #[error(transparent)]
    Io(#[from] crate::io::IoError),
    /// Building a data frame failed.
    #[error("data frame: {0}")]
    Polars(#[from] PolarsError),
    /// Plotting failed.
    #[error("plot: {0}")]
    Plot(String),
    /// Anything else.
    #[error("{0}")]
    Other(String),
}

/// The workspace root (parent of this crate's manifest directory).
pub fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("figures/ has a parent")
        .to_path_buf()
}

/// Path of a committed scene file, `figures/scenes/<name>.toml`.
pub fn scene_path(name: &str) -> PathBuf {
    workspace_root()
        .join("figures")
        .join("scenes")
        .join(format!("{name}.toml"))
}

/// Load and validate a committed scene.
pub fn load_scene(name: &str) -> Result<Scene, FigError> {
    let path = scene_path(name);
    let text = std::fs::read_to_string(&path)
        .map_err(|e| FigError::Other(format!("cannot read {}: {e}", path.display())))?;
    Scene::from_toml(&text).map_err(|e| FigError::Other(format!("{}: {e}", path.display())))
}

/// Environment variable that moves the data root (default `<workspace>/data`).
pub const DATA_DIR_ENV: &str = "PORODROP_DATA_DIR";

/// Environment variable that moves the figure folder (default `<workspace>/paper/figures`).
pub const FIGURE_DIR_ENV: &str = "PORODROP_FIGURE_DIR";

/// Environment variable that moves the reproduction report (default `<workspace>/paper/REPRODUCTION.md`).
pub const REPORT_ENV: &str = "PORODROP_REPORT";

fn env_path(var: &str) -> Option<PathBuf> {
    std::env::var_os(var)
        .filter(|v| !v.is_empty())
        .map(PathBuf::from)
}

/// The data root: `$PORODROP_DATA_DIR` if set, else `<workspace>/data`.
pub fn data_root() -> PathBuf {
    env_path(DATA_DIR_ENV).unwrap_or_else(|| workspace_root().join("data"))
}

/// `<data root>/<figure>/`.
pub fn data_dir(figure: &str) -> PathBuf {
    data_root().join(figure)
}

/// `$PORODROP_FIGURE_DIR` if set, else `paper/figures/` under the workspace root.
pub fn figure_dir() -> PathBuf {
    env_path(FIGURE_DIR_ENV).unwrap_or_else(|| workspace_root().join("paper").join("figures"))
}

/// `$PORODROP_REPORT` if set, else `paper/REPRODUCTION.md` under the workspace root.
pub fn report_path() -> PathBuf {
    env_path(REPORT_ENV).unwrap_or_else(|| workspace_root().join("paper").join("REPRODUCTION.md"))
}

/// How a target is run: from the command line (`--force`, `--jobs`, `-v`).
#[derive(Debug, Clone)]
pub struct Ctx {
    /// The run cache (`<data root>/cache`).
    pub cache: crate::figs::cache::Cache,
    /// Re-run every simulation even if cached.
    pub force: bool,
    /// Worker threads for independent runs of one target (≥ 1).
    pub jobs: usize,
    /// Print cache decisions and files written.
    pub verbose: bool,
}

impl Ctx {
    /// The default context: cache under [`data_root`], one job.
    pub fn new(force: bool, jobs: usize, verbose: bool) -> Self {
        Ctx {
            cache: crate::figs::cache::Cache::new(data_root().join("cache")),
            force,
            jobs: jobs.max(1),
            verbose,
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

/// The git commit of the working tree, when known.
pub fn git_commit() -> String {
    if let Ok(c) = std::env::var("PORODROP_GIT_COMMIT") {
        return c;
    }
    std::process::Command::new("git")
        .args(["rev-parse", "HEAD"])
        .current_dir(workspace_root())
        .output()
        .ok()
        .filter(|o| o.status.success())
        .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
        .unwrap_or_else(|| "unknown".to_string())
}

/// Provenance key-value metadata of every Parquet file of a scene.
pub fn provenance(scene: &Scene, figure: &str) -> Vec<(String, String)> {
    vec![
        ("porodrop.figure".into(), figure.into()),
        ("porodrop.version".into(), env!("CARGO_PKG_VERSION").into()),
        ("porodrop.git_commit".into(), git_commit()),
        ("porodrop.scheme".into(), scene.run.scheme.clone()),
        ("porodrop.dt_s".into(), format!("{}", scene.run.dt_s)),
        ("porodrop.n".into(), format!("{}", scene.params.n)),
        ("porodrop.scene_toml".into(), scene.to_toml()),
    ]
}

/// The scalar time series of a record as a frame (unit-named columns).
pub fn timeseries_frame(rec: &Record) -> Result<DataFrame, FigError> {
    series_frame(&rec.series)
}

/// [`timeseries_frame`] of a slice of observables.
pub fn series_frame(s: &[Observables]) -> Result<DataFrame, FigError> {
    let col = |name: &str, f: &dyn Fn(&solver::diagnostics::Observables) -> f64| {
        Column::new(name.into(), s.iter().map(f).collect::<Vec<f64>>())
    };
    Ok(DataFrame::new_infer_height(vec![
        col("t_s", &|o| o.t_s),
        col("position_um", &|o| o.position_um),
        col("right_boundary_um", &|o| o.right_boundary_um),
        col("boundary_velocity_um_s", &|o| o.boundary_velocity_um_s),
        col("com_velocity_um_s", &|o| o.com_velocity_um_s),
        col("total_regulator_um", &|o| o.total_regulator_um),
        col("c_left", &|o| o.c_left),
        col("c_centre", &|o| o.c_centre),
        col("c_right", &|o| o.c_right),
    ])?)
}

/// The field snapshots of a record in long format: one row per (t, x).
pub fn fields_frame(rec: &Record) -> Result<DataFrame, FigError> {
    snapshots_frame(&rec.field_x_um, &rec.fields)
}

/// [`fields_frame`] of snapshots on the grid `field_x_um` (µm).
pub fn snapshots_frame(
    field_x_um: &[f64],
    fields: &[FieldSnapshot],
) -> Result<DataFrame, FigError> {
    let m = field_x_um.len();
    let rows = fields.len() * m;
    let mut t = Vec::with_capacity(rows);
    let mut x = Vec::with_capacity(rows);
    let mut c = Vec::with_capacity(rows);
    let mut u = Vec::with_capacity(rows);
    let mut gel = Vec::with_capacity(rows);
    let mut w = Vec::with_capacity(rows);
    let mut dt = Vec::with_capacity(rows);
    for f in fields {
        for j in 0..m {
            t.push(f.t_s);
            x.push(field_x_um[j]);
            c.push(f.c[j]);
            u.push(f.u_um[j]);
            gel.push(f.gel_velocity_um_s[j]);
            w.push(f.w_um_s[j]);
            dt.push(f.tension_gradient[j]);
        }
    }
    let lab: Vec<f64> = x.iter().zip(&u).map(|(a, b)| a + b).collect();
    Ok(DataFrame::new_infer_height(vec![
        Column::new("t_s".into(), t),
        Column::new("x_um".into(), x),
        Column::new("lab_x_um".into(), lab),
        Column::new("c".into(), c),
        Column::new("u_um".into(), u),
        Column::new("gel_velocity_um_s".into(), gel),
        Column::new("w_um_s".into(), w),
        Column::new("tension_gradient_kg_um2_s2".into(), dt),
    ])?)
}

/// Write a frame as Parquet with the scene's provenance.
pub fn write_frame(
    path: &Path,
    df: &mut DataFrame,
    scene: &Scene,
    figure: &str,
) -> Result<(), FigError> {
    write_parquet_atomic(path, df, &provenance(scene, figure))?;
    Ok(())
}

/// A figure's key numbers as the start of its `summary.json` map.
pub fn summary_of(numbers: &BTreeMap<String, f64>) -> BTreeMap<String, serde_json::Value> {
    numbers
        .iter()
        .map(|(k, v)| (k.clone(), serde_json::json!(v)))
        .collect()
}

/// The tail of a target that draws from Fig. 1's cached run: write
/// `summary.json` (its key numbers, `scene`, and its time window under
/// `window_key`) into `dir`, and report the data file, the PNG/SVG pair at
/// `stem` and the summary as written.
#[allow(clippy::too_many_arguments)]
pub fn finish_from_fig1_run(
    numbers: BTreeMap<String, f64>,
    run: (String, bool),
    dir: &Path,
    data_file: PathBuf,
    stem: &Path,
    window_key: &str,
    window_s: [f64; 2],
) -> Result<Outcome, FigError> {
    let sum = dir.join("summary.json");
    let mut m = summary_of(&numbers);
    m.insert("scene".into(), serde_json::json!(super::fig1::ID));
    m.insert(window_key.into(), serde_json::json!(window_s));
    write_summary(&sum, &m)?;
    Ok(Outcome {
        numbers,
        runs: vec![run],
        paths: vec![
            data_file,
            stem.with_extension("png"),
            stem.with_extension("svg"),
            sum,
        ],
    })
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
