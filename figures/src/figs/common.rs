//! What every figure target shares: locating scene files and output folders,
//! provenance metadata, turning a [`Record`] into Parquet frames, and the
//! summary file.

use crate::io::{write_atomic, write_parquet_atomic};
use polars::prelude::*;
use solver::record::Record;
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

/// `data/<figure>/` under the workspace root.
pub fn data_dir(figure: &str) -> PathBuf {
    workspace_root().join("data").join(figure)
}

/// `paper/figures/` under the workspace root.
pub fn figure_dir() -> PathBuf {
    workspace_root().join("paper").join("figures")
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
    let s = &rec.series;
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
    let m = rec.field_x_um.len();
    let rows = rec.fields.len() * m;
    let mut t = Vec::with_capacity(rows);
    let mut x = Vec::with_capacity(rows);
    let mut c = Vec::with_capacity(rows);
    let mut u = Vec::with_capacity(rows);
    let mut gel = Vec::with_capacity(rows);
    let mut w = Vec::with_capacity(rows);
    let mut dt = Vec::with_capacity(rows);
    for f in &rec.fields {
        for j in 0..m {
            t.push(f.t_s);
            x.push(rec.field_x_um[j]);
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

/// Write `summary.json` (sorted keys, so the bytes are deterministic).
pub fn write_summary(
    path: &Path,
    summary: &BTreeMap<String, serde_json::Value>,
) -> Result<(), FigError> {
    let text = serde_json::to_string_pretty(summary).map_err(|e| FigError::Other(e.to_string()))?;
    write_atomic(path, format!("{text}\n").as_bytes())?;
    Ok(())
}
