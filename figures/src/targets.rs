//! Running figure targets by id, and the closing table of `figures`.
//!
//! A new target adds one entry to [`crate::figs::FIGURES`] and one arm to
//! [`build_target`] returning its [`Outcome`].

use crate::figs::common::{Ctx, FigError, Outcome};
use crate::figs::{
    appendix_b, attractors, bifurcation, curves, fig1, fig2, fig3, fig4, fig5, report, sensitivity,
    transition, FIGURES, STANDALONE,
};
use std::time::Instant;

/// Id of the report pseudo-target (`porodrop figure report`).
pub const REPORT: &str = "report";

/// Build one target (no printing).
pub fn build_target(id: &str, ctx: &Ctx) -> Result<Outcome, FigError> {
    match id {
        fig1::ID => fig1::build(ctx),
        fig2::ID => fig2::build(ctx),
        fig3::ID => fig3::build(ctx),
        fig4::ID => fig4::build(ctx),
        fig5::ID => fig5::build(ctx),
        appendix_b::ID => appendix_b::build(ctx),
        transition::ID => transition::build(ctx),
        attractors::ID => attractors::build(ctx),
        bifurcation::ID => bifurcation::build(ctx),
        curves::target::ID => curves::target::build(ctx),
        sensitivity::ID => sensitivity::build(ctx),
        REPORT => report::build(),
        other => {
            let mut known: Vec<&str> = FIGURES.iter().chain(STANDALONE).map(|f| f.id).collect();
            known.push(REPORT);
            Err(FigError::Other(format!(
                "unknown figure target `{other}` (known: {})",
                known.join(", ")
            )))
        }
    }
}

fn cache_word(o: &Outcome) -> &'static str {
    if o.runs.is_empty() {
        "-"
    } else if o.all_hits() {
        "hit"
    } else if o.runs.iter().any(|r| r.1) {
        "partial"
    } else {
        "miss"
    }
}

/// Run one target by id and print what it did.
pub fn run_target(id: &str, ctx: &Ctx) -> Result<(), FigError> {
    let start = Instant::now();
    let o = build_target(id, ctx)?;
    let wall = start.elapsed().as_secs_f64();
    for p in &o.paths {
        println!("wrote {}", p.display());
    }
    if ctx.verbose {
        for (k, hit) in &o.runs {
            println!(
                "  run {}: {}",
                &k[..12.min(k.len())],
                if *hit { "cache hit" } else { "simulated" }
            );
        }
    }
    for (k, v) in &o.numbers {
        if ctx.verbose || !k.starts_with("error_estimate.") {
            println!("  {k:<36} {v:>14.6e}");
        }
    }
    println!("{id}: done in {wall:.1} s (cache: {})", cache_word(&o));
    Ok(())
}

/// Run every target in registry order, then the report, and print one table:
/// target, wall time, cache, each claimed key number beside the paper's value.
pub fn run_all(ctx: &Ctx) -> Result<(), FigError> {
    let claims = report::load_claims().ok();
    let mut rows = Vec::new();
    let total = Instant::now();
    for f in FIGURES {
        let start = Instant::now();
        let o = build_target(f.id, ctx)?;
        let wall = start.elapsed().as_secs_f64();
        if ctx.verbose {
            for p in &o.paths {
                println!("wrote {}", p.display());
            }
        }
        println!("{:<11} {:>7.1} s  cache {}", f.id, wall, cache_word(&o));
        rows.push((f.id, wall, o));
    }
    // The quick work-precision benchmark: re-used only while solver, bench
    // code, scene and machine are those it was measured with, and then said
    // so (crate::bench::cache).
    let start = Instant::now();
    let (prov, reused) = crate::bench::quick_for_figures(ctx.force)?;
    let when = prov["measured_at_utc"].as_str().unwrap_or("?");
    let on = prov["machine"].as_str().unwrap_or("?");
    println!(
        "{:<11} {:>7.1} s  cache {} (bench --quick: timings measured {when} on {on}{})",
        "bench",
        start.elapsed().as_secs_f64(),
        if reused { "hit" } else { "miss" },
        if reused { ", re-used" } else { "" }
    );
    let rep = report::build()?;
    for p in &rep.paths {
        println!("wrote {}", p.display());
    }
    let simulated: usize = rows
        .iter()
        .map(|r| r.2.runs.iter().filter(|x| !x.1).count())
        .sum();
    println!();
    println!(
        "{:<11} {:>8} {:<8} {:<38} {:>12} {:>12} {:>8}  verdict",
        "target", "wall (s)", "cache", "key number", "ours", "paper", "dev"
    );
    for (id, wall, o) in &rows {
        let mine: Vec<&report::Claim> = claims
            .iter()
            .flat_map(|c| c.claim.iter())
            .filter(|c| c.target == *id)
            .collect();
        let mut first = true;
        let head = |first: bool| {
            if first {
                format!("{:<11} {:>8.1} {:<8}", id, wall, cache_word(o))
            } else {
                format!("{:<11} {:>8} {:<8}", "", "", "")
            }
        };
        if mine.is_empty() {
            println!("{}", head(true));
        }
        for c in mine {
            let ours = report::read_summary(&crate::figs::common::data_root(), &c.summary)?
                .and_then(|s| report::lookup(&s, &c.key))
                .or_else(|| o.numbers.get(&c.key).copied());
            let row = report::judge(c, ours);
            println!(
                "{} {:<38} {:>12} {:>12} {:>8}  {}",
                head(first),
                c.key,
                ours.map(|v| format!("{v:.4}"))
                    .unwrap_or_else(|| "—".into()),
                format!("{} {}", c.paper_text(), c.unit),
                row.deviation_text(),
                row.verdict
            );
            first = false;
        }
    }
    println!(
        "all targets in {:.1} s; {} simulation(s) run, {}",
        total.elapsed().as_secs_f64(),
        simulated,
        if simulated == 0 {
            "everything from the cache".to_string()
        } else {
            "the rest from the cache".to_string()
        }
    );
    Ok(())
}
