//! Claim `fig3.pe65_rest`: the paper's droplet rests at Pe 6.5 for
//! `γ ≤ 1e-5`; is that a coexisting attractor or a slow transient?
//!
//! For each such cell: the symmetric orbit's leading antisymmetric
//! multiplier `μ_a` and exponent `λ = ln|μ_a| / T_s`; the escape time
//! predicted for a seed `A_seed` of the antisymmetric component on the
//! symmetric orbit, `t_esc = ln(A_sat / A_seed) / λ` (`λ > 0`), with
//! `A_sat` the antisymmetric orbit's half-amplitude of `c(0, t)` (1 if that
//! orbit was not found); and when the cell's Fig. 3 run actually switched
//! (the one switch time, [`super::window::switch_time`], computed for every
//! simulated cell in `attractors.rs`). The prediction ignores the approach to the
//! symmetric orbit from the HSS (during which the antisymmetric component
//! grows at the HSS rate) and the projection of the seed on the Floquet
//! mode: it is an order-of-magnitude estimate (one e-fold is `1/λ`).

use super::table::Row;
use serde::{Deserialize, Serialize};
use serde_json::{json, Value};
use std::collections::BTreeMap;

/// `[pe65]` of `figures/scenes/attractors.toml`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Question {
    /// Péclet number of the claim.
    pub pe: f64,
    /// Largest γ of the claim (kg/s).
    pub gamma_max_kg_s: f64,
    /// Seed amplitudes of the antisymmetric component.
    pub seed_amplitudes: Vec<f64>,
}

/// The answer: flat key numbers and the per-cell table.
#[derive(Debug, Clone)]
pub struct Answer {
    /// `pe65_gamma_<γ>_…` numbers (finite ones only).
    pub numbers: BTreeMap<String, f64>,
    /// One object per cell.
    pub table: Value,
}

/// `γ` as a key fragment: `0`, `1.00e-5`, `3.16e-6`.
pub fn gamma_tag(g: f64) -> String {
    if g == 0.0 {
        "0".into()
    } else {
        format!("{g:.2e}")
    }
}

/// Answer `q` from the rows (their switch times included).
pub fn answer(q: &Question, rows: &[Row]) -> Answer {
    let mut numbers = BTreeMap::new();
    let mut table = Vec::new();
    for r in rows
        .iter()
        .filter(|r| r.cell.pe == q.pe && r.cell.gamma_kg_s <= q.gamma_max_kg_s)
    {
        let g = r.cell.gamma_kg_s;
        let tag = format!("pe65_gamma_{}", gamma_tag(g));
        let lam = r.sym.exponent_anti_1_s;
        let a_sat = r.anti.c_amplitude.unwrap_or(1.0);
        let escapes: Vec<(f64, Option<f64>)> = q
            .seed_amplitudes
            .iter()
            .map(|&s| (s, lam.filter(|l| *l > 0.0).map(|l| (a_sat / s).ln() / l)))
            .collect();
        let switched = r.window.as_ref().and_then(|w| w.switch_time_s);
        if let Some(l) = lam {
            numbers.insert(format!("{tag}_exponent_anti_1_s"), l);
        }
        if let Some(m) = r.sym.mu_anti {
            numbers.insert(format!("{tag}_mu_anti"), m);
        }
        for (s, e) in &escapes {
            if let Some(e) = e {
                numbers.insert(format!("{tag}_escape_seed_{s:e}_s"), *e);
            }
        }
        if let Some(t) = switched {
            numbers.insert(format!("{tag}_switch_time_s"), t);
        }
        table.push(json!({
            "gamma_kg_s": g,
            "fig3_class": r.cell.class.label(),
            "verdict": r.verdict.label(),
            "symmetric_orbit": r.sym.status.label(),
            "symmetric_period_s": r.sym.period_s,
            "mu_anti": r.sym.mu_anti,
            "exponent_anti_1_s": lam,
            "antisymmetric_orbit": r.anti.status.label(),
            "a_sat_c": a_sat,
            "escape_s": escapes.iter().map(|(s, e)| json!({"seed": s, "t_s": e})).collect::<Vec<_>>(),
            "run_switch_time_s": switched,
        }));
    }
    Answer {
        numbers,
        table: Value::Array(table),
    }
}
