//! The points of one bifurcation curve in (γ, Pe): at each γ of a
//! logarithmic grid, the Hopf points of the homogeneous steady state
//! (`solver::stability::critical_pe`, both symmetry classes), or the points
//! of one orbit branch continued in Pe from its Hopf point
//! (`solver::orbit::continuation::continue_branch`), or down in Pe from the
//! orbit a simulation reaches (`CurveSpec::from_pe`), where a multiplier
//! leaves the unit circle (torus: a complex pair, period doubling: a real
//! negative multiplier) or the branch turns in Pe (fold). Shared by
//! `porodrop curve` and the `curves` target; one row a point (schema in
//! `data/README.md`, `curves/curves.parquet`).

use crate::figs::common::FigError;
use solver::orbit::continuation::{
    continue_branch_watching, continue_from_watching, BranchRun, ContinuationOptions, Crossing,
    Fold, Known, Seed, Watch,
};
use solver::orbit::leading::LeadingOptions;
use solver::orbit::shooting::ShootingOptions;
use solver::orbit::{guess, solve_leading, Branch};
use solver::stability::{critical_pe, Symmetry};
use solver::Model;
use solver::Params;
use std::f64::consts::PI;
use std::path::PathBuf;

/// What a curve is made of.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CurveKind {
    /// Hopf points of the HSS.
    Hopf,
    /// A complex pair of multipliers crossing the unit circle.
    Torus,
    /// A real multiplier crossing -1.
    PeriodDoubling,
    /// The branch turning in Pe (a real multiplier at +1).
    Fold,
}

impl CurveKind {
    /// The name as in `--kind` and the `kind` column.
    pub fn name(self) -> &'static str {
        match self {
            CurveKind::Hopf => "hopf",
            CurveKind::Torus => "torus",
            CurveKind::PeriodDoubling => "period_doubling",
            CurveKind::Fold => "fold",
        }
    }
}

/// A validated `porodrop curve` request.
#[derive(Debug, Clone, PartialEq)]
pub struct CurveSpec {
    /// What the curve is made of: `[Hopf]`, `[Fold]`, or crossing kinds
    /// (`Torus`, `PeriodDoubling`), which one continuation of the branch
    /// locates together (each crossing classified by its multiplier).
    pub kinds: Vec<CurveKind>,
    /// The orbit branch (`None`: the HSS, for Hopf points).
    pub branch: Option<Branch>,
    /// Where a whole branch starts: `None`, at its Hopf point, continued up
    /// in Pe; `Some(pe)`, at the orbit of the class that a simulation from
    /// the HSS reaches at that Pe (an attractor, such as the fast moving
    /// orbit of Fig. 3's upper regular band, that no branch from a Hopf
    /// point reaches), continued down in Pe to its first crossing of the
    /// unit circle, where it stops being an attractor.
    pub from_pe: Option<f64>,
    /// The γ grid, ascending (kg/s).
    pub gammas: Vec<f64>,
    /// Lowest Pe of a point kept.
    pub pe_min: f64,
    /// Highest Pe of a point kept and of the continuation.
    pub pe_max: f64,
    /// Chebyshev nodes.
    pub n: usize,
    /// Target step of the period map (s).
    pub dt_s: f64,
    /// Error estimates by (N + 16, dt / 2).
    pub refine: bool,
    /// Folds: only the first along the branch from its Hopf point (where
    /// the branch first turns back in Pe); the continuation stops there.
    pub first_fold: bool,
    /// Worker threads.
    pub jobs: usize,
    /// Output file.
    pub out: PathBuf,
}

impl CurveSpec {
    /// Whether the curve holds points of kind `k`.
    pub fn takes(&self, k: CurveKind) -> bool {
        self.kinds.contains(&k)
    }

    /// Whether the curve is of folds (its continuation locates no
    /// crossings).
    pub fn folds(&self) -> bool {
        self.takes(CurveKind::Fold)
    }

    /// The kinds' names joined by `+` (`torus+period_doubling`).
    pub fn name(&self) -> String {
        let names: Vec<&str> = self.kinds.iter().map(|k| k.name()).collect();
        names.join("+")
    }
}

/// `K` points a decade from `lo` to `hi` (kg/s), both included, each
/// rounded to 13 significant digits (so that whole decades of `lo` are
/// exact: `1e-6 · 10²` is `1e-4`).
pub fn gamma_grid(lo: f64, hi: f64, per_decade: usize) -> Vec<f64> {
    let k = per_decade as f64;
    let steps = ((hi / lo).log10() * k + 1e-9).floor() as usize;
    let round = |g: f64| format!("{g:.12e}").parse::<f64>().unwrap_or(g);
    let mut g: Vec<f64> = (0..=steps)
        .map(|i| round(lo * 10f64.powf(i as f64 / k)))
        .collect();
    if g.last().is_some_and(|&l| l < hi * (1.0 - 1e-9)) {
        g.push(hi);
    }
    g
}

/// One point of a curve (the Parquet columns, plus the class of the
/// multiplier that decides it, for matching refined points).
#[derive(Debug, Clone, PartialEq)]
pub struct CurveRow {
    /// `hopf`, `torus`, `period_doubling` or `fold`.
    pub kind: &'static str,
    /// The orbit branch; for `hopf`, the branch born there.
    pub orbit: &'static str,
    /// Substrate friction γ (kg/s).
    pub gamma_kg_s: f64,
    /// Péclet number of the point.
    pub pe: f64,
    /// Period there (s; at a Hopf point `2π/ω`).
    pub period_s: f64,
    /// Modulus of the multiplier that decides the point (NaN for `hopf`).
    pub multiplier_modulus: f64,
    /// Its argument (rad; NaN for `hopf`).
    pub multiplier_argument_rad: f64,
    /// Error estimate of `pe` (module docs of `data/README.md`).
    pub pe_error: f64,
    /// Chebyshev nodes.
    pub n: u32,
    /// Target step of the period map (s).
    pub dt_s: f64,
    /// Symmetry class of the deciding multiplier (`hopf`: of the mode).
    pub class: Symmetry,
    /// For a fold: whether Pe is a local maximum along the branch there
    /// (`Fold::maximum`); `None` for the other kinds.
    pub maximum: Option<bool>,
    /// The orbit and the branch's tangent there, from which the point is
    /// tracked to the next γ (`None` for `hopf`).
    pub seed: Option<Seed>,
}

impl CurveRow {
    /// The `fold` row of `f` on `branch` at friction `gamma` (kg/s), `n`
    /// nodes and step `dt_s` (s).
    pub fn of_fold(branch: Branch, gamma: f64, n: usize, dt_s: f64, f: &Fold) -> CurveRow {
        CurveRow {
            kind: CurveKind::Fold.name(),
            orbit: branch.name(),
            gamma_kg_s: gamma,
            pe: f.pe,
            period_s: f.period_s,
            multiplier_modulus: f.multiplier_modulus,
            multiplier_argument_rad: f.multiplier_argument_rad,
            pe_error: f.pe_error,
            n: n as u32,
            dt_s,
            class: branch.class(),
            maximum: Some(f.maximum),
            seed: f.seed.clone(),
        }
    }

    /// The row of kind `kind` of crossing `c` on `branch` at friction
    /// `gamma` (kg/s), `n` nodes and step `dt_s` (s).
    pub fn of_crossing(
        kind: CurveKind,
        branch: Branch,
        gamma: f64,
        n: usize,
        dt_s: f64,
        c: &Crossing,
    ) -> CurveRow {
        CurveRow {
            kind: kind.name(),
            orbit: branch.name(),
            gamma_kg_s: gamma,
            pe: c.pe,
            period_s: c.period_s,
            multiplier_modulus: c.modulus,
            multiplier_argument_rad: c.argument_rad,
            pe_error: c.pe_error,
            n: n as u32,
            dt_s,
            class: c.class,
            maximum: None,
            seed: c.seed.clone(),
        }
    }
}

/// Tolerance of the Hopf points' bracket in Pe.
const HOPF_TOL: f64 = 1e-9;

/// The continuation settings of a curve at step `dt_s` (s).
pub fn curve_options(dt_s: f64) -> ContinuationOptions {
    ContinuationOptions {
        shooting: ShootingOptions {
            dt_s,
            ..ShootingOptions::default()
        },
        ds0: 0.02,
        ds_max: 6.0,
        ds_min: 1e-3,
        max_points: 300,
        growth: 1.5,
    }
}

/// The kind of a located crossing from its multiplier: a real negative
/// multiplier (argument exactly π) is a period doubling, a real positive one
/// none of the three, a complex pair a torus.
pub fn crossing_kind(c: &Crossing) -> Option<CurveKind> {
    if c.argument_rad.abs() == PI {
        Some(CurveKind::PeriodDoubling)
    } else if c.argument_rad == 0.0 {
        None
    } else {
        Some(CurveKind::Torus)
    }
}

/// The points of `spec`'s curve at friction `gamma` with `n` nodes and step
/// `dt_s`, or the reason there are none; with notes for stderr.
pub fn points_at(
    spec: &CurveSpec,
    gamma: f64,
    n: usize,
    dt_s: f64,
) -> (Vec<CurveRow>, Vec<String>) {
    let p = Params {
        gamma,
        n,
        ..Params::default()
    };
    let range = format!("[{}, {}]", spec.pe_min, spec.pe_max);
    let in_range = |pe: f64| pe >= spec.pe_min && pe <= spec.pe_max;
    let row = |class, orbit, pe, period_s, (m, a): (f64, f64), pe_error| CurveRow {
        kind: CurveKind::Hopf.name(),
        orbit,
        gamma_kg_s: gamma,
        pe,
        period_s,
        multiplier_modulus: m,
        multiplier_argument_rad: a,
        pe_error,
        n: n as u32,
        dt_s,
        class,
        maximum: None,
        seed: None,
    };
    let (mut rows, mut notes) = (Vec::new(), Vec::new());
    let Some(branch) = spec.branch else {
        for b in [Branch::Symmetric, Branch::Antisymmetric] {
            match critical_pe(&p, b.class(), 0.0, spec.pe_max, 0.5, HOPF_TOL) {
                Ok(c) => match (c.pe_cr, c.onset_period_s) {
                    (Some(pe), Some(t)) if in_range(pe) => rows.push(row(
                        b.class(),
                        b.name(),
                        pe,
                        t,
                        (f64::NAN, f64::NAN),
                        0.5 * HOPF_TOL,
                    )),
                    (Some(pe), _) => notes.push(format!(
                        "γ = {gamma:e} kg/s, N {n}: no {} Hopf point for Pe in {range} (the first at Pe = {pe:.6})",
                        b.name()
                    )),
                    _ => notes.push(format!(
                        "γ = {gamma:e} kg/s, N {n}: no {} Hopf point for Pe in {range} (the class is stable up to Pe {})",
                        b.name(),
                        spec.pe_max
                    )),
                },
                Err(e) => notes.push(format!(
                    "γ = {gamma:e} kg/s, N {n}: no {} Hopf point for Pe in {range}: {e}",
                    b.name()
                )),
            }
        }
        return (rows, notes);
    };
    // Only what the curve needs: a fold curve locates no crossings, a
    // crossing curve no folds.
    let folds = spec.folds();
    let watch = Watch {
        classes: [!folds; 2],
        folds,
        stop_at_fold: folds && spec.first_fold,
        stop_at_crossing: spec.from_pe.is_some(),
    };
    let opts = curve_options(dt_s);
    let run = match spec.from_pe {
        None => continue_branch_watching(&p, branch, 0.0, spec.pe_max, &opts, watch),
        Some(pe0) => continue_down(&p, branch, pe0, spec.pe_min, &opts, watch),
    };
    let run = match run {
        Ok(r) => r,
        Err(e) => {
            notes.push(format!(
                "γ = {gamma:e} kg/s, N {n}: no {} point on the {} branch for Pe in {range}: {e}",
                spec.name(),
                branch.name()
            ));
            return (rows, notes);
        }
    };
    if !folds {
        for u in &run.unlocated {
            notes.push(format!("γ = {gamma:e} kg/s, N {n}: {u}"));
        }
    }
    if folds {
        for f in run.folds.iter().filter(|f| in_range(f.pe)) {
            rows.push(CurveRow::of_fold(branch, gamma, n, dt_s, f));
        }
    } else {
        for c in run.crossings.iter().filter(|c| in_range(c.pe)) {
            let k = crossing_kind(c);
            if c.kind == "period_doubling" && k != Some(CurveKind::PeriodDoubling) {
                notes.push(format!(
                    "γ = {gamma:e} kg/s, N {n}: the crossing at Pe = {:.6} has a complex multiplier near -1 (argument {:.6} rad): a torus, not a period doubling",
                    c.pe, c.argument_rad
                ));
            }
            if let Some(k) = k.filter(|&k| spec.takes(k)) {
                rows.push(CurveRow::of_crossing(k, branch, gamma, n, dt_s, c));
            }
        }
    }
    if rows.is_empty() {
        let seen: Vec<String> = run
            .crossings
            .iter()
            .map(|c| format!("{} at Pe {:.4}", c.kind, c.pe))
            .chain(run.folds.iter().map(|f| format!("fold at Pe {:.4}", f.pe)))
            .collect();
        notes.push(format!(
            "γ = {gamma:e} kg/s, N {n}: no {} point on the {} branch for Pe in {range} ({}; continuation stopped: {}; events: {})",
            spec.name(),
            branch.name(),
            match spec.from_pe {
                None => format!("Hopf point Pe {:.4}", run.pe_hopf),
                Some(pe0) => format!("from the simulated orbit at Pe {pe0}"),
            },
            run.stop,
            if seen.is_empty() { "none".to_string() } else { seen.join(", ") }
        ));
    }
    (rows, notes)
}

/// Simulated time of the approach from the HSS to the orbit a branch is
/// continued down from (s; as `porodrop orbit`'s default `--t-max`).
pub const APPROACH_S: f64 = 20_000.0;

/// Pe step between the two orbits a branch is continued down from.
const DOWN_STEP_PE: f64 = 0.05;

/// The branch of `branch`'s class through the orbit a simulation from the
/// HSS reaches at `pe0` (at most [`APPROACH_S`]), continued down in Pe from
/// it and its neighbour `DOWN_STEP_PE` below (each shot by Newton–Picard), to
/// `pe_min`, watching `watch`.
fn continue_down(
    p: &Params,
    branch: Branch,
    pe0: f64,
    pe_min: f64,
    opts: &ContinuationOptions,
    watch: Watch,
) -> solver::Result<BranchRun> {
    let at = |pe: f64| Model::new(Params { pe, ..p.clone() });
    let model = at(pe0)?;
    let g = guess::from_simulation(&model, branch, opts.shooting.dt_s, APPROACH_S)?;
    // Newton–Picard: the two start orbits need no full tangent (the
    // continuation forms its own Jacobian at its first step).
    let lopts = LeadingOptions::default();
    let a = solve_leading(
        &model,
        branch,
        &g.x,
        g.period_s,
        &opts.shooting,
        &lopts,
        None,
    )?;
    let pe_b = pe0 - DOWN_STEP_PE;
    let b = solve_leading(
        &at(pe_b)?,
        branch,
        &a.x0,
        a.period_s,
        &opts.shooting,
        &lopts,
        None,
    )?;
    continue_from_watching(
        p,
        branch,
        Known {
            pe: pe0,
            x0: &a.x0,
            period_s: a.period_s,
        },
        Known {
            pe: pe_b,
            x0: &b.x0,
            period_s: b.period_s,
        },
        pe_min,
        pe0,
        opts,
        watch,
    )
}

/// The refined resolution of a curve at `n` nodes and step `dt_s`:
/// `(N + 16, dt / 2)`.
pub fn refined(n: usize, dt_s: f64) -> (usize, f64) {
    (n + 16, 0.5 * dt_s)
}

/// The refined error estimate: each coarse row's `pe_error` becomes
/// `|pe(N, dt) - pe(N + 16, dt / 2)|` with the refined row of the same
/// γ, kind, branch, class (and fold orientation) nearest in Pe (used for
/// Hopf points, one per class and γ); a row without one has no error
/// estimate (NaN), with a note.
pub fn refine_rows(coarse: &mut [CurveRow], fine: &[CurveRow], notes: &mut Vec<String>) {
    for r in coarse.iter_mut() {
        let twin = fine
            .iter()
            .filter(|f| {
                f.gamma_kg_s == r.gamma_kg_s
                    && f.kind == r.kind
                    && f.orbit == r.orbit
                    && f.class == r.class
                    && f.maximum == r.maximum
            })
            .min_by(|a, b| (a.pe - r.pe).abs().total_cmp(&(b.pe - r.pe).abs()));
        match twin {
            Some(f) => r.pe_error = (r.pe - f.pe).abs(),
            None => {
                let (n2, dt2) = refined(r.n as usize, r.dt_s);
                notes.push(format!(
                    "γ = {:e} kg/s: the {} point at Pe {:.6} has no counterpart at N {}, dt {}: its error is unknown (NaN)",
                    r.gamma_kg_s,
                    r.kind,
                    r.pe,
                    n2,
                    dt2
                ));
                r.pe_error = f64::NAN;
            }
        }
    }
}

/// The rows as the `curves/curves.parquet` frame (data/README.md).
pub fn curve_frame(rows: &[CurveRow]) -> Result<polars::prelude::DataFrame, FigError> {
    use polars::prelude::{Column, DataFrame};
    let f = |name: &str, g: &dyn Fn(&CurveRow) -> f64| {
        Column::new(name.into(), rows.iter().map(g).collect::<Vec<f64>>())
    };
    let s = |name: &str, g: &dyn Fn(&CurveRow) -> &'static str| {
        Column::new(name.into(), rows.iter().map(g).collect::<Vec<&str>>())
    };
    Ok(DataFrame::new_infer_height(vec![
        s("kind", &|r| r.kind),
        s("orbit", &|r| r.orbit),
        f("gamma_kg_s", &|r| r.gamma_kg_s),
        f("pe", &|r| r.pe),
        f("period_s", &|r| r.period_s),
        f("multiplier_modulus", &|r| r.multiplier_modulus),
        f("multiplier_argument_rad", &|r| r.multiplier_argument_rad),
        f("pe_error", &|r| r.pe_error),
        Column::new("n".into(), rows.iter().map(|r| r.n).collect::<Vec<u32>>()),
        f("dt_s", &|r| r.dt_s),
        s("class", &|r| match r.class {
            Symmetry::Symmetric => "symmetric",
            Symmetry::Antisymmetric => "antisymmetric",
        }),
        Column::new(
            "fold_maximum".into(),
            rows.iter()
                .map(|r| r.maximum)
                .collect::<Vec<Option<bool>>>(),
        ),
    ])?)
}
