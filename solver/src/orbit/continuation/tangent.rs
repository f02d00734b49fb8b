//! The exact unit tangent of a branch at a corrected point: the null vector
//! of the bordered Jacobian of periodicity and phase condition (without the
//! arclength row), with the point's own vector field as the phase vector;
//! and, from the same factorisation, the Newton correction's Pe component,
//! an estimate of the point's error in Pe.

use super::corrector::Corrected;
use crate::error::Result;
use crate::linalg::{Dense, Lu};
use crate::model::Model;
use crate::orbit::period_map::FlowMap;
use crate::orbit::shooting::{evaluate, norm, state_at, MapKind};
use crate::orbit::symmetry::Basis;
use crate::params::Params;
use crate::scheme::tableau::ars443;

/// The exact tangent at a corrected point.
pub(super) struct Tangent {
    /// Unit tangent `(t_y, t_τ, t_Pe)` in the continuation's metric, oriented
    /// along the direction it was asked to agree with.
    pub(super) v: (Vec<f64>, f64, f64),
    /// `|δPe|` of one Newton step of the bordered system (periodicity, phase
    /// condition, the tangent row) from the point: its error in Pe to first
    /// order in the corrector's residual.
    pub(super) pe_newton: f64,
}

/// The exact tangent at `c` (scale `t_h` s of `τ`), oriented so that its
/// product with `orient` is positive. `∂P/∂Pe` is a forward difference at the
/// point (relative step 1e-7); the monodromy is the corrector's closing one.
/// Two plain period maps and one `(m + 2)`-square LU.
pub(super) fn exact_tangent(
    base: &Params,
    basis: &Basis,
    t_h: f64,
    c: &Corrected,
    orient: (&[f64], f64, f64),
    kind: MapKind,
) -> Result<Tangent> {
    let m = basis.w_dim();
    let (x, period, steps) = (&c.shot.x0, c.shot.period_s, c.shot.steps);
    let model = Model::new(Params {
        pe: c.pe,
        ..base.clone()
    })?;
    let mut map = FlowMap::new(&model, ars443())?;
    let end = evaluate(&mut map, basis, x, period, steps, false, kind)?.end;
    let dpe = 1e-7 * c.pe.abs().max(1.0);
    let model2 = Model::new(Params {
        pe: c.pe + dpe,
        ..base.clone()
    })?;
    let mut map2 = FlowMap::new(&model2, ars443())?;
    let end2 = evaluate(&mut map2, basis, x, period, steps, false, kind)?.end;
    let dp: Vec<f64> = end2.iter().zip(&end).map(|(a, b)| (a - b) / dpe).collect();
    let dp = basis.w_coords(&dp);
    let diff: Vec<f64> = end.iter().zip(x).map(|(a, b)| a - b).collect();
    let r = basis.w_coords(&diff);
    let f = basis.w_coords(&map.rhs(x)?);
    let mut n_phase = f.clone();
    unit(&mut n_phase);
    let mb = c.shot.half_monodromy.as_ref().unwrap_or(&c.shot.monodromy);
    let k = m + 2;
    let mut a = Dense::zeros(k, k);
    for i in 0..m {
        for j in 0..m {
            a[(i, j)] = mb[(i, j)] - if i == j { 1.0 } else { 0.0 };
        }
        a[(i, m)] = f[i] * t_h * kind.fraction();
        a[(i, m + 1)] = dp[i];
        a[(m, i)] = n_phase[i];
        a[(m + 1, i)] = orient.0[i];
    }
    a[(m + 1, m)] = orient.1;
    a[(m + 1, m + 1)] = orient.2;
    let lu = Lu::new(&a)?;
    let mut v = vec![0.0; k];
    v[m + 1] = 1.0;
    lu.solve_in_place(&mut v)?;
    let s = v.iter().map(|a| a * a).sum::<f64>().sqrt();
    v.iter_mut().for_each(|a| *a /= s);
    let mut d: Vec<f64> = r.iter().map(|a| -a).collect();
    d.extend([0.0, 0.0]);
    lu.solve_in_place(&mut d)?;
    Ok(Tangent {
        v: (v[..m].to_vec(), v[m], v[m + 1]),
        pe_newton: d[m + 1].abs(),
    })
}

/// Scale `v` to unit Euclidean norm.
pub(super) fn unit(v: &mut [f64]) {
    let s = norm(v);
    v.iter_mut().for_each(|a| *a /= s);
}

/// Scale the direction `(t_y, t_τ, t_Pe)` to unit length in the
/// continuation's metric; its length before, or `None` (unchanged) where
/// that is zero or not finite.
pub(super) fn unit_direction(t: &mut (Vec<f64>, f64, f64)) -> Option<f64> {
    let len = (norm(&t.0).powi(2) + t.1 * t.1 + t.2 * t.2).sqrt();
    if !(len.is_finite() && len > 0.0) {
        return None;
    }
    t.0.iter_mut().for_each(|v| *v /= len);
    t.1 /= len;
    t.2 /= len;
    Some(len)
}

/// The unit vector field at the state of coordinates `y` (the phase vector
/// of a correction there).
pub(super) fn phase_vector(
    model: &Model,
    basis: &Basis,
    xc: &[f64],
    y: &[f64],
) -> Result<Vec<f64>> {
    let mut map = FlowMap::new(model, ars443())?;
    let x = state_at(basis, xc, y);
    let mut f = basis.w_coords(&map.rhs(&x)?);
    unit(&mut f);
    Ok(f)
}
