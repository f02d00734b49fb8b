//! The symmetric and the antisymmetric periodic orbit at every cell of one γ
//! row, by natural continuation in Pe with restarts.
//!
//! Per class the row's cells are visited in increasing Pe. A cell below the
//! class's Hopf point (`solver::stability::critical_pe` at the cell's `N`)
//! has no branch. Every other cell is solved by Newton–Picard
//! ([`solver::orbit::solve_leading`]: the orbit and the leading multipliers
//! of each symmetry class by subspace iteration, on the reflected
//! half-period map for the antisymmetric class) from the first of these
//! guesses that converges:
//!
//! 1. `extrapolated`: the secant extrapolation (state and period) of the
//!    chain's last two orbits at the same `N`; consecutive orbits share their
//!    phase through the phase condition;
//! 2. `neighbour`: the chain's last orbit at the same `N`;
//!
//!    (1 and 2 start the subspace iteration from the last orbit's subspace);
//! 3. `regridded`: where the resolution band changes, the last orbit
//!    interpolated to the new nodes (barycentric, exact for the polynomial);
//! 4. `bridged`: from the chain's last orbit in quarter steps of Pe (across
//!    a band change: first the last orbit on the new nodes at its own Pe),
//!    where a whole step's Newton leaves the admissible states;
//! 5. `simulation`: a simulated approach to the orbit from the weakly
//!    perturbed HSS (`solver::orbit::guess::from_simulation`, at most
//!    `sim_t_max_s`), which finds the orbit if it attracts within its class
//!    (the symmetric run is kept symmetric). Cheap (~0.5 s), so it is tried
//!    first at the start of every chain (the first cell above the Hopf
//!    point, the first cell of a new band whose regridded guess failed,
//!    every cell after a failure). Where two orbits of a class coexist it
//!    finds the attracting one;
//! 6. `arclength`: pseudo-arclength continuation
//!    ([`solver::orbit::continuation::continue_from`], dense) from the
//!    chain's last two orbits (across a band change regridded to the cell's
//!    nodes and solved there at their own Pe) towards the cell's Pe,
//!    stopped at the first fold; if it reaches the cell, Newton–Picard
//!    there from the two continuation points around it. If the branch turns
//!    back in Pe below the cell (a fold: a saddle-node of periodic orbits),
//!    the cell is `beyond_fold` for this class: the branch the row follows
//!    has no orbit there (another, disconnected orbit of the class is not
//!    excluded; the simulated approach is still tried first). Later cells
//!    of the row at the same `N` beyond the fold, while the chain has not
//!    moved, skip the chain guesses and the continuation;
//! 7. `hopf_continuation`: pseudo-arclength continuation from the Hopf point
//!    at the cell's `N` ([`solver::orbit::continuation::continue_branch`],
//!    dense: ~30–60 s CPU, stopped as soon as the branch passes the cell's
//!    Pe), then Newton–Picard at the cell's Pe from the last point: the
//!    orbit born at the Hopf point, also where it does not attract.
//!
//! At a cell Fig. 3 classes regular (its run moves on a stable cycle), an
//! antisymmetric orbit found unstable from the chain is followed by the
//! simulated approach: a stable orbit found there (another branch,
//! coexisting with the unstable one) is kept, with the unstable one's period
//! in its `reason`, and the chain follows it.
//!
//! **Descent** ([`descend`]). Every chain start of the row (an orbit found by
//! `simulation` or `hopf_continuation`) is then continued *down* in Pe by
//! the chain guesses and `bridged`, cell by cell, while its orbit attracts.
//! An orbit a restart finds can lie on another branch than the chain's
//! from below (the fast moving orbit of Fig. 3's upper regular band is on no
//! branch from a Hopf point): where the chain from below has no stable
//! orbit, the descent's stable one is the cell's entry. The descent stops
//! where it meets the chain from below (the same orbit), where its orbit
//! stops attracting (that cell keeps the unstable orbit if it had none) and
//! where its guesses fail.
//!
//! A cell where all fail is `no_convergence`, its reason lists each guess's
//! error (with Newton's last residual); the next cell tries its neighbours
//! (the last orbit found) and then restarts. The restarts are budgeted per
//! band and class along a row: at most 3 simulated approaches and one Hopf
//! continuation, and the Hopf continuation only within 1.5 in Pe of the
//! Hopf point (a reason says when a start was not tried for that cause).
//!
//! **Stability.** The leading Ritz multiplier of each class carries an error
//! estimate `ρ` (`solver::orbit::leading`); the verdict is the leading one's
//! (`|μ| ± ρ` inside or outside the unit circle). Where that is undecided
//! (`| |μ| - 1 | <= ρ`) the dense Floquet spectrum of the same orbit decides
//! (`solver::orbit::solve` from the converged state: one Newton step and all
//! `2N` multipliers); `method` says which.
//!
//! Every orbit is of the discrete map at the cell's step (`ars443`, `n =
//! ceil(T/dt)` steps, even), so it is the orbit the Fig. 3 run at that
//! resolution would approach.
//!
//! Parts: `types` (cells, settings, what was found), `cell` (the chain and
//! what one cell's solve works from), `guesses` (the guesses from the chain
//! and the chain starts), `arclength` (the continuation guess and the
//! fold), `entry` (a found orbit's row entry and stability verdict),
//! `row` (the cells of a row in order, with the budget of restarts) and
//! `descend` (the chain starts continued down).

mod arclength;
mod cell;
mod descend;
mod entry;
mod guesses;
mod row;
mod types;

pub use descend::SAME_ORBIT_PERIOD;
pub use entry::same_map_dt;
pub use row::row_class;
pub use types::{ClassOrbit, Newton, RowCell, Status};
