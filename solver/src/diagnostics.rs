//! Diagnostics of a trajectory: periods from interpolated crossings,
//! amplitudes, extrema, and the scalar observables recorded each sample.

use crate::error::Result;
use crate::model::{Model, State};

/// Scalar observables of one state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Observables {
    /// Time (s).
    pub t_s: f64,
    /// Droplet position `X(0, t) = u(0, t)` (µm).
    pub position_um: f64,
    /// Right boundary `L + u(L, t)` (µm).
    pub right_boundary_um: f64,
    /// Boundary velocity `U(0, t)` (µm/s).
    pub boundary_velocity_um_s: f64,
    /// Centre-of-mass velocity `<U>` (µm/s); zero by the no-net-motion identity.
    pub com_velocity_um_s: f64,
    /// Total regulator `∫ c dx` (µm).
    pub total_regulator_um: f64,
    /// `c` at the left boundary.
    pub c_left: f64,
    /// `c` at the centre `x = L/2`.
    pub c_centre: f64,
    /// `c` at the right boundary.
    pub c_right: f64,
}

impl Observables {
    /// Compute the observables of `state`.
    pub fn of(model: &Model, state: &State) -> Result<Self> {
        let mech = model.mechanics(state)?;
        let n = model.n();
        let g = &model.grid;
        Ok(Observables {
            t_s: state.t_s,
            position_um: state.u_um[0],
            right_boundary_um: g.length_um + state.u_um[n - 1],
            boundary_velocity_um_s: mech.gel_velocity_um_s[0],
            com_velocity_um_s: g.mean(&mech.gel_velocity_um_s),
            total_regulator_um: model.total_regulator(&state.c),
            c_left: state.c[0],
            c_centre: g.interpolate(&state.c, 0.5 * g.length_um),
            c_right: state.c[n - 1],
        })
    }
}

/// Times of upward crossings of `level` by the sampled signal `(t, y)`,
/// linearly interpolated between samples.
pub fn upward_crossings(t: &[f64], y: &[f64], level: f64) -> Vec<f64> {
    let mut out = Vec::new();
    for k in 1..y.len() {
        let (a, b) = (y[k - 1] - level, y[k] - level);
        if a < 0.0 && b >= 0.0 {
            let f = a / (a - b);
            out.push(t[k - 1] + f * (t[k] - t[k - 1]));
        }
    }
    out
}

/// Mean period of the signal over the samples with `t` in `[t_a, t_b]`:
/// from the first to the last upward crossing of the window mean, divided by
/// the number of cycles. `None` with fewer than two crossings.
pub fn period(t: &[f64], y: &[f64], t_a: f64, t_b: f64) -> Option<f64> {
    let (tw, yw) = window(t, y, t_a, t_b);
    if yw.is_empty() {
        return None;
    }
    let mean = yw.iter().sum::<f64>() / yw.len() as f64;
    let cr = upward_crossings(&tw, &yw, mean);
    if cr.len() < 2 {
        return None;
    }
    Some((cr[cr.len() - 1] - cr[0]) / (cr.len() - 1) as f64)
}

/// Half the peak-to-peak range over `[t_a, t_b]`.
pub fn amplitude(t: &[f64], y: &[f64], t_a: f64, t_b: f64) -> Option<f64> {
    let (_, yw) = window(t, y, t_a, t_b);
    if yw.is_empty() {
        return None;
    }
    let hi = yw.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
    let lo = yw.iter().cloned().fold(f64::INFINITY, f64::min);
    Some(0.5 * (hi - lo))
}

/// Maximum of `|y|` over `[t_a, t_b]`.
pub fn max_abs(t: &[f64], y: &[f64], t_a: f64, t_b: f64) -> Option<f64> {
    let (_, yw) = window(t, y, t_a, t_b);
    yw.iter().map(|v| v.abs()).reduce(f64::max)
}

/// Mean of `|y|` over `[t_a, t_b]`.
pub fn mean_abs(t: &[f64], y: &[f64], t_a: f64, t_b: f64) -> Option<f64> {
    let (_, yw) = window(t, y, t_a, t_b);
    if yw.is_empty() {
        return None;
    }
    Some(yw.iter().map(|v| v.abs()).sum::<f64>() / yw.len() as f64)
}

/// The samples with `t` in `[t_a, t_b]`.
pub fn window(t: &[f64], y: &[f64], t_a: f64, t_b: f64) -> (Vec<f64>, Vec<f64>) {
    t.iter()
        .zip(y)
        .filter(|(tt, _)| **tt >= t_a && **tt <= t_b)
        .map(|(a, b)| (*a, *b))
        .unzip()
}

/// First time at which `|y|` reaches `fraction` of `reference`.
pub fn first_reaching(t: &[f64], y: &[f64], reference: f64, fraction: f64) -> Option<f64> {
    t.iter()
        .zip(y)
        .find(|(_, v)| v.abs() >= fraction * reference)
        .map(|(tt, _)| *tt)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn period_and_amplitude_of_a_sine() {
        let t: Vec<f64> = (0..10_000).map(|k| k as f64 * 0.1).collect();
        let y: Vec<f64> = t
            .iter()
            .map(|&s| 3.0 * (2.0 * std::f64::consts::PI * s / 98.0).sin() + 1.0)
            .collect();
        let p = period(&t, &y, 0.0, 1000.0).unwrap();
        assert!((p - 98.0).abs() < 1e-3, "{p}");
        let a = amplitude(&t, &y, 0.0, 1000.0).unwrap();
        assert!((a - 3.0).abs() < 1e-3);
        assert!(period(&t, &vec![1.0; t.len()], 0.0, 1000.0).is_none());
    }
}
