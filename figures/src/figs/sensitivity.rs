//! The `sensitivity` target: where the paper's numbers come from.
//!
//! For the key numbers of Fig. 1 and of the linear stability of the HSS
//! (γ = 1e-5 kg/s) and each Appendix C parameter it computes the elasticity
//! `∂ ln q / ∂ ln p` with an error estimate; for each claim where ours
//! differs from the paper, the factor on each single parameter that would
//! reproduce the paper's value, and what that factor does to the claims that
//! agree at the nominal parameters; and the key numbers of every model variant
//! (`solver::variant`). Methods and error analysis: [`study`], [`ift`]
//! (derivatives of the orbit numbers from the implicit-function theorem on
//! the converged shooting system), [`derivatives`] and [`measure`]. The scene is `figures/scenes/sensitivity.toml`; nothing of
//! any other figure changes.
//!
//! Cached as a whole: the result is stored as JSON under
//! `<data root>/cache/<key>/sensitivity.json`, `key` =
//! [`crate::revision::key`] of the canonical scene TOML and the judging
//! fields of the claims it reads from `paper/claims.toml` (the targets and
//! verdicts come from them; their prose does not enter).

pub mod absent;
pub mod branch;
pub mod derivatives;
pub mod draw;
pub mod hss;
pub mod hypothesis;
pub mod ift;
pub mod keys;
pub mod measure;
pub mod orbits;
pub mod path;
pub mod study;
pub mod tables;

use super::common::*;
use super::report::{load_claims, Claim};
use hypothesis::{Hypothesis, KeyNumbers, Param, KEYS};
use keys::{OrbitSource, Part};
use polars::prelude::*;
use serde::{Deserialize, Serialize};
use solver::initial::Perturbation;
use solver::params::Params;
use solver::scene::{RecordSpec, RunSpec};
use solver::Scene;
use std::collections::BTreeMap;
use std::time::Instant;

/// Target id.
pub const ID: &str = "sensitivity";

/// The study's own options (`[study]` of the scene).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StudyOptions {
    /// Smaller step `h_1` in `ln p` of the central differences of the
    /// linear-stability numbers (`h_2 = 2 h_1`; the orbit numbers'
    /// derivatives take [`ift::DELTA`]).
    pub log_step: f64,
    /// Range of factors searched for a claim's fix.
    pub factor_range: [f64; 2],
    /// Nominal Pe of the rest claim (paper: 6.5).
    pub rest_pe: f64,
    /// Target step of the periodic-orbit solver (s): the base orbits take
    /// `n = ceil(T / orbit_dt_s)` (even) ars443 steps per period, and every
    /// neighbouring orbit the same `n`.
    pub orbit_dt_s: f64,
    /// Saturated window at the end of Fig. 1's protocol run (s).
    pub saturated_window_s: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct SceneFile {
    params: Params,
    initial: Perturbation,
    run: RunSpec,
    study: StudyOptions,
}

/// Nominal parameters, Fig. 1's protocol and the study options.
#[derive(Debug, Clone, PartialEq)]
pub struct StudySpec {
    /// Nominal parameters (Fig. 1's: Pe 6, γ 1e-5, the scene's N).
    pub params: Params,
    /// Fig. 1's initial perturbation.
    pub initial: Perturbation,
    /// Fig. 1's scheme, step, span and sampling.
    pub run: RunSpec,
    /// See [`StudyOptions::log_step`].
    pub log_step: f64,
    /// See [`StudyOptions::factor_range`].
    pub factor_range: [f64; 2],
    /// See [`StudyOptions::rest_pe`].
    pub rest_pe: f64,
    /// See [`StudyOptions::orbit_dt_s`].
    pub orbit_dt_s: f64,
    /// See [`StudyOptions::saturated_window_s`].
    pub saturated_window_s: f64,
}

impl StudySpec {
    /// Parse and validate the scene text.
    pub fn from_toml(text: &str) -> Result<Self, FigError> {
        let f: SceneFile = toml::from_str(text).map_err(|e| FigError::Other(e.to_string()))?;
        let o = &f.study;
        let scene = Scene {
            params: f.params.clone(),
            initial: f.initial.clone(),
            run: f.run.clone(),
            record: RecordSpec::default(),
        };
        scene.validate()?;
        let bad = |field: &str, why: &str| Err(FigError::Other(format!("study.{field}: {why}")));
        if !(o.log_step > 0.0 && o.log_step <= 0.25) {
            return bad("log_step", "must lie in (0, 0.25]");
        }
        let [lo, hi] = o.factor_range;
        if !(lo > 0.0 && lo < 1.0 && hi > 1.0 && hi.is_finite()) {
            return bad("factor_range", "must be [lo, hi] with 0 < lo < 1 < hi");
        }
        if !(o.orbit_dt_s > 0.0 && o.orbit_dt_s <= 0.1) {
            return bad("orbit_dt_s", "must lie in (0, 0.1] s");
        }
        if !(f.initial.antisymmetric_amplitude > 0.0
            && f.initial.antisymmetric_amplitude.is_finite())
        {
            return bad(
                "initial.antisymmetric_amplitude",
                "must be positive (the transition's seed)",
            );
        }
        if !(o.saturated_window_s > 0.0 && o.saturated_window_s < f.run.t_end_s) {
            return bad("saturated_window_s", "must lie in (0, run.t_end_s)");
        }
        if !(o.rest_pe > 0.0 && o.rest_pe.is_finite()) {
            return bad("rest_pe", "must be positive");
        }
        Ok(StudySpec {
            params: f.params,
            initial: f.initial,
            run: f.run,
            log_step: o.log_step,
            factor_range: o.factor_range,
            rest_pe: o.rest_pe,
            orbit_dt_s: o.orbit_dt_s,
            saturated_window_s: o.saturated_window_s,
        })
    }

    /// Fig. 1-like scene of the nominal parameters (for provenance).
    pub fn scene(&self) -> Scene {
        Scene {
            params: self.params.clone(),
            initial: self.initial.clone(),
            run: self.run.clone(),
            record: RecordSpec::default(),
        }
    }

    fn canonical(&self) -> String {
        let f = SceneFile {
            params: self.params.clone(),
            initial: self.initial.clone(),
            run: self.run.clone(),
            study: StudyOptions {
                log_step: self.log_step,
                factor_range: self.factor_range,
                rest_pe: self.rest_pe,
                orbit_dt_s: self.orbit_dt_s,
                saturated_window_s: self.saturated_window_s,
            },
        };
        toml::to_string(&f).expect("the scene serialises")
    }
}

/// Key numbers as a map (`None` = not measurable).
pub type Numbers = BTreeMap<String, Option<f64>>;

fn numbers(k: &KeyNumbers) -> Numbers {
    KEYS.iter()
        .map(|key| {
            let v = k.get(key);
            (key.to_string(), v.is_finite().then_some(v))
        })
        .collect()
}

fn key_numbers_of(n: &Numbers) -> KeyNumbers {
    let mut k = KeyNumbers::empty();
    for (i, key) in KEYS.iter().enumerate() {
        k.values[i] = n.get(*key).copied().flatten().unwrap_or(f64::NAN);
    }
    k
}

/// One row of the elasticity table.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ElasticityRow {
    /// Parameter name.
    pub parameter: String,
    /// Key number.
    pub key: String,
    /// Base value.
    pub base: Option<f64>,
    /// `D(h_1)`.
    pub d_h1: Option<f64>,
    /// `D(h_2)`.
    pub d_h2: Option<f64>,
    /// Richardson elasticity.
    pub elasticity: Option<f64>,
    /// Error estimate `|D(h_1) - D(h_2)|/3`.
    pub error_estimate: Option<f64>,
}

/// One hypothesis with its key numbers and the claims it reproduces.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct HypothesisRow {
    /// The claim it was searched for (empty for a variant).
    pub claim: String,
    /// Parameter name, or the variant name.
    pub parameter: String,
    /// The factor (`None` if no root in range).
    pub factor: Option<f64>,
    /// How the search ended (`found`, `no root in range`, …; `variant`).
    pub status: String,
    /// Key-number evaluations of the search.
    pub evaluations: usize,
    /// Why the search found no root, as computed (empty when found or a variant).
    pub why: String,
    /// Key numbers at the hypothesis (empty without a root).
    pub numbers: Numbers,
    /// Claims reproduced that differ at the base.
    pub fixes: Vec<String>,
    /// Claims reproduced at the base that differ here.
    pub breaks: Vec<String>,
    /// Claims reproduced at the base whose key is not measurable here.
    pub unmeasured: Vec<String>,
    /// Claims reproduced here.
    pub reproduced: Vec<String>,
}

/// Everything the study computes (the cached value).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Study {
    /// Key numbers at the nominal parameters.
    pub base: Numbers,
    /// Claims reproduced at the nominal parameters.
    pub base_reproduced: Vec<String>,
    /// Elasticities.
    pub elasticities: Vec<ElasticityRow>,
    /// Root searches (one per differing claim and parameter).
    pub roots: Vec<HypothesisRow>,
    /// Model variants at the nominal parameters.
    pub variants: Vec<HypothesisRow>,
    /// Fig. 1's protocol run at the nominal parameters (the one simulation):
    /// `transition_time_s`, `antisymmetric_period_s`, `position_amplitude_um`,
    /// `max_speed_um_s`.
    pub simulated: BTreeMap<String, f64>,
    /// Offset `n_*` of the predicted transition time (symmetric periods).
    pub transition_offset_periods: f64,
    /// Wall time per phase (s) and the period maps spent by the end of it
    /// `[symmetric plain, symmetric tangent, antisymmetric plain, antisymmetric tangent]`.
    pub phases: Vec<(String, f64, [usize; 4])>,
    /// Wall time of the computation (s).
    pub wall_s: f64,
}

fn opt(v: f64) -> Option<f64> {
    v.is_finite().then_some(v)
}

/// `(fixes, breaks, unmeasured, reproduced)` of `k` against the claims
/// reproduced at the base: a claim breaks when it is judged and differs; a
/// base-reproduced claim whose key is not measurable here is `unmeasured`.
fn classify(claims: &[Claim], base: &[String], k: &KeyNumbers) -> [Vec<String>; 4] {
    let v = study::verdicts(claims, k);
    let with = |want: Option<bool>| -> Vec<String> {
        v.iter()
            .filter(|x| x.2 == want)
            .map(|x| x.0.clone())
            .collect()
    };
    let (rep, differs, unknown) = (with(Some(true)), with(Some(false)), with(None));
    let fixes = rep.iter().filter(|c| !base.contains(c)).cloned().collect();
    let breaks = base
        .iter()
        .filter(|c| differs.contains(c))
        .cloned()
        .collect();
    let unmeasured = base
        .iter()
        .filter(|c| unknown.contains(c))
        .cloned()
        .collect();
    [fixes, breaks, unmeasured, rep]
}

/// Run the whole study on `jobs` threads.
pub fn compute(spec: &StudySpec, claims: &[Claim], jobs: usize) -> Result<Study, FigError> {
    let start = Instant::now();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs.max(1))
        .build()
        .map_err(|e| FigError::Other(format!("thread pool: {e}")))?;
    pool.install(|| {
        let src = OrbitSource::new(spec)?;
        let base = study::evaluate_all(&src, &[Hypothesis::BASE], &Part::ALL)[0];
        let [_, _, _, base_rep] = classify(claims, &[], &base);
        let mut phases = Vec::new();
        let mut mark = |name: &str, t: &mut Instant| {
            let m = orbits::MAPS
                .each_ref()
                .map(|a| a.load(std::sync::atomic::Ordering::Relaxed));
            phases.push((name.to_string(), t.elapsed().as_secs_f64(), m));
            *t = Instant::now();
        };
        let mut t = Instant::now();
        mark("base orbits", &mut t);
        let (el, tangents) = derivatives::elasticities(&src, &base, spec.log_step);
        mark("elasticities", &mut t);
        let roots = study::roots(&src, claims, &base, &el, spec.factor_range, &tangents);
        mark("roots", &mut t);
        let root_rows = roots
            .iter()
            .map(|r| {
                let k = r.numbers;
                let [fixes, breaks, unmeasured, reproduced] = k
                    .map(|k| classify(claims, &base_rep, &k))
                    .unwrap_or_default();
                HypothesisRow {
                    claim: r.claim.into(),
                    parameter: r.param.name().into(),
                    factor: opt(r.factor),
                    status: r.status.into(),
                    evaluations: r.evaluations,
                    why: r.why.clone(),
                    numbers: k.map(|k| numbers(&k)).unwrap_or_default(),
                    fixes,
                    breaks,
                    unmeasured,
                    reproduced,
                }
            })
            .collect();
        let vh = study::variant_hypotheses();
        let vk = study::evaluate_all(&src, &vh, &Part::ALL);
        mark("variants", &mut t);
        phases[0].1 = src.setup_s;
        let variants = vh
            .iter()
            .zip(&vk)
            .map(|(h, k)| {
                let [fixes, breaks, unmeasured, reproduced] = classify(claims, &base_rep, k);
                HypothesisRow {
                    claim: String::new(),
                    parameter: h.variant.name().into(),
                    factor: None,
                    status: "variant".into(),
                    evaluations: 1,
                    why: absent::why(spec, h, k),
                    numbers: numbers(k),
                    fixes,
                    breaks,
                    unmeasured,
                    reproduced,
                }
            })
            .collect();
        Ok(Study {
            base: numbers(&base),
            base_reproduced: base_rep,
            elasticities: el
                .iter()
                .map(|e| ElasticityRow {
                    parameter: e.param.name().into(),
                    key: e.key.into(),
                    base: opt(e.base),
                    d_h1: opt(e.d_h1),
                    d_h2: opt(e.d_h2),
                    elasticity: opt(e.elasticity),
                    error_estimate: opt(e.error),
                })
                .collect(),
            roots: root_rows,
            variants,
            simulated: [
                ("transition_time_s", src.measured_transition_s),
                ("antisymmetric_period_s", src.simulated.0),
                ("position_amplitude_um", src.simulated.1),
                ("max_speed_um_s", src.simulated.2),
            ]
            .iter()
            .map(|(k, v)| (k.to_string(), *v))
            .collect(),
            transition_offset_periods: src.offset_periods,
            phases,
            wall_s: start.elapsed().as_secs_f64(),
        })
    })
}

/// Cache key of the study (see the module doc): [`crate::revision::key`] of
/// the scene and the judging fields of the claims the study reads
/// (`study::JUDGED`: id, paper value, range, kind, tolerance; not their
/// prose, so an edited explanation does not re-run it).
pub fn cache_key(spec: &StudySpec, claims: &[Claim]) -> String {
    let mut judged = String::new();
    for (id, _) in study::JUDGED {
        let line = match claims.iter().find(|c| c.id == id) {
            Some(c) => format!(
                "claim {id} paper {:?} low {:?} high {:?} kind {:?} tolerance {:?}\n",
                c.paper, c.low, c.high, c.kind, c.tolerance
            ),
            None => format!("claim {id} absent\n"),
        };
        judged.push_str(&line);
    }
    crate::revision::key(
        "porodrop sensitivity study v3",
        &[spec.canonical().as_bytes(), judged.as_bytes()],
    )
}

/// The study of the committed scene, from the cache or computed now;
/// returns it with `(key, hit)`.
pub fn cached(ctx: &Ctx) -> Result<(Study, (String, bool)), FigError> {
    let path = scene_path(ID);
    let text = std::fs::read_to_string(&path)
        .map_err(|e| FigError::Other(format!("cannot read {}: {e}", path.display())))?;
    let spec = StudySpec::from_toml(&text)
        .map_err(|e| FigError::Other(format!("{}: {e}", path.display())))?;
    let claims = load_claims()?.claim;
    let key = cache_key(&spec, &claims);
    let file = ctx.cache.dir(&key).join("sensitivity.json");
    if !ctx.force {
        if let Some(s) = std::fs::read_to_string(&file)
            .ok()
            .and_then(|t| serde_json::from_str::<Study>(&t).ok())
        {
            return Ok((s, (key, true)));
        }
    }
    let s = compute(&spec, &claims, ctx.jobs)?;
    let text = serde_json::to_string_pretty(&s).map_err(|e| FigError::Other(e.to_string()))?;
    crate::io::write_atomic(&file, text.as_bytes())?;
    // Return what a cache hit will read back (serde_json's parser may differ
    // from the printed value in the last bit), so that hit and miss agree.
    let s = serde_json::from_str(&text).map_err(|e| FigError::Other(e.to_string()))?;
    Ok((s, (key, false)))
}

fn str_col(name: &str, v: Vec<String>) -> Column {
    Column::new(name.into(), v)
}

fn f_col(name: &str, v: Vec<Option<f64>>) -> Column {
    Column::new(
        name.into(),
        v.into_iter()
            .map(|x| x.unwrap_or(f64::NAN))
            .collect::<Vec<f64>>(),
    )
}

/// `elasticities.parquet`.
pub fn elasticity_frame(s: &Study) -> Result<DataFrame, FigError> {
    let e = &s.elasticities;
    Ok(DataFrame::new_infer_height(vec![
        str_col("parameter", e.iter().map(|r| r.parameter.clone()).collect()),
        str_col("key", e.iter().map(|r| r.key.clone()).collect()),
        f_col("base", e.iter().map(|r| r.base).collect()),
        f_col("d_h1", e.iter().map(|r| r.d_h1).collect()),
        f_col("d_h2", e.iter().map(|r| r.d_h2).collect()),
        f_col("elasticity", e.iter().map(|r| r.elasticity).collect()),
        f_col(
            "error_estimate",
            e.iter().map(|r| r.error_estimate).collect(),
        ),
    ])?)
}

/// `hypotheses.parquet`: root searches, then variants.
pub fn hypothesis_frame(s: &Study) -> Result<DataFrame, FigError> {
    let rows: Vec<&HypothesisRow> = s.roots.iter().chain(&s.variants).collect();
    let mut cols = vec![
        str_col("claim", rows.iter().map(|r| r.claim.clone()).collect()),
        str_col(
            "parameter",
            rows.iter().map(|r| r.parameter.clone()).collect(),
        ),
        f_col("factor", rows.iter().map(|r| r.factor).collect()),
        str_col("status", rows.iter().map(|r| r.status.clone()).collect()),
        str_col("why", rows.iter().map(|r| r.why.clone()).collect()),
        Column::new(
            "evaluations".into(),
            rows.iter()
                .map(|r| r.evaluations as u64)
                .collect::<Vec<u64>>(),
        ),
        str_col("fixes", rows.iter().map(|r| r.fixes.join(" ")).collect()),
        str_col("breaks", rows.iter().map(|r| r.breaks.join(" ")).collect()),
        str_col(
            "unmeasured",
            rows.iter().map(|r| r.unmeasured.join(" ")).collect(),
        ),
    ];
    for key in KEYS {
        cols.push(f_col(
            key,
            rows.iter()
                .map(|r| r.numbers.get(key).copied().flatten())
                .collect(),
        ));
    }
    Ok(DataFrame::new_infer_height(cols)?)
}

/// The summary: base key numbers, elasticities, the fix table and the variants.
pub fn summary(s: &Study, hit: bool) -> BTreeMap<String, serde_json::Value> {
    let mut m: BTreeMap<String, serde_json::Value> = BTreeMap::new();
    for (k, v) in &s.base {
        m.insert(k.clone(), serde_json::json!(v));
    }
    let mut el = serde_json::Map::new();
    for r in &s.elasticities {
        el.insert(
            format!("{}.{}", r.key, r.parameter),
            serde_json::json!({"value": r.elasticity, "error": r.error_estimate}),
        );
    }
    m.insert("elasticity".into(), serde_json::Value::Object(el));
    let fix = |r: &HypothesisRow| {
        serde_json::json!({
            "factor": r.factor, "status": r.status, "why": r.why, "fixes": r.fixes, "breaks": r.breaks,
            "unmeasured": r.unmeasured,
        })
    };
    let mut roots = serde_json::Map::new();
    for r in &s.roots {
        roots.insert(format!("{}.{}", r.claim, r.parameter), fix(r));
    }
    m.insert("fix".into(), serde_json::Value::Object(roots));
    let mut var = serde_json::Map::new();
    for r in &s.variants {
        let mut o = serde_json::Map::new();
        for (k, v) in &r.numbers {
            o.insert(k.clone(), serde_json::json!(v));
        }
        o.insert("fixes".into(), serde_json::json!(r.fixes));
        o.insert("breaks".into(), serde_json::json!(r.breaks));
        var.insert(r.parameter.clone(), serde_json::Value::Object(o));
    }
    m.insert("variant".into(), serde_json::Value::Object(var));
    m.insert(
        "base_reproduced".into(),
        serde_json::json!(s.base_reproduced),
    );
    let single_fix = s
        .roots
        .iter()
        .filter(|r| r.fixes.contains(&r.claim) && r.breaks.is_empty() && r.unmeasured.is_empty())
        .count();
    m.insert(
        "single_fixes_breaking_nothing".into(),
        serde_json::json!(single_fix),
    );
    m.insert("compute_wall_s".into(), serde_json::json!(s.wall_s));
    m.insert("simulated".into(), serde_json::json!(s.simulated));
    m.insert(
        "transition_offset_periods".into(),
        serde_json::json!(s.transition_offset_periods),
    );
    let ph: serde_json::Map<String, serde_json::Value> = s
        .phases
        .iter()
        .map(|(n, t, m)| (n.clone(), serde_json::json!({"wall_s": t, "maps": m})))
        .collect();
    m.insert("phases".into(), serde_json::Value::Object(ph));
    m.insert("cache_hit".into(), serde_json::json!(hit));
    m
}

/// The flat key numbers for the closing table and the snapshot test.
pub fn flat_numbers(s: &Study) -> BTreeMap<String, f64> {
    let mut out = BTreeMap::new();
    for (k, v) in &s.base {
        if let Some(v) = v {
            out.insert(k.clone(), *v);
        }
    }
    for r in &s.variants {
        for key in [
            "pe_cr_antisymmetric",
            "symmetric_period_s",
            "antisymmetric_period_s",
        ] {
            if let Some(Some(v)) = r.numbers.get(key) {
                out.insert(format!("variant.{}.{key}", r.parameter), *v);
            }
        }
    }
    out
}

/// Every number `tests/expected/sensitivity.toml` guards: the base key
/// numbers, `E.<key>.<parameter>` (elasticities), `fix.<claim>.<parameter>`
/// (factors found), `variant.<name>.<key>` (every finite key number).
pub fn guarded_numbers(s: &Study) -> BTreeMap<String, f64> {
    let mut out = BTreeMap::new();
    for (k, v) in &s.base {
        if let Some(v) = v {
            out.insert(k.clone(), *v);
        }
    }
    for e in &s.elasticities {
        if let Some(v) = e.elasticity {
            out.insert(format!("E.{}.{}", e.key, e.parameter), v);
        }
    }
    for r in &s.roots {
        if let Some(f) = r.factor {
            out.insert(format!("fix.{}.{}", r.claim, r.parameter), f);
        }
    }
    for r in &s.variants {
        for (k, v) in &r.numbers {
            if let Some(v) = v {
                out.insert(format!("variant.{}.{k}", r.parameter), *v);
            }
        }
    }
    out
}

/// The whole target.
pub fn build(ctx: &Ctx) -> Result<Outcome, FigError> {
    let (s, run) = cached(ctx)?;
    let spec_scene = {
        let text =
            std::fs::read_to_string(scene_path(ID)).map_err(|e| FigError::Other(e.to_string()))?;
        StudySpec::from_toml(&text)?.scene()
    };
    let dir = data_dir(ID);
    let ep = dir.join("elasticities.parquet");
    let hp = dir.join("hypotheses.parquet");
    write_frame(&ep, &mut elasticity_frame(&s)?, &spec_scene, ID)?;
    write_frame(&hp, &mut hypothesis_frame(&s)?, &spec_scene, ID)?;
    let stem = figure_dir().join(ID);
    draw::plot(&s, &stem)?;
    let sum = dir.join("summary.json");
    write_summary(&sum, &summary(&s, run.1))?;
    let md = report_path().with_file_name("SENSITIVITY.md");
    crate::io::write_atomic(&md, tables::render(&s).as_bytes())?;
    Ok(Outcome {
        numbers: flat_numbers(&s),
        runs: vec![run],
        paths: vec![
            ep,
            hp,
            stem.with_extension("png"),
            stem.with_extension("svg"),
            sum,
            md,
        ],
    })
}

/// Keep the `Param` names in one place for the figure.
pub fn param_names() -> Vec<&'static str> {
    Param::ALL.iter().map(|p| p.name()).collect()
}

/// Key numbers of a stored row (for tests and the figure).
pub fn row_key_numbers(n: &Numbers) -> KeyNumbers {
    key_numbers_of(n)
}
