//! The symmetric and the antisymmetric periodic orbit at every cell of one γ
//! row, by natural continuation in Pe.
//!
//! Per class the row's cells are visited in increasing Pe. A cell below the
//! class's Hopf point (`solver::stability::critical_pe` at the cell's `N`)
//! has no branch. The first cell above it is reached by pseudo-arclength
//! continuation from the Hopf point ([`continue_branch`], stopped as soon as
//! the branch passes the cell's Pe) and one Newton shooting at the cell's Pe
//! from the last point. Every later cell is shot from its Pe-neighbours'
//! orbits: the secant extrapolation of the last two converged orbits (state
//! and period; consecutive orbits share their phase through the phase
//! condition), and, if that fails, the last orbit itself. A cell whose Newton
//! fails keeps the chain's last orbit as the guess of the next cell; after
//! two failures in a row the chain stops (the branch is lost, e.g. at a fold
//! or where the orbit changes too much per grid step) and the remaining cells
//! are `no_convergence`. Where the resolution band changes (`N`), the last
//! orbit is interpolated to the new nodes (barycentric, exact for the
//! polynomial). The symmetric guess is symmetrised by [`solve`], and Newton
//! keeps it symmetric (up to round-off).
//!
//! Every orbit is of the discrete map at the cell's step (`ars443`, `n =
//! ceil(T/dt)` steps, even), so it is the orbit the Fig. 3 run at that
//! resolution would approach. Its stability is the dense Floquet spectrum
//! (`Orbit::floquet`, all `2N` multipliers of the monodromy Newton computes
//! anyway; the leading one per class is kept).

use serde::{Deserialize, Serialize};
use solver::orbit::continuation::{continue_branch, ContinuationOptions};
use solver::orbit::period_map::FlowMap;
use solver::orbit::shooting::ShootingOptions;
use solver::orbit::{solve, Branch, Orbit};
use solver::scheme::tableau::ars443;
use solver::stability::{critical_pe, Symmetry};
use solver::{Model, Params};

/// What was found for one class at one cell.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Status {
    /// The HSS is stable: not computed.
    NotComputed,
    /// Below the class's Hopf point (or no Hopf point in `[0, 40]`).
    NoBranch,
    /// Newton did not converge (or the chain had stopped before).
    NoConvergence,
    /// Found, some non-trivial `|μ| >= 1`.
    Unstable,
    /// Found, every non-trivial `|μ| < 1`.
    Stable,
}

impl Status {
    /// The label in the Parquet file.
    pub fn label(self) -> &'static str {
        match self {
            Status::NotComputed => "not_computed",
            Status::NoBranch => "no_branch",
            Status::NoConvergence => "no_convergence",
            Status::Unstable => "unstable",
            Status::Stable => "stable",
        }
    }
}

/// One class's orbit at one cell (numbers `None` unless found).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ClassOrbit {
    /// What was found.
    pub status: Status,
    /// Why not found (empty when found).
    pub reason: String,
    /// How the guess was made: `hopf_continuation`, `extrapolated`, `neighbour`.
    pub seed: String,
    /// Period (s).
    pub period_s: Option<f64>,
    /// Leading non-trivial `|μ|` of symmetric perturbations.
    pub mu_sym: Option<f64>,
    /// Leading non-trivial `|μ|` of antisymmetric perturbations.
    pub mu_anti: Option<f64>,
    /// `ln|μ_sym| / T` (1/s).
    pub exponent_sym_1_s: Option<f64>,
    /// `ln|μ_anti| / T` (1/s).
    pub exponent_anti_1_s: Option<f64>,
    /// Mean `|U(0, t)|` over one period (µm/s): total variation of `X(0, t)` over `T`.
    pub mean_speed_um_s: Option<f64>,
    /// Half peak-to-peak of `X(0, t)` (µm).
    pub position_amplitude_um: Option<f64>,
    /// Half peak-to-peak of `c(0, t)`.
    pub c_amplitude: Option<f64>,
    /// Newton residual `|Q_Wᵀ(Φ_T(x_0) - x_0)| / |y|`.
    pub residual: Option<f64>,
    /// Tangent-block period maps of the final Newton.
    pub tangent_maps: Option<usize>,
}

impl ClassOrbit {
    fn missing(status: Status, reason: String) -> Self {
        ClassOrbit {
            status,
            reason,
            seed: String::new(),
            period_s: None,
            mu_sym: None,
            mu_anti: None,
            exponent_sym_1_s: None,
            exponent_anti_1_s: None,
            mean_speed_um_s: None,
            position_amplitude_um: None,
            c_amplitude: None,
            residual: None,
            tangent_maps: None,
        }
    }

    /// Whether found and stable.
    pub fn stable(&self) -> bool {
        self.status == Status::Stable
    }
}

/// One cell of a row as the orbit search sees it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RowCell {
    /// Péclet number.
    pub pe: f64,
    /// Nodes.
    pub n: usize,
    /// Step of the cell's run (s).
    pub dt_s: f64,
    /// Whether the HSS is unstable (else nothing is computed).
    pub unstable: bool,
}

/// Newton settings of the orbit search (`[orbit]` of `figures/scenes/attractors.toml`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Newton {
    /// Converged when the relative residual is at most this.
    pub tol: f64,
    /// Most Newton iterations per shot.
    pub max_iterations: usize,
}

fn params(gamma: f64, pe: f64, n: usize) -> Params {
    Params {
        gamma,
        pe,
        n,
        ..Params::default()
    }
}

fn shooting(dt_s: f64, nw: &Newton) -> ShootingOptions {
    ShootingOptions {
        dt_s,
        tol: nw.tol,
        max_iterations: nw.max_iterations,
    }
}

/// The last converged orbits of a chain.
struct Prev {
    pe: f64,
    n: usize,
    x0: Vec<f64>,
    period_s: f64,
}

/// Mean `|∂t X(0, t)|` over one period: the total variation of `u(0, t_k)`
/// over the orbit's steps, divided by `T` (µm/s).
fn mean_speed(model: &Model, o: &Orbit) -> Result<f64, solver::Error> {
    let mut map = FlowMap::new(model, ars443())?;
    let mut x = o.x0.clone();
    let mut last = x[0];
    let mut tv = 0.0;
    map.advance(&mut x, o.dt_s, o.steps, None, |_, s| {
        tv += (s[0] - last).abs();
        last = s[0];
    })?;
    Ok(tv / o.period_s)
}

fn found(model: &Model, o: &Orbit, seed: &str) -> ClassOrbit {
    let lead = |c| o.floquet.leading(c);
    let (ms, ma) = (lead(Symmetry::Symmetric), lead(Symmetry::Antisymmetric));
    ClassOrbit {
        status: if o.floquet.stable() {
            Status::Stable
        } else {
            Status::Unstable
        },
        reason: String::new(),
        seed: seed.into(),
        period_s: Some(o.period_s),
        mu_sym: ms.map(|m| m.modulus),
        mu_anti: ma.map(|m| m.modulus),
        exponent_sym_1_s: ms.map(|m| m.exponent_1_s),
        exponent_anti_1_s: ma.map(|m| m.exponent_1_s),
        mean_speed_um_s: mean_speed(model, o).ok(),
        position_amplitude_um: Some(o.position_amplitude_um),
        c_amplitude: Some(o.c_amplitude),
        residual: Some(o.residual),
        tangent_maps: Some(o.tangent_maps),
    }
}

/// `x` on `from`'s nodes, interpolated to `to`'s nodes (`[u; c]` each).
fn regrid(from: &Model, to: &Model, x: &[f64]) -> Vec<f64> {
    let m = from.grid.interpolation_matrix(&to.grid.x_um);
    let nf = from.n();
    let mut out = m.apply(&x[..nf]);
    out.extend(m.apply(&x[nf..]));
    out
}

/// A Newton guess: state, period (s), how it was made.
type Guess = (Vec<f64>, f64, &'static str);

/// The orbit guesses for `cell` from the chain, best first.
fn guesses(
    gamma: f64,
    cell: &RowCell,
    model: &Model,
    prev: &[Prev],
) -> Result<Vec<Guess>, solver::Error> {
    let last = prev.last().expect("called with a chain");
    let mut out = Vec::new();
    if last.n != cell.n {
        let from = Model::new(params(gamma, last.pe, last.n))?;
        out.push((regrid(&from, model, &last.x0), last.period_s, "neighbour"));
        return Ok(out);
    }
    if let Some(p2) = prev.iter().rev().nth(1).filter(|p| p.n == cell.n) {
        let r = (cell.pe - last.pe) / (last.pe - p2.pe);
        let x: Vec<f64> = last
            .x0
            .iter()
            .zip(&p2.x0)
            .map(|(a, b)| a + r * (a - b))
            .collect();
        let t = last.period_s + r * (last.period_s - p2.period_s);
        out.push((x, t, "extrapolated"));
    }
    out.push((last.x0.clone(), last.period_s, "neighbour"));
    Ok(out)
}

/// The first orbit of a chain: continuation from the Hopf point past `pe`,
/// then a shot at `pe` from the last continuation point.
fn from_hopf(
    gamma: f64,
    branch: Branch,
    cell: &RowCell,
    model: &Model,
    nw: &Newton,
) -> Result<Orbit, solver::Error> {
    let opts = ContinuationOptions {
        shooting: shooting(cell.dt_s, nw),
        ds0: 0.02,
        ds_max: 1.0,
        ds_min: 1e-3,
        max_points: 60,
        growth: 2.0,
    };
    let run = continue_branch(&params(gamma, cell.pe, cell.n), branch, 0.0, cell.pe, &opts)?;
    let last = run
        .points
        .last()
        .filter(|p| p.pe >= cell.pe)
        .ok_or_else(|| {
            solver::Error::Invalid(format!(
                "continuation from the Hopf point did not reach Pe {}: {}",
                cell.pe, run.stop
            ))
        })?;
    solve(
        model,
        branch,
        &last.orbit.x0,
        last.orbit.period_s,
        &shooting(cell.dt_s, nw),
    )
}

/// The orbits of `branch` at every cell of one γ row (`cells` sorted by Pe).
pub fn row_class(gamma: f64, branch: Branch, cells: &[RowCell], nw: &Newton) -> Vec<ClassOrbit> {
    let mut out = Vec::with_capacity(cells.len());
    let mut chain: Vec<Prev> = Vec::new();
    let mut started = false;
    let mut fails = 0usize;
    let mut hopf: Vec<(usize, Option<f64>)> = Vec::new();
    for cell in cells {
        if !cell.unstable {
            out.push(ClassOrbit::missing(
                Status::NotComputed,
                "HSS stable".into(),
            ));
            continue;
        }
        let pe_h = match hopf.iter().find(|h| h.0 == cell.n) {
            Some(h) => h.1,
            None => {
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
                hopf.push((cell.n, h));
                h
            }
        };
        match pe_h {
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
            _ => {}
        }
        if started && (chain.is_empty() || fails >= 2) {
            out.push(ClassOrbit::missing(
                Status::NoConvergence,
                "continuation along the row stopped at a lower Pe".into(),
            ));
            continue;
        }
        let model = match Model::new(params(gamma, cell.pe, cell.n)) {
            Ok(m) => m,
            Err(e) => {
                out.push(ClassOrbit::missing(Status::NoConvergence, e.to_string()));
                continue;
            }
        };
        let result = if chain.is_empty() {
            started = true;
            from_hopf(gamma, branch, cell, &model, nw).map(|o| (o, "hopf_continuation"))
        } else {
            let mut last_err = solver::Error::Invalid("no guess".into());
            let mut got = None;
            match guesses(gamma, cell, &model, &chain) {
                Ok(gs) => {
                    for (x, t, how) in gs {
                        match solve(&model, branch, &x, t, &shooting(cell.dt_s, nw)) {
                            Ok(o) => {
                                got = Some((o, how));
                                break;
                            }
                            Err(e) => last_err = e,
                        }
                    }
                }
                Err(e) => last_err = e,
            }
            got.ok_or(last_err)
        };
        match result {
            Ok((o, how)) => {
                fails = 0;
                out.push(found(&model, &o, how));
                chain.push(Prev {
                    pe: cell.pe,
                    n: cell.n,
                    x0: o.x0,
                    period_s: o.period_s,
                });
                if chain.len() > 2 {
                    chain.remove(0);
                }
            }
            Err(e) => {
                fails += 1;
                out.push(ClassOrbit::missing(Status::NoConvergence, e.to_string()));
            }
        }
    }
    out
}
