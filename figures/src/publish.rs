//! `porodrop publish` (`cargo xtask publish`): refresh the committed
//! `paper/` copy from what the figure targets and the full bench generated.
//!
//! Every command of the README writes under the ignored data root only
//! (`data/<figure>/`, `data/paper/figures/`, `data/paper/REPRODUCTION.md`,
//! `data/bench/`, `data/bench_quick/`), so running them leaves the git tree
//! as it was. This command is the one explicit step that rewrites committed
//! files: it copies every figure PNG of [`figure_dir`] (not the quick
//! bench's `*_quick.png`) to `paper/figures/` and renders the report to
//! `paper/REPRODUCTION.md`. It refuses (one line, nothing written) unless
//! every figure target's PNG and the *full* bench's summary exist, so the
//! committed report never carries quick-bench numbers. The PNGs of the
//! standalone targets (`attractors.png` of `cargo xtask attractors`, not
//! part of `cargo xtask figures`) are copied when they exist and never
//! required.

use crate::figs::common::{
    bench_name, bench_plot_name, data_root, figure_dir, published_dir, FigError,
};
use crate::figs::{report, FIGURES};
use crate::io::write_atomic;
use std::path::{Path, PathBuf};

fn read(path: &Path) -> Result<Vec<u8>, FigError> {
    std::fs::read(path).map_err(|e| FigError::Other(format!("cannot read {}: {e}", path.display())))
}

/// What `publish` would copy: `(source, destination)` pairs, every
/// precondition checked first.
pub fn plan(data: &Path, figs: &Path, paper: &Path) -> Result<Vec<(PathBuf, PathBuf)>, FigError> {
    let bench = data.join(bench_name(false)).join("summary.json");
    let quick = report::read_summary(data, &format!("{}/summary.json", bench_name(false)))?
        .and_then(|s| s.get("quick").and_then(|q| q.as_bool()));
    match quick {
        None => {
            return Err(FigError::Other(format!(
                "publish: no full bench at {} (run `cargo xtask bench` first)",
                bench.display()
            )))
        }
        Some(true) => {
            return Err(FigError::Other(format!(
                "publish: {} is a quick bench (run `cargo xtask bench` without --quick)",
                bench.display()
            )))
        }
        Some(false) => {}
    }
    let mut needed: Vec<String> = FIGURES.iter().map(|f| f.id.to_string()).collect();
    needed.push(bench_plot_name(false).to_string());
    for stem in &needed {
        let p = figs.join(format!("{stem}.png"));
        if !p.is_file() {
            return Err(FigError::Other(format!(
                "publish: {} is missing (run `cargo xtask figures` and `cargo xtask bench` first)",
                p.display()
            )));
        }
    }
    let entries = std::fs::read_dir(figs)
        .map_err(|e| FigError::Other(format!("cannot read {}: {e}", figs.display())))?;
    let mut pngs: Vec<PathBuf> = entries
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| {
            let stem = p.file_stem().and_then(|s| s.to_str()).unwrap_or("");
            p.extension().and_then(|e| e.to_str()) == Some("png") && !stem.ends_with("_quick")
        })
        .collect();
    pngs.sort();
    let dest = paper.join("figures");
    let mut copies: Vec<(PathBuf, PathBuf)> = pngs
        .into_iter()
        .map(|p| {
            let name = p.file_name().map(|n| n.to_os_string()).unwrap_or_default();
            (p, dest.join(name))
        })
        .collect();
    // Generated Markdown beside the report (the sensitivity study's tables).
    let side = figs.parent().unwrap_or(figs).join("SENSITIVITY.md");
    if side.is_file() {
        copies.push((side, paper.join("SENSITIVITY.md")));
    }
    Ok(copies)
}

/// Copy the generated figures and render the report into `paper/`;
/// returns the files written.
pub fn publish() -> Result<Vec<PathBuf>, FigError> {
    let (data, paper) = (data_root(), published_dir());
    let copies = plan(&data, &figure_dir(), &paper)?;
    let claims = report::load_claims()?;
    let text = report::render(&claims, &data);
    let mut written = Vec::new();
    for (from, to) in copies {
        write_atomic(&to, &read(&from)?)?;
        written.push(to);
    }
    let rep = paper.join("REPRODUCTION.md");
    write_atomic(&rep, text?.as_bytes())?;
    written.push(rep);
    Ok(written)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn refuses_without_a_full_bench_and_copies_no_quick_plot() {
        let dir = tempfile::tempdir().unwrap();
        let (data, figs, paper) = (
            dir.path().join("data"),
            dir.path().join("figs"),
            dir.path().join("paper"),
        );
        std::fs::create_dir_all(&figs).unwrap();
        let mut stems: Vec<String> = FIGURES.iter().map(|f| f.id.to_string()).collect();
        stems.push("work_precision".into());
        stems.push("work_precision_quick".into());
        for s in &stems {
            std::fs::write(figs.join(format!("{s}.png")), b"png").unwrap();
        }
        let err = plan(&data, &figs, &paper).unwrap_err().to_string();
        assert!(err.contains("no full bench"), "{err}");
        let bench = data.join("bench");
        std::fs::create_dir_all(&bench).unwrap();
        std::fs::write(bench.join("summary.json"), b"{\"quick\": true}").unwrap();
        let err = plan(&data, &figs, &paper).unwrap_err().to_string();
        assert!(err.contains("quick bench"), "{err}");
        std::fs::write(bench.join("summary.json"), b"{\"quick\": false}").unwrap();
        let p = plan(&data, &figs, &paper).unwrap();
        assert_eq!(p.len(), stems.len() - 1);
        // A standalone target's PNG is copied when present, never required.
        assert!(!p.iter().any(|(f, _)| f.ends_with("attractors.png")));
        std::fs::write(figs.join("attractors.png"), b"png").unwrap();
        let p = plan(&data, &figs, &paper).unwrap();
        assert_eq!(p.len(), stems.len());
        assert!(p
            .iter()
            .any(|(_, to)| *to == paper.join("figures").join("attractors.png")));
        assert!(p
            .iter()
            .all(|(_, to)| to.starts_with(paper.join("figures"))));
        assert!(!p
            .iter()
            .any(|(f, _)| f.to_string_lossy().contains("_quick")));
        std::fs::remove_file(figs.join("fig1.png")).unwrap();
        let err = plan(&data, &figs, &paper).unwrap_err().to_string();
        assert!(err.contains("fig1.png"), "{err}");
    }
}
