//! The orbit section of the full `cargo xtask bench`: the cost of periodic
//! orbits with their Floquet multipliers (`solver::orbit`) at the Fig. 1
//! point (Pe 6, γ 1e-5 kg/s, N 48, step 0.05 s), and of one γ row of the
//! `bifurcation` target's continuation.
//!
//! Rows (wall seconds, the minimum over `REPEATS` runs, each from the same
//! simulated guess, which is not timed):
//! - `symmetric_dense`: [`solver::orbit::solve`], full spectrum;
//! - `symmetric_leading`: [`solver::orbit::solve_leading`] (Newton–Picard,
//!   leading multipliers by subspace iteration);
//! - `antisymmetric_dense_full_period`: shooting on the period map (the
//!   method before the half-period map), full spectrum;
//! - `antisymmetric_dense`: [`solver::orbit::solve`] (half-period map);
//! - `antisymmetric_leading`: [`solver::orbit::solve_leading`];
//! - `continuation_row`: both branches at γ 1e-5 with the `bifurcation`
//!   target's settings (one run).
//!
//! Each row also records the leading modulus per class it found, so the
//! cheap rows can be read against the dense ones. Wall times on a shared
//! machine are the raw material of ratios, not absolute promises.

use crate::error::FigError;
use serde_json::{json, Value};
use solver::orbit::continuation::continue_branch;
use solver::orbit::leading::LeadingOptions;
use solver::orbit::period_map::FlowMap;
use solver::orbit::shooting::{shoot_with, MapKind, ShootingOptions};
use solver::orbit::symmetry::Basis;
use solver::orbit::{guess, solve, solve_leading, Branch, Orbit};
use solver::scheme::tableau::ars443;
use solver::stability::Symmetry;
use solver::{Model, Params};
use std::time::Instant;

/// Repeats of each orbit timing.
const REPEATS: usize = 3;

fn timed<T>(mut f: impl FnMut() -> Result<T, FigError>) -> Result<(f64, T), FigError> {
    let mut best = f64::INFINITY;
    let mut out = None;
    for _ in 0..REPEATS {
        let t = Instant::now();
        let v = f()?;
        best = best.min(t.elapsed().as_secs_f64());
        out = Some(v);
    }
    Ok((best, out.expect("REPEATS > 0")))
}

fn dense_row(name: &str, wall: f64, o: &Orbit) -> Value {
    let l = |c| o.floquet.leading(c).map(|m| m.modulus);
    json!({
        "row": name, "wall_s": wall, "period_s": o.period_s,
        "tangent_maps": o.tangent_maps, "tangent_columns": 2 * (o.x0.len() / 2),
        "lead_sym_modulus": l(Symmetry::Symmetric),
        "lead_anti_modulus": l(Symmetry::Antisymmetric),
    })
}

/// Run the section; returns the `orbit` block of the bench summary.
pub fn run(log: &dyn Fn(String)) -> Result<Value, FigError> {
    let model = Model::new(Params {
        pe: 6.0,
        gamma: 1e-5,
        n: 48,
        ..Params::default()
    })?;
    let opts = ShootingOptions::default();
    let lopts = LeadingOptions::default();
    let mut rows = Vec::new();
    for branch in [Branch::Symmetric, Branch::Antisymmetric] {
        log(format!("orbit section: {} orbit", branch.name()));
        let g = guess::from_simulation(&model, branch, opts.dt_s, 20000.0)?;
        let (w, o) = timed(|| Ok(solve(&model, branch, &g.x, g.period_s, &opts)?))?;
        rows.push(dense_row(&format!("{}_dense", branch.name()), w, &o));
        if branch == Branch::Antisymmetric {
            let basis = Basis::new(&model);
            let (w, o) = timed(|| {
                let mut map = FlowMap::new(&model, ars443())?;
                let shot = shoot_with(&mut map, &basis, &g.x, g.period_s, &opts, MapKind::Period)?;
                Ok(Orbit::from_shot(&model, &basis, branch, shot, "ars443")?)
            })?;
            rows.push(dense_row("antisymmetric_dense_full_period", w, &o));
        }
        let (w, c) = timed(|| {
            Ok(solve_leading(
                &model, branch, &g.x, g.period_s, &opts, &lopts, None,
            )?)
        })?;
        let l = |cl| {
            c.lead(cl)
                .map(|r| json!({"modulus": r.multiplier.modulus, "error": r.error}))
        };
        rows.push(json!({
            "row": format!("{}_leading", branch.name()), "wall_s": w, "period_s": c.period_s,
            "passes": c.passes, "tangent_columns": c.leading.columns,
            "lead_sym": l(Symmetry::Symmetric), "lead_anti": l(Symmetry::Antisymmetric),
        }));
    }
    log("orbit section: one γ row of continuation (γ 1e-5, both branches)".into());
    let p = Params {
        gamma: 1e-5,
        n: crate::figs::bifurcation::N,
        ..Params::default()
    };
    let t = Instant::now();
    let mut points = 0;
    for branch in [Branch::Symmetric, Branch::Antisymmetric] {
        let run = continue_branch(
            &p,
            branch,
            0.0,
            crate::figs::bifurcation::PE_MAX,
            &crate::figs::bifurcation::options(),
        )?;
        points += run.points.len();
    }
    rows.push(json!({
        "row": "continuation_row", "wall_s": t.elapsed().as_secs_f64(), "points": points,
        "gamma_kg_s": 1e-5, "n": p.n,
    }));
    Ok(
        json!({ "point": {"pe": 6.0, "gamma_kg_s": 1e-5, "n": 48, "dt_s": opts.dt_s}, "rows": rows }),
    )
}

/// The orbit block of the bench summary as a markdown table (for the
/// report's speed section).
pub fn report_table(block: &Value) -> String {
    use std::fmt::Write as _;
    let mut out = String::new();
    let _ = writeln!(
        out,
        "**Periodic orbits** (`solver::orbit`, Pe 6, γ 1e-5 kg/s, N 48, step 0.05 s; \
         wall time, the minimum of {REPEATS} runs from the same simulated guess, which is not timed; \
         the continuation row: both branches of the `bifurcation` target at γ 1e-5):\n"
    );
    let _ = writeln!(
        out,
        "| row | wall time (s) | tangent maps or passes × columns | leading \\|μ\\| symmetric | leading \\|μ\\| antisymmetric |\n|---|---|---|---|---|"
    );
    let f = |v: Option<&Value>| match v.and_then(Value::as_f64) {
        Some(x) => format!("{x:.6}"),
        None => "—".into(),
    };
    for r in block["rows"].as_array().into_iter().flatten() {
        let work = match (r.get("tangent_maps"), r.get("passes"), r.get("points")) {
            (Some(t), _, _) => format!("{t} × {}", r["tangent_columns"]),
            (_, Some(p), _) => format!("{p} × {}", r["tangent_columns"]),
            (_, _, Some(p)) => format!("{p} branch points"),
            _ => "—".into(),
        };
        let lead = |k: &str, kk: &str| {
            r.get(k)
                .map(|v| f(Some(v)))
                .or_else(|| r.get(kk).map(|v| f(v.get("modulus"))))
                .unwrap_or_else(|| "—".into())
        };
        let _ = writeln!(
            out,
            "| {} | {:.3} | {work} | {} | {} |",
            r["row"].as_str().unwrap_or("?"),
            r["wall_s"].as_f64().unwrap_or(f64::NAN),
            lead("lead_sym_modulus", "lead_sym"),
            lead("lead_anti_modulus", "lead_anti"),
        );
    }
    let _ = writeln!(out);
    out
}
