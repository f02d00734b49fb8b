//! Fig. 3 as attractors (`cargo xtask attractors`): at every Fig. 3 cell
//! whose HSS is unstable, the symmetric and the antisymmetric periodic orbit
//! at that cell's resolution (`N`, `dt` of `figures/scenes/fig3.toml`) and
//! their Floquet stability, giving a verdict per cell ([`verdict`]):
//! `symmetric` (a stable non-moving oscillation), `antisymmetric` (stable
//! regular motion), `both` (bistable), `neither`, `not_found` (Newton
//! failed; the reason per class is in the table), `hss`. Beside it, Fig. 3's
//! class and numbers, and a stationarity test of the cell's analysis window
//! `[5000, 10000]` s ([`window`]): cells still switching inside the window.
//!
//! Orbits: [`orbits`] (natural continuation along each γ row from the Hopf
//! points). Each `(γ, class)` row is one job on a rayon pool (`jobs`
//! threads); a job is sequential and its numbers do not depend on the
//! thread count. Each job is cached as JSON under
//! `<data root>/cache/attractors/<key>.json`, `key` = SHA-256 of the row's
//! cells (Pe, N, dt, HSS stability), the Newton settings, the sources of this
//! file and of [`orbits`], and the solver version and revision.
//!
//! Claim `fig3.pe65_rest` ([`pe65`]): for the cells `γ ≤ 1e-5` at Pe 6.5, the
//! symmetric orbit's leading antisymmetric exponent `λ`, the escape time
//! `ln(A_sat / A_seed) / λ` predicted for the seeds of `[pe65]` and the time
//! the cell's run actually switched.
//!
//! Outputs: `data/attractors/attractors.parquet` (one row per Fig. 3 cell,
//! sorted by `(gamma_kg_s, pe)`), `data/attractors/summary.json` (counts per
//! verdict, verdict × Fig. 3 class, the switching cells with their window's
//! and their attractor's numbers, the Pe 6.5 table, wall times),
//! `paper/figures/attractors.{png,svg}`.

pub mod check;
pub mod draw;
pub mod job;
pub mod orbits;
pub mod pe65;
pub mod persist;
pub mod table;
pub mod verdict;
pub mod window;

use super::common::*;
use super::fig3;
use job::{row_job, RowRun};
use orbits::{Newton, RowCell};
use rayon::prelude::*;
use serde::Deserialize;
use solver::orbit::Branch;
use std::collections::BTreeMap;
use std::time::Instant;
use table::Row;
use verdict::{verdict, Verdict};

/// Target id.
pub const ID: &str = "attractors";

/// `figures/scenes/attractors.toml`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Config {
    /// Newton settings.
    pub orbit: Newton,
    /// The stationarity test.
    pub transients: window::Test,
    /// The Pe 6.5 question.
    pub pe65: pe65::Question,
    /// Irregular cells with a stable antisymmetric orbit.
    pub persistence: persist::Probe,
    /// Cells where the leading multipliers are checked against the dense spectrum.
    pub dense_check: check::DenseCheck,
}

impl Config {
    /// Parse and check.
    pub fn from_toml(text: &str) -> Result<Self, FigError> {
        let c: Config = toml::from_str(text).map_err(|e| FigError::Other(format!("{ID}: {e}")))?;
        let bad = |m: &str| Err(FigError::Other(format!("{ID} config: {m}")));
        if !(c.orbit.tol > 0.0 && c.orbit.tol < 1e-3) || c.orbit.max_iterations == 0 {
            return bad("orbit.tol must lie in (0, 1e-3) and orbit.max_iterations be >= 1");
        }
        let o = &c.orbit;
        if o.per_class < 2
            || o.max_passes == 0
            || !(o.mu_tol > 0.0 && o.mu_tol < 1e-2)
            || !(o.sim_t_max_s > 0.0 && o.sim_t_max_s.is_finite())
        {
            return bad("orbit.per_class must be >= 2, orbit.max_passes >= 1, orbit.mu_tol in (0, 1e-2) and orbit.sim_t_max_s > 0");
        }
        if c.transients.sub_windows < 3
            || c.transients.sigmas.is_nan()
            || c.transients.sigmas <= 0.0
        {
            return bad("transients.sub_windows must be >= 3 and transients.sigmas > 0");
        }
        if c.pe65
            .seed_amplitudes
            .iter()
            .any(|a| !(*a > 0.0 && *a < 1.0))
        {
            return bad("pe65.seed_amplitudes must lie in (0, 1)");
        }
        let p = &c.persistence;
        let ok = p.seed_perturbation > 0.0
            && p.seed_perturbation < 0.5
            && p.tail_s > 0.0
            && p.t_end_s >= p.tail_s
            && p.t_end_s.is_finite();
        if !ok {
            return bad("persistence.seed_perturbation must lie in (0, 0.5) and 0 < persistence.tail_s <= persistence.t_end_s");
        }
        Ok(c)
    }

    /// The committed scene.
    pub fn load() -> Result<Self, FigError> {
        let p = scene_path(ID);
        let text = std::fs::read_to_string(&p)
            .map_err(|e| FigError::Other(format!("cannot read {}: {e}", p.display())))?;
        Self::from_toml(&text)
    }
}

/// The Fig. 3 rows (`phase_diagram.parquet`), building Fig. 3 first (a
/// cache hit when it is up to date; never forced from here).
fn fig3_rows(ctx: &Ctx) -> Result<Vec<fig3::CellResult>, FigError> {
    let quiet = Ctx {
        force: false,
        ..ctx.clone()
    };
    fig3::build(&quiet)?;
    let p = fig3::Paths::standard().data.join("phase_diagram.parquet");
    let (df, _) = crate::io::read_parquet(&p)?;
    fig3::frame_rows(&df)
}

/// Where and when `timings.json` is written: the machine (CPU model and
/// logical CPU count), the UTC time and the worker threads of this build.
fn timings_provenance(jobs: usize) -> serde_json::Value {
    let now = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_secs());
    serde_json::json!({
        "machine": crate::bench::cache::machine_id(),
        "written_at_utc": crate::bench::cache::utc_text(now),
        "jobs": jobs,
    })
}

/// Build the target.
pub fn build(ctx: &Ctx) -> Result<Outcome, FigError> {
    let start = Instant::now();
    let cfg = Config::load()?;
    let f3 = fig3::Config::load()?;
    let mut cells3 = fig3_rows(ctx)?;
    cells3.sort_by(|a, b| {
        (a.gamma_kg_s, a.pe)
            .partial_cmp(&(b.gamma_kg_s, b.pe))
            .unwrap()
    });
    let mut gammas: Vec<f64> = cells3.iter().map(|r| r.gamma_kg_s).collect();
    gammas.dedup();
    let row_cells = |g: f64| -> Vec<RowCell> {
        cells3
            .iter()
            .filter(|r| r.gamma_kg_s == g)
            .map(|r| RowCell {
                pe: r.pe,
                n: r.n as usize,
                dt_s: r.dt_s,
                unstable: r.class != fig3::Class::Hss,
                regular: r.class == fig3::Class::Regular,
            })
            .collect()
    };
    let jobs: Vec<(f64, Branch)> = gammas
        .iter()
        .flat_map(|&g| [(g, Branch::Symmetric), (g, Branch::Antisymmetric)])
        .collect();
    let cache = data_root().join("cache").join(ID);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(ctx.jobs)
        .build()
        .map_err(|e| FigError::Other(e.to_string()))?;
    // Every row job, or this share's (`figs::shard`).
    let jobs = super::shard::share(ctx.shard, jobs);
    let done: Vec<Result<(RowRun, String, bool), FigError>> = pool.install(|| {
        jobs.par_iter()
            .map(|&(g, b)| row_job(&cache, g, b, &row_cells(g), &cfg.orbit, ctx.force))
            .collect()
    });
    if let Some(sh) = ctx.shard {
        let mut runs = Vec::new();
        for r in done {
            let (_, key, hit) = r?;
            runs.push((key, hit));
        }
        return Ok(Outcome::of_share(
            ID,
            sh,
            runs,
            2 * gammas.len(),
            "row jobs",
        ));
    }
    let mut runs = Vec::new();
    let mut by_job: BTreeMap<(usize, bool), RowRun> = BTreeMap::new();
    for (r, (g, b)) in done.into_iter().zip(&jobs) {
        let (run, key, hit) = r?;
        if ctx.verbose {
            eprintln!(
                "attractors: γ {g:e} {}: {:.1} s{}",
                b.name(),
                run.wall_s,
                if hit { " (cached)" } else { "" }
            );
        }
        runs.push((key, hit));
        let gi = gammas.iter().position(|x| x == g).unwrap_or(0);
        by_job.insert((gi, *b == Branch::Antisymmetric), run);
    }
    // Rows: orbits, verdict, window test.
    let fig3_cache = fig3::Paths::standard().cache;
    let scenes: BTreeMap<(u64, u64), solver::Scene> = f3
        .cells()
        .into_iter()
        .map(|c| ((c.gamma_kg_s.to_bits(), c.pe.to_bits()), c.scene))
        .collect();
    let mut rows = Vec::with_capacity(cells3.len());
    let mut series = BTreeMap::new();
    for (gi, &g) in gammas.iter().enumerate() {
        let here: Vec<&fig3::CellResult> = cells3.iter().filter(|r| r.gamma_kg_s == g).collect();
        for (k, c3) in here.iter().enumerate() {
            let pick = |anti: bool| {
                by_job
                    .get(&(gi, anti))
                    .and_then(|r| r.orbits.get(k))
                    .cloned()
            };
            let (sym, anti) = match (pick(false), pick(true)) {
                (Some(s), Some(a)) => (s, a),
                _ => return Err(FigError::Other(format!("{ID}: row γ {g:e} is short"))),
            };
            let (v, complete) = verdict(&sym, &anti);
            let run = scenes
                .get(&(g.to_bits(), c3.pe.to_bits()))
                .filter(|_| c3.cache_key.is_some())
                .and_then(|s| fig3::load_cell(&fig3_cache, s, f3.early_exit.as_ref()));
            let win = run.as_ref().and_then(|r| {
                let cut = c3.transient_cut_s?;
                let t_end = f3.base.run.t_end_s;
                let mut w = window::stationarity(
                    &r.t_s,
                    &r.position_um,
                    &r.velocity_um_s,
                    cut,
                    t_end,
                    &cfg.transients,
                )?;
                // The one switch time (window.rs): from the symmetric
                // orbit's level where found, with the antisymmetric period.
                let tail = (t_end - cut) / cfg.transients.sub_windows as f64;
                w.switch_time_s = window::switch_time(
                    &r.t_s,
                    &r.position_um,
                    sym.position_amplitude_um.unwrap_or(w.amplitude_um[0]),
                    tail,
                    anti.period_s.unwrap_or(w.period_estimate_s),
                    cfg.transients.floor_amplitude_um,
                );
                w.drifting_if_switched_before(cut);
                Some(w)
            });
            if let Some(r) = run {
                series.insert((g.to_bits(), c3.pe.to_bits()), r);
            }
            rows.push(Row {
                cell: (*c3).clone(),
                verdict: v,
                complete,
                sym,
                anti,
                window: win,
            });
        }
    }
    let dir = data_dir(ID);
    let pq = dir.join("attractors.parquet");
    let meta = vec![
        ("porodrop.figure".to_string(), ID.to_string()),
        ("porodrop.version".into(), env!("CARGO_PKG_VERSION").into()),
        ("porodrop.git_commit".into(), git_commit()),
        ("porodrop.scheme".into(), "ars443".into()),
        ("porodrop.dt_s".into(), "per cell (column dt_s)".into()),
        ("porodrop.n".into(), "per cell (column n)".into()),
        (
            "porodrop.scene_toml".into(),
            std::fs::read_to_string(scene_path(ID)).unwrap_or_default(),
        ),
    ];
    crate::io::write_parquet_atomic(&pq, &mut table::frame(&rows)?, &meta)?;
    let stem = figure_dir().join(ID);
    draw::plot(&rows, &stem)?;
    let p65 = pe65::answer(&cfg.pe65, &rows);
    let mut numbers = BTreeMap::new();
    let mut extra = BTreeMap::new();
    for v in Verdict::ALL {
        let k = rows.iter().filter(|r| r.verdict == v).count();
        numbers.insert(format!("count_{}", v.label()), k as f64);
    }
    numbers.insert(
        "count_incomplete".into(),
        rows.iter().filter(|r| !r.complete).count() as f64,
    );
    let switching: Vec<&Row> = rows
        .iter()
        .filter(|r| r.window.as_ref().is_some_and(|w| w.switching))
        .collect();
    numbers.insert("count_switching".into(), switching.len() as f64);
    let drifting: Vec<&Row> = rows
        .iter()
        .filter(|r| r.window.as_ref().is_some_and(|w| w.drifting))
        .collect();
    numbers.insert("count_drifting".into(), drifting.len() as f64);
    numbers.insert("cells".into(), rows.len() as f64);
    numbers.extend(p65.numbers.clone());
    extra.insert("cross_table".into(), table::cross_table(&rows));
    extra.insert("not_found_reasons".into(), table::reasons(&rows));
    extra.insert("folds".into(), table::folds(&rows));
    numbers.insert(
        "count_beyond_fold".into(),
        rows.iter()
            .flat_map(|r| [&r.sym, &r.anti])
            .filter(|c| c.status == orbits::Status::BeyondFold)
            .count() as f64,
    );
    extra.insert(
        "not_found_cells".into(),
        serde_json::Value::Array(
            rows.iter()
                .filter(|r| r.verdict == Verdict::NotFound)
                .map(table::not_found_entry)
                .collect(),
        ),
    );
    // Step control of the final solves (solver::orbit::step_control).
    let classes = || rows.iter().flat_map(|r| [&r.sym, &r.anti]);
    for (key, k) in [
        (
            "count_orbits_at_residual_floor",
            classes().filter(|c| c.residual_floor.is_some()).count(),
        ),
        (
            "count_orbits_with_scaled_steps",
            classes()
                .filter(|c| c.scaled_steps.unwrap_or(0) > 0)
                .count(),
        ),
        (
            "count_orbits_with_halvings",
            classes().filter(|c| c.halvings.unwrap_or(0) > 0).count(),
        ),
        (
            "count_orbits_with_unchecked_steps",
            classes()
                .filter(|c| c.unchecked_steps.unwrap_or(0) > 0)
                .count(),
        ),
    ] {
        numbers.insert(key.into(), k as f64);
    }
    extra.insert(
        "switching_cells".into(),
        serde_json::Value::Array(switching.iter().map(|r| table::switch_entry(r)).collect()),
    );
    extra.insert(
        "drifting_cells".into(),
        serde_json::Value::Array(drifting.iter().map(|r| table::switch_entry(r)).collect()),
    );
    extra.insert("pe65".into(), p65.table);
    extra.insert("pe65_answer".into(), serde_json::Value::String(p65.text));
    // Leading against dense multipliers on a few cells (check.rs).
    let chk = check::run(&rows, &cfg.dense_check, &cfg.orbit);
    numbers.insert("dense_check_entries".into(), chk.entries.len() as f64);
    numbers.insert("dense_check_max_abs_mu_diff".into(), chk.max_diff);
    numbers.insert("dense_check_max_estimate".into(), chk.max_estimate);
    numbers.insert("dense_check_disagreements".into(), chk.disagreements as f64);
    extra.insert(
        "dense_check".into(),
        serde_json::Value::Array(chk.entries.clone()),
    );
    // Irregular cells with a stable antisymmetric orbit (persist.rs).
    let probes: Vec<serde_json::Value> = rows
        .iter()
        .filter_map(|r| {
            let run = series.get(&(r.cell.gamma_kg_s.to_bits(), r.cell.pe.to_bits()));
            persist::probe(r, run, &cfg.persistence)
        })
        .collect();
    for a in [
        "slow_transient",
        "coexisting_attractor",
        "undecided",
        "orbit_not_holding_seeded_run",
    ] {
        let k = probes.iter().filter(|p| p["answer"] == a).count();
        numbers.insert(format!("irregular_stable_orbit_{a}"), k as f64);
    }
    extra.insert(
        "irregular_with_stable_antisymmetric_orbit_answer".into(),
        serde_json::Value::String(persist::summary_text(&probes)),
    );
    extra.insert(
        "irregular_with_stable_antisymmetric_orbit".into(),
        serde_json::Value::Array(probes),
    );
    let sum = dir.join("summary.json");
    let mut m = summary_of(&numbers);
    m.extend(extra);
    write_summary(&sum, &m)?;
    // Wall times are not deterministic: a file of their own.
    let wall: BTreeMap<String, f64> = by_job
        .values()
        .map(|r| (format!("{}_{:e}", r.branch, r.gamma_kg_s), r.wall_s))
        .chain(
            chk.dense_wall_s
                .iter()
                .enumerate()
                .map(|(k, w)| (format!("dense_check_{k}_s"), *w)),
        )
        .chain(std::iter::once((
            "target_s".to_string(),
            start.elapsed().as_secs_f64(),
        )))
        .collect();
    let tp = dir.join("timings.json");
    let mut timings = summary_of(&wall);
    timings.insert("provenance".into(), timings_provenance(ctx.jobs));
    write_summary(&tp, &timings)?;
    Ok(Outcome {
        numbers,
        runs,
        paths: vec![
            pq,
            stem.with_extension("png"),
            stem.with_extension("svg"),
            sum,
            tp,
        ],
    })
}
