//! The `curves` target (`cargo xtask curves`): Fig. 3's boundaries as
//! bifurcation curves over its own γ rows, Pe 4–13.
//!
//! - `hopf`, `hss`: the Hopf points of both symmetry classes;
//! - `torus` and `period_doubling`, `symmetric`: where the symmetric orbit's
//!   multipliers cross the unit circle (its stability window);
//! - `fold`, `antisymmetric`: the first fold of the moving orbit's branch
//!   from its Hopf point, where it first turns back in Pe;
//! - `torus` and `period_doubling`, `antisymmetric`, from Pe 13: where the
//!   fast moving orbit of the upper regular band stops being an attractor
//!   (its branch continued down from the orbit a simulation reaches there).
//!
//! Each orbit curve is traced in γ by tracking ([`super::chain`]) at
//! `N` 32 (the fast orbit's at 64), dt 0.05 s, and each of its points is
//! followed from its own orbit to `N + 16`, dt 0.025 s at the same γ; a
//! point's `pe_error` is the difference of the two. Each curve is cached as Parquet under
//! `data/cache/curves-<key>.parquet`, keyed by [`crate::revision::key`] of
//! its spec (which covers the source). Written: `data/curves/curves.parquet`
//! (schema in `data/README.md`), `summary.json` (points per curve, the notes
//! of the tracing, key numbers at γ 1e-5 kg/s), and the curves drawn over
//! Fig. 3 and, where `cargo xtask attractors` has run, the attractor map.

use super::chain::{refined_trace, Traced};
use super::draw::{plot_over_attractors, plot_over_fig3, ATTRACTORS_STEM, FIG3_STEM};
use super::ends::{Resonance, CODIM2_NOTE};
use super::points::{curve_frame, refined, CurveKind, CurveRow, CurveSpec};
use super::read::frame_curves;
use crate::figs::attractors::draw::read_map_cells;
use crate::figs::common::*;
use crate::figs::fig3::{frame_rows, Config as Fig3Config};
use crate::io::parquet::meta_get;
use rayon::prelude::*;
use solver::orbit::Branch;
use std::collections::BTreeMap;
use std::path::PathBuf;
use std::time::Instant;

/// Target id.
pub const ID: &str = "curves";

/// Nodes of the curves from Hopf points (their points refined at `N + 16`).
pub const N: usize = 32;

/// Target step of the curves' period maps (s; their points refined at half).
pub const DT_S: f64 = 0.05;

/// One curve of the target.
#[derive(Debug, Clone, Copy)]
pub struct Curve {
    /// Its kinds.
    pub kinds: &'static [CurveKind],
    /// Its branch (`None`: the HSS).
    pub branch: Option<Branch>,
    /// Where its whole branches start (`CurveSpec::from_pe`).
    pub from_pe: Option<f64>,
    /// Its nodes.
    pub n: usize,
    /// Its γ rows: Fig. 3's up to this friction (kg/s).
    pub gamma_max: f64,
}

/// The curves computed. The symmetric orbit's torus and period-doubling
/// points are traced together, as the crossings of one branch (one whole
/// branch a γ serves both). The fast moving orbit of Fig. 3's upper regular
/// band (period about 26 s at Pe 12) is on no branch from a Hopf point: its
/// branch is continued down from the orbit a simulation reaches at Pe 13,
/// Fig. 3's top, to where it stops being an attractor; at `N` 64, Fig. 3's
/// resolution above Pe 10, over the rows where that band is (γ ≤ 5e-5
/// kg/s).
pub const CURVES: [Curve; 4] = [
    Curve {
        kinds: &[CurveKind::Hopf],
        branch: None,
        from_pe: None,
        n: N,
        gamma_max: f64::INFINITY,
    },
    Curve {
        kinds: &[CurveKind::Torus, CurveKind::PeriodDoubling],
        branch: Some(Branch::Symmetric),
        from_pe: None,
        n: N,
        gamma_max: f64::INFINITY,
    },
    Curve {
        kinds: &[CurveKind::Fold],
        branch: Some(Branch::Antisymmetric),
        from_pe: None,
        n: N,
        gamma_max: f64::INFINITY,
    },
    Curve {
        kinds: &[CurveKind::Torus, CurveKind::PeriodDoubling],
        branch: Some(Branch::Antisymmetric),
        from_pe: Some(13.0),
        n: 64,
        gamma_max: 5e-5,
    },
];

/// A whole branch at least every this many γ of a traced curve (a check
/// of the tracked points, and where new events are found).
pub const WHOLE_EVERY: usize = 6;

/// The spec of one curve over Fig. 3's γ rows.
pub fn spec(c: &Curve, cfg: &Fig3Config) -> CurveSpec {
    let mut gammas: Vec<f64> = cfg
        .grid
        .gamma_kg_s
        .iter()
        .chain(&cfg.grid.beyond_paper_gamma_kg_s)
        .copied()
        .collect();
    gammas.retain(|&g| g <= c.gamma_max);
    gammas.sort_by(f64::total_cmp);
    gammas.dedup();
    CurveSpec {
        kinds: c.kinds.to_vec(),
        branch: c.branch,
        from_pe: c.from_pe,
        gammas,
        pe_min: cfg.grid.pe_min,
        pe_max: cfg.grid.pe_max,
        n: c.n,
        dt_s: DT_S,
        refine: true,
        first_fold: true,
        jobs: 1,
        out: PathBuf::new(),
    }
}

/// A traced curve with its error estimates, and whether it came from the
/// cache.
type Cached = (Traced, bool);

/// The cache key of a curve (its spec, the refined resolution and the
/// whole-branch spacing; [`crate::revision::key`] covers the source).
fn key(s: &CurveSpec) -> String {
    let text = format!(
        "{:?} {:?} {:?} {:?} {} {} {} {} {:?} {} {WHOLE_EVERY}",
        s.kinds,
        s.branch,
        s.from_pe,
        s.gammas,
        s.pe_min,
        s.pe_max,
        s.n,
        s.dt_s,
        s.refine.then(|| refined(s.n, s.dt_s)),
        s.first_fold
    );
    crate::revision::key("porodrop curve v2", &[text.as_bytes()])
}

/// One curve with its error estimates ([`refined_trace`]): from the cache
/// (a file whose `porodrop.cache_key` is its key, its notes in
/// `porodrop.curve_notes`, its resonances in `porodrop.curve_resonances`),
/// or traced and cached.
fn one(s: &CurveSpec, force: bool) -> Result<Cached, FigError> {
    let k = key(s);
    let path = data_root()
        .join("cache")
        .join(format!("curves-{k}.parquet"));
    if !force {
        if let Ok((df, meta)) = crate::io::read_parquet(&path) {
            let ours = meta_get(&meta, "porodrop.cache_key") == Some(k.as_str());
            let notes = meta_get(&meta, "porodrop.curve_notes")
                .and_then(|t| serde_json::from_str::<Vec<String>>(t).ok());
            let resonances = meta_get(&meta, "porodrop.curve_resonances")
                .and_then(|t| serde_json::from_str::<Vec<Resonance>>(t).ok());
            if let (true, Some(notes), Some(resonances), Ok(rows)) =
                (ours, notes, resonances, frame_curves(&df))
            {
                let t = Traced {
                    rows,
                    notes,
                    resonances,
                };
                return Ok((t, true));
            }
        }
    }
    let t = refined_trace(s, WHOLE_EVERY);
    let mut df = curve_frame(&t.rows)?;
    let json = |v: serde_json::Result<String>| v.map_err(|e| FigError::Other(e.to_string()));
    let meta = vec![
        ("porodrop.figure".to_string(), ID.to_string()),
        ("porodrop.cache_key".into(), k),
        (
            "porodrop.curve_notes".into(),
            json(serde_json::to_string(&t.notes))?,
        ),
        (
            "porodrop.curve_resonances".into(),
            json(serde_json::to_string(&t.resonances))?,
        ),
        ("porodrop.solver_version".into(), solver::VERSION.into()),
        (
            "porodrop.code_revision".into(),
            crate::revision::CODE_REVISION.to_string(),
        ),
    ];
    crate::io::write_parquet_atomic(&path, &mut df, &meta)?;
    Ok((t, false))
}

/// Build the target (Fig. 3's cells must exist: `cargo xtask fig3`).
pub fn build(ctx: &Ctx) -> Result<Outcome, FigError> {
    let cfg = Fig3Config::load()?;
    let specs: Vec<CurveSpec> = CURVES.iter().map(|c| spec(c, &cfg)).collect();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(ctx.jobs)
        .build()
        .map_err(|e| FigError::Other(e.to_string()))?;
    // Every curve as an independent task on one pool (its points are
    // refined in parallel on the same pool), or this share's curves
    // (`figs::shard`).
    let specs = crate::figs::shard::share(ctx.shard, specs);
    let t0 = Instant::now();
    let traced: Vec<Result<Cached, FigError>> =
        pool.install(|| specs.par_iter().map(|s| one(s, ctx.force)).collect());
    if let Some(sh) = ctx.shard {
        let mut runs = Vec::new();
        for (s, t) in specs.iter().zip(traced) {
            runs.push((key(s), t?.1));
        }
        return Ok(Outcome::of_share(ID, sh, runs, CURVES.len(), "curves"));
    }
    let wall = t0.elapsed().as_secs_f64();
    let mut rows = Vec::new();
    let mut notes = BTreeMap::new();
    let mut runs = Vec::new();
    let mut counts = BTreeMap::new();
    let mut resonances: Vec<Resonance> = Vec::new();
    for (s, t) in specs.iter().zip(traced) {
        let (t, hit) = t?;
        let (r, n) = (t.rows, t.notes);
        resonances.extend(t.resonances);
        runs.push((key(s), hit));
        let name = format!("{}_{}", s.name(), s.branch.map_or("hss", |b| b.name()));
        for k in &s.kinds {
            let c = r.iter().filter(|p| p.kind == k.name()).count();
            counts.insert(
                format!("{}_{}", k.name(), s.branch.map_or("hss", |b| b.name())),
                c,
            );
        }
        if !n.is_empty() {
            notes.insert(name, n);
        }
        rows.extend(r);
    }
    rows.sort_by(|a, b| {
        (a.kind, a.orbit)
            .cmp(&(b.kind, b.orbit))
            .then(a.gamma_kg_s.total_cmp(&b.gamma_kg_s))
            .then(a.pe.total_cmp(&b.pe))
    });
    let dir = data_dir(ID);
    let pq = dir.join("curves.parquet");
    let meta = vec![
        ("porodrop.figure".to_string(), ID.to_string()),
        ("porodrop.version".into(), env!("CARGO_PKG_VERSION").into()),
        ("porodrop.git_commit".into(), git_commit()),
        (
            "porodrop.n".into(),
            CURVES
                .iter()
                .map(|c| c.n.to_string())
                .collect::<Vec<_>>()
                .join(","),
        ),
        ("porodrop.dt_s".into(), DT_S.to_string()),
        ("porodrop.refine".into(), "true".into()),
    ];
    let mut df = curve_frame(&rows)?;
    crate::io::write_parquet_atomic(&pq, &mut df, &meta)?;
    let numbers = key_numbers(&rows);
    let mut paths = vec![pq];
    let cells_path = data_root().join("fig3").join("phase_diagram.parquet");
    let (cells_df, _) = crate::io::read_parquet(&cells_path).map_err(|e| {
        FigError::Other(format!(
            "curves: Fig. 3's cells {} cannot be read ({e}): run `cargo xtask fig3` first",
            cells_path.display()
        ))
    })?;
    let cells = frame_rows(&cells_df)?;
    let stem = figure_dir().join(FIG3_STEM);
    plot_over_fig3(&rows, &resonances, &cells, &stem)?;
    paths.extend([stem.with_extension("png"), stem.with_extension("svg")]);
    let att = data_root().join("attractors").join("attractors.parquet");
    if att.exists() {
        let map = read_map_cells(&att)?;
        let stem = figure_dir().join(ATTRACTORS_STEM);
        plot_over_attractors(&rows, &resonances, &map, &stem)?;
        paths.extend([stem.with_extension("png"), stem.with_extension("svg")]);
    }
    let sum = dir.join("summary.json");
    let mut m = summary_of(&numbers);
    m.insert("points".into(), serde_json::json!(counts));
    let codim2: Vec<&String> = notes
        .values()
        .flatten()
        .filter(|n| n.starts_with(CODIM2_NOTE))
        .collect();
    m.insert("codimension_two".into(), serde_json::json!(codim2));
    m.insert("notes".into(), serde_json::json!(notes));
    let resolution: Vec<serde_json::Value> = CURVES
        .iter()
        .map(|c| {
            let (n2, dt2) = refined(c.n, DT_S);
            serde_json::json!({
                "kinds": c.kinds.iter().map(|k| k.name()).collect::<Vec<_>>(),
                "orbit": c.branch.map_or("hss", |b| b.name()),
                "n": c.n, "dt_s": DT_S, "refined_n": n2, "refined_dt_s": dt2,
            })
        })
        .collect();
    m.insert("resolution".into(), serde_json::json!(resolution));
    m.insert("wall_s".into(), serde_json::json!(wall));
    write_summary(&sum, &m)?;
    paths.push(sum);
    Ok(Outcome {
        numbers,
        runs,
        paths,
    })
}

/// The key numbers: each curve's Pe at γ 1e-5 kg/s (the lowest point of a
/// kind there) with its error estimate.
fn key_numbers(rows: &[CurveRow]) -> BTreeMap<String, f64> {
    let mut out = BTreeMap::new();
    for r in rows.iter().filter(|r| r.gamma_kg_s == 1e-5) {
        let k = format!("{}_{}_{}_pe_1e-5", r.kind, r.orbit, class_name(r));
        if !out.contains_key(&k) {
            out.insert(format!("error_estimate.{k}"), r.pe_error);
            out.insert(k, r.pe);
        }
    }
    out
}

/// `symmetric` or `antisymmetric`: the deciding multiplier's class.
fn class_name(r: &CurveRow) -> &'static str {
    match r.class {
        solver::stability::Symmetry::Symmetric => "symmetric",
        solver::stability::Symmetry::Antisymmetric => "antisymmetric",
    }
}
