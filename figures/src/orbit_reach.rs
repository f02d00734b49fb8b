//! The periodic orbit of one symmetry class at one point `(Pe, γ)`, for
//! `porodrop orbit`: wherever an orbit of the class exists on its branch,
//! not only where a simulation from the HSS settles on it.
//!
//! **Resolution.** Unless the caller sets `N`, it is Fig. 3's resolution
//! band at this Pe (`figures/scenes/fig3.toml`, [`band_n`]): N 48 up to
//! Pe 10 and N 64 above, where N 48 blows up on the steep regulator fronts.
//!
//! **Two routes**, the second only where the first fails:
//! 1. a simulated approach from the weakly perturbed HSS
//!    ([`guess::from_simulation`]) and Newton shooting from there
//!    ([`solve`]). It finds the orbit only where the orbit attracts from the
//!    HSS.
//! 2. The class's branch continued in Pe from its Hopf point
//!    ([`continue_branch_until`], with `porodrop curve`'s settings, stopping
//!    at the branch's first fold), and Newton shooting at Pe from the linear
//!    interpolation of the two branch points around it. It reaches orbits
//!    that do not attract from the HSS (bistable cells, unstable orbits), as
//!    far as the branch reaches from its Hopf point.
//!
//! Where neither route finds an orbit, [`FigError::NotFound`] (exit code 3)
//! says why in terms of what was computed: what the simulated approach gave,
//! the class's Hopf point, the Pe range the branch covers and why its
//! continuation stopped (its fold, where the branch turns back in Pe).

use crate::figs::common::FigError;
use crate::figs::curves::points::curve_options;
use crate::figs::fig3::Config as Fig3Config;
use solver::orbit::continuation::continue_branch_until;
use solver::orbit::shooting::ShootingOptions;
use solver::orbit::{guess, solve, Branch, Orbit};
use solver::stability::critical_pe;
use solver::Model;

/// An orbit found, and how.
#[derive(Debug, Clone)]
pub struct Reached {
    /// The orbit.
    pub orbit: Orbit,
    /// The route that found it (module doc), in words.
    pub route: String,
    /// Simulated time of the approach from the HSS (s; 0 when not run to
    /// a guess).
    pub simulated_s: f64,
}

/// Fig. 3's number of nodes at `pe` (its resolution band, from the
/// `figures/scenes/fig3.toml` built into the binary, so that `orbit` needs
/// no repository).
pub fn band_n(pe: f64) -> Result<usize, FigError> {
    let text = include_str!("../scenes/fig3.toml");
    Ok(Fig3Config::from_toml(text)?.band(pe).n)
}

/// The orbit of `branch` for `model` at its Pe (module doc), shooting with
/// `opts`, the simulated approach at most `t_max_s` (s).
pub fn reach(
    model: &Model,
    branch: Branch,
    opts: &ShootingOptions,
    t_max_s: f64,
) -> Result<Reached, FigError> {
    let p = &model.params;
    let simulated = match guess::from_simulation(model, branch, opts.dt_s, t_max_s) {
        Ok(g) => match solve(model, branch, &g.x, g.period_s, opts) {
            Ok(orbit) => {
                return Ok(Reached {
                    orbit,
                    route: "simulated approach from the HSS, then Newton shooting".into(),
                    simulated_s: g.simulated_s,
                })
            }
            Err(e) => format!(
                "the simulated approach from the HSS gave a guess ({:.1} s simulated), \
                 but Newton shooting from it failed: {e}",
                g.simulated_s
            ),
        },
        Err(e) => format!("the simulated approach from the HSS found none: {e}"),
    };
    let name = branch.name();
    let crit = critical_pe(p, branch.class(), 0.0, 40.0, 0.5, 1e-9)?;
    let Some(pe_h) = crit.pe_cr else {
        return Err(FigError::NotFound(format!(
            "no {name} orbit at Pe = {}, gamma = {}: {simulated}; and the HSS has no {name} \
             Hopf point for Pe in [0, 40], so there is no {name} branch to continue",
            p.pe, p.gamma
        )));
    };
    let pe_max = p.pe.max(pe_h) + 1e-9;
    let run = continue_branch_until(p, branch, 0.0, pe_max, &curve_options(opts.dt_s), true)
        .map_err(|e| {
            FigError::NotFound(format!(
                "no {name} orbit at Pe = {}, gamma = {}: {simulated}; and the {name} branch \
                 could not be continued from its Hopf point at Pe = {pe_h:.6}: {e}",
                p.pe, p.gamma
            ))
        })?;
    let mut shot_failures = Vec::new();
    for w in run.points.windows(2) {
        let (a, b) = (&w[0], &w[1]);
        if a.pe == b.pe || (a.pe - p.pe) * (b.pe - p.pe) > 0.0 {
            continue;
        }
        let f = (p.pe - a.pe) / (b.pe - a.pe);
        let x: Vec<f64> = a
            .orbit
            .x0
            .iter()
            .zip(&b.orbit.x0)
            .map(|(u, v)| u + f * (v - u))
            .collect();
        let t = a.orbit.period_s + f * (b.orbit.period_s - a.orbit.period_s);
        match solve(model, branch, &x, t, opts) {
            Ok(orbit) => {
                return Ok(Reached {
                    orbit,
                    route: format!(
                        "continued from the Hopf point at Pe = {pe_h:.6} ({} branch points), \
                         then Newton shooting at Pe = {} ({simulated})",
                        run.points.len(),
                        p.pe
                    ),
                    simulated_s: 0.0,
                })
            }
            Err(e) => shot_failures.push(format!(
                "shooting between the branch points at Pe {:.5} and {:.5} failed: {e}",
                a.pe, b.pe
            )),
        }
    }
    let (lo, hi) = run
        .points
        .iter()
        .fold((pe_h, pe_h), |(l, h), q| (l.min(q.pe), h.max(q.pe)));
    let folds: Vec<String> = run.folds.iter().map(|f| format!("{:.5}", f.pe)).collect();
    let fold_text = if folds.is_empty() {
        String::new()
    } else {
        format!(
            "; it turns back in Pe at a fold at Pe = {} (beyond it this branch has no orbit)",
            folds.join(", ")
        )
    };
    Err(FigError::NotFound(format!(
        "no {name} orbit at Pe = {}, gamma = {}: {simulated}; the {name} branch continued from \
         its Hopf point at Pe = {pe_h:.6} covers Pe {lo:.5} to {hi:.5} in {} points and stopped \
         ({}){fold_text}{}",
        p.pe,
        p.gamma,
        run.points.len(),
        run.stop,
        if shot_failures.is_empty() {
            String::new()
        } else {
            format!("; {}", shot_failures.join("; "))
        }
    )))
}
