//! `porodrop curve`: one bifurcation curve in (γ, Pe). At each γ of a
//! logarithmic grid, the Hopf points of the homogeneous steady state
//! (`solver::stability::critical_pe`, both symmetry classes), or the points
//! of one orbit branch continued in Pe from its Hopf point
//! (`solver::orbit::continuation::continue_branch`) where a multiplier
//! leaves the unit circle (torus: a complex pair, period doubling: a real
//! negative multiplier) or the branch turns in Pe (fold). One Parquet row a
//! point (schema in `data/README.md`, `curves/curves.parquet`); a γ without
//! such a point in `[pe-min, pe-max]` has no row and a line on stderr with
//! the reason.

use crate::figs::common::FigError;
pub use crate::figs::curves::chain::curve_rows;
pub use crate::figs::curves::points::{
    crossing_kind, curve_frame, curve_options, gamma_grid, points_at, refine_rows, CurveKind,
    CurveRow, CurveSpec,
};
use crate::figs::curves::read::kind_of;
use solver::orbit::Branch;
use solver::Params;
use std::path::PathBuf;
use std::time::Instant;

/// Flags of `porodrop curve`.
#[derive(clap::Args, Debug, Clone)]
pub struct CurveArgs {
    /// What the curve is made of: hopf, torus, period_doubling or fold;
    /// `torus,period_doubling` locates both on one continuation a γ.
    #[arg(long)]
    pub kind: String,
    /// Whose bifurcation: hss (with hopf) or the symmetric or antisymmetric
    /// orbit (with torus, period_doubling, fold).
    #[arg(long)]
    pub orbit: String,
    /// Smallest positive friction γ of the grid (kg/s).
    #[arg(long = "gamma-min", allow_hyphen_values = true)]
    pub gamma_min: f64,
    /// Largest friction γ of the grid (kg/s).
    #[arg(long = "gamma-max", allow_hyphen_values = true)]
    pub gamma_max: f64,
    /// Grid points per decade of γ.
    #[arg(long = "per-decade", default_value_t = 4, allow_hyphen_values = true)]
    pub per_decade: i64,
    /// Also γ = 0.
    #[arg(long = "include-zero")]
    pub include_zero: bool,
    /// Lowest Pe of a point kept.
    #[arg(long = "pe-min", default_value_t = 4.0, allow_hyphen_values = true)]
    pub pe_min: f64,
    /// Highest Pe: the continuation stops beyond it.
    #[arg(long = "pe-max", default_value_t = 13.0, allow_hyphen_values = true)]
    pub pe_max: f64,
    /// Number of Chebyshev nodes.
    #[arg(long, default_value_t = 32)]
    pub n: usize,
    /// Target time step of the period map (s).
    #[arg(long, default_value_t = 0.05, allow_hyphen_values = true)]
    pub dt: f64,
    /// Recompute every point at (N + 16, dt / 2); `pe_error` becomes the
    /// difference of the two.
    #[arg(long)]
    pub refine: bool,
    /// Continue each whole branch down in Pe from the orbit a simulation
    /// from the HSS reaches at this Pe (an attractor no branch from a Hopf
    /// point reaches), to its first crossing of the unit circle, instead of
    /// up from its Hopf point.
    #[arg(long = "from-pe", allow_hyphen_values = true)]
    pub from_pe: Option<f64>,
    /// With `--kind fold`: only the first fold along the branch from its
    /// Hopf point (the continuation stops there).
    #[arg(long = "first-fold")]
    pub first_fold: bool,
    /// Worker threads over γ [default: the CPUs available to this process].
    #[arg(long, allow_hyphen_values = true)]
    pub jobs: Option<i64>,
    /// Output Parquet file (one row a point).
    #[arg(long)]
    pub out: PathBuf,
}

fn bad(msg: String) -> FigError {
    FigError::Other(msg)
}

/// Check every flag of `porodrop curve` (one error naming the first bad one;
/// the command line gives exit code 2 and writes nothing).
pub fn validate(a: &CurveArgs) -> Result<CurveSpec, FigError> {
    let mut kinds = Vec::new();
    for k in a.kind.split(',').map(str::trim) {
        let kind = kind_of(k).ok_or_else(|| {
            bad(format!(
                "--kind {k}: unknown (known: hopf, torus, period_doubling, fold)"
            ))
        })?;
        if !kinds.contains(&kind) {
            kinds.push(kind);
        }
    }
    let branch = match a.orbit.as_str() {
        "hss" => None,
        "symmetric" => Some(Branch::Symmetric),
        "antisymmetric" => Some(Branch::Antisymmetric),
        o => {
            return Err(bad(format!(
                "--orbit {o}: unknown (known: hss, symmetric, antisymmetric)"
            )))
        }
    };
    let alone = |k: CurveKind| kinds.contains(&k) && kinds.len() > 1;
    if alone(CurveKind::Hopf) || alone(CurveKind::Fold) {
        return Err(bad(format!(
            "--kind {}: hopf and fold each make a curve alone (only torus,period_doubling combine)",
            a.kind
        )));
    }
    match (kinds[0], branch) {
        (CurveKind::Hopf, Some(b)) => {
            return Err(bad(format!(
                "--kind hopf --orbit {}: a Hopf point is a bifurcation of the HSS (--orbit hss)",
                b.name()
            )))
        }
        (k, None) if k != CurveKind::Hopf => {
            return Err(bad(format!(
                "--kind {} --orbit hss: a {} is a bifurcation of an orbit (--orbit symmetric or antisymmetric)",
                a.kind,
                k.name()
            )))
        }
        _ => {}
    }
    let (lo, hi) = (a.gamma_min, a.gamma_max);
    if !(lo.is_finite() && hi.is_finite() && lo > 0.0) {
        return Err(bad(format!(
            "--gamma-min {lo} --gamma-max {hi}: need finite values with gamma-min > 0 (γ = 0 by --include-zero)"
        )));
    }
    if lo > hi {
        return Err(bad(format!(
            "--gamma-min {lo} > --gamma-max {hi}: need gamma-min <= gamma-max"
        )));
    }
    if a.per_decade < 1 {
        return Err(bad(format!(
            "--per-decade {}: must be a positive integer",
            a.per_decade
        )));
    }
    if !(a.pe_min.is_finite() && a.pe_max.is_finite() && a.pe_min >= 0.0 && a.pe_min < a.pe_max) {
        return Err(bad(format!(
            "--pe-min {} --pe-max {}: need finite values with 0 <= pe-min < pe-max",
            a.pe_min, a.pe_max
        )));
    }
    if let Some(pe0) = a.from_pe {
        if branch.is_none() || !(pe0.is_finite() && pe0 > a.pe_min && pe0 <= a.pe_max) {
            return Err(bad(format!(
                "--from-pe {pe0}: needs an orbit branch and a Pe in (pe-min, pe-max] = ({}, {}]",
                a.pe_min, a.pe_max
            )));
        }
    }
    if !(a.dt.is_finite() && a.dt > 0.0) {
        return Err(bad(format!("--dt {}: must be positive and finite", a.dt)));
    }
    let jobs = match a.jobs {
        None => std::thread::available_parallelism().map_or(1, |n| n.get().min(64)),
        Some(j) if (1..=64).contains(&j) => j as usize,
        Some(j) => return Err(bad(format!("--jobs {j}: must be between 1 and 64"))),
    };
    if a.out.extension().and_then(|e| e.to_str()) != Some("parquet") {
        return Err(bad(format!(
            "--out {}: the output file must end in .parquet",
            a.out.display()
        )));
    }
    Params {
        gamma: hi,
        n: a.n,
        ..Params::default()
    }
    .validate()?;
    let mut gammas = gamma_grid(lo, hi, a.per_decade as usize);
    if a.include_zero {
        gammas.insert(0, 0.0);
    }
    Ok(CurveSpec {
        kinds,
        branch,
        from_pe: a.from_pe,
        gammas,
        pe_min: a.pe_min,
        pe_max: a.pe_max,
        n: a.n,
        dt_s: a.dt,
        refine: a.refine,
        first_fold: a.first_fold,
        jobs,
        out: a.out.clone(),
    })
}

/// `porodrop curve`.
pub fn curve_cmd(a: CurveArgs) -> Result<(), FigError> {
    let spec = validate(&a)?;
    let t0 = Instant::now();
    let traced = curve_rows(&spec, usize::MAX)?;
    let (rows, notes) = (traced.rows, traced.notes);
    let wall = t0.elapsed().as_secs_f64();
    for n in &notes {
        eprintln!("porodrop curve: {n}");
    }
    let meta = vec![
        ("porodrop.figure".to_string(), "curve".to_string()),
        ("porodrop.version".into(), env!("CARGO_PKG_VERSION").into()),
        (
            "porodrop.git_commit".into(),
            crate::figs::common::git_commit(),
        ),
        ("porodrop.kind".into(), spec.name()),
        (
            "porodrop.orbit".into(),
            spec.branch.map_or("hss", |b| b.name()).to_string(),
        ),
        ("porodrop.n".into(), spec.n.to_string()),
        ("porodrop.dt_s".into(), spec.dt_s.to_string()),
        ("porodrop.refine".into(), spec.refine.to_string()),
    ];
    let mut df = curve_frame(&rows)?;
    crate::io::write_parquet_atomic(&spec.out, &mut df, &meta)?;
    println!(
        "{}",
        serde_json::json!({
            "kind": spec.name(), "orbit": spec.branch.map_or("hss", |b| b.name()),
            "gammas": spec.gammas.len(), "points": rows.len(), "notes": notes.len(),
            "wall_s": wall, "out": spec.out.display().to_string(),
            "rows": rows.iter().map(|r| serde_json::json!({
                "kind": r.kind, "gamma_kg_s": r.gamma_kg_s, "pe": r.pe, "orbit": r.orbit,
                "class": r.class, "period_s": r.period_s,
                "multiplier_modulus": r.multiplier_modulus,
                "multiplier_argument_rad": r.multiplier_argument_rad,
                "pe_error": r.pe_error,
            })).collect::<Vec<_>>(),
        })
    );
    Ok(())
}
