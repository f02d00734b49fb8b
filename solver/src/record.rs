//! Recording a run: the scalar observables at every sample and, when the
//! scene asks for them, field snapshots interpolated to a uniform grid of
//! `x` in the body frame. Only what the scene asks for is kept.

use crate::diagnostics::Observables;
use crate::driver::{run, RunStats};
use crate::error::Result;
use crate::linalg::Dense;
use crate::model::{Model, State};
use crate::scene::Scene;

/// Fields of one snapshot on the uniform grid `Record::field_x_um`.
#[derive(Debug, Clone, PartialEq)]
pub struct FieldSnapshot {
    /// Time (s).
    pub t_s: f64,
    /// Regulator `c` (dimensionless).
    pub c: Vec<f64>,
    /// Displacement `u` (µm).
    pub u_um: Vec<f64>,
    /// Gel velocity `U` (µm/s).
    pub gel_velocity_um_s: Vec<f64>,
    /// Advection velocity `w = v - U` (µm/s).
    pub w_um_s: Vec<f64>,
    /// Active tension gradient `∂_x T(c)` (kg/(µm² s²)).
    pub tension_gradient: Vec<f64>,
}

/// Everything a run recorded.
#[derive(Debug, Clone, PartialEq)]
pub struct Record {
    /// Observables at every sample.
    pub series: Vec<Observables>,
    /// Body-frame positions of the field points (µm).
    pub field_x_um: Vec<f64>,
    /// Field snapshots.
    pub fields: Vec<FieldSnapshot>,
    /// Work done.
    pub stats: RunStats,
    /// The final state (a checkpoint to continue from).
    pub final_state: State,
}

/// Run `scene` from its initial state and record what it asks for.
pub fn simulate(scene: &Scene) -> Result<Record> {
    let model = Model::new(scene.params.clone())?;
    let state = scene.initial.state(&model);
    simulate_from(scene, &model, state)
}

/// Run `scene`'s time stepping from a given state (e.g. a checkpoint).
pub fn simulate_from(scene: &Scene, model: &Model, mut state: State) -> Result<Record> {
    let rec = &scene.record;
    let npts = rec.field_points;
    let l = model.params.length_um;
    let field_x_um: Vec<f64> = (0..npts)
        .map(|i| l * i as f64 / (npts.max(2) - 1) as f64)
        .collect();
    let interp = if npts > 0 {
        Some(model.grid.interpolation_matrix(&field_x_um))
    } else {
        None
    };
    let every = if npts > 0 {
        (rec.field_sample_s / scene.run.sample_s).round() as u64
    } else {
        0
    };
    let mut series = Vec::new();
    let mut fields = Vec::new();
    let mut k = 0u64;
    let stats = run(model, &mut state, &scene.run, |m, s| {
        series.push(Observables::of(m, s)?);
        if let Some(ip) = &interp {
            if k.is_multiple_of(every) && s.t_s >= rec.field_from_s - 1e-9 {
                fields.push(snapshot(m, s, ip)?);
            }
        }
        k += 1;
        Ok(())
    })?;
    Ok(Record {
        series,
        field_x_um,
        fields,
        stats,
        final_state: state,
    })
}

fn snapshot(model: &Model, s: &State, ip: &Dense) -> Result<FieldSnapshot> {
    let mech = model.mechanics(s)?;
    let tension: Vec<f64> = s.c.iter().map(|&c| model.params.tension(c)).collect();
    let dt = model.grid.d1.apply(&tension);
    Ok(FieldSnapshot {
        t_s: s.t_s,
        c: ip.apply(&s.c),
        u_um: ip.apply(&s.u_um),
        gel_velocity_um_s: ip.apply(&mech.gel_velocity_um_s),
        w_um_s: ip.apply(&mech.w_um_s),
        tension_gradient: ip.apply(&dt),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A run continued from its own checkpoint retraces the uninterrupted
    /// run bit for bit (the scheme is one-step and the model autonomous):
    /// Fig. 4 takes its main run after the spin-up as the unperturbed
    /// Lyapunov twin on this ground. Fig. 4's model and step, 0–40 s
    /// against 0–20 s continued to 40 s.
    #[test]
    fn a_run_continued_from_its_checkpoint_retraces_the_uninterrupted_run() {
        let text = "[params]\npe = 9.5\ngamma = 1e-5\nn = 64\n\
            [initial]\nsymmetric_amplitude = 1e-3\nantisymmetric_amplitude = 1e-6\nseed = 1\n\
            [run]\nscheme = \"ars443\"\ndt_s = 0.05\nt_end_s = 40.0\nsample_s = 0.5\n";
        let whole = Scene::from_toml(text).unwrap();
        let mut first = whole.clone();
        first.run.t_end_s = 20.0;
        let a = simulate(&whole).unwrap();
        let b = simulate(&first).unwrap();
        let model = Model::new(whole.params.clone()).unwrap();
        let c = simulate_from(&whole, &model, b.final_state.clone()).unwrap();
        assert_eq!(a.final_state.c, c.final_state.c);
        assert_eq!(a.final_state.u_um, c.final_state.u_um);
        let tail = &a.series[a.series.len() - c.series.len()..];
        assert!(c.series.len() >= 40, "{} samples", c.series.len());
        for (p, q) in tail.iter().zip(&c.series) {
            assert!((p.t_s - q.t_s).abs() < 1e-9, "{} vs {}", p.t_s, q.t_s);
            assert_eq!(p.position_um, q.position_um, "at t = {}", p.t_s);
            assert_eq!(p.boundary_velocity_um_s, q.boundary_velocity_um_s);
        }
    }
}
