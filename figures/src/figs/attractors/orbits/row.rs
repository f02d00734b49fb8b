//! One class along one γ row: the cells in increasing Pe, each solved from
//! the guesses in order within the row's budget of restarts, and the chain
//! of orbits carried from cell to cell.

use super::arclength::{arclength, Arclength, Fold};
use super::cell::{extend_chain, CellCtx, Prev};
use super::descend::{descend, Start};
use super::entry::found;
use super::guesses::{bridged, chain_guesses, from_hopf, from_simulation};
use super::types::{params, ClassOrbit, Newton, RowCell, Status};
use solver::orbit::{Branch, LeadingOrbit};
use solver::stability::critical_pe;
use solver::Model;

/// The class's Hopf point at `n` nodes (memoised per `n`), `None` if none in `[0, 40]`.
fn hopf_point(
    memo: &mut Vec<(usize, Option<f64>)>,
    gamma: f64,
    branch: Branch,
    cell: &RowCell,
) -> Option<f64> {
    if let Some(h) = memo.iter().find(|h| h.0 == cell.n) {
        return h.1;
    }
    let h = critical_pe(
        &params(gamma, cell.pe, cell.n),
        branch.class(),
        0.0,
        40.0,
        0.5,
        1e-9,
    )
    .ok()
    .and_then(|c| c.pe_cr);
    memo.push((cell.n, h));
    h
}

/// Largest distance in Pe from the Hopf point a chain is started by the
/// dense continuation: at N 64 one continuation from the Hopf point (Pe
/// ~5.7) to Pe 11 takes over 2 min of CPU per class and row (2-core AMD
/// EPYC), more than all other cells of the row together.
const MAX_HOPF_DISTANCE: f64 = 1.5;

/// Most simulated approaches per band and class along a row (each ~1–4 s).
const MAX_SIMULATIONS: usize = 3;

/// The chain starts used along a row: `(N, is_hopf)` per attempt. The
/// Hopf continuation (dense, 30 s to minutes) is tried at most once per band.
#[derive(Default)]
struct Budget {
    used: Vec<(usize, bool)>,
}

impl Budget {
    fn simulations(&self, n: usize) -> usize {
        self.used.iter().filter(|u| u.0 == n && !u.1).count()
    }
    fn hopf_tried(&self, n: usize) -> bool {
        self.used.iter().any(|u| u.0 == n && u.1)
    }
}

/// What one cell's search gave.
enum Outcome {
    /// An orbit, and the guess it converged from.
    Found(LeadingOrbit, &'static str),
    /// No orbit: the row's branch turned back at this fold below the cell's
    /// Pe; the other guesses' errors.
    Beyond(Fold, String),
    /// No orbit: every guess's error.
    Failed(String),
}

/// The nodes of the row's band at `pe`: those of the last cell at or below
/// it (the first cell's below the row).
fn band_at(cells: &[RowCell], pe: f64) -> usize {
    cells
        .iter()
        .take_while(|c| c.pe <= pe)
        .last()
        .or(cells.first())
        .map_or(0, |c| c.n)
}

/// Solve one cell of `cells` from the guesses in order (module docs).
/// `fold` is the fold of this class's branch found along the row so far:
/// where it lies below the cell's Pe and the chain has not moved since, the
/// guesses from the chain (which follow that branch) are not tried. The
/// fold counts where it was computed at the resolution of its own Pe's band
/// (as Fig. 3 resolves each Pe by its band): then also for the cells of a
/// finer band above it, without continuing the branch again at their `N`.
fn solve_cell(
    cx: &CellCtx,
    cells: &[RowCell],
    pe_hopf: f64,
    budget: &mut Budget,
    fold: &mut Option<Fold>,
) -> Outcome {
    let (cell, chain) = (cx.cell, cx.chain);
    let mut errors = Vec::new();
    let known_fold = fold.filter(|f| {
        (f.n == cell.n || f.n == band_at(cells, f.pe))
            && f.pe < cell.pe
            && chain.last().is_some_and(|p| p.pe == f.from_pe)
    });
    if let Some(f) = known_fold {
        errors.push(format!(
            "extrapolated, neighbour, bridged, arclength: not tried (the chain's branch folds at Pe {:.4})",
            f.pe
        ));
    } else {
        match chain_guesses(cx) {
            Ok(gs) => {
                for (x, t, start, how) in gs {
                    match cx.solve(&x, t, start) {
                        Ok(o) => return Outcome::Found(o, how),
                        Err(e) => errors.push(format!("{how}: {e}")),
                    }
                }
            }
            Err(e) => errors.push(format!("chain: {e}")),
        }
        if !chain.is_empty() {
            match bridged(cx) {
                Ok(o) => return Outcome::Found(o, "bridged"),
                Err(e) => errors.push(format!("bridged: {e}")),
            }
        }
    }
    let own_run = cell.regular && cx.branch == Branch::Antisymmetric;
    if own_run || budget.simulations(cell.n) < MAX_SIMULATIONS {
        if !own_run {
            budget.used.push((cell.n, false));
        }
        match from_simulation(cx) {
            Ok(o) => return Outcome::Found(o, "simulation"),
            Err(e) => errors.push(format!("simulation: {e}")),
        }
    } else {
        errors.push(format!(
            "simulation: not tried ({MAX_SIMULATIONS} already tried at N {})",
            cell.n
        ));
    }
    if let Some(f) = known_fold {
        return Outcome::Beyond(f, errors.join("; "));
    }
    match arclength(cx) {
        Ok(Arclength::Reached(o)) => return Outcome::Found(o, "arclength"),
        Ok(Arclength::Folded(f)) => {
            *fold = Some(f);
            return Outcome::Beyond(f, errors.join("; "));
        }
        Err(e) => errors.push(format!("arclength: {e}")),
    }
    if cell.pe - pe_hopf > MAX_HOPF_DISTANCE {
        errors.push(format!(
            "hopf_continuation: not tried (Pe {} is {:.2} above the Hopf point, more than {MAX_HOPF_DISTANCE}: minutes of dense continuation)",
            cell.pe,
            cell.pe - pe_hopf
        ));
        return Outcome::Failed(errors.join("; "));
    }
    if budget.hopf_tried(cell.n) {
        errors.push(format!(
            "hopf_continuation: not tried (tried once at N {})",
            cell.n
        ));
        return Outcome::Failed(errors.join("; "));
    }
    budget.used.push((cell.n, true));
    match from_hopf(cx) {
        Ok(o) => Outcome::Found(o, "hopf_continuation"),
        Err(e) => {
            errors.push(format!("hopf_continuation: {e}"));
            Outcome::Failed(errors.join("; "))
        }
    }
}

/// The orbits of `branch` at every cell of one γ row (`cells` sorted by Pe):
/// the chain up from the Hopf point, then every chain start continued down
/// ([`super::descend`]).
pub fn row_class(gamma: f64, branch: Branch, cells: &[RowCell], nw: &Newton) -> Vec<ClassOrbit> {
    let mut out = Vec::with_capacity(cells.len());
    let mut starts: Vec<Start> = Vec::new();
    let mut chain: Vec<Prev> = Vec::new();
    let mut hopf: Vec<(usize, Option<f64>)> = Vec::new();
    let mut budget = Budget::default();
    let mut fold: Option<Fold> = None;
    for (at, cell) in cells.iter().enumerate() {
        if !cell.unstable {
            out.push(ClassOrbit::missing(
                Status::NotComputed,
                "HSS stable".into(),
            ));
            continue;
        }
        let pe_h = match hopf_point(&mut hopf, gamma, branch, cell) {
            None => {
                out.push(ClassOrbit::missing(
                    Status::NoBranch,
                    format!("no {} Hopf point for Pe in [0, 40]", branch.name()),
                ));
                continue;
            }
            Some(h) if cell.pe < h => {
                out.push(ClassOrbit::missing(
                    Status::NoBranch,
                    format!("below the {} Hopf point Pe {h:.6}", branch.name()),
                ));
                continue;
            }
            Some(h) => h,
        };
        let model = match Model::new(params(gamma, cell.pe, cell.n)) {
            Ok(m) => m,
            Err(e) => {
                out.push(ClassOrbit::missing(Status::NoConvergence, e.to_string()));
                continue;
            }
        };
        let t0 = std::time::Instant::now();
        let cx = CellCtx {
            gamma,
            branch,
            cell,
            model: &model,
            chain: &chain,
            nw,
        };
        let got = solve_cell(&cx, cells, pe_h, &mut budget, &mut fold);
        if std::env::var_os("PORODROP_ATTRACTORS_DEBUG").is_some() {
            eprintln!(
                "attractors: γ {gamma:e} {} Pe {} N {}: {} ({:.1} s)",
                branch.name(),
                cell.pe,
                cell.n,
                match &got {
                    Outcome::Found(_, how) => how.to_string(),
                    Outcome::Beyond(f, e) => format!("{}; {e}", f.reason(branch)),
                    Outcome::Failed(e) => e.clone(),
                },
                t0.elapsed().as_secs_f64()
            );
        }
        match got {
            Outcome::Found(o, how) => {
                let mut entry = found(&model, &o, how, nw);
                let (mut o, mut how) = (o, how);
                // At a Fig. 3 regular cell the run moves on a stable cycle:
                // where the row's branch gave an unstable orbit, the simulated
                // approach looks for that attractor (another branch; it
                // coexists with the unstable one) and the chain follows it.
                if cell.regular
                    && branch == Branch::Antisymmetric
                    && how != "simulation"
                    && entry.status == Status::Unstable
                {
                    if let Ok(o2) = from_simulation(&cx) {
                        let e2 = found(&model, &o2, "simulation", nw);
                        if e2.status == Status::Stable {
                            entry = ClassOrbit {
                                reason: format!(
                                    "the row's branch ({how}) has an unstable orbit here (period {:.2} s); this stable one coexists with it",
                                    o.period_s
                                ),
                                ..e2
                            };
                            o = o2;
                            how = "simulation";
                        }
                    }
                }
                out.push(entry);
                let prev = Prev::of(cell, o);
                if matches!(how, "simulation" | "hopf_continuation") {
                    starts.push(Start {
                        at,
                        orbit: prev.clone(),
                        how,
                    });
                }
                extend_chain(&mut chain, prev);
            }
            Outcome::Beyond(f, others) => out.push(ClassOrbit {
                fold: Some((f.pe, f.from_pe)),
                ..ClassOrbit::missing(
                    Status::BeyondFold,
                    format!("{}; {others}", f.reason(branch)),
                )
            }),
            Outcome::Failed(reason) => {
                // Lever c: the computed conditioning of the nearest orbit.
                let why = match chain.last() {
                    Some(p) => p.conditioning(),
                    None => "no orbit of this class found before it along the row".into(),
                };
                out.push(ClassOrbit::missing(
                    Status::NoConvergence,
                    format!("{reason}; {why}"),
                ))
            }
        }
    }
    for start in starts {
        descend(gamma, branch, cells, start, &mut out, nw);
    }
    out
}
