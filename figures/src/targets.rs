//! Running figure targets by id, and the closing table of `figures`.

use crate::figs::common::FigError;
use crate::figs::{fig1, FIGURES};
use std::time::Instant;

/// Run one target by id.
pub fn run_target(id: &str, _force: bool) -> Result<(), FigError> {
    let start = Instant::now();
    match id {
        fig1::ID => {
            let (f, paths) = fig1::run()?;
            for p in &paths {
                println!("wrote {}", p.display());
            }
            for (k, v) in &f.numbers {
                println!(
                    "  {k:<28} {v:>14.6e}   (± {:.1e} vs refined)",
                    f.error_estimate[k]
                );
            }
        }
        other => {
            let known: Vec<&str> = FIGURES.iter().map(|f| f.id).collect();
            return Err(FigError::Other(format!(
                "unknown figure target `{other}` (known: {})",
                known.join(", ")
            )));
        }
    }
    println!("{id}: done in {:.1} s", start.elapsed().as_secs_f64());
    Ok(())
}

/// Run every target in registry order.
pub fn run_all(force: bool) -> Result<(), FigError> {
    for f in FIGURES {
        run_target(f.id, force)?;
    }
    Ok(())
}
