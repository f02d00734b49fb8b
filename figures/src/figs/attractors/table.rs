//! The rows of `attractors.parquet` and the summary's tables.

use super::orbits::ClassOrbit;
use super::verdict::Verdict;
use super::window::Stationarity;
use crate::figs::common::FigError;
use crate::figs::fig3::{CellResult, Class};
use polars::prelude::*;
use serde_json::{json, Value};
use std::collections::BTreeMap;

/// One Fig. 3 cell with its attractors.
#[derive(Debug, Clone)]
pub struct Row {
    /// Fig. 3's row of the cell.
    pub cell: CellResult,
    /// The verdict.
    pub verdict: Verdict,
    /// Both classes settled.
    pub complete: bool,
    /// The symmetric orbit.
    pub sym: ClassOrbit,
    /// The antisymmetric orbit.
    pub anti: ClassOrbit,
    /// The window test (simulated cells).
    pub window: Option<Stationarity>,
}

impl Row {
    /// The paper's model at this cell's γ, Pe and `N` (`None` if invalid).
    pub fn model(&self) -> Option<solver::Model> {
        solver::Model::new(solver::Params {
            gamma: self.cell.gamma_kg_s,
            pe: self.cell.pe,
            n: self.cell.n as usize,
            ..solver::Params::default()
        })
        .ok()
    }
}

fn orbit_columns(prefix: &str, rows: &[Row], get: fn(&Row) -> &ClassOrbit) -> Vec<Column> {
    let o = |f: &dyn Fn(&ClassOrbit) -> Option<f64>| -> Vec<Option<f64>> {
        rows.iter().map(|r| f(get(r))).collect()
    };
    let s = |f: &dyn Fn(&ClassOrbit) -> String| -> Vec<String> {
        rows.iter().map(|r| f(get(r))).collect()
    };
    let name = |n: &str| format!("{prefix}_{n}").into();
    vec![
        Column::new(name("status"), s(&|c| c.status.label().into())),
        Column::new(name("reason"), s(&|c| c.reason.clone())),
        Column::new(name("seed"), s(&|c| c.seed.clone())),
        Column::new(name("method"), s(&|c| c.method.clone())),
        Column::new(name("period_s"), o(&|c| c.period_s)),
        Column::new(name("mu_sym"), o(&|c| c.mu_sym)),
        Column::new(name("mu_anti"), o(&|c| c.mu_anti)),
        Column::new(name("mu_error"), o(&|c| c.mu_error)),
        Column::new(name("exponent_sym_1_s"), o(&|c| c.exponent_sym_1_s)),
        Column::new(name("exponent_anti_1_s"), o(&|c| c.exponent_anti_1_s)),
        Column::new(name("mean_speed_um_s"), o(&|c| c.mean_speed_um_s)),
        Column::new(name("amplitude_um"), o(&|c| c.position_amplitude_um)),
        Column::new(name("residual"), o(&|c| c.residual)),
        Column::new(name("residual_floor"), o(&|c| c.residual_floor)),
        Column::new(
            name("scaled_steps"),
            rows.iter()
                .map(|r| get(r).scaled_steps.map(|v| v as u32))
                .collect::<Vec<Option<u32>>>(),
        ),
        Column::new(
            name("halvings"),
            rows.iter()
                .map(|r| get(r).halvings.map(|v| v as u32))
                .collect::<Vec<Option<u32>>>(),
        ),
        Column::new(
            name("unchecked_steps"),
            rows.iter()
                .map(|r| get(r).unchecked_steps.map(|v| v as u32))
                .collect::<Vec<Option<u32>>>(),
        ),
    ]
}

/// The rows as the frame of `attractors.parquet`.
pub fn frame(rows: &[Row]) -> Result<DataFrame, FigError> {
    let f = |g: &dyn Fn(&Row) -> f64| rows.iter().map(g).collect::<Vec<f64>>();
    let o = |g: &dyn Fn(&Row) -> Option<f64>| rows.iter().map(g).collect::<Vec<_>>();
    let w = |g: &dyn Fn(&Stationarity) -> Option<f64>| {
        rows.iter()
            .map(|r| r.window.as_ref().and_then(g))
            .collect::<Vec<Option<f64>>>()
    };
    let mut cols = vec![
        Column::new("gamma_kg_s".into(), f(&|r| r.cell.gamma_kg_s)),
        Column::new("pe".into(), f(&|r| r.cell.pe)),
        Column::new(
            "beyond_paper".into(),
            rows.iter()
                .map(|r| r.cell.beyond_paper)
                .collect::<Vec<bool>>(),
        ),
        Column::new(
            "n".into(),
            rows.iter().map(|r| r.cell.n).collect::<Vec<u32>>(),
        ),
        Column::new("dt_s".into(), f(&|r| r.cell.dt_s)),
        Column::new(
            "fig3_class".into(),
            rows.iter()
                .map(|r| r.cell.class.label())
                .collect::<Vec<&str>>(),
        ),
        Column::new(
            "fig3_mean_speed_um_s".into(),
            o(&|r| r.cell.mean_speed_um_s),
        ),
        Column::new("fig3_amplitude_um".into(), o(&|r| r.cell.amplitude_um)),
        Column::new(
            "verdict".into(),
            rows.iter()
                .map(|r| r.verdict.label())
                .collect::<Vec<&str>>(),
        ),
        Column::new(
            "verdict_complete".into(),
            rows.iter().map(|r| r.complete).collect::<Vec<bool>>(),
        ),
    ];
    cols.extend(orbit_columns("sym", rows, |r| &r.sym));
    cols.extend(orbit_columns("anti", rows, |r| &r.anti));
    cols.extend([
        Column::new(
            "window_switching".into(),
            rows.iter()
                .map(|r| r.window.as_ref().map(|w| w.switching))
                .collect::<Vec<Option<bool>>>(),
        ),
        Column::new(
            "window_drifting".into(),
            rows.iter()
                .map(|r| r.window.as_ref().map(|w| w.drifting))
                .collect::<Vec<Option<bool>>>(),
        ),
        Column::new("window_switch_time_s".into(), w(&|s| s.switch_time_s)),
        Column::new(
            "window_amplitude_first_um".into(),
            w(&|s| s.amplitude_um.first().copied()),
        ),
        Column::new(
            "window_amplitude_last_um".into(),
            w(&|s| s.amplitude_um.last().copied()),
        ),
        Column::new(
            "window_speed_first_um_s".into(),
            w(&|s| s.speed_um_s.first().copied()),
        ),
        Column::new(
            "window_speed_last_um_s".into(),
            w(&|s| s.speed_um_s.last().copied()),
        ),
    ]);
    Ok(DataFrame::new_infer_height(cols)?)
}

/// `{verdict: {fig3 class: count}}` over every cell.
pub fn cross_table(rows: &[Row]) -> Value {
    let mut t: BTreeMap<&str, BTreeMap<&str, usize>> = BTreeMap::new();
    for v in Verdict::ALL {
        let e = t.entry(v.label()).or_default();
        for c in Class::ALL {
            let k = rows
                .iter()
                .filter(|r| r.verdict == v && r.cell.class == c)
                .count();
            if k > 0 {
                e.insert(c.label(), k);
            }
        }
    }
    json!(t)
}

/// `{class: {reason: count}}` of the classes not found (Newton failures).
pub fn reasons(rows: &[Row]) -> Value {
    let mut t: BTreeMap<String, BTreeMap<String, usize>> = BTreeMap::new();
    for r in rows {
        for (name, c) in [("symmetric", &r.sym), ("antisymmetric", &r.anti)] {
            if c.status == super::orbits::Status::NoConvergence {
                // The reason up to its first number: one bucket per cause.
                let head: String = c
                    .reason
                    .split(|ch: char| ch.is_ascii_digit())
                    .next()
                    .unwrap_or("")
                    .trim()
                    .to_string();
                *t.entry(name.into()).or_default().entry(head).or_default() += 1;
            }
        }
    }
    json!(t)
}

/// The folds found along the rows: per (γ, class) the fold's Pe, the Pe
/// the continuation started from, and the cells beyond it (with their Fig. 3
/// class), in row order.
pub fn folds(rows: &[Row]) -> Value {
    let mut out: Vec<Value> = Vec::new();
    let mut seen: BTreeMap<(u64, &str, u64), usize> = BTreeMap::new();
    for r in rows {
        for (name, c) in [("symmetric", &r.sym), ("antisymmetric", &r.anti)] {
            let Some((pe, from)) = c.fold else { continue };
            let key = (r.cell.gamma_kg_s.to_bits(), name, pe.to_bits());
            let i = *seen.entry(key).or_insert_with(|| {
                out.push(json!({
                    "gamma_kg_s": r.cell.gamma_kg_s,
                    "branch": name,
                    "n": r.cell.n,
                    "fold_pe": pe,
                    "from_pe": from,
                    "cells_beyond": [],
                }));
                out.len() - 1
            });
            if let Some(a) = out[i]["cells_beyond"].as_array_mut() {
                a.push(json!({"pe": r.cell.pe, "fig3_class": r.cell.class.label()}));
            }
        }
    }
    Value::Array(out)
}

/// A switching cell: the window's numbers beside its attractors'.
pub fn switch_entry(r: &Row) -> Value {
    let w = r.window.as_ref();
    json!({
        "gamma_kg_s": r.cell.gamma_kg_s,
        "pe": r.cell.pe,
        "fig3_class": r.cell.class.label(),
        "verdict": r.verdict.label(),
        "switch_time_s": w.and_then(|w| w.switch_time_s),
        "window_amplitude_um": w.map(|w| &w.amplitude_um),
        "window_speed_um_s": w.map(|w| &w.speed_um_s),
        "sigma_amplitude_um": w.map(|w| w.sigma_amplitude_um),
        "sigma_speed_um_s": w.map(|w| w.sigma_speed_um_s),
        "fig3_mean_speed_um_s": r.cell.mean_speed_um_s,
        "symmetric_orbit": {"status": r.sym.status.label(), "amplitude_um": r.sym.position_amplitude_um, "mean_speed_um_s": r.sym.mean_speed_um_s, "mu_anti": r.sym.mu_anti},
        "antisymmetric_orbit": {"status": r.anti.status.label(), "amplitude_um": r.anti.position_amplitude_um, "mean_speed_um_s": r.anti.mean_speed_um_s, "period_s": r.anti.period_s},
    })
}

/// A cell whose verdict is `not_found`: per class not found, its status,
/// the computed conditioning of the nearest orbit (the reason's last part,
/// `orbits/row.rs`) and the first guess's error.
pub fn not_found_entry(r: &Row) -> Value {
    let class = |c: &ClassOrbit| {
        let parts: Vec<&str> = c.reason.split("; ").collect();
        json!({
            "status": c.status.label(),
            "first_error": parts.first().copied().unwrap_or(""),
            "why": match c.status {
                super::orbits::Status::NoConvergence => parts.last().copied().unwrap_or(""),
                super::orbits::Status::BeyondFold => parts.first().copied().unwrap_or(""),
                _ => "",
            },
        })
    };
    json!({
        "gamma_kg_s": r.cell.gamma_kg_s,
        "pe": r.cell.pe,
        "n": r.cell.n,
        "fig3_class": r.cell.class.label(),
        "symmetric_orbit": class(&r.sym),
        "antisymmetric_orbit": class(&r.anti),
    })
}
