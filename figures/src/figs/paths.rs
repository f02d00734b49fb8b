//! Where things are: the repository (found at run time, never baked in at
//! compile time), the committed scenes, and every generated output. These
//! functions are the single place output paths are decided: everything the
//! README's commands write lies under the ignored data root; only
//! [`published_dir`] (`porodrop publish`) is committed.

use crate::error::FigError;
use solver::Scene;
use std::path::{Path, PathBuf};

/// The repository root fixed for this process by [`set_root`] (the
/// command line does so from `--root` or the current directory).
static ROOT: std::sync::OnceLock<PathBuf> = std::sync::OnceLock::new();

/// Whether `dir` is a porodrop repository: a `Cargo.toml` declaring
/// `[workspace]` beside `figures/scenes/`.
pub fn is_repository(dir: &Path) -> bool {
    dir.join("figures").join("scenes").is_dir()
        && std::fs::read_to_string(dir.join("Cargo.toml"))
            .map(|t| t.lines().any(|l| l.trim() == "[workspace]"))
            .unwrap_or(false)
}

/// The nearest porodrop repository at or above `start`.
pub fn find_root(start: &Path) -> Option<PathBuf> {
    start
        .ancestors()
        .find(|d| is_repository(d))
        .map(Path::to_path_buf)
}

/// The repository root for figure targets: `explicit` (`--root DIR`) if
/// given, else the nearest repository at or above the current directory.
/// The error is one line saying what was looked for and where.
pub fn locate_root(explicit: Option<&Path>) -> Result<PathBuf, FigError> {
    if let Some(dir) = explicit {
        return if is_repository(dir) {
            Ok(dir.to_path_buf())
        } else {
            Err(FigError::Other(format!(
                "--root {}: not a porodrop repository (no Cargo.toml with [workspace] beside figures/scenes/)",
                dir.display()
            )))
        };
    }
    let cwd = std::env::current_dir()
        .map_err(|e| FigError::Other(format!("cannot read the current directory: {e}")))?;
    find_root(&cwd).ok_or_else(|| {
        FigError::Other(format!(
            "no porodrop repository at or above {} (a Cargo.toml with [workspace] beside figures/scenes/); run inside the repository or pass --root DIR",
            cwd.display()
        ))
    })
}

/// Fix the repository root for the rest of the process (first call wins).
pub fn set_root(dir: PathBuf) {
    let _ = ROOT.set(dir);
}

/// The repository root: the one fixed by [`set_root`], else the nearest
/// repository at or above the current directory (what `cargo test` and
/// `cargo run` give), else the current directory. Nothing is baked in at
/// compile time, so an installed binary works on any checkout.
pub fn workspace_root() -> PathBuf {
    if let Some(r) = ROOT.get() {
        return r.clone();
    }
    let cwd = std::env::current_dir().unwrap_or_else(|_| PathBuf::from("."));
    find_root(&cwd).unwrap_or(cwd)
}

/// Path of a committed scene file, `figures/scenes/<name>.toml`.
pub fn scene_path(name: &str) -> PathBuf {
    workspace_root()
        .join("figures")
        .join("scenes")
        .join(format!("{name}.toml"))
}

/// Load and validate a committed scene.
pub fn load_scene(name: &str) -> Result<Scene, FigError> {
    let path = scene_path(name);
    let text = std::fs::read_to_string(&path)
        .map_err(|e| FigError::Other(format!("cannot read {}: {e}", path.display())))?;
    Scene::from_toml(&text).map_err(|e| FigError::Other(format!("{}: {e}", path.display())))
}

/// Environment variable that moves the data root (default `<workspace>/data`).
pub const DATA_DIR_ENV: &str = "PORODROP_DATA_DIR";

/// Environment variable that moves the figure folder (default `<data root>/paper/figures`).
pub const FIGURE_DIR_ENV: &str = "PORODROP_FIGURE_DIR";

/// Environment variable that moves the reproduction report (default `<data root>/paper/REPRODUCTION.md`).
pub const REPORT_ENV: &str = "PORODROP_REPORT";

fn env_path(var: &str) -> Option<PathBuf> {
    std::env::var_os(var)
        .filter(|v| !v.is_empty())
        .map(PathBuf::from)
}

/// The data root: `$PORODROP_DATA_DIR` if set, else `<workspace>/data`
/// (ignored by git except its README: everything the README's commands
/// generate lives under it).
pub fn data_root() -> PathBuf {
    env_path(DATA_DIR_ENV).unwrap_or_else(|| workspace_root().join("data"))
}

/// `<data root>/<figure>/`.
pub fn data_dir(figure: &str) -> PathBuf {
    data_root().join(figure)
}

/// Where the targets draw their PNG/SVG: `$PORODROP_FIGURE_DIR` if set, else
/// `<data root>/paper/figures/` (generated, not committed; `porodrop publish`
/// copies it to the committed `paper/figures/`).
pub fn figure_dir() -> PathBuf {
    env_path(FIGURE_DIR_ENV).unwrap_or_else(|| data_root().join("paper").join("figures"))
}

/// Where `figures` / `figure report` write the report: `$PORODROP_REPORT` if
/// set, else `<data root>/paper/REPRODUCTION.md` (its images are
/// `figures/<id>.png` beside it, as in the committed `paper/`).
pub fn report_path() -> PathBuf {
    env_path(REPORT_ENV).unwrap_or_else(|| data_root().join("paper").join("REPRODUCTION.md"))
}

/// The committed copy that only `porodrop publish` writes: `<workspace>/paper/`.
pub fn published_dir() -> PathBuf {
    workspace_root().join("paper")
}

/// Folder (under the data root) of the full bench, `bench`, or of the quick
/// bench, `bench_quick`: the two never overwrite each other.
pub fn bench_name(quick: bool) -> &'static str {
    if quick {
        "bench_quick"
    } else {
        "bench"
    }
}

/// File stem (in [`figure_dir`]) of the work-precision plot of the full or
/// the quick bench.
pub fn bench_plot_name(quick: bool) -> &'static str {
    if quick {
        "work_precision_quick"
    } else {
        "work_precision"
    }
}

/// The git commit of the repository (`$PORODROP_GIT_COMMIT` if set), or
/// `unknown` outside a porodrop repository or without git. Asked once per
/// process.
pub fn git_commit() -> String {
    static COMMIT: std::sync::OnceLock<String> = std::sync::OnceLock::new();
    if let Ok(c) = std::env::var("PORODROP_GIT_COMMIT") {
        return c;
    }
    COMMIT
        .get_or_init(|| {
            let root = ROOT
                .get()
                .cloned()
                .or_else(|| std::env::current_dir().ok().and_then(|c| find_root(&c)));
            root.and_then(|r| {
                std::process::Command::new("git")
                    .args(["rev-parse", "HEAD"])
                    .current_dir(r)
                    .output()
                    .ok()
            })
            .filter(|o| o.status.success())
            .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
            .unwrap_or_else(|| "unknown".to_string())
        })
        .clone()
}
