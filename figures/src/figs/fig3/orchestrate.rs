//! The target: a full run, one shard, or a merge, and the outputs they write.

use super::*;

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

pub(super) fn write_json(path: &Path, v: &impl serde::Serialize) -> Result<(), FigError> {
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
    let dkey = derived_key(cfg_text, opts.refined);
    if let (None, false) = (opts.shard, opts.force) {
        if let Some(d) = load_derived(&paths.cache, &dkey) {
            let runs = d
                .rows
                .iter()
                .filter_map(|r| r.cache_key.clone())
                .map(|k| (k, true));
            let mut report = Report {
                hits: d.rows.iter().filter(|r| r.cache_key.is_some()).count(),
                runs: runs.collect(),
                ..Default::default()
            };
            let sw = Sweep {
                rows: d.rows.clone(),
                runs: BTreeMap::new(),
                simulated: 0,
                hits: report.hits,
                wall_s: start.elapsed().as_secs_f64(),
            };
            finish(
                cfg,
                &metadata(cfg_text),
                paths,
                opts,
                sw,
                Some(d),
                start,
                &mut report,
            )?;
            return Ok(report);
        }
    }
    let all = cfg.cells();
    let cells: Vec<Cell> = match opts.shard {
        Some(s) => s.select(all),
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
    finish(cfg, &meta, paths, opts, sw, None, start, &mut report)?;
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
            let run =
                load_cell(&paths.cache, &c.scene, cfg.early_exit.as_ref()).ok_or_else(|| {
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
        None,
        start,
        &mut report,
    )?;
    Ok(report)
}

/// How many simulated cells stopped on a certified cycle, by class, and
/// the model time integrated against running every cell to `t_end_s`.
pub fn early_exit_stats(cfg: &Config, sw: &Sweep) -> serde_json::Value {
    let t_end = cfg.base.run.t_end_s;
    let mut by_class = BTreeMap::<&str, (usize, usize)>::new();
    let (mut stopped, mut integrated) = (0usize, 0.0);
    for r in &sw.rows {
        let Some(run) = r.cache_key.as_ref().and_then(|k| sw.runs.get(k)) else {
            continue;
        };
        let e = by_class.entry(r.class.label()).or_default();
        e.1 += 1;
        if run.cycle_period_s.is_some() {
            e.0 += 1;
            stopped += 1;
        }
        integrated += run.integrated_to_s.min(t_end);
    }
    let full = sw.runs.len() as f64 * t_end;
    serde_json::json!({
        "criteria": cfg.early_exit,
        "cells_stopped_early": stopped,
        "of_simulated": sw.runs.len(),
        "stopped_of_class": by_class.iter().map(|(k, (a, b))| (k.to_string(), serde_json::json!({"stopped": a, "of": b}))).collect::<serde_json::Map<_, _>>(),
        "model_time_integrated_s": integrated,
        "model_time_without_early_exit_s": full,
        "model_time_saved_fraction": if full > 0.0 { 1.0 - integrated / full } else { 0.0 },
    })
}

/// The config text recorded in the provenance metadata.
fn meta_text(meta: &[(String, String)]) -> String {
    meta.iter()
        .find(|(k, _)| k == "porodrop.fig3_config")
        .map(|(_, v)| v.clone())
        .unwrap_or_default()
}

#[allow(clippy::too_many_arguments)]
pub(super) fn finish(
    cfg: &Config,
    meta: &[(String, String)],
    paths: &Paths,
    opts: &Options,
    sw: Sweep,
    derived: Option<Derived>,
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
    let (line, line_hit) = cached_pe_cr_line(cfg, &gammas, &paths.cache, opts)?;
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
    let derived_hit = derived.is_some();
    let d = match derived {
        Some(d) => d,
        None => {
            let d = Derived {
                rows: sw.rows.clone(),
                robustness: robustness(cfg, &sw, &paths.cache, opts)?,
                early_exit: early_exit_stats(cfg, &sw),
                cell_wall_s: sw.runs.values().map(|r| r.wall_s).sum(),
            };
            if opts.shard.is_none() {
                store_derived(
                    &paths.cache,
                    &derived_key(&meta_text(meta), opts.refined),
                    &d,
                )?;
            }
            d
        }
    };
    let (rob, early_exit, cell_wall) = (d.robustness, d.early_exit, d.cell_wall_s);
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
    let timings = serde_json::json!({
        "sweep_wall_s": sw.wall_s,
        "sum_of_cell_wall_s_when_simulated": cell_wall,
        "pe_cr_line_wall_s": line_s,
        "pe_cr_line_cache_hit": line_hit,
        "robustness_wall_s": rob_s,
        "total_wall_s": start.elapsed().as_secs_f64(),
        "jobs": opts.jobs,
        "simulated_now": sw.simulated,
        "cache_hits": sw.hits,
        "early_exit": early_exit,
        "derived_cache_hit": derived_hit,
        "cells": sw.runs.values().map(|r| serde_json::json!({
            "cache_key": r.key, "wall_s": r.wall_s, "integrated_to_s": r.integrated_to_s,
            "cycle_period_s": r.cycle_period_s})).collect::<Vec<_>>(),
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
pub(super) fn outcome(report: Report, paths: &Paths) -> Result<Outcome, FigError> {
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
