//! `cargo xtask <target>`: thin task runner for porodrop.
//!
//! Every figure target shells out to the `porodrop` binary of the
//! `porodrop-figures` package in the (single, optimised) dev profile; this
//! crate deliberately depends on nothing heavy so it compiles in seconds.

use std::path::PathBuf;
use std::process::ExitCode;

use xshell::{cmd, Shell};

const USAGE: &str = "\
usage: cargo xtask <target> [flags]

targets:
  figures                 all figures            (porodrop figures [flags])
  fig1 fig2 fig3 fig4 fig5 appendix_b bifurcation transition sensitivity
                          one figure             (porodrop figure <name> [flags])
  attractors              Fig. 3 as attractors   (porodrop figure attractors [flags];
                          not part of `figures`: ~27 min CPU cold, cached)
  curves                  Fig. 3's boundaries as bifurcation curves (porodrop figure curves
                          [flags]; after fig3; not part of `figures`: costly cold, cached)
  bench                   benchmarks             (porodrop bench [--quick] [--out DIR])
  report                  the report             (porodrop figure report [flags])
  publish                 copy data/paper/ (figures, report) into the committed paper/
                                                 (porodrop publish; needs the full bench)
  check                   cargo fmt --check, clippy -D warnings, cargo test
  help                    this text

flags of the figure targets and report:
  --force                 recompute even if cached outputs are up to date
  --jobs N, --jobs=N      worker threads across independent runs (default: all CPUs)
  -v, --verbose           more output
flags of bench (it always runs, sequentially: it measures time):
  --quick                 reduced set (writes data/bench_quick/, not data/bench/)
  --out DIR, --out=DIR    one output directory
any target but check and help:
  -- ARGS...              pass ARGS to porodrop verbatim

Everything the targets write goes under the ignored data/ (figures and report
in data/paper/); only `publish` writes the committed paper/.

The single dev profile (opt-level 3) is used throughout; --release is never passed.";

const FIGURES: [&str; 11] = [
    "fig1",
    "fig2",
    "fig3",
    "fig4",
    "fig5",
    "appendix_b",
    "bifurcation",
    "curves",
    "transition",
    "attractors",
    "sensitivity",
];

/// What to run.
#[derive(Debug, PartialEq, Eq)]
enum Task {
    /// `porodrop <args...>`.
    Porodrop(Vec<String>),
    /// fmt + clippy + test.
    Check,
    /// Print usage.
    Help,
}

/// Parses `cargo xtask` arguments (everything after `xtask`). Errors are one
/// line, shown with the usage text and exit code 2.
fn parse(args: &[String]) -> Result<Task, String> {
    let Some((target, rest)) = args.split_first() else {
        return Err("missing target".into());
    };
    let mut base: Vec<String> = match target.as_str() {
        "help" | "-h" | "--help" => return Ok(Task::Help),
        "check" => {
            return match rest.first() {
                None => Ok(Task::Check),
                Some(f) => Err(format!("`check` takes no flags, got `{f}`")),
            }
        }
        "figures" => vec!["figures".into()],
        "bench" => vec!["bench".into()],
        "report" => vec!["figure".into(), "report".into()],
        "publish" => vec!["publish".into()],
        t if FIGURES.contains(&t) => vec!["figure".into(), t.into()],
        t => return Err(format!("unknown target `{t}`")),
    };
    // porodrop's figure targets take --force, --jobs N and -v only; bench
    // takes --quick and --out only; publish takes none.
    let bench = target == "bench";
    let mut it = rest.iter();
    while let Some(flag) = it.next() {
        let f = flag.as_str();
        if f == "--" {
            base.extend(it.by_ref().cloned());
            break;
        }
        let name = f.split('=').next().unwrap_or(f);
        let bench_flag = matches!(name, "--quick" | "--out");
        let target_flag = matches!(name, "--force" | "--jobs" | "-v" | "--verbose");
        let allowed = if target == "publish" {
            false
        } else if bench {
            bench_flag
        } else {
            target_flag
        };
        if !allowed && (bench_flag || target_flag) {
            let takes = match target.as_str() {
                "publish" => "publish takes no flags",
                "bench" => "bench takes --quick, --out DIR",
                _ => "figure targets take --force, --jobs N, -v",
            };
            return Err(format!(
                "flag `{f}` is not supported by target `{target}` ({takes})"
            ));
        }
        match f {
            "--force" | "--quick" | "-v" | "--verbose" => base.push(f.into()),
            "--jobs" | "--out" => {
                let Some(v) = it.next() else {
                    return Err(format!("flag `{f}` needs a value"));
                };
                base.push(f.into());
                base.push(v.clone());
            }
            _ if f.starts_with("--jobs=") || f.starts_with("--out=") => base.push(f.into()),
            _ => return Err(format!("unknown flag `{f}` for target `{target}`")),
        }
    }
    Ok(Task::Porodrop(base))
}

/// Workspace root: the parent of this crate's manifest directory, as cargo
/// sets it when it runs `cargo xtask` (so a binary built in another checkout
/// and reused from a copied `target/` still works on this one), else as it
/// was when this crate was compiled.
fn workspace_root() -> PathBuf {
    let here = std::env::var_os("CARGO_MANIFEST_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")));
    here.parent().map(PathBuf::from).unwrap_or(here)
}

fn run(task: Task) -> Result<(), xshell::Error> {
    let sh = Shell::new()?;
    sh.change_dir(workspace_root());
    match task {
        Task::Help => println!("{USAGE}"),
        Task::Porodrop(args) => {
            // Only the `porodrop` binary: no test or example is built for a
            // figure. Its dependencies resolve to the same features as in
            // `cargo test --workspace` (`tests/tests/one_build.rs`), so the
            // two share one build of polars.
            cmd!(sh, "cargo build --quiet -p porodrop-figures --bin porodrop").run()?;
            let target = std::env::var_os("CARGO_TARGET_DIR")
                .map(PathBuf::from)
                .unwrap_or_else(|| workspace_root().join("target"));
            let exe = target
                .join("debug")
                .join(format!("porodrop{}", std::env::consts::EXE_SUFFIX));
            cmd!(sh, "{exe} {args...}").run()?;
        }
        Task::Check => {
            cmd!(sh, "cargo fmt --all -- --check").run()?;
            cmd!(sh, "cargo clippy --workspace --all-targets -- -D warnings").run()?;
            cmd!(sh, "cargo test --workspace").run()?;
        }
    }
    Ok(())
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let task = match parse(&args) {
        Ok(t) => t,
        Err(e) => {
            eprintln!("xtask: error: {e}\n\n{USAGE}");
            return ExitCode::from(2);
        }
    };
    match run(task) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("xtask: {e}");
            ExitCode::FAILURE
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p(args: &[&str]) -> Result<Task, String> {
        parse(&args.iter().map(|s| s.to_string()).collect::<Vec<_>>())
    }

    fn v(args: &[&str]) -> Task {
        Task::Porodrop(args.iter().map(|s| s.to_string()).collect())
    }

    #[test]
    fn targets_map_to_porodrop_commands() {
        assert_eq!(p(&["figures", "--force"]), Ok(v(&["figures", "--force"])));
        assert_eq!(p(&["fig3"]), Ok(v(&["figure", "fig3"])));
        assert_eq!(
            p(&["appendix_b", "--jobs", "2", "-v"]),
            Ok(v(&["figure", "appendix_b", "--jobs", "2", "-v"]))
        );
        assert_eq!(
            p(&["bench", "--quick", "--out=x"]),
            Ok(v(&["bench", "--quick", "--out=x"]))
        );
        assert_eq!(p(&["bench", "--", "--raw"]), Ok(v(&["bench", "--raw"])));
        assert_eq!(p(&["report"]), Ok(v(&["figure", "report"])));
        assert_eq!(p(&["publish"]), Ok(v(&["publish"])));
        assert_eq!(p(&["check"]), Ok(Task::Check));
        assert_eq!(p(&["help"]), Ok(Task::Help));
    }

    #[test]
    fn bad_input_is_rejected() {
        assert!(p(&[]).is_err());
        assert!(p(&["fig9"]).is_err());
        assert!(p(&["fig1", "--release"]).is_err());
        assert!(p(&["fig1", "--jobs"]).is_err());
        assert!(p(&["check", "--force"]).is_err());
        assert!(p(&["fig2", "--quick"]).is_err());
        assert!(p(&["figures", "--out", "x"]).is_err());
        assert!(p(&["report", "--out=x"]).is_err());
        assert!(p(&["bench", "--force"]).is_err());
        assert!(p(&["bench", "--jobs", "2"]).is_err());
        assert!(p(&["bench", "-v"]).is_err());
        assert!(p(&["publish", "--force"]).is_err());
    }
}
