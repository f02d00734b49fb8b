//! The map whose fixed point a shooting seeks, applied once: the period
//! map `Φ_T` or the reflected half-period map `R Φ_{T/2}` of an
//! antisymmetric orbit ([`super::shooting`] explains the two). Below the
//! shooting and its step control, which both close it.

use super::period_map::FlowMap;
use super::symmetry::reflect;
use crate::error::Result;

/// The map whose fixed point the shooting seeks.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MapKind {
    /// The period map `Φ_T`.
    Period,
    /// The reflected half-period map `R Φ_{T/2}` (antisymmetric orbits).
    HalfReflected,
}

impl MapKind {
    /// Fraction of the period the map covers (`∂map/∂T = fraction · F`).
    pub fn fraction(self) -> f64 {
        match self {
            MapKind::Period => 1.0,
            MapKind::HalfReflected => 0.5,
        }
    }
}

/// The Euclidean norm of `v`.
pub(super) fn norm(v: &[f64]) -> f64 {
    v.iter().map(|a| a * a).sum::<f64>().sqrt()
}

/// Apply the map `P` of `kind` to `x` in place: `steps` steps of
/// `period_s / steps` for [`MapKind::Period`]; `steps / 2` of them, then the
/// reflection `R`, for [`MapKind::HalfReflected`] (`steps` even). With
/// `tangent = (block, m)` the `m` column-major `2N` columns become
/// `DP · block` (reflected too). `observe(k, state)` sees every step's state
/// before the reflection. The one closing map of the shooting, the
/// Newton–Picard passes, their step control and the sensitivity study.
pub fn close_map<F>(
    map: &mut FlowMap,
    x: &mut Vec<f64>,
    period_s: f64,
    steps: usize,
    kind: MapKind,
    mut tangent: Option<(&mut [f64], usize)>,
    observe: F,
) -> Result<()>
where
    F: FnMut(usize, &[f64]),
{
    let n2 = x.len();
    let h = period_s / steps as f64;
    let taken = match kind {
        MapKind::Period => steps,
        MapKind::HalfReflected => steps / 2,
    };
    map.advance(
        x,
        h,
        taken,
        tangent.as_mut().map(|(b, m)| (&mut **b, *m)),
        observe,
    )?;
    if kind == MapKind::HalfReflected {
        *x = reflect(x);
        if let Some((block, _)) = tangent {
            for col in block.chunks_exact_mut(n2) {
                let r = reflect(col);
                col.copy_from_slice(&r);
            }
        }
    }
    Ok(())
}
