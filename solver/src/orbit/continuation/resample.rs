//! A [`Seed`] carried to another number of nodes: the same orbit and
//! tangent as functions of `x`, sampled on the other Chebyshev–Lobatto grid
//! by barycentric interpolation ([`crate::grid::Grid::interpolation_matrix`]).
//!
//! The state `[u; c]` is interpolated field by field. The tangent's state
//! part is held in the reflection basis `W` of its grid: it is taken to the
//! full nodal vector (`Q_W t_y`), interpolated the same way, and projected on
//! the other grid's `W` (`Q_Wᵀ`; the three neutral directions have no part
//! in either, so nothing is lost but the interpolation error). On a finer
//! grid the interpolant of a degree-`N − 1` polynomial is exact: the state
//! is the same function, so a seed refined in `N` starts the tracking at the
//! coarse event exactly, and what moves the event is the discretisation
//! alone. The tangent's components are rescaled to a unit vector in the new
//! grid's metric by the tracking itself.

use super::types::Seed;
use crate::error::{Error, Result};
use crate::grid::Grid;
use crate::model::Model;
use crate::orbit::symmetry::Basis;
use crate::params::Params;

impl Seed {
    /// The seed on `to.n` nodes (the other parameters of `to` give the
    /// domain length; the seed's own `N` is read from its state).
    pub fn resampled(&self, to: &Params) -> Result<Seed> {
        let n_from = self.x0.len() / 2;
        if n_from * 2 != self.x0.len() || n_from < crate::grid::MIN_NODES {
            return Err(Error::Invalid(format!(
                "Seed::resampled: a state of {} values is not [u; c] on a grid",
                self.x0.len()
            )));
        }
        let at = |n: usize| {
            Model::new(Params {
                n,
                pe: self.pe,
                ..to.clone()
            })
        };
        let (from, onto) = (at(n_from)?, at(to.n)?);
        let (b_from, b_onto) = (Basis::new(&from), Basis::new(&onto));
        if self.tangent.0.len() != b_from.w_dim() {
            return Err(Error::Invalid(format!(
                "Seed::resampled: a {}-dimensional tangent on N {n_from} (needs {})",
                self.tangent.0.len(),
                b_from.w_dim()
            )));
        }
        let grid: &Grid = &from.grid;
        let m = grid.interpolation_matrix(&onto.grid.x_um);
        let fields = |v: &[f64]| -> Vec<f64> {
            let (u, c) = v.split_at(n_from);
            let mut out = m.apply(u);
            out.extend(m.apply(c));
            out
        };
        let x0 = fields(&self.x0);
        let t_y = b_onto.w_coords(&fields(&b_from.from_w(&self.tangent.0)));
        Ok(Seed {
            event: self.event,
            pe: self.pe,
            x0,
            period_s: self.period_s,
            tangent: (t_y, self.tangent.1, self.tangent.2),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::orbit::continuation::Tracked;

    /// A seed taken to more nodes and back is the same seed: the finer
    /// grid's interpolant of a degree-`N − 1` polynomial is exact, and so is
    /// the coarse grid's of that interpolant.
    #[test]
    fn a_seed_refined_and_coarsened_is_itself() {
        let n = 16;
        let base = Params {
            n,
            ..Params::default()
        };
        let model = Model::new(base.clone()).unwrap();
        let basis = Basis::new(&model);
        let x = &model.grid.x_um;
        let l = base.length_um;
        let mut x0: Vec<f64> = x.iter().map(|&s| 0.3 * (s / l - 0.5).powi(3)).collect();
        x0.extend(x.iter().map(|&s| 1.0 + 0.1 * (3.0 * s / l).cos()));
        let t_y: Vec<f64> = (0..basis.w_dim()).map(|i| (i as f64).sin()).collect();
        let seed = Seed {
            event: Tracked::Fold { maximum: true },
            pe: 6.0,
            x0,
            period_s: 90.0,
            tangent: (t_y, 0.2, 0.5),
        };
        let fine = seed
            .resampled(&Params {
                n: 24,
                ..base.clone()
            })
            .unwrap();
        assert_eq!(fine.x0.len(), 48);
        assert_eq!(
            fine.tangent.0.len(),
            Basis::new(
                &Model::new(Params {
                    n: 24,
                    ..base.clone()
                })
                .unwrap()
            )
            .w_dim()
        );
        let back = fine.resampled(&base).unwrap();
        let err = |a: &[f64], b: &[f64]| {
            a.iter()
                .zip(b)
                .map(|(p, q)| (p - q).abs())
                .fold(0.0, f64::max)
        };
        assert!(
            err(&back.x0, &seed.x0) < 1e-12,
            "{}",
            err(&back.x0, &seed.x0)
        );
        assert!(
            err(&back.tangent.0, &seed.tangent.0) < 1e-12,
            "{}",
            err(&back.tangent.0, &seed.tangent.0)
        );
        assert_eq!((back.tangent.1, back.tangent.2), (0.2, 0.5));
    }

    #[test]
    fn a_state_of_odd_length_is_refused() {
        let seed = Seed {
            event: Tracked::Fold { maximum: true },
            pe: 6.0,
            x0: vec![0.0; 33],
            period_s: 90.0,
            tangent: (vec![], 0.0, 1.0),
        };
        assert!(seed.resampled(&Params::default()).is_err());
    }
}
