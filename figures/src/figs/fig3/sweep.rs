//! Running (or reading) the cells of a sweep in parallel and classifying them.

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

/// Most columns of one ensemble batch; a larger group is cut into batches
/// of this size in Pe order.
pub const MAX_BATCH: usize = 32;

/// The batches of the cells to simulate (`simulate[i]`): cells with equal
/// [`batch_key`] (the same scene but for Pe: one `(γ, resolution band)`
/// group of the Fig. 3 grid), in the order of `cells`, cut into chunks of
/// [`MAX_BATCH`]; a cell whose scheme the ensemble does not batch is a batch
/// of its own. The batches follow from `cells` and the scene alone, never
/// from the cache or the thread count.
pub fn batches(cells: &[Cell], simulate: &[bool]) -> Vec<Vec<usize>> {
    let mut groups: Vec<(String, Vec<usize>)> = Vec::new();
    for (i, c) in cells.iter().enumerate().filter(|(i, _)| simulate[*i]) {
        if !batchable(&c.scene) {
            groups.push((String::new(), vec![i]));
            continue;
        }
        let key = batch_key(&c.scene);
        match groups.iter_mut().find(|(k, _)| *k == key) {
            Some((_, g)) => g.push(i),
            None => groups.push((key, vec![i])),
        }
    }
    groups
        .into_iter()
        .flat_map(|(_, g)| {
            g.chunks(MAX_BATCH)
                .map(<[usize]>::to_vec)
                .collect::<Vec<_>>()
        })
        .collect()
}

/// Cost of a batch in step-products (`N² × steps × width`), to start the
/// largest first (the order changes no number).
fn cost(cells: &[Cell], batch: &[usize]) -> f64 {
    let s = &cells[batch[0]].scene;
    let n = s.params.n as f64;
    n * n * (s.run.t_end_s / s.run.dt_s) * batch.len() as f64
}

/// Run (or read) `cells` and classify them: the HSS growth rate of every
/// cell, then the unstable cells by [`batches`] on the rayon pool (each
/// batch sequential), a batch read from the cache only when all its cells
/// are there (else it is simulated whole, so that its composition and hence
/// its numbers never depend on what happened to be cached).
pub fn sweep(
    cfg: &Config,
    cells: &[Cell],
    cache: &Path,
    opts: &Options,
) -> Result<Sweep, FigError> {
    let start = Instant::now();
    let early = cfg.early_exit.as_ref();
    let pool = pool(opts.jobs)?;
    let growth: Vec<f64> = pool.install(|| {
        cells
            .par_iter()
            .map(|c| hss_growth(&c.scene))
            .collect::<Result<_, _>>()
    })?;
    let simulate: Vec<bool> = growth.iter().map(|&g| g >= 0.0).collect();
    let mut order = batches(cells, &simulate);
    order.sort_by(|a, b| cost(cells, b).total_cmp(&cost(cells, a)));
    let total: usize = order.iter().map(Vec::len).sum();
    let bar = if opts.progress {
        ProgressBar::with_draw_target(Some(total as u64), ProgressDrawTarget::stderr())
    } else {
        ProgressBar::hidden()
    };
    bar.set_style(
        ProgressStyle::with_template(
            "fig3 [{elapsed_precise}] {bar:30} {pos}/{len} simulated cells, {msg}, ETA {eta}",
        )
        .map_err(|e| FigError::Other(e.to_string()))?,
    );
    let hits = AtomicUsize::new(0);
    let sims = AtomicUsize::new(0);
    bar.set_message("0 cache hits");
    let out: Vec<Result<Vec<(usize, CellRun)>, FigError>> = pool.install(|| {
        order
            .par_iter()
            .map(|batch| {
                let cached: Option<Vec<CellRun>> = if opts.force {
                    None
                } else {
                    batch
                        .iter()
                        .map(|&i| load_cell(cache, &cells[i].scene, early))
                        .collect()
                };
                let runs = match cached {
                    Some(r) => {
                        hits.fetch_add(r.len(), Ordering::Relaxed);
                        r
                    }
                    None => {
                        let scenes: Vec<&Scene> = batch.iter().map(|&i| &cells[i].scene).collect();
                        let r = if batchable(scenes[0]) {
                            run_batch_cells(cache, &scenes, early)?
                        } else {
                            vec![run_single(cache, scenes[0])?]
                        };
                        sims.fetch_add(r.len(), Ordering::Relaxed);
                        r
                    }
                };
                bar.set_message(format!("{} cache hits", hits.load(Ordering::Relaxed)));
                bar.inc(batch.len() as u64);
                Ok(batch.iter().copied().zip(runs).collect())
            })
            .collect()
    });
    bar.finish();
    let mut by_cell: BTreeMap<usize, CellRun> = BTreeMap::new();
    for r in out {
        by_cell.extend(r?);
    }
    let mut rows = Vec::with_capacity(cells.len());
    let mut runs = BTreeMap::new();
    for (i, c) in cells.iter().enumerate() {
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
            hss_growth_rate_1_s: growth[i],
            n: c.scene.params.n as u32,
            dt_s: c.scene.run.dt_s,
            cache_key: None,
        };
        if let Some(r) = by_cell.remove(&i) {
            let a = analyse(&r, c.scene.run.t_end_s, &cfg.analysis)?;
            row.class = a.class;
            row.k_modes = a.k_modes;
            row.mean_speed_um_s = a.mean_speed_um_s;
            row.amplitude_um = a.amplitude_um;
            row.dominant_period_s = a.dominant_period_s;
            row.transient_cut_s = a.transient_cut_s;
            row.cache_key = Some(r.key.clone());
            runs.insert(r.key.clone(), r);
        }
        rows.push(row);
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
