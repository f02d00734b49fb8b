//! The `porodrop` command line: `simulate`, `stability`, `figure`, `figures`,
//! `bench`, `publish`.
//!
//! `simulate` and `stability` need no repository (scenes by path, defaults
//! built in); the other commands find it from the current directory (the
//! nearest `Cargo.toml` with `[workspace]` beside `figures/scenes/`) or from
//! `--root DIR`. Bad input, a usage error of clap included, gives one line
//! `porodrop: error: …` naming what is wrong and exit code 2; a run that blows up gives exit code 1 with the time and
//! cause; an orbit that does not exist where it was asked (`orbit`), exit code 3 with the computed reason. Nothing is written unless the run succeeded, and files are written
//! atomically.

use crate::figs::common::{fields_frame, provenance, timeseries_frame, FigError};
use crate::io::write_parquet_atomic;
use clap::{Parser, Subcommand};
use solver::diagnostics::{amplitude, max_abs, period};
use solver::record::simulate;
use solver::stability::{critical_pe, leading, modes, Symmetry};
use solver::{Model, Scene};
use std::path::PathBuf;
use std::process::ExitCode;

/// porodrop: the active poroelastic droplet of Kulawiak et al. (2018).
#[derive(Parser, Debug)]
#[command(name = "porodrop", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Run one simulation and write its time series as Parquet.
    Simulate(SimulateArgs),
    /// Linear stability of the homogeneous steady state.
    Stability(StabilityArgs),
    /// A periodic orbit by Newton shooting, with its Floquet multipliers.
    Orbit(crate::orbit_cmd::OrbitArgs),
    /// Continue an orbit branch in Pe from its Hopf point; writes Parquet.
    Continue(crate::orbit_cmd::ContinueArgs),
    /// One bifurcation curve in (γ, Pe) (Hopf, torus, period-doubling or
    /// fold points over a γ grid); writes Parquet.
    Curve(crate::curve_cmd::CurveArgs),
    /// Build one figure target (fig1, fig2, fig4, fig5, appendix_b, report).
    Figure {
        /// Target id.
        id: String,
        #[command(flatten)]
        opts: TargetOpts,
    },
    /// Build every figure target, then the report, and print one table.
    Figures {
        #[command(flatten)]
        opts: TargetOpts,
    },
    /// Work-precision benchmark of every time scheme (writes
    /// data/bench/{work_precision.parquet,summary.json} and
    /// data/paper/figures/work_precision.{png,svg}; with --quick,
    /// data/bench_quick/ and work_precision_quick.{png,svg}). It always runs
    /// (it measures time) and runs sequentially.
    Bench {
        /// Reduced set for CI (< 60 s).
        #[arg(long)]
        quick: bool,
        /// One directory for every output (default: as above).
        #[arg(long)]
        out: Option<PathBuf>,
        /// The repository (default: the nearest one at or above the current directory).
        #[arg(long, value_name = "DIR")]
        root: Option<PathBuf>,
    },
    /// Copy the generated figures (data/paper/figures/*.png) and render the
    /// report into the committed paper/ (needs every figure and the full bench).
    Publish {
        /// The repository (default: the nearest one at or above the current directory).
        #[arg(long, value_name = "DIR")]
        root: Option<PathBuf>,
    },
}

/// Flags shared by `figure` and `figures`.
#[derive(clap::Args, Debug)]
struct TargetOpts {
    /// Re-run every simulation even if it is in the cache.
    #[arg(long)]
    force: bool,
    /// Worker threads for the independent runs of a target (each run is
    /// sequential; the count changes no number) [default: the CPUs
    /// available to this process].
    #[arg(long, value_parser = clap::value_parser!(u16).range(1..=64))]
    jobs: Option<u16>,
    /// Print cache decisions and every file written.
    #[arg(short, long)]
    verbose: bool,
    /// fig3, attractors and curves: run one share `I/N` of the target's jobs
    /// (`0 <= I < N`; with `N` alone, `I` is read from `SLURM_ARRAY_TASK_ID`).
    /// fig3 writes a shard file (merged by `--merge N`); attractors and
    /// curves compute their share into the cache, and a plain run then
    /// writes the target from it.
    #[arg(long, value_name = "I/N")]
    shard: Option<String>,
    /// fig3 only: merge the `N` shard files into the full result.
    #[arg(long, value_name = "N")]
    merge: Option<usize>,
    /// The repository (default: the nearest one at or above the current directory).
    #[arg(long, value_name = "DIR")]
    root: Option<PathBuf>,
}

impl TargetOpts {
    fn ctx(&self) -> crate::figs::common::Ctx {
        let jobs = self
            .jobs
            .map(usize::from)
            .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get().min(64)));
        crate::figs::common::Ctx::new(self.force, jobs, self.verbose)
    }
}

#[derive(clap::Args, Debug)]
struct SimulateArgs {
    /// Scene TOML ([params], [initial], [run], [record]); flags override it.
    #[arg(long)]
    config: Option<PathBuf>,
    /// Péclet number.
    #[arg(long, allow_hyphen_values = true)]
    pe: Option<f64>,
    /// Substrate friction γ (kg/s).
    #[arg(long, allow_hyphen_values = true)]
    gamma: Option<f64>,
    /// Number of Chebyshev nodes.
    #[arg(long)]
    n: Option<usize>,
    /// End time (s).
    #[arg(long = "t-end", allow_hyphen_values = true)]
    t_end: Option<f64>,
    /// Scheme name.
    #[arg(long)]
    scheme: Option<String>,
    /// Time step (s).
    #[arg(long, allow_hyphen_values = true)]
    dt: Option<f64>,
    /// Output interval (s).
    #[arg(long, allow_hyphen_values = true)]
    sample: Option<f64>,
    /// Seed of the antisymmetric perturbation.
    #[arg(long)]
    seed: Option<u64>,
    /// Amplitude of the seeded antisymmetric perturbation.
    #[arg(long, allow_hyphen_values = true)]
    noise: Option<f64>,
    /// Output Parquet file of the time series.
    #[arg(long)]
    out: Option<PathBuf>,
    /// Also write the fields (long format) to `<out stem>_fields.parquet`.
    #[arg(long)]
    fields: bool,
    /// Print a JSON summary to stdout.
    #[arg(long)]
    json: bool,
}

#[derive(clap::Args, Debug)]
struct StabilityArgs {
    /// Substrate friction γ (kg/s).
    #[arg(long, allow_hyphen_values = true)]
    gamma: Option<f64>,
    /// Number of Chebyshev nodes.
    #[arg(long)]
    n: Option<usize>,
    /// Péclet number: report the leading eigenvalues there instead of the Pe_cr search.
    #[arg(long, allow_hyphen_values = true)]
    pe: Option<f64>,
    /// Print JSON.
    #[arg(long)]
    json: bool,
}

/// A clap usage error as one line: its first paragraph (the kind and the
/// offending argument), without clap's `error:` prefix, tips and usage.
fn usage_error_line(e: &clap::Error) -> String {
    use clap::error::ErrorKind;
    if matches!(
        e.kind(),
        ErrorKind::MissingSubcommand | ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand
    ) {
        return "missing command (simulate, stability, figure, figures, bench, publish; see porodrop --help)".into();
    }
    let text = e.render().to_string();
    let para: Vec<&str> = text
        .lines()
        .skip_while(|l| l.trim().is_empty())
        .take_while(|l| !l.trim().is_empty())
        .map(str::trim)
        .collect();
    let line = para.join(" ");
    let line = line.strip_prefix("error: ").unwrap_or(&line).to_string();
    if line.is_empty() {
        format!("{:?}", e.kind())
    } else {
        line
    }
}

/// Fix the repository root for a figure, bench or publish command.
fn with_root(explicit: Option<&std::path::Path>) -> Result<(), FigError> {
    crate::figs::common::set_root(crate::figs::common::locate_root(explicit)?);
    Ok(())
}

/// Entry point of the `porodrop` binary.
pub fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            use clap::error::ErrorKind;
            if matches!(e.kind(), ErrorKind::DisplayHelp | ErrorKind::DisplayVersion) {
                let _ = e.print();
                return ExitCode::SUCCESS;
            }
            eprintln!("porodrop: error: {}", usage_error_line(&e));
            return ExitCode::from(2);
        }
    };
    let result = match cli.command {
        Command::Simulate(a) => simulate_cmd(a),
        Command::Stability(a) => stability_cmd(a),
        Command::Orbit(a) => crate::orbit_cmd::orbit_cmd(a),
        Command::Continue(a) => crate::orbit_cmd::continue_cmd(a),
        Command::Curve(a) => crate::curve_cmd::curve_cmd(a),
        Command::Figure { id, opts }
            if opts.shard.is_some()
                && (id == crate::figs::attractors::ID || id == crate::figs::curves::target::ID) =>
        {
            if opts.merge.is_some() {
                Err(FigError::Other(format!(
                    "--merge applies to fig3 only; `{id}` is assembled from the cache by a plain run"
                )))
            } else {
                crate::figs::shard::Shard::parse(opts.shard.as_deref().unwrap_or_default())
                    .and_then(|s| {
                        with_root(opts.root.as_deref())?;
                        let ctx = crate::figs::common::Ctx {
                            shard: Some(s),
                            ..opts.ctx()
                        };
                        crate::targets::run_target(&id, &ctx)
                    })
            }
        }
        Command::Figure { id, opts } if opts.shard.is_some() || opts.merge.is_some() => {
            if id != crate::figs::fig3::ID {
                Err(FigError::Other(format!(
                    "--shard applies to fig3, attractors and curves, --merge to fig3 only, not `{id}`"
                )))
            } else {
                with_root(opts.root.as_deref()).and_then(|()| {
                    crate::figs::fig3::cli(&opts.ctx(), opts.shard.as_deref(), opts.merge).map(
                        |o| {
                            for p in &o.paths {
                                println!("wrote {}", p.display());
                            }
                        },
                    )
                })
            }
        }
        Command::Figure { id, opts } => with_root(opts.root.as_deref())
            .and_then(|()| crate::targets::run_target(&id, &opts.ctx())),
        Command::Figures { opts } => {
            with_root(opts.root.as_deref()).and_then(|()| crate::targets::run_all(&opts.ctx()))
        }
        Command::Bench { quick, out, root } => {
            with_root(root.as_deref()).and_then(|()| crate::bench::bench(quick, out))
        }
        Command::Publish { root } => with_root(root.as_deref()).and_then(|()| {
            crate::publish::publish().map(|paths| {
                for p in paths {
                    println!("wrote {}", p.display());
                }
            })
        }),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("porodrop: error: {e}");
            match e {
                FigError::Solver(solver::Error::BlowUp { .. }) => ExitCode::from(1),
                FigError::NotFound(_) => ExitCode::from(3),
                _ => ExitCode::from(2),
            }
        }
    }
}

fn build_scene(a: &SimulateArgs) -> Result<Scene, FigError> {
    let mut scene = match &a.config {
        Some(p) => {
            let text = std::fs::read_to_string(p)
                .map_err(|e| FigError::Other(format!("cannot read {}: {e}", p.display())))?;
            Scene::from_toml(&text).map_err(|e| FigError::Other(format!("{}: {e}", p.display())))?
        }
        None => Scene::from_toml("").map_err(FigError::Solver)?,
    };
    if let Some(v) = a.pe {
        scene.params.pe = v;
    }
    if let Some(v) = a.gamma {
        scene.params.gamma = v;
    }
    if let Some(v) = a.n {
        scene.params.n = v;
    }
    if let Some(v) = a.t_end {
        scene.run.t_end_s = v;
    }
    if let Some(v) = &a.scheme {
        scene.run.scheme = v.clone();
    }
    if let Some(v) = a.dt {
        scene.run.dt_s = v;
    }
    if let Some(v) = a.sample {
        scene.run.sample_s = v;
    }
    if let Some(v) = a.seed {
        scene.initial.seed = v;
    }
    if let Some(v) = a.noise {
        scene.initial.antisymmetric_amplitude = v;
    }
    if a.fields && scene.record.field_points == 0 {
        scene.record.field_points = 64;
        scene.record.field_sample_s = scene.run.sample_s;
    }
    scene.validate()?;
    Ok(scene)
}

fn simulate_cmd(a: SimulateArgs) -> Result<(), FigError> {
    let scene = build_scene(&a)?;
    if a.fields && a.out.is_none() {
        return Err(FigError::Other("--fields needs --out FILE.parquet".into()));
    }
    if let Some(out) = &a.out {
        if out.extension().and_then(|e| e.to_str()) != Some("parquet") {
            return Err(FigError::Other(format!(
                "--out {}: the output file must end in .parquet",
                out.display()
            )));
        }
    }
    let rec = simulate(&scene)?;
    if let Some(out) = &a.out {
        let meta = provenance(&scene, "simulate");
        write_parquet_atomic(out, &mut timeseries_frame(&rec)?, &meta)?;
        if a.fields {
            let stem = out.with_extension("");
            let fpath = PathBuf::from(format!("{}_fields.parquet", stem.display()));
            write_parquet_atomic(&fpath, &mut fields_frame(&rec)?, &meta)?;
        }
    }
    let t: Vec<f64> = rec.series.iter().map(|o| o.t_s).collect();
    let x: Vec<f64> = rec.series.iter().map(|o| o.position_um).collect();
    let v: Vec<f64> = rec
        .series
        .iter()
        .map(|o| o.boundary_velocity_um_s)
        .collect();
    let (t0, t1) = (t[0], *t.last().unwrap());
    let half = 0.5 * (t0 + t1);
    let q0 = rec.series[0].total_regulator_um;
    let drift = rec
        .series
        .iter()
        .map(|o| ((o.total_regulator_um - q0) / q0).abs())
        .fold(0.0, f64::max);
    let summary = serde_json::json!({
        "wall_s": rec.stats.wall_s,
        "steps": rec.stats.steps,
        "rhs_evals": rec.stats.rhs_evals,
        "dt_s": rec.stats.dt_s,
        "window_s": [half, t1],
        "position_amplitude_um": amplitude(&t, &x, half, t1),
        "position_period_s": period(&t, &x, half, t1),
        "max_speed_um_s": max_abs(&t, &v, half, t1),
        "regulator_drift_rel": drift,
    });
    if a.json {
        println!("{summary}");
    } else {
        println!(
            "simulated {t1} s with {} (dt {} s, N {}) in {:.3} s: {} steps",
            scene.run.scheme, rec.stats.dt_s, scene.params.n, rec.stats.wall_s, rec.stats.steps
        );
        println!(
            "{}",
            serde_json::to_string_pretty(&summary).unwrap_or_default()
        );
    }
    Ok(())
}

fn stability_cmd(a: StabilityArgs) -> Result<(), FigError> {
    let mut p = solver::Params::default();
    if let Some(g) = a.gamma {
        p.gamma = g;
    }
    if let Some(n) = a.n {
        p.n = n;
    }
    if let Some(pe) = a.pe {
        p.pe = pe;
    }
    p.validate()?;
    let out = if a.pe.is_some() {
        let model = Model::new(p.clone())?;
        let ms = modes(&model)?;
        serde_json::json!({
            "pe": p.pe, "gamma": p.gamma, "n": p.n,
            "leading_symmetric": leading(&ms, Symmetry::Symmetric),
            "leading_antisymmetric": leading(&ms, Symmetry::Antisymmetric),
            "modes": ms.iter().take(8).collect::<Vec<_>>(),
        })
    } else {
        let s = critical_pe(&p, Symmetry::Symmetric, 0.0, 40.0, 0.5, 1e-6)?;
        let an = critical_pe(&p, Symmetry::Antisymmetric, 0.0, 40.0, 0.5, 1e-6)?;
        let overall = match (s.pe_cr, an.pe_cr) {
            (Some(x), Some(y)) => Some(x.min(y)),
            (x, y) => x.or(y),
        };
        serde_json::json!({
            "gamma": p.gamma, "n": p.n,
            "pe_cr": overall,
            "pe_cr_symmetric": s.pe_cr,
            "pe_cr_antisymmetric": an.pe_cr,
            "onset_period_symmetric_s": s.onset_period_s,
            "onset_period_antisymmetric_s": an.onset_period_s,
        })
    };
    if a.json {
        println!("{out}");
    } else {
        println!("{}", serde_json::to_string_pretty(&out).unwrap_or_default());
    }
    Ok(())
}
