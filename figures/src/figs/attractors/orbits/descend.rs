//! Every chain a row starts, continued down in Pe: the attractors that the
//! row's chain from below does not reach.
//!
//! The row's chain runs up in Pe from the class's Hopf point, and where it
//! fails it restarts from a simulated approach or the Hopf continuation (a
//! *chain start*). An orbit found by a restart can lie on another branch
//! than the chain below it: the fast moving orbit of Fig. 3's upper regular
//! band, for one, is on no branch from a Hopf point, and the chain from below
//! ends at the slow orbit's fold. So from every chain start the same chain
//! guesses (`extrapolated`, `neighbour`, `regridded`: Newton–Picard from the
//! chain's last two orbits, cheap) are continued down, cell by cell, while
//! the orbit they give attracts; at each cell its orbit is compared with the
//! entry from below:
//!
//! - the same orbit (periods within [`SAME_ORBIT_PERIOD`]): the two chains
//!   are on one branch from here down, and the descent stops;
//! - a stable orbit where the entry from below is not (unstable, beyond its
//!   branch's fold, or not found): the stable one is the entry, and its
//!   `reason` says what the chain from below had;
//! - a stable orbit beside a stable entry: the entry stays, and its `reason`
//!   names the other stable orbit (the class is bistable with itself);
//! - an unstable orbit: the entry where there was none, and the descent
//!   stops there, where the orbit has stopped being an attractor (as the
//!   fast orbit's curve of the `curves` target stops at its first crossing).
//!
//! The descent also stops where its guesses all fail, and at the cells with
//! no branch (the HSS stable, or below the Hopf point).

use super::cell::{extend_chain, CellCtx, Prev};
use super::entry::found;
use super::guesses::{bridged, chain_guesses};
use super::types::{params, ClassOrbit, Newton, RowCell, Status};
use solver::orbit::{Branch, LeadingOrbit};
use solver::Model;

/// Relative period difference at or below which two orbits of a class at one
/// cell are the same orbit. Each is a fixed point of the discrete map with
/// `ceil(T_guess / dt)` steps (even), so one orbit solved from two guesses
/// can be two maps' orbits: at Fig. 3's steps the period moves by about
/// 1e-5 relative per two steps (γ 1e-8 kg/s, Pe 11, N 64: 27.14165 s at 544
/// steps, 27.14226 s at 542; γ 1e-5, Pe 11.5: 27.46262 s at 552, 27.46443 s
/// at 546), and the guesses of neighbouring cells differ by at most ~1 s, 20
/// steps: 1e-4. Distinct orbits of one class differ by percent (the fast and
/// the slow moving orbit at γ 1e-5, Pe 11.5: 27.5 s against 47.7 s), except
/// next to a fold, where the two orbits merge and the descent stopping there
/// only leaves the cell as the chain from below found it.
pub const SAME_ORBIT_PERIOD: f64 = 1e-3;

/// A chain start of the row: the cell index, the orbit's chain entry and
/// how it was found (`simulation`, `hopf_continuation`).
pub(super) struct Start {
    /// Index of the cell in the row.
    pub(super) at: usize,
    /// The orbit found there.
    pub(super) orbit: Prev,
    /// The guess it came from.
    pub(super) how: &'static str,
}

/// What the chain from below had at a cell, in a few words.
fn below(up: &ClassOrbit) -> String {
    match (up.status, up.period_s, up.fold) {
        (Status::Unstable, Some(t), _) => format!("an unstable orbit (period {t:.2} s)"),
        (Status::BeyondFold, _, Some((pe, _))) => {
            format!("no orbit (its branch folds at Pe {pe:.4})")
        }
        (Status::Stable, Some(t), _) => format!("a stable orbit (period {t:.2} s)"),
        _ => format!("no orbit ({})", up.status.label()),
    }
}

/// The first chain guess that converges at the context's cell, else
/// every guess's error.
fn solve_down(cx: &CellCtx) -> Result<(LeadingOrbit, &'static str), String> {
    let mut errors = Vec::new();
    for (x, t, start, how) in chain_guesses(cx).map_err(|e| format!("chain: {e}"))? {
        match cx.solve(&x, t, start) {
            Ok(o) => return Ok((o, how)),
            Err(e) => errors.push(format!("{how}: {e}")),
        }
    }
    match bridged(cx) {
        Ok(o) => Ok((o, "bridged")),
        Err(e) => {
            errors.push(format!("bridged: {e}"));
            Err(errors.join("; "))
        }
    }
}

/// Continue `start` down the row (`cells` sorted by Pe), updating `out`,
/// the entries found from below (module docs).
pub(super) fn descend(
    gamma: f64,
    branch: Branch,
    cells: &[RowCell],
    start: Start,
    out: &mut [ClassOrbit],
    nw: &Newton,
) {
    let from = format!(
        "continued down from the orbit at Pe {} ({})",
        cells[start.at].pe, start.how
    );
    let mut chain = vec![start.orbit];
    for i in (0..start.at).rev() {
        let cell = &cells[i];
        if matches!(out[i].status, Status::NotComputed | Status::NoBranch) {
            return;
        }
        let Ok(model) = Model::new(params(gamma, cell.pe, cell.n)) else {
            return;
        };
        let cx = CellCtx {
            gamma,
            branch,
            cell,
            model: &model,
            chain: &chain,
            nw,
        };
        let debug = std::env::var_os("PORODROP_ATTRACTORS_DEBUG").is_some();
        let (o, how) = match solve_down(&cx) {
            Ok(got) => got,
            Err(e) => {
                if debug {
                    eprintln!(
                        "attractors: γ {gamma:e} {} Pe {} N {}: {from}: {e}",
                        branch.name(),
                        cell.pe,
                        cell.n
                    );
                }
                return;
            }
        };
        let up = &out[i];
        if debug {
            eprintln!(
                "attractors: γ {gamma:e} {} Pe {} N {}: {from}: period {:.9} s ({} steps); from below: {:?} s ({:?} steps)",
                branch.name(),
                cell.pe,
                cell.n,
                o.period_s,
                o.steps,
                up.period_s,
                up.steps
            );
        }
        let same = up
            .period_s
            .is_some_and(|t| (t - o.period_s).abs() <= SAME_ORBIT_PERIOD * t);
        if same {
            return;
        }
        let e = found(&model, &o, how, nw);
        let stable = e.stable();
        if up.stable() && stable {
            let note = format!(
                "another stable orbit of the class coexists here (period {:.2} s, {from})",
                o.period_s
            );
            let r = &mut out[i].reason;
            *r = if r.is_empty() {
                note
            } else {
                format!("{r}; {note}")
            };
        } else if stable || up.period_s.is_none() {
            out[i] = ClassOrbit {
                reason: format!("{from}; the row's chain from below has {}", below(up)),
                fold: up.fold,
                ..e
            };
        }
        if !stable {
            return;
        }
        extend_chain(&mut chain, Prev::of(cell, o));
    }
}
