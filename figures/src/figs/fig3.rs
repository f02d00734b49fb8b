//! Fig. 3: the phase diagram over substrate friction γ and active tension Pe
//! — the class of motion (top) and the mean speed (bottom). The sweep is
//! `figures/scenes/fig3.toml`.
//!
//! **Cells.** Every `(γ, Pe)` of the grid is one cell. Its class:
//! - `HSS`: the homogeneous steady state is linearly stable
//!   (`solver::stability::modes` at the cell's `N`: every non-trivial
//!   eigenvalue has `Re λ < 0`); not simulated;
//! - otherwise the cell's scene is run for `t_end_s` (10 000 s) and the
//!   droplet position `X(0, t)` after the transient is classified by
//!   [`solver::spectrum::excited_modes`]: `non-moving` (`K = 0`), `regular`
//!   (`1 <= K <= 4`), `irregular` (`K >= 5`); `blew-up` if the run failed.
//!
//! **Transient rule.** The first `transient_fraction` (0.5) of the run is
//! discarded: the analysis window is `[t_end / 2, t_end]`.
//!
//! **Per-cell numbers** (over the window): `mean_speed_um_s` the time
//! average of `|U(0, t)|` over the samples; `amplitude_um` half the
//! peak-to-peak range of `X(0, t)`; `dominant_period_s` the period of the
//! strongest spectral mode (null when not moving).
//!
//! **Running.** Cells run in parallel on a rayon pool of `jobs` threads
//! (each run is sequential, so the thread count changes no number), with an
//! indicatif progress bar on stderr. Each simulated cell is cached as
//! `<data root>/cache/fig3/<key>.parquet` (`t_s`, `position_um`,
//! `boundary_velocity_um_s`; status, error and wall time in the metadata),
//! `key` = SHA-256 of `"porodrop fig3 cell v1"`, the solver version and
//! revision, and the cell scene's canonical TOML. An interrupted sweep
//! resumes; a second run is all hits.
//!
//! **Outputs.** `data/fig3/phase_diagram.parquet` (one row per cell, sorted
//! by `(gamma_kg_s, pe)`, byte-identical at any thread count: no timings in
//! it), `data/fig3/pe_cr.parquet` (the stability line),
//! `data/fig3/summary.json` (key numbers, robustness), `data/fig3/timings.json`
//! (wall times: not deterministic), `paper/figures/fig3.{png,svg}`.
//!
//! **Sharding.** `--shard I/N` (`0 <= I < N`; `I` from `SLURM_ARRAY_TASK_ID`
//! when the flag gives only `N`) runs the cells with index `≡ I (mod N)` in
//! the sorted cell list and writes `data/fig3/shards/shard_I_of_N.parquet`;
//! `--merge N` concatenates the `N` shards into `phase_diagram.parquet`
//! (identical bytes to an unsharded run) and then writes the summary and the
//! figure, reading the cached series for the robustness study.

mod draw;

use super::common::{
    data_dir, data_root, figure_dir, git_commit, scene_path, Ctx, FigError, Outcome,
};
use crate::io::parquet::meta_get;
use crate::io::{read_parquet, write_atomic, write_parquet_atomic};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use polars::prelude::*;
use rayon::prelude::*;
use serde::Deserialize;
use solver::record::simulate;
use solver::spectrum::{excited_modes_after, Criteria, Motion};
use solver::stability::{critical_pe, modes, Symmetry};
use solver::{Model, Scene};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

/// Figure id.
pub const ID: &str = "fig3";

// ------------------------------------------------------------ config ----

/// The sweep description `figures/scenes/fig3.toml`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Config {
    /// Scene of every cell before `pe`, `gamma`, `n`, `dt_s` are set.
    pub base: Scene,
    /// The `(γ, Pe)` grid.
    pub grid: GridSpec,
    /// Resolution bands by Pe.
    pub resolution: Vec<Band>,
    /// Transient rule and classifier thresholds.
    pub analysis: Analysis,
    /// The `Pe_cr(γ)` line.
    pub stability: StabilitySpec,
    /// Resolution robustness.
    pub robustness: RobustnessSpec,
}

/// The `(γ, Pe)` grid.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GridSpec {
    /// γ values of the paper's range (kg/s).
    pub gamma_kg_s: Vec<f64>,
    /// γ values below the paper's range (kg/s), marked `beyond_paper`.
    pub beyond_paper_gamma_kg_s: Vec<f64>,
    /// Smallest Pe.
    pub pe_min: f64,
    /// Largest Pe.
    pub pe_max: f64,
    /// Pe step.
    pub pe_step: f64,
}

/// A resolution band: cells with `pe <= pe_max` (first match) use `n`, `dt_s`.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Band {
    /// Upper Pe of the band.
    pub pe_max: f64,
    /// Chebyshev nodes.
    pub n: usize,
    /// Time step (s).
    pub dt_s: f64,
}

/// Transient rule and classifier.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Analysis {
    /// Fraction of the run discarded as transient.
    pub transient_fraction: f64,
    /// Classifier thresholds.
    pub criteria: Criteria,
}

/// The stability line.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StabilitySpec {
    /// Nodes of the stability problem.
    pub n: usize,
    /// Lower Pe bracket.
    pub pe_lo: f64,
    /// Upper Pe bracket.
    pub pe_hi: f64,
    /// Scan step in Pe.
    pub scan_step: f64,
    /// Bisection tolerance in Pe.
    pub tol: f64,
    /// γ points per decade of the line.
    pub points_per_decade: usize,
    /// Smallest positive γ of the line (kg/s); γ = 0 is added.
    pub gamma_min_kg_s: f64,
    /// Largest γ of the line (kg/s).
    pub gamma_max_kg_s: f64,
}

/// Resolution robustness: rows re-run at a finer resolution.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RobustnessSpec {
    /// γ rows re-run (kg/s).
    pub refined_gamma_kg_s: Vec<f64>,
    /// Nodes added.
    pub n_add: usize,
    /// Step multiplier.
    pub dt_factor: f64,
}

impl Config {
    /// Parse and validate.
    pub fn from_toml(text: &str) -> Result<Self, FigError> {
        let c: Config = toml::from_str(text).map_err(|e| FigError::Other(format!("fig3: {e}")))?;
        c.base.validate()?;
        let bad = |m: &str| Err(FigError::Other(format!("fig3 config: {m}")));
        if c.grid.gamma_kg_s.is_empty() || c.grid.pe_step.is_nan() || c.grid.pe_step <= 0.0 {
            return bad("empty grid or non-positive pe_step");
        }
        if c.resolution.is_empty() {
            return bad("no [[resolution]] band");
        }
        if c.resolution.last().map(|b| b.pe_max).unwrap_or(0.0) < c.grid.pe_max {
            return bad("the last resolution band must cover pe_max");
        }
        if !(0.0..1.0).contains(&c.analysis.transient_fraction) {
            return bad("transient_fraction must lie in [0, 1)");
        }
        Ok(c)
    }

    /// The committed `figures/scenes/fig3.toml`.
    pub fn load() -> Result<Self, FigError> {
        let p = scene_path(ID);
        let text = std::fs::read_to_string(&p)
            .map_err(|e| FigError::Other(format!("cannot read {}: {e}", p.display())))?;
        Self::from_toml(&text)
    }

    /// The Pe values of the grid.
    pub fn pe_values(&self) -> Vec<f64> {
        let g = &self.grid;
        let steps = ((g.pe_max - g.pe_min) / g.pe_step + 1e-9).floor() as usize;
        (0..=steps)
            .map(|i| ((g.pe_min + i as f64 * g.pe_step) * 1e9).round() / 1e9)
            .collect()
    }

    /// The resolution band of `pe`.
    pub fn band(&self, pe: f64) -> Band {
        *self
            .resolution
            .iter()
            .find(|b| pe <= b.pe_max + 1e-12)
            .unwrap_or_else(|| self.resolution.last().expect("validated non-empty"))
    }

    /// The scene of one cell.
    pub fn cell_scene(&self, gamma: f64, pe: f64) -> Scene {
        let b = self.band(pe);
        let mut s = self.base.clone();
        s.params.pe = pe;
        s.params.gamma = gamma;
        s.params.n = b.n;
        s.run.dt_s = b.dt_s;
        s
    }

    /// Every cell, sorted by `(γ, Pe)`.
    pub fn cells(&self) -> Vec<Cell> {
        let mut out = Vec::new();
        let mut gs: Vec<(f64, bool)> = self
            .grid
            .gamma_kg_s
            .iter()
            .map(|&g| (g, false))
            .chain(self.grid.beyond_paper_gamma_kg_s.iter().map(|&g| (g, true)))
            .collect();
        gs.sort_by(|a, b| a.0.total_cmp(&b.0));
        gs.dedup_by(|a, b| a.0 == b.0);
        for (g, beyond) in gs {
            for pe in self.pe_values() {
                out.push(Cell {
                    gamma_kg_s: g,
                    pe,
                    beyond_paper: beyond,
                    scene: self.cell_scene(g, pe),
                });
            }
        }
        out
    }
}

/// One `(γ, Pe)` cell.
#[derive(Debug, Clone, PartialEq)]
pub struct Cell {
    /// Substrate friction (kg/s).
    pub gamma_kg_s: f64,
    /// Péclet number.
    pub pe: f64,
    /// Below the paper's γ range.
    pub beyond_paper: bool,
    /// Its scene.
    pub scene: Scene,
}

// ------------------------------------------------------------- paths ----

/// Where a sweep reads and writes.
#[derive(Debug, Clone, PartialEq)]
pub struct Paths {
    /// `data/fig3/`.
    pub data: PathBuf,
    /// The cell cache, `<data root>/cache/fig3/`.
    pub cache: PathBuf,
    /// `paper/figures/` (gets `fig3.png`, `fig3.svg`).
    pub figures: PathBuf,
}

impl Paths {
    /// The default places (honouring `PORODROP_DATA_DIR`, `PORODROP_FIGURE_DIR`).
    pub fn standard() -> Self {
        Paths {
            data: data_dir(ID),
            cache: data_root().join("cache").join(ID),
            figures: figure_dir(),
        }
    }

    /// Everything under one folder (tests): `<root>/fig3`, `<root>/cache/fig3`, `<root>/figures`.
    pub fn under(root: &Path) -> Self {
        Paths {
            data: root.join(ID),
            cache: root.join("cache").join(ID),
            figures: root.join("figures"),
        }
    }

    /// Shard file `shards/shard_I_of_N.parquet`.
    pub fn shard(&self, s: Shard) -> PathBuf {
        self.data
            .join("shards")
            .join(format!("shard_{}_of_{}.parquet", s.index, s.count))
    }
}

/// One share of the sweep: cells with index `≡ index (mod count)`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// `0 <= index < count`.
    pub index: usize,
    /// Number of shards.
    pub count: usize,
}

impl Shard {
    /// Parse `I/N`, or `N` alone with `I` from `SLURM_ARRAY_TASK_ID`.
    pub fn parse(text: &str) -> Result<Shard, FigError> {
        let err = |m: String| FigError::Other(format!("--shard {text}: {m}"));
        let (i, n) = match text.split_once('/') {
            Some((i, n)) => (
                i.trim()
                    .parse::<usize>()
                    .map_err(|e| err(format!("index: {e}")))?,
                n.trim()
                    .parse::<usize>()
                    .map_err(|e| err(format!("count: {e}")))?,
            ),
            None => {
                let n = text
                    .trim()
                    .parse::<usize>()
                    .map_err(|e| err(format!("count: {e}")))?;
                let id = std::env::var("SLURM_ARRAY_TASK_ID")
                    .map_err(|_| err("no index given and SLURM_ARRAY_TASK_ID is not set".into()))?;
                let i = id
                    .trim()
                    .parse::<usize>()
                    .map_err(|e| err(format!("SLURM_ARRAY_TASK_ID={id}: {e}")))?;
                (i, n)
            }
        };
        if n == 0 || i >= n {
            return Err(err(format!("need 0 <= I < N, got I = {i}, N = {n}")));
        }
        Ok(Shard { index: i, count: n })
    }
}

/// How to run.
#[derive(Debug, Clone)]
pub struct Options {
    /// Rayon threads (>= 1).
    pub jobs: usize,
    /// Re-simulate even if cached.
    pub force: bool,
    /// Show the progress bar on stderr.
    pub progress: bool,
    /// Run only this share.
    pub shard: Option<Shard>,
    /// Run the resolution robustness rows.
    pub refined: bool,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            jobs: 1,
            force: false,
            progress: true,
            shard: None,
            refined: true,
        }
    }
}

// -------------------------------------------------------------- cache ----

/// The cache key of a cell scene (module docs).
pub fn cell_key(scene: &Scene) -> String {
    super::cache::scene_hash(b"porodrop fig3 cell v1\n", scene)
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

fn cache_file(dir: &Path, key: &str) -> PathBuf {
    dir.join(format!("{key}.parquet"))
}

fn col(df: &DataFrame, name: &str) -> Result<Vec<f64>, FigError> {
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

// ----------------------------------------------------------- results ----

/// Class of a cell.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Class {
    /// The HSS is linearly stable.
    Hss,
    /// Unstable HSS, `K = 0`.
    NonMoving,
    /// `1 <= K <= 4`.
    Regular,
    /// `K >= 5`.
    Irregular,
    /// The run failed.
    BlewUp,
}

impl Class {
    /// Every class, in legend order.
    pub const ALL: [Class; 5] = [
        Class::Hss,
        Class::NonMoving,
        Class::Regular,
        Class::Irregular,
        Class::BlewUp,
    ];

    /// The label in the Parquet file and the legend.
    pub fn label(self) -> &'static str {
        match self {
            Class::Hss => "HSS",
            Class::NonMoving => "non-moving",
            Class::Regular => "regular",
            Class::Irregular => "irregular",
            Class::BlewUp => "blew-up",
        }
    }

    /// Inverse of [`Class::label`].
    pub fn from_label(s: &str) -> Option<Class> {
        Class::ALL.into_iter().find(|c| c.label() == s)
    }

    fn of_motion(m: Motion) -> Class {
        match m {
            Motion::Rest => Class::NonMoving,
            Motion::Regular => Class::Regular,
            Motion::Irregular => Class::Irregular,
        }
    }
}

/// One row of `phase_diagram.parquet`.
#[derive(Debug, Clone, PartialEq)]
pub struct CellResult {
    /// Substrate friction (kg/s).
    pub gamma_kg_s: f64,
    /// Péclet number.
    pub pe: f64,
    /// Below the paper's γ range.
    pub beyond_paper: bool,
    /// Class.
    pub class: Class,
    /// Excited modes `K` (null for HSS / blew-up).
    pub k_modes: Option<u32>,
    /// Mean `|U(0, t)|` after the transient (µm/s).
    pub mean_speed_um_s: Option<f64>,
    /// Half peak-to-peak of `X(0, t)` after the transient (µm).
    pub amplitude_um: Option<f64>,
    /// Period of the strongest mode (s).
    pub dominant_period_s: Option<f64>,
    /// Start of the analysis window (s).
    pub transient_cut_s: Option<f64>,
    /// Largest HSS growth rate `max Re λ` (1/s).
    pub hss_growth_rate_1_s: f64,
    /// Nodes.
    pub n: u32,
    /// Time step (s).
    pub dt_s: f64,
    /// Cache key of the run (null when not simulated).
    pub cache_key: Option<String>,
}

/// The largest growth rate of the HSS (1/s) at a cell's parameters.
pub fn hss_growth(scene: &Scene) -> Result<f64, FigError> {
    let model = Model::new(scene.params.clone())?;
    let ms = modes(&model)?;
    Ok(ms
        .first()
        .map(|m| m.growth_rate_1_s)
        .unwrap_or(f64::NEG_INFINITY))
}

/// A cell's class, `K` and `[mean speed (µm/s), amplitude (µm), dominant
/// period (s), transient cut (s)]`.
pub type CellNumbers = (Class, Option<u32>, [Option<f64>; 4]);

/// Classify a simulated cell's series.
pub fn analyse(run: &CellRun, t_end_s: f64, analysis: &Analysis) -> Result<CellNumbers, FigError> {
    if run.error.is_some() || run.t_s.is_empty() {
        return Ok((Class::BlewUp, None, [None; 4]));
    }
    let t0 = run.t_s[0];
    let cut = t0 + analysis.transient_fraction * (t_end_s - t0);
    let m = excited_modes_after(&run.t_s, &run.position_um, cut, &analysis.criteria)?;
    let first = run.t_s.iter().position(|&t| t >= cut).unwrap_or(0);
    let v = &run.velocity_um_s[first..];
    let speed = v.iter().map(|a| a.abs()).sum::<f64>() / v.len() as f64;
    Ok((
        Class::of_motion(m.motion()),
        Some(m.k as u32),
        [
            Some(speed),
            Some(m.amplitude_um),
            m.dominant_period_s,
            Some(cut),
        ],
    ))
}

/// Everything one sweep produced.
#[derive(Debug, Clone)]
pub struct Sweep {
    /// Rows, sorted by `(γ, Pe)`.
    pub rows: Vec<CellResult>,
    /// Runs of the simulated cells, by cache key.
    pub runs: BTreeMap<String, CellRun>,
    /// Simulated now / cache hits.
    pub simulated: usize,
    /// Cache hits.
    pub hits: usize,
    /// Wall time of the sweep (s).
    pub wall_s: f64,
}

fn pool(jobs: usize) -> Result<rayon::ThreadPool, FigError> {
    rayon::ThreadPoolBuilder::new()
        .num_threads(jobs.max(1))
        .build()
        .map_err(|e| FigError::Other(format!("thread pool: {e}")))
}

/// Run (or read) `cells` and classify them.
pub fn sweep(
    cfg: &Config,
    cells: &[Cell],
    cache: &Path,
    opts: &Options,
) -> Result<Sweep, FigError> {
    let start = Instant::now();
    let bar = if opts.progress {
        ProgressBar::with_draw_target(Some(cells.len() as u64), ProgressDrawTarget::stderr())
    } else {
        ProgressBar::hidden()
    };
    bar.set_style(
        ProgressStyle::with_template(
            "fig3 [{elapsed_precise}] {bar:30} {pos}/{len} cells, {msg}, ETA {eta}",
        )
        .map_err(|e| FigError::Other(e.to_string()))?,
    );
    let hits = AtomicUsize::new(0);
    let sims = AtomicUsize::new(0);
    bar.set_message("0 cache hits");
    let out: Vec<Result<(CellResult, Option<CellRun>), FigError>> =
        pool(opts.jobs)?.install(|| {
            cells
                .par_iter()
                .map(|c| {
                    let growth = hss_growth(&c.scene)?;
                    let mut row = CellResult {
                        gamma_kg_s: c.gamma_kg_s,
                        pe: c.pe,
                        beyond_paper: c.beyond_paper,
                        class: Class::Hss,
                        k_modes: None,
                        mean_speed_um_s: None,
                        amplitude_um: None,
                        dominant_period_s: None,
                        transient_cut_s: None,
                        hss_growth_rate_1_s: growth,
                        n: c.scene.params.n as u32,
                        dt_s: c.scene.run.dt_s,
                        cache_key: None,
                    };
                    let mut run = None;
                    if growth >= 0.0 {
                        let r = run_cell(cache, &c.scene, opts.force)?;
                        if r.hit {
                            hits.fetch_add(1, Ordering::Relaxed);
                        } else {
                            sims.fetch_add(1, Ordering::Relaxed);
                        }
                        let (class, k, [sp, amp, per, cut]) =
                            analyse(&r, c.scene.run.t_end_s, &cfg.analysis)?;
                        row.class = class;
                        row.k_modes = k;
                        row.mean_speed_um_s = sp;
                        row.amplitude_um = amp;
                        row.dominant_period_s = per;
                        row.transient_cut_s = cut;
                        row.cache_key = Some(r.key.clone());
                        run = Some(r);
                    }
                    bar.set_message(format!("{} cache hits", hits.load(Ordering::Relaxed)));
                    bar.inc(1);
                    Ok((row, run))
                })
                .collect()
        });
    bar.finish();
    let mut rows = Vec::new();
    let mut runs = BTreeMap::new();
    for r in out {
        let (row, run) = r?;
        rows.push(row);
        if let Some(run) = run {
            runs.insert(run.key.clone(), run);
        }
    }
    sort_rows(&mut rows);
    Ok(Sweep {
        rows,
        runs,
        simulated: sims.into_inner(),
        hits: hits.into_inner(),
        wall_s: start.elapsed().as_secs_f64(),
    })
}

fn sort_rows(rows: &mut [CellResult]) {
    rows.sort_by(|a, b| {
        a.gamma_kg_s
            .total_cmp(&b.gamma_kg_s)
            .then(a.pe.total_cmp(&b.pe))
    });
}

// ------------------------------------------------------------ parquet ----

/// The rows as a frame (the schema of `phase_diagram.parquet`).
pub fn rows_frame(rows: &[CellResult]) -> Result<DataFrame, FigError> {
    let f = |g: &dyn Fn(&CellResult) -> f64| rows.iter().map(g).collect::<Vec<f64>>();
    let o = |g: &dyn Fn(&CellResult) -> Option<f64>| rows.iter().map(g).collect::<Vec<_>>();
    Ok(DataFrame::new_infer_height(vec![
        Column::new("gamma_kg_s".into(), f(&|r| r.gamma_kg_s)),
        Column::new("pe".into(), f(&|r| r.pe)),
        Column::new(
            "beyond_paper".into(),
            rows.iter().map(|r| r.beyond_paper).collect::<Vec<bool>>(),
        ),
        Column::new(
            "class".into(),
            rows.iter().map(|r| r.class.label()).collect::<Vec<&str>>(),
        ),
        Column::new(
            "k_modes".into(),
            rows.iter().map(|r| r.k_modes).collect::<Vec<Option<u32>>>(),
        ),
        Column::new("mean_speed_um_s".into(), o(&|r| r.mean_speed_um_s)),
        Column::new("amplitude_um".into(), o(&|r| r.amplitude_um)),
        Column::new("dominant_period_s".into(), o(&|r| r.dominant_period_s)),
        Column::new("transient_cut_s".into(), o(&|r| r.transient_cut_s)),
        Column::new("hss_growth_rate_1_s".into(), f(&|r| r.hss_growth_rate_1_s)),
        Column::new("n".into(), rows.iter().map(|r| r.n).collect::<Vec<u32>>()),
        Column::new("dt_s".into(), f(&|r| r.dt_s)),
        Column::new(
            "cache_key".into(),
            rows.iter()
                .map(|r| r.cache_key.clone())
                .collect::<Vec<Option<String>>>(),
        ),
    ])?)
}

/// Inverse of [`rows_frame`].
pub fn frame_rows(df: &DataFrame) -> Result<Vec<CellResult>, FigError> {
    let g = |n: &str| -> Result<Vec<Option<f64>>, FigError> {
        let ca = df.column(n)?.f64()?;
        Ok((0..ca.len()).map(|i| ca.get(i)).collect())
    };
    let (gamma, pe) = (g("gamma_kg_s")?, g("pe")?);
    let (sp, amp, per, cut) = (
        g("mean_speed_um_s")?,
        g("amplitude_um")?,
        g("dominant_period_s")?,
        g("transient_cut_s")?,
    );
    let (growth, dt) = (g("hss_growth_rate_1_s")?, g("dt_s")?);
    let beyond: Vec<Option<bool>> = {
        let ca = df.column("beyond_paper")?.bool()?;
        (0..ca.len()).map(|i| ca.get(i)).collect()
    };
    let class: Vec<Option<&str>> = {
        let ca = df.column("class")?.str()?;
        (0..ca.len()).map(|i| ca.get(i)).collect()
    };
    let k: Vec<Option<u32>> = {
        let ca = df.column("k_modes")?.u32()?;
        (0..ca.len()).map(|i| ca.get(i)).collect()
    };
    let n: Vec<Option<u32>> = {
        let ca = df.column("n")?.u32()?;
        (0..ca.len()).map(|i| ca.get(i)).collect()
    };
    let key: Vec<Option<&str>> = {
        let ca = df.column("cache_key")?.str()?;
        (0..ca.len()).map(|i| ca.get(i)).collect()
    };
    let miss = || FigError::Other("phase diagram: unexpected null".into());
    (0..df.height())
        .map(|i| {
            Ok(CellResult {
                gamma_kg_s: gamma[i].ok_or_else(miss)?,
                pe: pe[i].ok_or_else(miss)?,
                beyond_paper: beyond[i].ok_or_else(miss)?,
                class: class[i]
                    .and_then(Class::from_label)
                    .ok_or_else(|| FigError::Other(format!("bad class {:?}", class[i])))?,
                k_modes: k[i],
                mean_speed_um_s: sp[i],
                amplitude_um: amp[i],
                dominant_period_s: per[i],
                transient_cut_s: cut[i],
                hss_growth_rate_1_s: growth[i].ok_or_else(miss)?,
                n: n[i].ok_or_else(miss)?,
                dt_s: dt[i].ok_or_else(miss)?,
                cache_key: key[i].map(str::to_string),
            })
        })
        .collect()
}

/// Provenance of fig3's Parquet files (no timings: deterministic).
pub fn metadata(cfg_text: &str) -> Vec<(String, String)> {
    vec![
        ("porodrop.figure".into(), ID.into()),
        ("porodrop.version".into(), env!("CARGO_PKG_VERSION").into()),
        (
            "porodrop.solver".into(),
            format!("{} revision {}", solver::VERSION, solver::SOLVER_REVISION),
        ),
        ("porodrop.git_commit".into(), git_commit()),
        ("porodrop.fig3_config".into(), cfg_text.into()),
    ]
}

// ---------------------------------------------------------- stability ----

/// `Pe_cr` of both symmetry classes at one γ.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PeCr {
    /// Substrate friction (kg/s).
    pub gamma_kg_s: f64,
    /// Symmetric class (None: stable up to `pe_hi`).
    pub symmetric: Option<f64>,
    /// Antisymmetric class.
    pub antisymmetric: Option<f64>,
}

impl PeCr {
    /// Where the HSS loses stability: the smaller of the two.
    pub fn overall(&self) -> Option<f64> {
        match (self.symmetric, self.antisymmetric) {
            (Some(a), Some(b)) => Some(a.min(b)),
            (a, b) => a.or(b),
        }
    }
}

/// `Pe_cr` at `gamma` with the `[stability]` settings.
pub fn pe_cr(cfg: &Config, gamma: f64) -> Result<PeCr, FigError> {
    let s = &cfg.stability;
    let mut p = cfg.base.params.clone();
    p.gamma = gamma;
    p.n = s.n;
    let one = |sym| -> Result<Option<f64>, FigError> {
        Ok(critical_pe(&p, sym, s.pe_lo, s.pe_hi, s.scan_step, s.tol)?.pe_cr)
    };
    Ok(PeCr {
        gamma_kg_s: gamma,
        symmetric: one(Symmetry::Symmetric)?,
        antisymmetric: one(Symmetry::Antisymmetric)?,
    })
}

/// The γ values of the line: 0, then `points_per_decade` per decade.
pub fn line_gammas(cfg: &Config) -> Vec<f64> {
    let s = &cfg.stability;
    let (a, b) = (s.gamma_min_kg_s.log10(), s.gamma_max_kg_s.log10());
    let k = ((b - a) * s.points_per_decade as f64).round() as usize;
    let mut v = vec![0.0];
    v.extend((0..=k).map(|i| 10f64.powf(a + (b - a) * i as f64 / k.max(1) as f64)));
    v
}

/// The `Pe_cr(γ)` line, on `jobs` threads.
pub fn pe_cr_line(cfg: &Config, gammas: &[f64], jobs: usize) -> Result<Vec<PeCr>, FigError> {
    pool(jobs)?.install(|| gammas.par_iter().map(|&g| pe_cr(cfg, g)).collect())
}

fn line_frame(line: &[PeCr]) -> Result<DataFrame, FigError> {
    Ok(DataFrame::new_infer_height(vec![
        Column::new(
            "gamma_kg_s".into(),
            line.iter().map(|p| p.gamma_kg_s).collect::<Vec<f64>>(),
        ),
        Column::new(
            "pe_cr".into(),
            line.iter().map(|p| p.overall()).collect::<Vec<_>>(),
        ),
        Column::new(
            "pe_cr_symmetric".into(),
            line.iter().map(|p| p.symmetric).collect::<Vec<_>>(),
        ),
        Column::new(
            "pe_cr_antisymmetric".into(),
            line.iter().map(|p| p.antisymmetric).collect::<Vec<_>>(),
        ),
    ])?)
}

// --------------------------------------------------------- robustness ----

/// Class changes of the simulated cells when one analysis choice changes.
pub fn reclassify(
    cfg: &Config,
    rows: &[CellResult],
    runs: &BTreeMap<String, CellRun>,
    analysis: &Analysis,
) -> Result<Vec<(f64, f64, Class, Class)>, FigError> {
    let mut changed = Vec::new();
    for r in rows {
        let Some(key) = &r.cache_key else { continue };
        let Some(run) = runs.get(key) else {
            return Err(FigError::Other(format!("run {key} missing")));
        };
        let (c, _, _) = analyse(run, cfg.base.run.t_end_s, analysis)?;
        if c != r.class {
            changed.push((r.gamma_kg_s, r.pe, r.class, c));
        }
    }
    Ok(changed)
}

fn changes_json(ch: &[(f64, f64, Class, Class)], of: usize) -> serde_json::Value {
    serde_json::json!({
        "changed": ch.len(),
        "of_simulated": of,
        "cells": ch.iter().map(|(g, p, a, b)| serde_json::json!({
            "gamma_kg_s": g, "pe": p, "from": a.label(), "to": b.label()
        })).collect::<Vec<_>>(),
    })
}

/// The robustness study: analysis variants on the cached series, and
/// (when `refined`) the `[robustness]` rows re-run at a finer resolution.
pub fn robustness(
    cfg: &Config,
    sw: &Sweep,
    cache: &Path,
    opts: &Options,
) -> Result<serde_json::Value, FigError> {
    let base = cfg.analysis;
    let sim = sw.rows.iter().filter(|r| r.cache_key.is_some()).count();
    let mut out = serde_json::Map::new();
    let mut variant = |name: &str, a: Analysis| -> Result<(), FigError> {
        let ch = reclassify(cfg, &sw.rows, &sw.runs, &a)?;
        out.insert(name.into(), changes_json(&ch, sim));
        Ok(())
    };
    let c = base.criteria;
    let with = |f: &dyn Fn(&mut Analysis)| {
        let mut a = base;
        f(&mut a);
        a
    };
    variant(
        "threshold_x10",
        with(&|a| a.criteria.relative_power_threshold = 10.0 * c.relative_power_threshold),
    )?;
    variant(
        "threshold_div10",
        with(&|a| a.criteria.relative_power_threshold = 0.1 * c.relative_power_threshold),
    )?;
    variant(
        "rest_amplitude_x10",
        with(&|a| a.criteria.rest_amplitude_um = 10.0 * c.rest_amplitude_um),
    )?;
    variant(
        "rest_amplitude_div10",
        with(&|a| a.criteria.rest_amplitude_um = 0.1 * c.rest_amplitude_um),
    )?;
    variant(
        "resolution_bins_1",
        with(&|a| a.criteria.resolution_bins = 1.0),
    )?;
    variant(
        "resolution_bins_4",
        with(&|a| a.criteria.resolution_bins = 4.0),
    )?;
    variant(
        "window_last_quarter",
        with(&|a| a.transient_fraction = 0.75),
    )?;
    variant(
        "window_last_three_quarters",
        with(&|a| a.transient_fraction = 0.25),
    )?;
    if opts.refined && !cfg.robustness.refined_gamma_kg_s.is_empty() {
        let rb = &cfg.robustness;
        let mut fine = cfg.clone();
        for b in &mut fine.resolution {
            b.n += rb.n_add;
            b.dt_s *= rb.dt_factor;
        }
        let cells: Vec<Cell> = fine
            .cells()
            .into_iter()
            .filter(|c| rb.refined_gamma_kg_s.contains(&c.gamma_kg_s))
            .collect();
        let fs = sweep(&fine, &cells, cache, opts)?;
        let mut ch = Vec::new();
        let mut speed = Vec::new();
        for f in &fs.rows {
            if let Some(r) = sw
                .rows
                .iter()
                .find(|r| r.gamma_kg_s == f.gamma_kg_s && r.pe == f.pe)
            {
                if r.class != f.class {
                    ch.push((r.gamma_kg_s, r.pe, r.class, f.class));
                }
                if let (Some(a), Some(b)) = (r.mean_speed_um_s, f.mean_speed_um_s) {
                    speed.push((b - a).abs());
                }
            }
        }
        let mut j = changes_json(&ch, fs.rows.len());
        j["refined_n_add"] = serde_json::json!(rb.n_add);
        j["refined_dt_factor"] = serde_json::json!(rb.dt_factor);
        j["gamma_kg_s"] = serde_json::json!(rb.refined_gamma_kg_s);
        j["max_abs_mean_speed_change_um_s"] =
            serde_json::json!(speed.iter().cloned().fold(0.0, f64::max));
        out.insert("resolution_refined".into(), j);
    }
    Ok(serde_json::Value::Object(out))
}

// ------------------------------------------------------------ summary ----

fn near(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * b.abs().max(1e-300)
}

fn row_at(rows: &[CellResult], gamma: f64, pe: f64) -> Option<&CellResult> {
    rows.iter()
        .find(|r| near(r.gamma_kg_s, gamma) && (r.pe - pe).abs() < 1e-9)
}

/// The key numbers of `summary.json` (see `figures/scenes/fig3_claims_note.md`).
pub fn summary(
    rows: &[CellResult],
    line: &[PeCr],
    pe_cr_cells: &BTreeMap<String, PeCr>,
) -> BTreeMap<String, serde_json::Value> {
    use serde_json::json;
    let mut m = BTreeMap::new();
    let count = |paper: bool| {
        let mut c = BTreeMap::new();
        for k in Class::ALL {
            let n = rows
                .iter()
                .filter(|r| r.class == k && r.beyond_paper != paper)
                .count();
            c.insert(k.label().to_string(), n);
        }
        c
    };
    m.insert("class_counts_paper_range".into(), json!(count(true)));
    m.insert("class_counts_beyond_paper".into(), json!(count(false)));
    m.insert("cells".into(), json!(rows.len()));
    if let Some(p) = pe_cr_cells.get("1e-5") {
        m.insert("pe_cr_gamma_1e-5".into(), json!(p.overall()));
        m.insert("pe_cr_symmetric_gamma_1e-5".into(), json!(p.symmetric));
        m.insert(
            "pe_cr_antisymmetric_gamma_1e-5".into(),
            json!(p.antisymmetric),
        );
    }
    if let Some(p) = pe_cr_cells.get("1e-2") {
        m.insert("pe_cr_gamma_1e-2".into(), json!(p.overall()));
    }
    let g2 = rows
        .iter()
        .filter(|r| near(r.gamma_kg_s, 1e-2))
        .collect::<Vec<_>>();
    m.insert(
        "hss_always_stable_gamma_1e-2".into(),
        json!(!g2.is_empty() && g2.iter().all(|r| r.class == Class::Hss)),
    );
    m.insert(
        "pe_cr_line".into(),
        json!(line
            .iter()
            .map(|p| json!({"gamma_kg_s": p.gamma_kg_s, "pe_cr": p.overall()}))
            .collect::<Vec<_>>()),
    );
    // Pe 6.5: speeds over γ; paper: at rest for γ <= 1e-5 and γ >= 5e-4,
    // ≈ 2 µm/s in between.
    let speeds = |pe: f64| {
        rows.iter()
            .filter(|r| (r.pe - pe).abs() < 1e-9 && !r.beyond_paper)
            .map(|r| (r.gamma_kg_s, r.mean_speed_um_s.unwrap_or(0.0), r.class))
            .collect::<Vec<_>>()
    };
    let s65 = speeds(6.5);
    let between: Vec<f64> = s65
        .iter()
        .filter(|(g, _, _)| *g > 1e-5 * 1.0001 && *g < 5e-4 * 0.9999)
        .map(|(_, s, _)| *s)
        .collect();
    m.insert(
        "pe6.5_speed_by_gamma".into(),
        json!(s65
            .iter()
            .map(|(g, s, c)| json!({"gamma_kg_s": g, "mean_speed_um_s": s, "class": c.label()}))
            .collect::<Vec<_>>()),
    );
    m.insert(
        "pe6.5_mean_speed_between_1e-5_and_5e-4_um_s".into(),
        json!(if between.is_empty() {
            None
        } else {
            Some(between.iter().sum::<f64>() / between.len() as f64)
        }),
    );
    m.insert(
        "pe6.5_rest_at_gamma_le_1e-5_and_ge_5e-4".into(),
        json!(s65
            .iter()
            .filter(|(g, _, _)| *g <= 1e-5 * 1.0001 || *g >= 5e-4 * 0.9999)
            .all(|(_, _, c)| matches!(c, Class::Hss | Class::NonMoving))),
    );
    m.insert(
        "pe6.5_moving_strictly_between_1e-5_and_5e-4".into(),
        json!(s65
            .iter()
            .filter(|(g, _, _)| *g > 1e-5 * 1.0001 && *g < 5e-4 * 0.9999)
            .all(|(_, _, c)| matches!(c, Class::Regular | Class::Irregular))),
    );
    for pe in [8.5, 12.5] {
        let s = speeds(pe);
        if let Some((g, v, _)) = s.iter().cloned().max_by(|a, b| a.1.total_cmp(&b.1)) {
            m.insert(format!("max_speed_pe{pe}_um_s"), json!(v));
            m.insert(format!("max_speed_pe{pe}_at_gamma_kg_s"), json!(g));
        }
    }
    // Irregular band: at γ = 5e-5 for Pe >= 11; none at larger γ.
    let at = |g: f64| {
        rows.iter()
            .filter(move |r| near(r.gamma_kg_s, g))
            .collect::<Vec<_>>()
    };
    let r5 = at(5e-5);
    let hi: Vec<_> = r5.iter().filter(|r| r.pe >= 11.0 - 1e-9).collect();
    m.insert(
        "gamma_5e-5_irregular_fraction_pe_ge_11".into(),
        json!(
            hi.iter().filter(|r| r.class == Class::Irregular).count() as f64
                / hi.len().max(1) as f64
        ),
    );
    m.insert(
        "irregular_cells_gamma_gt_5e-5".into(),
        json!(rows
            .iter()
            .filter(|r| r.gamma_kg_s > 5e-5 * 1.0001 && r.class == Class::Irregular)
            .count()),
    );
    m.insert(
        "lowest_irregular_pe_by_gamma".into(),
        json!(rows.iter().filter(|r| r.class == Class::Irregular).fold(
            BTreeMap::<String, f64>::new(),
            |mut acc, r| {
                let e = acc.entry(format!("{:e}", r.gamma_kg_s)).or_insert(r.pe);
                *e = e.min(r.pe);
                acc
            }
        )),
    );
    // γ = 1e-5 column in detail.
    let r1 = at(1e-5);
    m.insert(
        "gamma_1e-5_by_pe".into(),
        json!(r1
            .iter()
            .map(|r| json!({
                "pe": r.pe, "class": r.class.label(), "k_modes": r.k_modes,
                "mean_speed_um_s": r.mean_speed_um_s,
                "dominant_period_s": r.dominant_period_s,
                "amplitude_um": r.amplitude_um,
            }))
            .collect::<Vec<_>>()),
    );
    let cls = |pe: f64| row_at(rows, 1e-5, pe).map(|r| r.class);
    let first_unstable = r1.iter().find(|r| r.class != Class::Hss);
    m.insert(
        "gamma_1e-5_first_unstable_pe".into(),
        json!(first_unstable.map(|r| r.pe)),
    );
    m.insert(
        "gamma_1e-5_regular_just_above_pe_cr".into(),
        json!(first_unstable.map(|r| r.class == Class::Regular)),
    );
    m.insert(
        "gamma_1e-5_first_unstable_period_s".into(),
        json!(first_unstable.and_then(|r| r.dominant_period_s)),
    );
    let lo_moving_end = 7.5;
    m.insert(
        "gamma_1e-5_non_moving_between_pe_cr_and_7.5".into(),
        json!(r1
            .iter()
            .any(|r| r.pe < lo_moving_end && r.class == Class::NonMoving)),
    );
    m.insert(
        "gamma_1e-5_moving_for_all_pe_ge_7.5".into(),
        json!(r1
            .iter()
            .filter(|r| r.pe >= lo_moving_end - 1e-9)
            .all(|r| matches!(r.class, Class::Regular | Class::Irregular))),
    );
    m.insert(
        "gamma_1e-5_regular_pe_8.5_and_9".into(),
        json!(cls(8.5) == Some(Class::Regular) && cls(9.0) == Some(Class::Regular)),
    );
    for pe in [8.5, 9.0, 11.5, 12.0, 12.5, 13.0] {
        m.insert(
            format!("gamma_1e-5_pe{pe}_dominant_period_s"),
            json!(row_at(rows, 1e-5, pe).and_then(|r| r.dominant_period_s)),
        );
    }
    m.insert(
        "gamma_1e-5_irregular_pe_9.5_to_11".into(),
        json!([9.5, 10.0, 10.5, 11.0]
            .iter()
            .all(|&p| cls(p) == Some(Class::Irregular))),
    );
    m.insert(
        "gamma_1e-5_regular_pe_ge_11.5".into(),
        json!(r1
            .iter()
            .filter(|r| r.pe >= 11.5 - 1e-9)
            .all(|r| r.class == Class::Regular)),
    );
    m
}

// ---------------------------------------------------------------- run ----

/// What [`run`] wrote and measured.
#[derive(Debug, Clone, Default)]
pub struct Report {
    /// Files written.
    pub paths: Vec<PathBuf>,
    /// Cells simulated now.
    pub simulated: usize,
    /// Cache hits.
    pub hits: usize,
    /// `(cache key, hit)` of every simulated cell.
    pub runs: Vec<(String, bool)>,
    /// Wall time (s).
    pub wall_s: f64,
    /// Class counts (all cells).
    pub counts: BTreeMap<String, usize>,
}

fn write_json(path: &Path, v: &impl serde::Serialize) -> Result<(), FigError> {
    let text = serde_json::to_string_pretty(v).map_err(|e| FigError::Other(e.to_string()))?;
    write_atomic(path, format!("{text}\n").as_bytes())?;
    Ok(())
}

/// The whole target with the committed config: a full run, one shard, or a merge.
pub fn run_standard(opts: &Options, merge: Option<usize>) -> Result<Report, FigError> {
    let text = std::fs::read_to_string(scene_path(ID))
        .map_err(|e| FigError::Other(format!("cannot read {}: {e}", scene_path(ID).display())))?;
    let cfg = Config::from_toml(&text)?;
    match merge {
        Some(n) => merge_shards(&cfg, &text, &Paths::standard(), opts, n),
        None => run(&cfg, &text, &Paths::standard(), opts),
    }
}

/// Run the sweep (or one shard of it) with `cfg` (whose TOML text is
/// `cfg_text`, stored as provenance) and write the outputs under `paths`.
pub fn run(
    cfg: &Config,
    cfg_text: &str,
    paths: &Paths,
    opts: &Options,
) -> Result<Report, FigError> {
    let start = Instant::now();
    let all = cfg.cells();
    let cells: Vec<Cell> = match opts.shard {
        Some(s) => all
            .into_iter()
            .enumerate()
            .filter(|(i, _)| i % s.count == s.index)
            .map(|(_, c)| c)
            .collect(),
        None => all,
    };
    let sw = sweep(cfg, &cells, &paths.cache, opts)?;
    let meta = metadata(cfg_text);
    let mut report = Report {
        simulated: sw.simulated,
        hits: sw.hits,
        runs: sw.runs.values().map(|r| (r.key.clone(), r.hit)).collect(),
        ..Default::default()
    };
    if let Some(s) = opts.shard {
        let p = paths.shard(s);
        write_parquet_atomic(&p, &mut rows_frame(&sw.rows)?, &meta)?;
        report.paths.push(p);
        report.wall_s = start.elapsed().as_secs_f64();
        return Ok(report);
    }
    finish(cfg, &meta, paths, opts, sw, start, &mut report)?;
    Ok(report)
}

/// Combine `n` shard files into the outputs of an unsharded run.
pub fn merge_shards(
    cfg: &Config,
    cfg_text: &str,
    paths: &Paths,
    opts: &Options,
    n: usize,
) -> Result<Report, FigError> {
    let start = Instant::now();
    let mut rows = Vec::new();
    for i in 0..n {
        let p = paths.shard(Shard { index: i, count: n });
        let (df, _) = read_parquet(&p)?;
        rows.extend(frame_rows(&df)?);
    }
    sort_rows(&mut rows);
    let expect = cfg.cells();
    if rows.len() != expect.len()
        || rows
            .iter()
            .zip(&expect)
            .any(|(r, c)| r.gamma_kg_s != c.gamma_kg_s || r.pe != c.pe)
    {
        return Err(FigError::Other(format!(
            "fig3 merge: the {n} shards hold {} cells, the grid has {} (or they differ)",
            rows.len(),
            expect.len()
        )));
    }
    let mut runs = BTreeMap::new();
    for (r, c) in rows.iter().zip(&expect) {
        if r.cache_key.is_some() {
            let run = load_cell(&paths.cache, &c.scene).ok_or_else(|| {
                FigError::Other(format!(
                    "fig3 merge: cell (γ {}, Pe {}) is not in the cache {}",
                    c.gamma_kg_s,
                    c.pe,
                    paths.cache.display()
                ))
            })?;
            runs.insert(run.key.clone(), run);
        }
    }
    let sw = Sweep {
        rows,
        runs,
        simulated: 0,
        hits: 0,
        wall_s: 0.0,
    };
    let mut report = Report::default();
    finish(
        cfg,
        &metadata(cfg_text),
        paths,
        opts,
        sw,
        start,
        &mut report,
    )?;
    Ok(report)
}

fn finish(
    cfg: &Config,
    meta: &[(String, String)],
    paths: &Paths,
    opts: &Options,
    sw: Sweep,
    start: Instant,
    report: &mut Report,
) -> Result<(), FigError> {
    let pd = paths.data.join("phase_diagram.parquet");
    write_parquet_atomic(&pd, &mut rows_frame(&sw.rows)?, meta)?;
    let t_line = Instant::now();
    let mut gammas = line_gammas(cfg);
    for g in [1e-5, 1e-2] {
        if !gammas.iter().any(|&x| near(x, g)) {
            gammas.push(g);
        }
    }
    gammas.sort_by(|a, b| a.total_cmp(b));
    let line = pe_cr_line(cfg, &gammas, opts.jobs)?;
    let line_s = t_line.elapsed().as_secs_f64();
    let lp = paths.data.join("pe_cr.parquet");
    write_parquet_atomic(&lp, &mut line_frame(&line)?, meta)?;
    let mut named = BTreeMap::new();
    for (name, g) in [("1e-5", 1e-5), ("1e-2", 1e-2)] {
        if let Some(p) = line.iter().find(|p| near(p.gamma_kg_s, g)) {
            named.insert(name.to_string(), *p);
        }
    }
    let t_rob = Instant::now();
    let rob = robustness(cfg, &sw, &paths.cache, opts)?;
    let rob_s = t_rob.elapsed().as_secs_f64();
    let mut sum = summary(&sw.rows, &line, &named);
    sum.insert("robustness".into(), rob);
    sum.insert(
        "definitions".into(),
        serde_json::json!({
            "transient_fraction": cfg.analysis.transient_fraction,
            "criteria": {
                "relative_power_threshold": cfg.analysis.criteria.relative_power_threshold,
                "rest_amplitude_um": cfg.analysis.criteria.rest_amplitude_um,
                "resolution_bins": cfg.analysis.criteria.resolution_bins,
            },
            "t_end_s": cfg.base.run.t_end_s,
            "sample_s": cfg.base.run.sample_s,
            "resolution": cfg.resolution.iter().map(|b| serde_json::json!({
                "pe_max": b.pe_max, "n": b.n, "dt_s": b.dt_s})).collect::<Vec<_>>(),
            "initial": {
                "symmetric_amplitude": cfg.base.initial.symmetric_amplitude,
                "antisymmetric_amplitude": cfg.base.initial.antisymmetric_amplitude,
                "seed": cfg.base.initial.seed,
            },
        }),
    );
    let sp = paths.data.join("summary.json");
    write_json(&sp, &sum)?;
    let stem = paths.figures.join(ID);
    draw::plot(&sw.rows, &line, &stem)?;
    let cell_wall: f64 = sw.runs.values().map(|r| r.wall_s).sum();
    let timings = serde_json::json!({
        "sweep_wall_s": sw.wall_s,
        "sum_of_cell_wall_s_when_simulated": cell_wall,
        "pe_cr_line_wall_s": line_s,
        "robustness_wall_s": rob_s,
        "total_wall_s": start.elapsed().as_secs_f64(),
        "jobs": opts.jobs,
        "simulated_now": sw.simulated,
        "cache_hits": sw.hits,
        "cells": sw.runs.values().map(|r| serde_json::json!({"cache_key": r.key, "wall_s": r.wall_s})).collect::<Vec<_>>(),
    });
    let tp = paths.data.join("timings.json");
    write_json(&tp, &timings)?;
    for k in Class::ALL {
        report.counts.insert(
            k.label().into(),
            sw.rows.iter().filter(|r| r.class == k).count(),
        );
    }
    report.paths.extend([
        pd,
        lp,
        sp,
        tp,
        stem.with_extension("png"),
        stem.with_extension("svg"),
    ]);
    report.wall_s = start.elapsed().as_secs_f64();
    Ok(())
}

// ------------------------------------------------------ entry points ----

/// The flat key numbers of a summary: its top-level numbers, and booleans
/// as 1 / 0 (nested values are left to `summary.json`).
pub fn flat_numbers(sum: &BTreeMap<String, serde_json::Value>) -> BTreeMap<String, f64> {
    sum.iter()
        .filter_map(|(k, v)| match v {
            serde_json::Value::Number(n) => n.as_f64().map(|x| (k.clone(), x)),
            serde_json::Value::Bool(b) => Some((k.clone(), if *b { 1.0 } else { 0.0 })),
            _ => None,
        })
        .collect()
}

fn outcome(report: Report, paths: &Paths) -> Result<Outcome, FigError> {
    let sp = paths.data.join("summary.json");
    let numbers = match std::fs::read_to_string(&sp) {
        Ok(text) if report.paths.contains(&sp) => {
            let m: BTreeMap<String, serde_json::Value> =
                serde_json::from_str(&text).map_err(|e| FigError::Other(e.to_string()))?;
            flat_numbers(&m)
        }
        _ => BTreeMap::new(),
    };
    Ok(Outcome {
        numbers,
        runs: report.runs,
        paths: report.paths,
    })
}

/// The registry target: the whole sweep with the committed config.
pub fn build(ctx: &Ctx) -> Result<Outcome, FigError> {
    cli(ctx, None, None)
}

/// `porodrop figure fig3 [--shard I/N | --merge N]`.
pub fn cli(ctx: &Ctx, shard: Option<&str>, merge: Option<usize>) -> Result<Outcome, FigError> {
    if shard.is_some() && merge.is_some() {
        return Err(FigError::Other(
            "--shard and --merge exclude each other".into(),
        ));
    }
    let opts = Options {
        jobs: ctx.jobs,
        force: ctx.force,
        progress: true,
        shard: shard.map(Shard::parse).transpose()?,
        refined: true,
    };
    let report = run_standard(&opts, merge)?;
    eprintln!(
        "fig3: {} simulated, {} cache hits, {:.1} s",
        report.simulated, report.hits, report.wall_s
    );
    outcome(report, &Paths::standard())
}
