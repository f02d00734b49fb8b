//! `porodrop orbit` and `porodrop continue`: periodic orbits, their Floquet
//! multipliers and branches in Pe (solver::orbit).

use crate::figs::branch_rows::{branch_frame, branch_rows};
use crate::figs::common::FigError;
use serde_json::json;
use solver::orbit::continuation::{continue_branch, ContinuationOptions};
use solver::orbit::floquet::Multiplier;
use solver::orbit::leading::LeadingOptions;
use solver::orbit::shooting::ShootingOptions;
use solver::orbit::{guess, solve_leading, Branch, Orbit};
use solver::stability::Symmetry;
use solver::{Model, Params};
use std::time::Instant;

/// Flags of `porodrop orbit`.
#[derive(clap::Args, Debug)]
pub struct OrbitArgs {
    /// Péclet number.
    #[arg(long, allow_hyphen_values = true)]
    pub pe: f64,
    /// Substrate friction γ (kg/s).
    #[arg(long, allow_hyphen_values = true)]
    pub gamma: f64,
    /// Branch: symmetric or antisymmetric.
    #[arg(long, default_value = "symmetric")]
    pub branch: String,
    /// Number of Chebyshev nodes [default: Fig. 3's resolution band at this
    /// Pe: 48 up to Pe 10, 64 above].
    #[arg(long)]
    pub n: Option<usize>,
    /// Target time step of the period map (s).
    #[arg(long, default_value_t = 0.05, allow_hyphen_values = true)]
    pub dt: f64,
    /// Longest simulation for the starting guess (s); where it finds no
    /// orbit, the branch is continued from its Hopf point instead
    /// (`figures::orbit_reach`).
    #[arg(long = "t-max", default_value_t = 20000.0, allow_hyphen_values = true)]
    pub t_max: f64,
    /// Only the leading multiplier per class, by Newton–Picard and subspace
    /// iteration (`solver::orbit::solve_leading`), not the full spectrum.
    #[arg(long)]
    pub leading: bool,
    /// Print JSON.
    #[arg(long)]
    pub json: bool,
}

fn check_positive(name: &str, v: f64) -> Result<(), FigError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(FigError::Other(format!(
            "--{name} {v}: must be positive and finite"
        )))
    }
}

/// The multipliers as JSON rows.
pub fn multipliers_json(ms: &[Multiplier]) -> serde_json::Value {
    json!(ms
        .iter()
        .map(|m| json!({
            "re": m.re, "im": m.im, "modulus": m.modulus, "argument_rad": m.argument_rad,
            "exponent_1_s": m.exponent_1_s, "class": m.class, "purity": m.purity,
            "trivial": m.trivial,
        }))
        .collect::<Vec<_>>())
}

/// The verdict on an orbit's stability, naming the unstable classes.
pub fn verdict(o: &Orbit) -> String {
    if o.floquet.stable() {
        return "stable".into();
    }
    let mut classes = Vec::new();
    for (c, name) in [
        (Symmetry::Symmetric, "symmetric"),
        (Symmetry::Antisymmetric, "antisymmetric"),
    ] {
        if o.floquet.leading(c).is_some_and(|m| m.modulus >= 1.0) {
            classes.push(name);
        }
    }
    format!("unstable against {} perturbations", classes.join(" and "))
}

/// A summary of an orbit as JSON.
pub fn orbit_json(o: &Orbit, p: &Params) -> serde_json::Value {
    let lead = |c| {
        o.floquet.leading(c).map(|m: &Multiplier| {
            json!({"modulus": m.modulus, "argument_rad": m.argument_rad, "exponent_1_s": m.exponent_1_s})
        })
    };
    json!({
        "pe": p.pe, "gamma": p.gamma, "n": p.n,
        "branch": o.branch,
        "period_s": o.period_s,
        "steps": o.steps, "dt_s": o.dt_s, "scheme": o.scheme,
        "position_amplitude_um": o.position_amplitude_um,
        "c_amplitude": o.c_amplitude,
        "drift_per_period_um": o.drift_um,
        "newton_residual": o.residual,
        "newton_iterations": o.iterations,
        "tangent_maps": o.tangent_maps,
        "symmetry_defect": o.symmetry_defect,
        "trivial_multiplier_distance": o.floquet.trivial_distance,
        "class_coupling": o.floquet.class_coupling,
        "verdict": verdict(o),
        "leading_symmetric": lead(Symmetry::Symmetric),
        "leading_antisymmetric": lead(Symmetry::Antisymmetric),
        "multipliers": multipliers_json(&o.floquet.multipliers),
    })
}

/// `porodrop orbit`.
pub fn orbit_cmd(a: OrbitArgs) -> Result<(), FigError> {
    let branch = Branch::parse(&a.branch)?;
    check_positive("dt", a.dt)?;
    check_positive("t-max", a.t_max)?;
    if !(a.pe.is_finite() && a.gamma.is_finite()) {
        return Err(FigError::Other(format!(
            "--pe {} --gamma {}: must be finite",
            a.pe, a.gamma
        )));
    }
    let n = match a.n {
        Some(n) => n,
        None => crate::orbit_reach::band_n(a.pe)?,
    };
    let p = Params {
        pe: a.pe,
        gamma: a.gamma,
        n,
        ..Params::default()
    };
    p.validate()?;
    let model = Model::new(p.clone())?;
    let opts = ShootingOptions {
        dt_s: a.dt,
        ..ShootingOptions::default()
    };
    let t0 = Instant::now();
    if a.leading {
        // Newton–Picard from a simulated guess only.
        let g = guess::from_simulation(&model, branch, a.dt, a.t_max)?;
        let t_guess = t0.elapsed().as_secs_f64();
        let t1 = Instant::now();
        let lo = solve_leading(
            &model,
            branch,
            &g.x,
            g.period_s,
            &opts,
            &LeadingOptions::default(),
            None,
        )?;
        let t_shoot = t1.elapsed().as_secs_f64();
        let lead = |c| {
            lo.lead(c).map(|r| {
                json!({"modulus": r.multiplier.modulus, "argument_rad": r.multiplier.argument_rad,
                       "exponent_1_s": r.multiplier.exponent_1_s, "error": r.error})
            })
        };
        let out = json!({
            "pe": p.pe, "gamma": p.gamma, "n": p.n, "branch": branch,
            "period_s": lo.period_s, "steps": lo.steps, "dt_s": lo.dt_s,
            "newton_residual": lo.residual, "passes": lo.passes,
            "tangent_columns": lo.leading.columns, "converged": lo.leading.converged,
            "stable": lo.leading.stable(),
            "leading_symmetric": lead(Symmetry::Symmetric),
            "leading_antisymmetric": lead(Symmetry::Antisymmetric),
            "timing_s": {"guess": t_guess, "shooting_and_floquet": t_shoot, "guess_simulated_s": g.simulated_s},
        });
        println!(
            "{}",
            if a.json {
                out.to_string()
            } else {
                serde_json::to_string_pretty(&out).unwrap_or_default()
            }
        );
        return Ok(());
    }
    let r = crate::orbit_reach::reach(&model, branch, &opts, a.t_max)?;
    let o = r.orbit;
    let mut out = orbit_json(&o, &p);
    out["route"] = json!(r.route);
    out["timing_s"] =
        json!({"total": t0.elapsed().as_secs_f64(), "guess_simulated_s": r.simulated_s});
    if a.json {
        println!("{out}");
    } else {
        let mut brief = out.clone();
        brief["multipliers"] = multipliers_json(
            &o.floquet
                .multipliers
                .iter()
                .filter(|m| m.trivial.is_some() || m.modulus > 0.5)
                .cloned()
                .collect::<Vec<_>>(),
        );
        println!(
            "{}",
            serde_json::to_string_pretty(&brief).unwrap_or_default()
        );
    }
    Ok(())
}

/// Flags of `porodrop continue`.
#[derive(clap::Args, Debug)]
pub struct ContinueArgs {
    /// Substrate friction γ (kg/s).
    #[arg(long, allow_hyphen_values = true)]
    pub gamma: f64,
    /// Lowest Pe kept (the branch starts at its Hopf point).
    #[arg(long = "pe-from", allow_hyphen_values = true)]
    pub pe_from: f64,
    /// Highest Pe: the continuation stops beyond it.
    #[arg(long = "pe-to", allow_hyphen_values = true)]
    pub pe_to: f64,
    /// Branch: symmetric or antisymmetric.
    #[arg(long, default_value = "symmetric")]
    pub branch: String,
    /// Number of Chebyshev nodes.
    #[arg(long, default_value_t = 48)]
    pub n: usize,
    /// Target time step of the period map (s).
    #[arg(long, default_value_t = 0.05, allow_hyphen_values = true)]
    pub dt: f64,
    /// Output Parquet file (one row per branch point).
    #[arg(long)]
    pub out: std::path::PathBuf,
    /// Print JSON.
    #[arg(long)]
    pub json: bool,
}

/// `porodrop continue`.
pub fn continue_cmd(a: ContinueArgs) -> Result<(), FigError> {
    let branch = Branch::parse(&a.branch)?;
    check_positive("dt", a.dt)?;
    if !(a.pe_from.is_finite() && a.pe_to.is_finite() && a.pe_from < a.pe_to) {
        return Err(FigError::Other(format!(
            "--pe-from {} --pe-to {}: need finite values with pe-from < pe-to",
            a.pe_from, a.pe_to
        )));
    }
    if a.out.extension().and_then(|e| e.to_str()) != Some("parquet") {
        return Err(FigError::Other(format!(
            "--out {}: the output file must end in .parquet",
            a.out.display()
        )));
    }
    let p = Params {
        gamma: a.gamma,
        n: a.n,
        ..Params::default()
    };
    p.validate()?;
    let opts = ContinuationOptions {
        shooting: ShootingOptions {
            dt_s: a.dt,
            ..ShootingOptions::default()
        },
        ..ContinuationOptions::default()
    };
    let t0 = Instant::now();
    let mut run = continue_branch(&p, branch, 0.0, a.pe_to, &opts)?;
    let wall = t0.elapsed().as_secs_f64();
    run.points
        .retain(|pt| pt.pe >= a.pe_from && pt.pe <= a.pe_to);
    let meta = vec![
        ("porodrop.figure".to_string(), "continue".to_string()),
        ("porodrop.version".into(), env!("CARGO_PKG_VERSION").into()),
        (
            "porodrop.git_commit".into(),
            crate::figs::common::git_commit(),
        ),
        ("porodrop.n".into(), a.n.to_string()),
        ("porodrop.dt_s".into(), a.dt.to_string()),
        ("porodrop.branch".into(), branch.name().to_string()),
    ];
    let mut df = branch_frame(&branch_rows(a.gamma, &run))?;
    crate::io::write_parquet_atomic(&a.out, &mut df, &meta)?;
    let out = json!({
        "gamma": a.gamma, "branch": branch, "pe_hopf": run.pe_hopf,
        "hopf_period_s": run.hopf_period_s, "points": run.points.len(),
        "crossings": run.crossings, "stop": run.stop, "wall_s": wall,
        "out": a.out.display().to_string(),
    });
    if a.json {
        println!("{out}");
    } else {
        println!("{}", serde_json::to_string_pretty(&out).unwrap_or_default());
    }
    Ok(())
}
