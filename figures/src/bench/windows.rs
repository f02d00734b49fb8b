//! The four windows and every setting's error and cost on each.

use super::run::{errors, once, timed, Signal, Window};
use super::setting::{setting_label, settings, Plan, Setting};
use super::starts::Starts;
use crate::error::FigError;
use solver::driver::RunStats;
use solver::Scene;
use std::collections::BTreeMap;

/// Length of the irregular (Pe 9.5) window (s): shorter than the measured
/// Lyapunov time (26.5 s), so that errors measure accuracy, not chaos.
pub const IRREGULAR_WINDOW_S: f64 = 20.0;

/// One setting on one window: its cost and its errors against the reference.
pub(super) struct Row {
    pub(super) window: String,
    pub(super) s: Setting,
    pub(super) o_stats: RunStats,
    pub(super) wall_s: f64,
    pub(super) repeats: u32,
    pub(super) err_c: f64,
    pub(super) err_u: f64,
    pub(super) err_pos: f64,
    pub(super) err_period: f64,
}

impl Row {
    /// `max(err_c, err_u_rel, err_pos_rel)`: the plot's ordinate.
    pub(super) fn error(&self) -> f64 {
        self.err_c.max(self.err_u).max(self.err_pos)
    }
}

/// The windows, from the start states.
pub(super) fn windows(plan: &Plan, scene: &Scene, starts: &Starts) -> Vec<Window> {
    vec![
        Window {
            name: "symmetric",
            params: scene.params.clone(),
            start: None,
            t0: 0.0,
            len: plan.window_s,
            period_of: Some(Signal::CentreC),
        },
        Window {
            name: "antisymmetric",
            params: scene.params.clone(),
            start: Some(starts.saturated.clone()),
            t0: 3000.0,
            len: plan.window_s,
            period_of: Some(Signal::Position),
        },
        Window {
            name: "irregular",
            params: starts.pe95.clone(),
            start: Some(starts.irregular.clone()),
            t0: 1000.0,
            len: IRREGULAR_WINDOW_S,
            period_of: None,
        },
        Window {
            name: "paper_window",
            params: scene.params.clone(),
            start: Some(starts.saturated.clone()),
            t0: 3000.0,
            len: plan.paper_window_s,
            period_of: None,
        },
    ]
}

/// Run every setting on every window: the rows, and per window the second
/// reference's error against the first (the references' own error).
pub(super) fn measure(
    plan: &Plan,
    scene: &Scene,
    windows: &[Window],
    log: &dyn Fn(String),
) -> Result<(Vec<Row>, BTreeMap<String, serde_json::Value>), FigError> {
    let mut rows: Vec<Row> = Vec::new();
    let mut ref_err = BTreeMap::new();
    for w in windows {
        let (r, _) = once(w, scene, &plan.refs[0], None)?;
        let (r2, _) = once(w, scene, &plan.refs[1], None)?;
        let e2 = errors(w, &r2, &r);
        ref_err.insert(
            w.name.to_string(),
            serde_json::json!({"err_c": e2.0, "err_u_rel": e2.1, "err_pos_rel": e2.2,
                               "err_period_rel": e2.3, "error": e2.0.max(e2.1).max(e2.2)}),
        );
        log(format!(
            "window {}: references agree to {:.2e}",
            w.name,
            e2.0.max(e2.1).max(e2.2)
        ));
        let mut list = settings(plan.quick, &plan.ns);
        if w.name == "paper_window" {
            list.push(Setting {
                scheme: "paper",
                n: 120,
                dt_s: 1e-3,
                rtol: None,
            });
        }
        for s in list {
            let o = match timed(w, scene, &s, plan.repeats) {
                Ok(o) => o,
                Err(e) => {
                    log(format!("{} {}: {e}", w.name, setting_label(&s)));
                    continue;
                }
            };
            let (ec, eu, ep, eper) = errors(w, &o, &r);
            rows.push(Row {
                window: w.name.to_string(),
                s: s.clone(),
                o_stats: o.stats,
                wall_s: o.wall_s,
                repeats: o.repeats,
                err_c: ec,
                err_u: eu,
                err_pos: ep,
                err_period: eper,
            });
            let row = rows.last().unwrap();
            log(format!(
                "{:13} {:26} error {:.2e} wall {:.4} s ({} steps, {} rhs, {} rejected)",
                w.name,
                setting_label(&s),
                row.error(),
                row.wall_s,
                o.stats.steps,
                o.stats.rhs_evals,
                o.stats.rejected_steps
            ));
        }
    }
    Ok((rows, ref_err))
}
