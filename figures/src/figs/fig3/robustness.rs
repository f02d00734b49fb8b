//! The robustness study: analysis variants on the cached series and a
//! refined-resolution re-run of chosen γ rows.

use super::*;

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
        let c = analyse(run, cfg.base.run.t_end_s, analysis)?.class;
        if c != r.class {
            changed.push((r.gamma_kg_s, r.pe, r.class, c));
        }
    }
    Ok(changed)
}

pub(super) fn changes_json(ch: &[(f64, f64, Class, Class)], of: usize) -> serde_json::Value {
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
