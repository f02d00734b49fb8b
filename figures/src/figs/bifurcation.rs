//! The bifurcation diagram of the periodic orbits (`cargo xtask
//! bifurcation`): for γ = 1e-5 and 1e-4 kg/s, the symmetric and the
//! antisymmetric branch continued in Pe from their Hopf points
//! ([`solver::orbit::continuation`]), period and amplitude against Pe,
//! stable solid and unstable dashed, Hopf points and the points where a
//! Floquet multiplier leaves the unit circle marked.
//!
//! Also the symmetric orbit at Pe 6.5, γ 1e-5 (the paper's resting droplet,
//! claim `fig3.pe65_rest`): its leading antisymmetric exponent and the time
//! a seed of 1e-6 needs to grow to order one at that rate.
//!
//! Every point is in `data/bifurcation/branches.parquet`; the crossings and
//! Hopf points in `summary.json`. The branches are cached as JSON under
//! `data/cache/bifurcation-<hash>.json`, keyed by
//! [`crate::revision::key`] of the parameters and the options.

use super::branch_rows::{branch_frame, branch_rows, BranchRow};
use super::common::*;
use crate::plot::{save_png_svg, Figure, LinePanel, LineStyle, Series, DEFAULT_SIZE};
use plotters::style::RGBColor;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use solver::orbit::continuation::{continue_branch, ContinuationOptions};
use solver::orbit::shooting::ShootingOptions;
use solver::orbit::{guess, solve, Branch};
use solver::stability::Symmetry;
use solver::Params;
use std::collections::BTreeMap;
use std::time::Instant;

/// Target id.
pub const ID: &str = "bifurcation";

/// The friction values (kg/s).
pub const GAMMAS: [f64; 2] = [1e-5, 1e-4];

/// Highest Pe continued to.
pub const PE_MAX: f64 = 8.0;

/// Nodes of the branch computations.
pub const N: usize = 32;

/// The continuation settings of the target.
pub fn options() -> ContinuationOptions {
    ContinuationOptions {
        shooting: ShootingOptions::default(),
        ds0: 0.02,
        // The arclength is dominated by the orbit's coordinates (µm and
        // concentration units, |y| up to ~40): a step of 4 is a few percent
        // of the amplitude.
        ds_max: 12.0,
        ds_min: 1e-3,
        max_points: 100,
        growth: 2.0,
    }
}

#[derive(Debug, Clone, Serialize, Deserialize)]
struct Stored {
    gamma: f64,
    branch: String,
    pe_hopf: f64,
    hopf_period_s: f64,
    rows: Vec<BranchRow>,
    crossings: serde_json::Value,
    stop: String,
    wall_s: f64,
}

fn key(gamma: f64, branch: Branch) -> String {
    let p = Params {
        gamma,
        n: N,
        ..Params::default()
    };
    let spec = format!("{:?}{}{PE_MAX}", options(), branch.name());
    crate::revision::key(
        "porodrop bifurcation branch v3",
        &[p.to_toml().as_bytes(), spec.as_bytes()],
    )
}

fn compute(gamma: f64, branch: Branch) -> Result<Stored, FigError> {
    let p = Params {
        gamma,
        n: N,
        ..Params::default()
    };
    let t0 = Instant::now();
    let run = continue_branch(&p, branch, 0.0, PE_MAX, &options())?;
    let rows = branch_rows(gamma, &run);
    Ok(Stored {
        gamma,
        branch: branch.name().into(),
        pe_hopf: run.pe_hopf,
        hopf_period_s: run.hopf_period_s,
        rows,
        crossings: serde_json::to_value(&run.crossings).unwrap_or_default(),
        stop: run.stop.clone(),
        wall_s: t0.elapsed().as_secs_f64(),
    })
}

fn segments(
    rows: &[BranchRow],
    y: impl Fn(&BranchRow) -> f64,
    label: &str,
    color: RGBColor,
) -> Vec<Series> {
    let mut out = Vec::new();
    let mut i = 0;
    while i < rows.len() {
        let s = rows[i].stable;
        let mut j = i;
        while j + 1 < rows.len() && rows[j + 1].stable == s {
            j += 1;
        }
        // Overlap one point so the segments join.
        let hi = (j + 1).min(rows.len() - 1);
        let xs: Vec<f64> = rows[i..=hi].iter().map(|r| r.pe).collect();
        let ys: Vec<f64> = rows[i..=hi].iter().map(&y).collect();
        let name = if i == 0 {
            label.to_string()
        } else {
            String::new()
        };
        out.push(Series::new(name, xs, ys).color(color).style(if s {
            LineStyle::Solid
        } else {
            LineStyle::Dashed
        }));
        i = j + 1;
    }
    out
}

/// Build the target.
pub fn build(ctx: &Ctx) -> Result<Outcome, FigError> {
    let jobs: Vec<(f64, Branch)> = GAMMAS
        .iter()
        .flat_map(|&g| [(g, Branch::Symmetric), (g, Branch::Antisymmetric)])
        .collect();
    let cache_dir = data_root().join("cache");
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(ctx.jobs)
        .build()
        .map_err(|e| FigError::Other(e.to_string()))?;
    let results: Vec<Result<(Stored, bool), FigError>> = pool.install(|| {
        jobs.par_iter()
            .map(|&(g, b)| {
                let k = key(g, b);
                let path = cache_dir.join(format!("bifurcation-{k}.json"));
                if !ctx.force {
                    if let Some(s) = std::fs::read_to_string(&path)
                        .ok()
                        .and_then(|t| serde_json::from_str::<Stored>(&t).ok())
                    {
                        return Ok((s, true));
                    }
                }
                let s = compute(g, b)?;
                let text = serde_json::to_string(&s).map_err(|e| FigError::Other(e.to_string()))?;
                crate::io::write_atomic(&path, text.as_bytes())?;
                Ok((s, false))
            })
            .collect()
    });
    let mut stored = Vec::new();
    let mut hits = Vec::new();
    for (r, (g, b)) in results.into_iter().zip(&jobs) {
        let (s, hit) = r?;
        hits.push((key(*g, *b), hit));
        stored.push(s);
    }
    let dir = data_dir(ID);
    let pq = dir.join("branches.parquet");
    let rows: Vec<BranchRow> = stored.iter().flat_map(|s| s.rows.clone()).collect();
    let mut df = branch_frame(&rows)?;
    let meta = vec![
        ("porodrop.figure".to_string(), ID.to_string()),
        ("porodrop.version".into(), env!("CARGO_PKG_VERSION").into()),
        ("porodrop.git_commit".into(), git_commit()),
        ("porodrop.scheme".into(), "ars443".into()),
        ("porodrop.dt_s".into(), options().shooting.dt_s.to_string()),
        ("porodrop.n".into(), N.to_string()),
        ("porodrop.scene_toml".into(), String::new()),
    ];
    crate::io::write_parquet_atomic(&pq, &mut df, &meta)?;
    // Figure: per γ, period (top) and c amplitude (bottom).
    let mut fig = Figure::new().title("Periodic-orbit branches (stable solid, unstable dashed)");
    let colors = [RGBColor(31, 119, 180), RGBColor(214, 39, 40)];
    for &g in &GAMMAS {
        let mut top = LinePanel::new("Pe", "period T (s)").title(format!("γ = {g:e} kg/s"));
        let mut bot = LinePanel::new("Pe", "amplitude of c(0, t)");
        let mut hopf_x = Vec::new();
        let (mut hopf_t, mut hopf_a) = (Vec::new(), Vec::new());
        let (mut cx, mut ct, mut ca) = (Vec::new(), Vec::new(), Vec::new());
        for (k, s) in stored.iter().filter(|s| s.gamma == g).enumerate() {
            for ser in segments(&s.rows, |r| r.period_s, &s.branch, colors[k % 2]) {
                top = top.with(ser);
            }
            for ser in segments(&s.rows, |r| r.c_amplitude, &s.branch, colors[k % 2]) {
                bot = bot.with(ser);
            }
            hopf_x.push(s.pe_hopf);
            hopf_t.push(s.hopf_period_s);
            hopf_a.push(0.0);
            if let Some(cs) = s.crossings.as_array() {
                for c in cs {
                    let pe = c["pe"].as_f64().unwrap_or(f64::NAN);
                    cx.push(pe);
                    ct.push(c["period_s"].as_f64().unwrap_or(f64::NAN));
                    let a = s
                        .rows
                        .iter()
                        .min_by(|x, y| (x.pe - pe).abs().total_cmp(&(y.pe - pe).abs()))
                        .map_or(f64::NAN, |r| r.c_amplitude);
                    ca.push(a);
                }
            }
        }
        top = top
            .with(Series::new("Hopf (HSS)", hopf_x.clone(), hopf_t).style(LineStyle::Markers))
            .with(Series::new("|μ| = 1", cx.clone(), ct).style(LineStyle::Markers));
        bot = bot
            .with(Series::new("Hopf (HSS)", hopf_x, hopf_a).style(LineStyle::Markers))
            .with(Series::new("|μ| = 1", cx, ca).style(LineStyle::Markers));
        fig = fig.panel(top, 1.0).panel(bot, 1.0);
    }
    let stem = figure_dir().join(ID);
    save_png_svg(stem.as_path(), (DEFAULT_SIZE.0, DEFAULT_SIZE.1 * 2), &fig)
        .map_err(|e| FigError::Plot(e.to_string()))?;
    let mut numbers = BTreeMap::new();
    let mut extra = BTreeMap::new();
    for s in &stored {
        let tag = format!("{}_{:.0e}", s.branch, s.gamma);
        numbers.insert(format!("pe_hopf_{tag}"), s.pe_hopf);
        numbers.insert(format!("hopf_period_s_{tag}"), s.hopf_period_s);
        numbers.insert(format!("points_{tag}"), s.rows.len() as f64);
        numbers.insert(format!("wall_s_{tag}"), s.wall_s);
        if let Some(last) = s.rows.last() {
            numbers.insert(format!("last_pe_{tag}"), last.pe);
        }
        if let Some(first_unstable) = s.rows.iter().find(|r| !r.stable) {
            numbers.insert(format!("first_unstable_pe_{tag}"), first_unstable.pe);
        }
        if let Some(cs) = s.crossings.as_array() {
            for c in cs {
                let name = format!(
                    "crossing_pe_{}_{}_{tag}",
                    c["kind"].as_str().unwrap_or("unknown"),
                    c["class"].as_str().unwrap_or("unknown")
                );
                let mut key = name.clone();
                let mut k = 2;
                while numbers.contains_key(&key) {
                    key = format!("{name}_{k}");
                    k += 1;
                }
                numbers.insert(key, c["pe"].as_f64().unwrap_or(f64::NAN));
            }
        }
        extra.insert(format!("crossings_{tag}"), s.crossings.clone());
        extra.insert(format!("stop_{tag}"), serde_json::json!(s.stop));
    }
    // fig3.pe65_rest: the symmetric orbit at Pe 6.5, γ 1e-5 (N 48, as the
    // Fig. 1 scene): its antisymmetric exponent and the time a 1e-6 seed
    // needs to grow by 1e6 (to order one) at that rate.
    let m65 = solver::Model::new(Params {
        pe: 6.5,
        gamma: 1e-5,
        n: 48,
        ..Params::default()
    })?;
    let dt = options().shooting.dt_s;
    let g65 = guess::from_simulation(&m65, Branch::Symmetric, dt, 20000.0)?;
    let o65 = solve(
        &m65,
        Branch::Symmetric,
        &g65.x,
        g65.period_s,
        &options().shooting,
    )?;
    if let Some(mu) = o65.floquet.leading(Symmetry::Antisymmetric) {
        numbers.insert("pe65_symmetric_orbit_period_s".into(), o65.period_s);
        numbers.insert("pe65_antisymmetric_modulus".into(), mu.modulus);
        numbers.insert("pe65_antisymmetric_exponent_1_s".into(), mu.exponent_1_s);
        numbers.insert(
            "pe65_growth_time_1e6_s".into(),
            if mu.exponent_1_s > 0.0 {
                (1e6f64).ln() / mu.exponent_1_s
            } else {
                f64::INFINITY
            },
        );
    }
    let sum = dir.join("summary.json");
    let mut m = summary_of(&numbers);
    m.extend(extra);
    write_summary(&sum, &m)?;
    Ok(Outcome {
        numbers,
        runs: hits,
        paths: vec![
            pq,
            stem.with_extension("png"),
            stem.with_extension("svg"),
            sum,
        ],
    })
}
