//! The "Fig. 3 as attractors" part of the report, read from
//! `attractors/summary.json` and `attractors/timings.json` (the standalone
//! target `cargo xtask attractors`, `figures/src/figs/attractors.rs`). The
//! target is not part of `cargo xtask figures`: without its summary the
//! section says how to build it, and nothing fails.

use super::engine::{fmt_value, jget, jtext, read_summary};
use crate::figs::common::FigError;
use std::fmt::Write as _;
use std::path::Path;

/// The verdicts in legend order (`attractors::verdict::Verdict::ALL`).
const VERDICTS: [&str; 6] = [
    "hss",
    "symmetric",
    "antisymmetric",
    "both",
    "neither",
    "not_found",
];

/// Fig. 3's classes in its legend order.
const CLASSES: [&str; 5] = ["HSS", "non-moving", "regular", "irregular", "blew-up"];

/// A number of the summary as text.
fn num(s: &serde_json::Value, key: &str) -> String {
    jtext(s.get(key))
}

/// The section (always written; "not built" without the summary).
pub fn section(out: &mut String, root: &Path) -> Result<(), FigError> {
    let _ = writeln!(out, "### Fig. 3 as attractors — target `attractors`\n");
    let Some(s) = read_summary(root, "attractors/summary.json")? else {
        let _ = writeln!(
            out,
            "Not built: run `cargo xtask attractors` (standalone, not part of \
             `cargo xtask figures`; it needs Fig. 3's cells).\n"
        );
        return Ok(());
    };
    let _ = writeln!(out, "![attractors](figures/attractors.png)\n");
    let _ = writeln!(
        out,
        "Beyond the paper: at every Fig. 3 cell whose HSS is unstable, the \
         symmetric and the antisymmetric periodic orbit of the cell's discrete \
         map (its N and dt, ars443) by Newton–Picard shooting, and their \
         leading Floquet multipliers per symmetry class. Verdict: `symmetric` \
         (a stable non-moving oscillation), `antisymmetric` (stable regular \
         motion), `both` (bistable), `neither` (both classes found unstable or \
         without branch, or beyond a fold of the branch followed along the row), \
         `not_found` (Newton–Picard failed from every guess for a class that \
         should exist). Data: `data/attractors/attractors.parquet`.\n"
    );
    counts(out, &s);
    cross_table(out, &s);
    switching(out, &s);
    drifting(out, &s);
    pe65(out, &s);
    if let Some(t) = s
        .get("irregular_with_stable_antisymmetric_orbit_answer")
        .and_then(|v| v.as_str())
    {
        let _ = writeln!(
            out,
            "**Irregular cells with a stable antisymmetric orbit** \
             (`figures/src/figs/attractors/persist.rs`). {t}\n"
        );
    }
    folds(out, &s);
    not_found(out, &s);
    cost(out, root)?;
    Ok(())
}

fn counts(out: &mut String, s: &serde_json::Value) {
    let list: Vec<String> = VERDICTS
        .iter()
        .map(|v| format!("{v} {}", num(s, &format!("count_{v}"))))
        .collect();
    let _ = writeln!(
        out,
        "**Counts** ({} cells): {}; incomplete verdicts {} (a stable orbit found \
         while the other class was not); cells still switching inside the \
         analysis window {}. Step control of the final Newton–Picard solves \
         (`solver/src/orbit/step_control.rs`): {} orbits with a step shortened to \
         keep c > −1, {} with halved steps, {} accepted at the estimated \
         round-off floor of the residual (flagged per orbit in the \
         `*_residual_floor` columns). Leading multipliers against the dense \
         spectrum on {} check cells: largest |Δ|μ|| {} against the largest \
         estimate {}, {} verdict disagreements.\n",
        num(s, "cells"),
        list.join(", "),
        num(s, "count_incomplete"),
        num(s, "count_switching"),
        num(s, "count_orbits_with_scaled_steps"),
        num(s, "count_orbits_with_halvings"),
        num(s, "count_orbits_at_residual_floor"),
        num(s, "dense_check_entries"),
        num(s, "dense_check_max_abs_mu_diff"),
        num(s, "dense_check_max_estimate"),
        num(s, "dense_check_disagreements"),
    );
}

fn cross_table(out: &mut String, s: &serde_json::Value) {
    let Some(t) = s.get("cross_table") else {
        return;
    };
    let _ = writeln!(
        out,
        "Verdict × Fig. 3 class (cells):\n\n| verdict | {} |\n|---|{}",
        CLASSES.join(" | "),
        "---|".repeat(CLASSES.len())
    );
    for v in VERDICTS {
        let row: Vec<String> = CLASSES
            .iter()
            .map(|c| {
                t.get(v)
                    .and_then(|r| r.get(*c))
                    .map_or("0".into(), |k| jtext(Some(k)))
            })
            .collect();
        let _ = writeln!(out, "| {v} | {} |", row.join(" | "));
    }
    let _ = writeln!(out);
}

/// A list of numbers as "a / b / …".
fn list(v: Option<&serde_json::Value>) -> String {
    v.and_then(|a| a.as_array()).map_or("—".into(), |a| {
        a.iter()
            .map(|x| jtext(Some(x)))
            .collect::<Vec<_>>()
            .join(" / ")
    })
}

fn switching(out: &mut String, s: &serde_json::Value) {
    let Some(cells) = s.get("switching_cells").and_then(|v| v.as_array()) else {
        return;
    };
    let _ = writeln!(
        out,
        "**Cells switching inside the analysis window** ({}; \
         `figures/src/figs/attractors/window.rs`): the window's half-amplitude \
         of X(0,t) and mean speed per 1000-s sub-window beside the orbits'.\n",
        cells.len()
    );
    if cells.is_empty() {
        return;
    }
    let _ = writeln!(
        out,
        "| γ (kg/s) | Pe | Fig. 3 | verdict | switch (s) | window amplitude (µm) | window speed (µm/s) | Fig. 3 speed (µm/s) | sym. orbit amplitude (µm) | anti. orbit amplitude (µm) | anti. orbit speed (µm/s) |\n|---|---|---|---|---|---|---|---|---|---|---|"
    );
    for c in cells {
        let _ = writeln!(
            out,
            "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |",
            jtext(c.get("gamma_kg_s")),
            jtext(c.get("pe")),
            jtext(c.get("fig3_class")),
            jtext(c.get("verdict")),
            jtext(c.get("switch_time_s")),
            list(c.get("window_amplitude_um")),
            list(c.get("window_speed_um_s")),
            jtext(c.get("fig3_mean_speed_um_s")),
            jtext(jget(c, "symmetric_orbit.amplitude_um")),
            jtext(jget(c, "antisymmetric_orbit.amplitude_um")),
            jtext(jget(c, "antisymmetric_orbit.mean_speed_um_s")),
        );
    }
    let _ = writeln!(out);
}

/// The drifting cells: statistics that change without a switch inside the window.
fn drifting(out: &mut String, s: &serde_json::Value) {
    let Some(cells) = s.get("drifting_cells").and_then(|v| v.as_array()) else {
        return;
    };
    if cells.is_empty() {
        return;
    }
    let list: Vec<String> = cells
        .iter()
        .map(|c| {
            format!(
                "γ {} Pe {} ({}, verdict {}; left the symmetric level at {} s; half-amplitude per sub-window {} µm)",
                jtext(c.get("gamma_kg_s")),
                jtext(c.get("pe")),
                jtext(c.get("fig3_class")),
                jtext(c.get("verdict")),
                jtext(c.get("switch_time_s")),
                list(c.get("window_amplitude_um")),
            )
        })
        .collect();
    let _ = writeln!(
        out,
        "**Drifting, not switching** ({}): windows whose first and last \
         sub-window differ beyond the fluctuation level although the run left \
         the symmetric orbit's level before the window starts, so the change \
         is not a switch between the two orbits: an irregular signal's drift, \
         or an irregular transient settling on another motion (its last \
         sub-windows agree): {}.\n",
        cells.len(),
        list.join("; ")
    );
}

fn pe65(out: &mut String, s: &serde_json::Value) {
    let Some(text) = s.get("pe65_answer").and_then(|v| v.as_str()) else {
        return;
    };
    let _ = writeln!(
        out,
        "**Claim `fig3.pe65_rest`: the resting droplet at Pe 6.5** \
         (`figures/src/figs/attractors/pe65.rs`; exponent λ = ln|μ_anti|/T of \
         the symmetric orbit). {text}\n"
    );
    let Some(rows) = s.get("pe65").and_then(|v| v.as_array()) else {
        return;
    };
    let _ = writeln!(
        out,
        "| γ (kg/s) | Fig. 3 | verdict | symmetric orbit | |μ_anti| | λ (1/s) | e-fold (s) | answer |\n|---|---|---|---|---|---|---|---|"
    );
    for r in rows {
        let _ = writeln!(
            out,
            "| {} | {} | {} | {} | {} | {} | {} | {} |",
            jtext(r.get("gamma_kg_s")),
            jtext(r.get("fig3_class")),
            jtext(r.get("verdict")),
            jtext(r.get("symmetric_orbit")),
            r.get("mu_anti")
                .and_then(|v| v.as_f64())
                .map_or("—".into(), |m| format!("{m:.5}")),
            jtext(r.get("exponent_anti_1_s")),
            jtext(r.get("e_fold_s")),
            jtext(r.get("answer")),
        );
    }
    let _ = writeln!(out);
}

fn not_found(out: &mut String, s: &serde_json::Value) {
    let cells = s
        .get("not_found_cells")
        .and_then(|v| v.as_array())
        .cloned()
        .unwrap_or_default();
    if cells.is_empty() {
        let _ = writeln!(out, "**Still not found**: no cell.\n");
        return;
    }
    let _ = writeln!(
        out,
        "**Still not found** ({} cells). Causes by class (the first words of \
         each reason, `not_found_reasons`): {}.\n",
        cells.len(),
        reason_counts(s.get("not_found_reasons"))
    );
    let _ = writeln!(
        out,
        "| γ (kg/s) | Pe | N | Fig. 3 | symmetric | antisymmetric | why (computed) |\n|---|---|---|---|---|---|---|"
    );
    for c in &cells {
        let why: Vec<String> = ["symmetric_orbit", "antisymmetric_orbit"]
            .iter()
            .filter_map(|k| {
                let w = jget(c, &format!("{k}.why")).and_then(|v| v.as_str())?;
                (!w.is_empty()).then(|| format!("{}: {w}", &k[..k.len() - 6]))
            })
            .collect();
        let _ = writeln!(
            out,
            "| {} | {} | {} | {} | {} | {} | {} |",
            jtext(c.get("gamma_kg_s")),
            jtext(c.get("pe")),
            jtext(c.get("n")),
            jtext(c.get("fig3_class")),
            jtext(jget(c, "symmetric_orbit.status")),
            jtext(jget(c, "antisymmetric_orbit.status")),
            why.join("; ")
        );
    }
    let _ = writeln!(out);
}

/// The branches that end at a fold along a row (`beyond_fold` cells).
fn folds(out: &mut String, s: &serde_json::Value) {
    let list = s
        .get("folds")
        .and_then(|v| v.as_array())
        .cloned()
        .unwrap_or_default();
    if list.is_empty() {
        return;
    }
    let _ = writeln!(
        out,
        "**Branches that end at a fold** ({} class-cells `beyond_fold`; \
         `figures/src/figs/attractors/orbits/arclength.rs`, guess `arclength`): where \
         Newton–Picard failed from the row's neighbours, pseudo-arclength \
         continuation from the last two orbits found (`solver::orbit::continuation::continue_from`) \
         shows the branch turning back in Pe: a saddle-node of periodic orbits, \
         beyond which the branch the row follows has no orbit. Each cell beyond \
         it is settled for that class (an orbit of the class on another, \
         disconnected branch is not excluded).\n\n\
         | γ (kg/s) | class | N | continued from Pe | fold at Pe | cells beyond (Fig. 3 class) |\n|---|---|---|---|---|---|",
        num(s, "count_beyond_fold")
    );
    for f in &list {
        let cells: Vec<String> = f
            .get("cells_beyond")
            .and_then(|v| v.as_array())
            .map(|a| {
                a.iter()
                    .map(|c| format!("{} ({})", jtext(c.get("pe")), jtext(c.get("fig3_class"))))
                    .collect()
            })
            .unwrap_or_default();
        let _ = writeln!(
            out,
            "| {} | {} | {} | {} | {} | {} |",
            jtext(f.get("gamma_kg_s")),
            jtext(f.get("branch")),
            jtext(f.get("n")),
            jtext(f.get("from_pe")),
            f.get("fold_pe")
                .and_then(|v| v.as_f64())
                .map_or("—".into(), |p| format!("{p:.4}")),
            cells.join(", ")
        );
    }
    let _ = writeln!(out);
}

/// The cost from `timings.json`: each job is sequential, so the sum of the
/// jobs' times is about the orbits' CPU time; a cached job keeps the time of
/// its computation. Where and when the file was written comes from its
/// `provenance`.
fn cost(out: &mut String, root: &Path) -> Result<(), FigError> {
    let Some(t) = read_summary(root, "attractors/timings.json")? else {
        return Ok(());
    };
    let Some(obj) = t.as_object() else {
        return Ok(());
    };
    let job = |k: &String| k.starts_with("symmetric_") || k.starts_with("antisymmetric_");
    let jobs: f64 = obj
        .iter()
        .filter(|(k, _)| job(k))
        .filter_map(|(_, v)| v.as_f64())
        .sum();
    let slowest = obj
        .iter()
        .filter(|(k, _)| job(k))
        .filter_map(|(k, v)| v.as_f64().map(|x| (k, x)))
        .max_by(|a, b| a.1.total_cmp(&b.1));
    let measured = match t.get("provenance") {
        Some(p) => format!(
            "written {} on {} with {} worker threads",
            jtext(p.get("written_at_utc")),
            jtext(p.get("machine")),
            jtext(p.get("jobs"))
        ),
        None => "no provenance recorded".into(),
    };
    let _ = writeln!(
        out,
        "**Cost** (`data/attractors/timings.json`, wall times; {measured}): the \
         (γ, class) row jobs took {} s together, each job's time of its \
         computation (a job runs sequentially, so this is about its CPU time; a \
         cached job keeps the time it was computed in){}; this build of the \
         target took {} s (cached jobs are read, not recomputed). What the \
         target costs cold and how that was measured: `docs/performance.md`.\n",
        fmt_value(jobs),
        slowest.map_or(String::new(), |(k, x)| format!(
            ", the slowest `{k}` {} s",
            fmt_value(x)
        )),
        jtext(t.get("target_s")),
    );
    Ok(())
}

/// `{class: {reason: count}}` as "class: reason … (count); …" (JSON text
/// if it has another shape).
fn reason_counts(v: Option<&serde_json::Value>) -> String {
    let Some(classes) = v.and_then(|v| v.as_object()) else {
        return jtext(v);
    };
    let parts: Vec<String> = classes
        .iter()
        .map(|(class, reasons)| {
            let items: Vec<String> = reasons
                .as_object()
                .map(|m| {
                    m.iter()
                        .map(|(r, n)| format!("{} … ({})", r.trim_end(), jtext(Some(n))))
                        .collect()
                })
                .unwrap_or_default();
            format!("{class}: {}", items.join("; "))
        })
        .collect();
    parts.join(". ")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn without_a_summary_the_section_says_how_to_build_it() {
        let dir = std::env::temp_dir().join(format!("porodrop-att-report-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let mut out = String::new();
        section(&mut out, &dir).unwrap();
        assert!(out.contains("run `cargo xtask attractors`"), "{out}");
        std::fs::remove_dir_all(&dir).ok();
    }

    #[test]
    fn a_summary_gives_counts_table_and_the_missing_cells() {
        let dir = std::env::temp_dir().join(format!("porodrop-att-report2-{}", std::process::id()));
        std::fs::create_dir_all(dir.join("attractors")).unwrap();
        let s = serde_json::json!({
            "cells": 3.0, "count_hss": 1.0, "count_not_found": 1.0, "count_neither": 1.0,
            "cross_table": {"hss": {"HSS": 1}, "neither": {"irregular": 1}, "not_found": {"regular": 1}},
            "not_found_cells": [{"gamma_kg_s": 1e-5, "pe": 12.0, "n": 64, "fig3_class": "regular",
                "symmetric_orbit": {"status": "no_convergence", "why": "nearest orbit found (Pe 11.5, N 64): 2 unstable"},
                "antisymmetric_orbit": {"status": "stable", "why": ""}}],
            "pe65_answer": "γ 1.00e-5: slow transient", "pe65": [],
        });
        std::fs::write(dir.join("attractors/summary.json"), s.to_string()).unwrap();
        let mut out = String::new();
        section(&mut out, &dir).unwrap();
        assert!(out.contains("| neither | 0 | 0 | 0 | 1 | 0 |"), "{out}");
        assert!(
            out.contains("symmetric: nearest orbit found (Pe 11.5, N 64)"),
            "{out}"
        );
        assert!(out.contains("Still not found** (1 cells)"), "{out}");
        assert!(out.contains("slow transient"), "{out}");
        // The cost states where its timings were written, from their provenance.
        let t = serde_json::json!({
            "symmetric_1e-5": 2.0, "antisymmetric_1e-5": 3.0, "target_s": 1.5,
            "provenance": {"machine": "CPU X, 8 logical CPUs", "written_at_utc": "2026-01-02T03:04:05Z", "jobs": 2},
        });
        std::fs::write(dir.join("attractors/timings.json"), t.to_string()).unwrap();
        let mut out = String::new();
        section(&mut out, &dir).unwrap();
        assert!(
            out.contains(
                "wall times; written 2026-01-02T03:04:05Z on CPU X, 8 logical CPUs with 2 \
                 worker threads): the (γ, class) row jobs took 5 s together"
            ),
            "{out}"
        );
        assert!(
            out.contains("the slowest `antisymmetric_1e-5` 3 s"),
            "{out}"
        );
        std::fs::remove_dir_all(&dir).ok();
    }
}
