//! What one cell's solve works from: the chain of the last orbits found
//! along the row, the cell's model and settings, and the regridding of an
//! orbit to another resolution band.

use super::types::{Newton, RowCell};
use solver::orbit::leading::Subspace;
use solver::orbit::{solve_leading, Branch, LeadingOrbit};
use solver::Model;

/// The last converged orbits of a chain.
#[derive(Clone)]
pub(super) struct Prev {
    /// Péclet number.
    pub(super) pe: f64,
    /// Nodes.
    pub(super) n: usize,
    /// The state `[u (µm); c]` on the orbit.
    pub(super) x0: Vec<f64>,
    /// Period (s).
    pub(super) period_s: f64,
    /// The subspace of the leading multipliers, to start the next cell's iteration.
    pub(super) subspace: Subspace,
    /// Non-trivial leading Ritz multipliers with `|μ| > 1` (of the `k` per class).
    pub(super) unstable: usize,
    /// Largest non-trivial `ln|μ|`.
    pub(super) ln_mu_max: f64,
}

impl Prev {
    /// The chain entry of the orbit `o` found at `cell`.
    pub(super) fn of(cell: &RowCell, o: LeadingOrbit) -> Self {
        let nontrivial = || {
            o.leading
                .ritz
                .iter()
                .filter(|r| r.multiplier.trivial.is_none())
        };
        let unstable = nontrivial().filter(|r| r.multiplier.modulus > 1.0).count();
        let ln_mu_max = nontrivial()
            .map(|r| r.multiplier.modulus.ln())
            .fold(f64::NEG_INFINITY, f64::max);
        Prev {
            pe: cell.pe,
            n: cell.n,
            x0: o.x0,
            period_s: o.period_s,
            subspace: o.subspace,
            unstable,
            ln_mu_max,
        }
    }

    /// Why single shooting from here is hard: the map's perturbations grow
    /// by `|μ_max| = e^{λT}` per period along the unstable directions.
    pub(super) fn conditioning(&self) -> String {
        format!(
            "nearest orbit found (Pe {}, N {}): {} unstable leading multipliers, ln|μ_max| = {:.3} (single shooting amplifies errors by |μ_max| = {:.3e} per period)",
            self.pe,
            self.n,
            self.unstable,
            self.ln_mu_max,
            self.ln_mu_max.exp()
        )
    }
}

/// Append `p` to the chain, which keeps the last two orbits at one `N`
/// (an orbit at a new band's `N` starts the chain afresh).
pub(super) fn extend_chain(chain: &mut Vec<Prev>, p: Prev) {
    if chain.last().is_some_and(|q| q.n != p.n) {
        chain.clear();
    }
    chain.push(p);
    if chain.len() > 2 {
        chain.remove(0);
    }
}

/// `x` on `from`'s nodes, interpolated to `to`'s nodes (`[u; c]` each).
pub(super) fn regrid(from: &Model, to: &Model, x: &[f64]) -> Vec<f64> {
    let m = from.grid.interpolation_matrix(&to.grid.x_um);
    let nf = from.n();
    let mut out = m.apply(&x[..nf]);
    out.extend(m.apply(&x[nf..]));
    out
}

/// What one cell's solve works from (one struct for all the guesses).
pub(super) struct CellCtx<'a> {
    /// Friction of the row (kg/s).
    pub(super) gamma: f64,
    /// The class searched.
    pub(super) branch: Branch,
    /// The cell.
    pub(super) cell: &'a RowCell,
    /// The paper's model at the cell.
    pub(super) model: &'a Model,
    /// The last orbits found along the row (at most two).
    pub(super) chain: &'a [Prev],
    /// Newton settings.
    pub(super) nw: &'a Newton,
}

impl CellCtx<'_> {
    /// Newton–Picard at the cell from `(x, t)`.
    pub(super) fn solve(
        &self,
        x: &[f64],
        t: f64,
        start: Option<Subspace>,
    ) -> Result<LeadingOrbit, solver::Error> {
        self.solve_at(self.model, x, t, start)
    }

    /// Newton–Picard for `model` (the cell's step and settings) from `(x, t)`.
    pub(super) fn solve_at(
        &self,
        model: &Model,
        x: &[f64],
        t: f64,
        start: Option<Subspace>,
    ) -> Result<LeadingOrbit, solver::Error> {
        solve_leading(
            model,
            self.branch,
            x,
            t,
            &self.nw.shooting(self.cell.dt_s),
            &self.nw.leading(),
            start,
        )
    }
}
