//! The leading multipliers against the dense spectrum on a few cells
//! (`[dense_check]` of `figures/scenes/attractors.toml`).
//!
//! At each listed cell and for each class found, the dense Floquet spectrum
//! (`solver::orbit::solve`: one Newton step from the Newton–Picard orbit's
//! state, all `2N` multipliers) of the same discrete map (same steps per
//! period, [`super::orbits::same_map_dt`]) is compared with the leading Ritz
//! multipliers: per class the difference of the leading `|μ|`, beside the
//! Ritz error estimate `ρ` (`solver::orbit::leading`: for a well-conditioned
//! eigenvalue the error is ≲ `ρ`, plus the change of `μ` between the two
//! Newton solutions, both within the `1e-10` residual), and whether the
//! verdicts agree. The wall times (dense solve here, leading per cell from
//! the row jobs) go to `timings.json`.

use super::orbits::{same_map_dt, ClassOrbit, Newton, Status};
use super::table::Row;
use serde::{Deserialize, Serialize};
use serde_json::{json, Value};
use solver::orbit::{solve, Branch};
use solver::stability::Symmetry;
use std::time::Instant;

/// `[dense_check]`: the cells `[γ (kg/s), Pe]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DenseCheck {
    /// `[γ, Pe]` pairs (grid cells of Fig. 3).
    pub cells: Vec<[f64; 2]>,
}

/// The comparison: one entry per (cell, class), the largest `|Δ|μ||`, the
/// largest estimate, the disagreements, and the dense solves' wall times (s).
pub struct Checked {
    /// Entries (deterministic).
    pub entries: Vec<Value>,
    /// Largest `|Δ|μ||` over entries and classes.
    pub max_diff: f64,
    /// Largest `ρ` over entries.
    pub max_estimate: f64,
    /// Verdicts that differ.
    pub disagreements: usize,
    /// Wall time of each dense solve (s; not deterministic).
    pub dense_wall_s: Vec<f64>,
}

fn one(
    row: &Row,
    o: &ClassOrbit,
    branch: Branch,
    nw: &Newton,
) -> Option<(Value, f64, f64, bool, f64)> {
    if !matches!(o.status, Status::Stable | Status::Unstable) {
        return None;
    }
    let (x0, t, steps) = (o.x0.as_ref()?, o.period_s?, o.steps?);
    let model = row.model()?;
    let t0 = Instant::now();
    let d = solve(&model, branch, x0, t, &nw.shooting(same_map_dt(t, steps))).ok()?;
    let wall = t0.elapsed().as_secs_f64();
    let dm = |c| d.floquet.leading(c).map(|m| m.modulus);
    let (ds, da) = (dm(Symmetry::Symmetric), dm(Symmetry::Antisymmetric));
    let diff = |a: Option<f64>, b: Option<f64>| match (a, b) {
        (Some(a), Some(b)) => (a - b).abs(),
        _ => 0.0,
    };
    let md = diff(o.mu_sym, ds).max(diff(o.mu_anti, da));
    let agree = d.floquet.stable() == o.stable();
    let e = o.mu_error.unwrap_or(0.0);
    Some((
        json!({
            "gamma_kg_s": row.cell.gamma_kg_s, "pe": row.cell.pe, "n": row.cell.n,
            "branch": branch.name(), "method": o.method,
            "mu_sym_leading": o.mu_sym, "mu_sym_dense": ds,
            "mu_anti_leading": o.mu_anti, "mu_anti_dense": da,
            "max_abs_diff": md, "estimate": e,
            "period_leading_s": t, "period_dense_s": d.period_s,
            "verdict_leading": o.status.label(),
            "verdict_dense": if d.floquet.stable() { "stable" } else { "unstable" },
            "agree": agree,
        }),
        md,
        e,
        agree,
        wall,
    ))
}

/// Run the check on `rows`.
pub fn run(rows: &[Row], chk: &DenseCheck, nw: &Newton) -> Checked {
    let mut out = Checked {
        entries: Vec::new(),
        max_diff: 0.0,
        max_estimate: 0.0,
        disagreements: 0,
        dense_wall_s: Vec::new(),
    };
    for r in rows.iter().filter(|r| {
        chk.cells
            .iter()
            .any(|c| c[0] == r.cell.gamma_kg_s && c[1] == r.cell.pe)
    }) {
        for (o, b) in [
            (&r.sym, Branch::Symmetric),
            (&r.anti, Branch::Antisymmetric),
        ] {
            if let Some((v, md, e, agree, wall)) = one(r, o, b, nw) {
                out.entries.push(v);
                out.max_diff = out.max_diff.max(md);
                out.max_estimate = out.max_estimate.max(e);
                out.disagreements += usize::from(!agree);
                out.dense_wall_s.push(wall);
            }
        }
    }
    out
}
