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

use super::orbits::Status;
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
    /// The answer per cell in words (`coexisting_attractor` where the
    /// symmetric orbit is stable, `slow_transient` where it escapes at a
    /// positive exponent).
    pub text: String,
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
    let mut texts: Vec<String> = Vec::new();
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
        let answer = match (r.sym.status, lam) {
            (Status::Stable, _) => "coexisting_attractor",
            (Status::Unstable, Some(l)) if l > 0.0 => "slow_transient",
            _ => "undecided",
        };
        let e_fold = lam.filter(|l| *l > 0.0).map(|l| 1.0 / l);
        texts.push(match answer {
            "coexisting_attractor" => format!(
                "γ {}: the symmetric (resting) oscillation is a stable orbit (antisymmetric |μ| {:.4}, exponent {:.2e} 1/s){}",
                gamma_tag(g),
                r.sym.mu_anti.unwrap_or(f64::NAN),
                lam.unwrap_or(f64::NAN),
                if r.anti.stable() { ", coexisting with the stable antisymmetric orbit (bistable)" } else { "" }
            ),
            "slow_transient" => format!(
                "γ {}: the symmetric oscillation is unstable with exponent {:.2e} 1/s (e-folding {:.0} s): a slow transient; predicted escape {} s for the seeds {:?}, the Fig. 3 run switched at {} s",
                gamma_tag(g),
                lam.unwrap_or(f64::NAN),
                e_fold.unwrap_or(f64::NAN),
                escapes.iter().map(|(_, e)| e.map_or("-".to_string(), |e| format!("{e:.0}"))).collect::<Vec<_>>().join(" / "),
                q.seed_amplitudes,
                switched.map_or("-".to_string(), |t| format!("{t:.0}"))
            ),
            _ => format!("γ {}: undecided (symmetric orbit {})", gamma_tag(g), r.sym.status.label()),
        });
        table.push(json!({
            "answer": answer,
            "e_fold_s": e_fold,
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
        text: texts.join("; "),
    }
}
