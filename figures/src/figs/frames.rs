//! Parquet frames of a run: provenance metadata and [`Record`] -> DataFrame
//! (unit-named columns; schemas in `data/README.md`).

use super::paths::git_commit;
use crate::error::FigError;
use crate::io::write_parquet_atomic;
use polars::prelude::*;
use solver::diagnostics::Observables;
use solver::record::{FieldSnapshot, Record};
use solver::Scene;
use std::path::Path;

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
