//! Running (or reading) the cells of a sweep in parallel and classifying them.

#[allow(unused_imports)]
use super::*;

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

/// Everything one sweep produced.
#[derive(Debug, Clone)]
pub struct Sweep {
    /// Rows, sorted by `(γ, Pe)`.
    pub rows: Vec<CellResult>,
    /// Runs of the simulated cells, by cache key.
    pub runs: BTreeMap<String, CellRun>,
    /// Cells simulated now.
    pub simulated: usize,
    /// Cache hits.
    pub hits: usize,
    /// Wall time of the sweep (s).
    pub wall_s: f64,
}

pub(super) fn pool(jobs: usize) -> Result<rayon::ThreadPool, FigError> {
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
                        let a = analyse(&r, c.scene.run.t_end_s, &cfg.analysis)?;
                        row.class = a.class;
                        row.k_modes = a.k_modes;
                        row.mean_speed_um_s = a.mean_speed_um_s;
                        row.amplitude_um = a.amplitude_um;
                        row.dominant_period_s = a.dominant_period_s;
                        row.transient_cut_s = a.transient_cut_s;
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

pub(super) fn sort_rows(rows: &mut [CellResult]) {
    rows.sort_by(|a, b| {
        a.gamma_kg_s
            .total_cmp(&b.gamma_kg_s)
            .then(a.pe.total_cmp(&b.pe))
    });
}
