//! Fig. 3 cells classed `irregular` whose antisymmetric orbit is stable:
//! is the Fig. 3 run still approaching the orbit at 10 000 s (a slow
//! transient), or does a non-periodic attractor coexist with it?
//!
//! Per such cell, three computed numbers:
//!
//! 1. **The predicted approach.** The orbit's leading non-trivial multiplier
//!    `μ_1 = max(|μ_sym|, |μ_anti|) < 1` gives the e-folding time of the
//!    distance to the orbit, `τ = T / (-ln μ_1)` (s). A run inside the
//!    orbit's basin that is a distance `d` from it at 5000 s is at `d
//!    e^{-5000/τ}` at 10 000 s.
//! 2. **A run seeded on the orbit.** The orbit's state `x_0` with its
//!    deviation from the HSS scaled by `1 + ε` (`ε` = `seed_perturbation`;
//!    the scaling keeps the total regulator, a conserved quantity), run for
//!    `t_end_s` at the cell's step with the scheme of Fig. 3 (ars443). It
//!    *stays* when the half-amplitude of `X(0, t)` over its last sub-window
//!    is within `2ε` (relative) of the orbit's: the deviation did not grow.
//! 3. **The Fig. 3 run's distance.** The relative deviation `δ_k = |a_k -
//!    a_orbit| / a_orbit` of the half-amplitude of `X(0, t)` per sub-window
//!    of `[5000, 10000]` s, and its observed e-folding rate (least-squares
//!    slope of `ln δ_k` against the sub-window centres; `> 0` is a decay).
//!
//! The answer per cell: `slow_transient` when the seeded run stays and the
//! Fig. 3 run's `δ` decays at an observed rate of at least a third of
//! `1/τ`; `coexisting_attractor` when the seeded run stays, the Fig. 3 run
//! does not approach at such a rate over the 5000-s window and is still
//! farther from the orbit than the seeded run (`δ > 2ε` in the last
//! sub-window): the orbit attracts its neighbourhood at the rate `1/τ`, the
//! Fig. 3 run is not in that neighbourhood and does not enter it, so it
//! lies on another (non-periodic) attractor or on a transient much slower
//! than the orbit's own approach; `orbit_not_holding_seeded_run` if the
//! seeded run leaves (contradicting the Floquet verdict); `undecided`
//! without the numbers.

use super::table::Row;
use super::window::half_range;
use crate::figs::fig3::CellRun;
use serde::{Deserialize, Serialize};
use serde_json::{json, Value};
use solver::orbit::period_map::FlowMap;
use solver::scheme::tableau::ars443;

/// `[persistence]` of `figures/scenes/attractors.toml`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Probe {
    /// Relative scaling `ε` of the orbit state's deviation from the HSS.
    pub seed_perturbation: f64,
    /// Length of the seeded run (s).
    pub t_end_s: f64,
    /// Sub-window length for the last-window amplitude (s).
    pub tail_s: f64,
}

/// Half-amplitude of `X(0, t)` per `tail_s` sub-window of a seeded run
/// from the orbit state `x0` (scaled as in the module docs), `None` if the
/// run fails.
fn seeded_run(row: &Row, x0: &[f64], p: &Probe) -> Option<Vec<f64>> {
    let model = row.model()?;
    let n = model.n();
    let c0 = model.params.c0;
    let mut x: Vec<f64> = x0
        .iter()
        .enumerate()
        .map(|(i, v)| {
            let o = if i < n { 0.0 } else { c0 };
            o + (1.0 + p.seed_perturbation) * (v - o)
        })
        .collect();
    let dt = row.cell.dt_s;
    let per = (p.tail_s / dt).round().max(1.0) as usize;
    let chunks = (p.t_end_s / p.tail_s).round().max(1.0) as usize;
    let mut map = FlowMap::new(&model, ars443()).ok()?;
    let mut amps = Vec::with_capacity(chunks);
    for _ in 0..chunks {
        let (mut lo, mut hi) = (x[0], x[0]);
        map.advance(&mut x, dt, per, None, |_, s| {
            lo = lo.min(s[0]);
            hi = hi.max(s[0]);
        })
        .ok()?;
        if !x.iter().all(|v| v.is_finite()) {
            return None;
        }
        amps.push(0.5 * (hi - lo));
    }
    Some(amps)
}

/// Least-squares slope of `y` against `t`.
fn slope(t: &[f64], y: &[f64]) -> f64 {
    let k = t.len() as f64;
    let (mt, my) = (t.iter().sum::<f64>() / k, y.iter().sum::<f64>() / k);
    let num: f64 = t.iter().zip(y).map(|(a, b)| (a - mt) * (b - my)).sum();
    let den: f64 = t.iter().map(|a| (a - mt).powi(2)).sum();
    num / den
}

/// The probe of one cell (module docs), `None` unless the cell is Fig. 3
/// `irregular` with a stable antisymmetric orbit.
pub fn probe(row: &Row, run: Option<&CellRun>, p: &Probe) -> Option<Value> {
    if row.cell.class != crate::figs::fig3::Class::Irregular || !row.anti.stable() {
        return None;
    }
    let a = &row.anti;
    let (t_as, a_orb) = (a.period_s?, a.position_amplitude_um?);
    let mu1 = a.mu_sym.unwrap_or(0.0).max(a.mu_anti.unwrap_or(0.0));
    let tau = t_as / -mu1.ln();
    let seeded = a.x0.as_ref().and_then(|x0| seeded_run(row, x0, p));
    let seeded_dev = seeded
        .as_ref()
        .and_then(|v| v.last())
        .map(|l| (l - a_orb).abs() / a_orb);
    let stays = seeded_dev.map(|d| d <= 2.0 * p.seed_perturbation);
    // The Fig. 3 run's sub-window deviations.
    let w = row.window.as_ref();
    let devs: Option<Vec<f64>> = w.map(|w| {
        w.amplitude_um
            .iter()
            .map(|x| (x - a_orb).abs() / a_orb)
            .collect()
    });
    let (rate, first_last) = match (&devs, run) {
        (Some(d), Some(r)) if d.len() >= 2 && d.iter().all(|v| *v > 0.0) => {
            let t0 = row.cell.transient_cut_s.unwrap_or(5000.0);
            let t_end = *r.t_s.last().unwrap_or(&10000.0);
            let wlen = (t_end - t0) / d.len() as f64;
            let tc: Vec<f64> = (0..d.len()).map(|k| t0 + (k as f64 + 0.5) * wlen).collect();
            let ly: Vec<f64> = d.iter().map(|v| v.ln()).collect();
            (Some(-slope(&tc, &ly)), Some((d[0], d[d.len() - 1])))
        }
        _ => (None, None),
    };
    let verdict = match (stays, rate, first_last) {
        (Some(false), _, _) => "orbit_not_holding_seeded_run",
        (Some(true), Some(r), _) if r * tau >= 1.0 / 3.0 => "slow_transient",
        (Some(true), Some(_), Some((_, dl))) if dl > 2.0 * p.seed_perturbation => {
            "coexisting_attractor"
        }
        _ => "undecided",
    };
    let fig3_last_amp = run.map(|r| {
        let t_end = *r.t_s.last().unwrap_or(&0.0);
        let tail: Vec<f64> = r
            .t_s
            .iter()
            .zip(&r.position_um)
            .filter(|(t, _)| **t >= t_end - p.tail_s)
            .map(|(_, x)| *x)
            .collect();
        half_range(&tail)
    });
    Some(json!({
        "gamma_kg_s": row.cell.gamma_kg_s,
        "pe": row.cell.pe,
        "n": row.cell.n,
        "orbit_period_s": t_as,
        "orbit_amplitude_um": a_orb,
        "orbit_mu_leading": mu1,
        "approach_efold_s": tau,
        "seeded_run_amplitude_um": seeded,
        "seeded_run_last_relative_deviation": seeded_dev,
        "seeded_run_stays": stays,
        "fig3_window_relative_deviation": devs,
        "fig3_last_window_amplitude_um": fig3_last_amp,
        "fig3_observed_decay_rate_1_s": rate,
        "predicted_decay_rate_1_s": 1.0 / tau,
        "answer": verdict,
    }))
}

/// One sentence over the probes (the summary's answer text).
pub fn summary_text(probes: &[Value]) -> String {
    if probes.is_empty() {
        return "No Fig. 3 cell classed irregular has a stable antisymmetric orbit.".into();
    }
    let count = |a: &str| probes.iter().filter(|p| p["answer"] == a).count();
    let range = |k: &str| {
        let v: Vec<f64> = probes.iter().filter_map(|p| p[k].as_f64()).collect();
        let lo = v.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        (lo, hi)
    };
    let cells: Vec<String> = probes
        .iter()
        .map(|p| {
            format!(
                "γ {:e} Pe {}: {}",
                p["gamma_kg_s"].as_f64().unwrap_or(f64::NAN),
                p["pe"].as_f64().unwrap_or(f64::NAN),
                p["answer"].as_str().unwrap_or("")
            )
        })
        .collect();
    let (t0, t1) = range("approach_efold_s");
    let (d0, d1) = range("seeded_run_last_relative_deviation");
    let (r0, r1) = range("fig3_observed_decay_rate_1_s");
    format!(
        "{} Fig. 3 cells classed irregular have a stable antisymmetric orbit ({}). \
         The orbit's leading multiplier predicts an approach with e-folding time {t0:.0}–{t1:.0} s; \
         a run seeded on the orbit (deviation scaled by 1 + ε) ends within {d0:.1e}–{d1:.1e} (relative \
         half-amplitude) of it after its run length; the Fig. 3 run's relative distance to the orbit's \
         half-amplitude over [5000, 10000] s decays at {r0:.1e}–{r1:.1e} 1/s against the predicted \
         1/τ. Answers: {} coexisting_attractor (the orbit attracts its neighbourhood but the Fig. 3 run \
         does not enter it: another, non-periodic attractor, or a transient far slower than the orbit's \
         own approach), {} slow_transient, {} undecided, {} orbit_not_holding_seeded_run.",
        probes.len(),
        cells.join("; "),
        count("coexisting_attractor"),
        count("slow_transient"),
        count("undecided"),
        count("orbit_not_holding_seeded_run"),
    )
}
