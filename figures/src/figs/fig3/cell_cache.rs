//! The per-cell run cache: one Parquet file per simulated cell scene.

#[allow(unused_imports)]
use super::*;

/// The cache key of a cell scene (module docs).
pub fn cell_key(scene: &Scene) -> String {
    crate::figs::cache::scene_hash(b"porodrop fig3 cell v1\n", scene)
}

/// A simulated cell's series (or its failure).
#[derive(Debug, Clone, PartialEq)]
pub struct CellRun {
    /// Cache key.
    pub key: String,
    /// `None` if the run succeeded, else the solver's error.
    pub error: Option<String>,
    /// Sample times (s).
    pub t_s: Vec<f64>,
    /// `X(0, t)` (µm).
    pub position_um: Vec<f64>,
    /// `U(0, t)` (µm/s).
    pub velocity_um_s: Vec<f64>,
    /// Wall time of the simulation when it ran (s).
    pub wall_s: f64,
    /// Read from the cache.
    pub hit: bool,
}

pub(super) fn cache_file(dir: &Path, key: &str) -> PathBuf {
    dir.join(format!("{key}.parquet"))
}

pub(super) fn col(df: &DataFrame, name: &str) -> Result<Vec<f64>, FigError> {
    Ok(df.column(name)?.f64()?.into_no_null_iter().collect())
}

/// Read a cached cell, `None` if absent or stale.
pub fn load_cell(dir: &Path, scene: &Scene) -> Option<CellRun> {
    let key = cell_key(scene);
    let (df, meta) = read_parquet(&cache_file(dir, &key)).ok()?;
    if meta_get(&meta, "porodrop.cache_key") != Some(key.as_str()) {
        return None;
    }
    let error = match meta_get(&meta, "porodrop.status")? {
        "ok" => None,
        _ => Some(meta_get(&meta, "porodrop.error").unwrap_or("").to_string()),
    };
    let wall_s = meta_get(&meta, "porodrop.wall_s")?.parse().ok()?;
    Some(CellRun {
        key,
        error,
        t_s: col(&df, "t_s").ok()?,
        position_um: col(&df, "position_um").ok()?,
        velocity_um_s: col(&df, "boundary_velocity_um_s").ok()?,
        wall_s,
        hit: true,
    })
}

/// Simulate a cell (or read it from the cache) and store it.
pub fn run_cell(dir: &Path, scene: &Scene, force: bool) -> Result<CellRun, FigError> {
    if !force {
        if let Some(r) = load_cell(dir, scene) {
            return Ok(r);
        }
    }
    let key = cell_key(scene);
    let start = Instant::now();
    let (error, t, x, v) = match simulate(scene) {
        Ok(rec) => (
            None,
            rec.series.iter().map(|o| o.t_s).collect(),
            rec.series.iter().map(|o| o.position_um).collect(),
            rec.series
                .iter()
                .map(|o| o.boundary_velocity_um_s)
                .collect(),
        ),
        Err(e @ solver::Error::BlowUp { .. }) => (Some(e.to_string()), vec![], vec![], vec![]),
        Err(e) => return Err(e.into()),
    };
    let wall_s = start.elapsed().as_secs_f64();
    let mut df = DataFrame::new_infer_height(vec![
        Column::new("t_s".into(), &t),
        Column::new("position_um".into(), &x),
        Column::new("boundary_velocity_um_s".into(), &v),
    ])?;
    let meta = vec![
        ("porodrop.cache_key".to_string(), key.clone()),
        (
            "porodrop.status".to_string(),
            if error.is_none() { "ok" } else { "blew_up" }.to_string(),
        ),
        (
            "porodrop.error".to_string(),
            error.clone().unwrap_or_default(),
        ),
        ("porodrop.wall_s".to_string(), format!("{wall_s}")),
        ("porodrop.scene_toml".to_string(), scene.to_toml()),
    ];
    write_parquet_atomic(&cache_file(dir, &key), &mut df, &meta)?;
    Ok(CellRun {
        key,
        error,
        t_s: t,
        position_um: x,
        velocity_um_s: v,
        wall_s,
        hit: false,
    })
}
