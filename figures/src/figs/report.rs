//! The reproduction report `paper/REPRODUCTION.md`, generated (never edited
//! by hand) from `paper/claims.toml` and the figures' `summary.json` files.
//!
//! Every claim names the summary file (relative to the data root) and the key
//! that answers it, how it is judged ([`Kind`]) and a tolerance fixed a priori
//! by how the paper states the number (see `paper/claims.toml`), and the
//! explanation to print when it differs. A claim whose summary does not exist
//! yet (a target not built, e.g. `fig3` before it exists) is listed as "not
//! yet answered".

use super::common::{data_root, git_commit, report_path, workspace_root, FigError, Outcome};
use crate::io::write_atomic;
use serde::Deserialize;
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// How a claim is judged.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Kind {
    /// `|ours - paper| <= tolerance · |paper|`.
    Relative,
    /// `|ours - paper| <= tolerance` (for a paper value of 0).
    Absolute,
    /// `ours` inside `[low, high]` widened by `tolerance · |value|` at each end.
    Range,
    /// `ours < paper`.
    LessThan,
    /// `ours >= paper`.
    AtLeast,
}

/// One quantitative claim of the paper.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Claim {
    /// Stable id, e.g. `fig1.symmetric_period`.
    pub id: String,
    /// What is claimed, in a few words.
    pub statement: String,
    /// Where the paper says it, e.g. "results.tex, Fig. 1 caption".
    pub quote: String,
    /// The paper's value (or bound; the centre of a range).
    pub paper: f64,
    /// Lower end of a range (kind `range`).
    #[serde(default)]
    pub low: Option<f64>,
    /// Upper end of a range (kind `range`).
    #[serde(default)]
    pub high: Option<f64>,
    /// Unit of `paper` and of the key.
    #[serde(default)]
    pub unit: String,
    /// The target whose summary answers it.
    pub target: String,
    /// The summary file, relative to the data root (`fig1/summary.json`).
    pub summary: String,
    /// The key in the summary (dots descend into objects).
    pub key: String,
    /// How it is judged.
    pub kind: Kind,
    /// Tolerance (see [`Kind`]).
    #[serde(default)]
    pub tolerance: f64,
    /// Why ours differs, printed when it does.
    #[serde(default)]
    pub explanation: String,
}

impl Claim {
    /// The paper's value as text (a range as `low–high`, a bound with its sign).
    pub fn paper_text(&self) -> String {
        let f = |v: f64| crate::plot::fmt_tick(v);
        match (self.kind, self.low, self.high) {
            (Kind::Range, Some(a), Some(b)) => format!("{}–{}", f(a), f(b)),
            (Kind::LessThan, _, _) => format!("< {}", f(self.paper)),
            (Kind::AtLeast, _, _) => format!("≥ {}", f(self.paper)),
            _ => f(self.paper),
        }
    }
}

/// A figure shown in the report, with the paper's caption in our words.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FigureEntry {
    /// Target id; the image is `figures/<id>.png`.
    pub id: String,
    /// The paper's figure, e.g. "Fig. 1".
    pub paper_figure: String,
    /// What the paper's caption says, paraphrased.
    pub paper_caption: String,
    /// What our figure shows and how it was made.
    pub ours: String,
    /// Extra images (file stems in `paper/figures/`).
    #[serde(default)]
    pub extra: Vec<String>,
}

/// `paper/claims.toml`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Claims {
    /// The claims, in report order.
    pub claim: Vec<Claim>,
    /// The figures, in report order.
    #[serde(default)]
    pub figure: Vec<FigureEntry>,
}

/// `paper/claims.toml` under the workspace root.
pub fn claims_path() -> PathBuf {
    workspace_root().join("paper").join("claims.toml")
}

/// Parse `paper/claims.toml`.
pub fn load_claims() -> Result<Claims, FigError> {
    let p = claims_path();
    let text = std::fs::read_to_string(&p)
        .map_err(|e| FigError::Other(format!("cannot read {}: {e}", p.display())))?;
    parse_claims(&text).map_err(|e| FigError::Other(format!("{}: {e}", p.display())))
}

/// Parse and check claims text (unique ids; ranges have both ends).
pub fn parse_claims(text: &str) -> Result<Claims, String> {
    let c: Claims = toml::from_str(text).map_err(|e| e.to_string())?;
    let mut seen = std::collections::BTreeSet::new();
    for cl in &c.claim {
        if !seen.insert(cl.id.clone()) {
            return Err(format!("duplicate claim id `{}`", cl.id));
        }
        if cl.kind == Kind::Range && (cl.low.is_none() || cl.high.is_none()) {
            return Err(format!("claim `{}`: kind range needs low and high", cl.id));
        }
        if cl.tolerance.is_nan() || cl.tolerance < 0.0 {
            return Err(format!("claim `{}`: tolerance must be ≥ 0", cl.id));
        }
    }
    Ok(c)
}

/// A judged claim.
#[derive(Debug, Clone, PartialEq)]
pub struct Judged {
    /// Our value, if answered.
    pub ours: Option<f64>,
    /// Relative deviation from the paper (absolute for a paper value of 0;
    /// distance to the nearer end for a range, 0 inside).
    pub deviation: Option<f64>,
    /// "reproduced", "differs" or "not yet answered".
    pub verdict: &'static str,
}

impl Judged {
    /// The deviation as text (`+10.8 %`, or the absolute value for kind absolute).
    pub fn deviation_text(&self) -> String {
        match self.deviation {
            Some(d) => format!("{:+.1} %", 100.0 * d),
            None => "—".into(),
        }
    }
}

/// Judge a claim against our value.
pub fn judge(c: &Claim, ours: Option<f64>) -> Judged {
    let Some(v) = ours.filter(|v| v.is_finite()) else {
        return Judged {
            ours,
            deviation: None,
            verdict: "not yet answered",
        };
    };
    let rel = |p: f64| {
        if p != 0.0 {
            Some((v - p) / p.abs())
        } else {
            None
        }
    };
    let (deviation, ok) = match c.kind {
        Kind::Relative => {
            let d = rel(c.paper);
            (d, d.is_some_and(|d| d.abs() <= c.tolerance))
        }
        Kind::Absolute => (None, (v - c.paper).abs() <= c.tolerance),
        Kind::Range => {
            let (a, b) = (c.low.unwrap_or(c.paper), c.high.unwrap_or(c.paper));
            let d = if v < a {
                (v - a) / a.abs()
            } else if v > b {
                (v - b) / b.abs()
            } else {
                0.0
            };
            (Some(d), d.abs() <= c.tolerance)
        }
        Kind::LessThan => (None, v < c.paper),
        Kind::AtLeast => (None, v >= c.paper),
    };
    Judged {
        ours: Some(v),
        deviation,
        verdict: if ok { "reproduced" } else { "differs" },
    }
}

/// Look up a key (dots descend into objects) in a summary.
/// Booleans count as 1 (true) and 0 (false).
pub fn lookup(summary: &serde_json::Value, key: &str) -> Option<f64> {
    let num = |v: &serde_json::Value| v.as_f64().or_else(|| v.as_bool().map(|b| b as u8 as f64));
    if let Some(v) = summary.get(key) {
        return num(v);
    }
    let mut cur = summary;
    for part in key.split('.') {
        cur = cur.get(part)?;
    }
    num(cur)
}

/// Read a summary file relative to `root`.
pub fn read_summary(root: &Path, rel: &str) -> Option<serde_json::Value> {
    let text = std::fs::read_to_string(root.join(rel)).ok()?;
    serde_json::from_str(&text).ok()
}

fn fmt_value(v: f64) -> String {
    if v == 0.0 {
        "0".into()
    } else if v.abs() < 1e-3 || v.abs() >= 1e5 {
        format!("{v:.2e}")
    } else {
        format!("{:.4}", v)
            .trim_end_matches('0')
            .trim_end_matches('.')
            .to_string()
    }
}

/// Render the report from claims and the summaries under `root`.
pub fn render(claims: &Claims, root: &Path) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "# Reproduction report: Kulawiak, Löber, Bär, Engel (2018)\n\n\
         *Generated by `porodrop figures` / `porodrop figure report` from \
         `paper/claims.toml` and `data/*/summary.json`; do not edit by hand.*\n\n\
         Commit `{}`, solver {} (numerics revision {}).\n",
        git_commit(),
        solver::VERSION,
        solver::SOLVER_REVISION
    );
    let _ = writeln!(
        out,
        "## Claims\n\n\
         Tolerances are fixed a priori by how the paper states a number: 5 % for a \
         value given plainly (\"T_s = 24 s\"), 10 % for one given as approximate \
         (\"≈ 42 µm\", \"about 100 s\"); ranges are widened by the same rule; \
         qualitative statements are judged by the sign or bound named in the row. \
         \"dev\" is the relative deviation from the paper's value (from the nearer \
         end of a range, 0 inside it).\n"
    );
    let _ = writeln!(
        out,
        "| claim | where | paper | ours | dev | verdict |\n|---|---|---|---|---|---|"
    );
    let mut notes = Vec::new();
    for c in &claims.claim {
        let ours = read_summary(root, &c.summary).and_then(|s| lookup(&s, &c.key));
        let j = judge(c, ours);
        let mark = match j.verdict {
            "reproduced" => "reproduced".to_string(),
            "differs" => {
                notes.push((c.id.clone(), c.statement.clone(), c.explanation.clone()));
                format!("**differs** ([note](#{}))", anchor(&c.id))
            }
            v => v.to_string(),
        };
        let _ = writeln!(
            out,
            "| {} (`{}`) | {} | {} | {} | {} | {} |",
            c.statement.replace('|', "\\|"),
            c.id,
            c.quote,
            format!("{} {}", c.paper_text(), c.unit).trim_end(),
            j.ours
                .map(|v| format!("{} {}", fmt_value(v), c.unit)
                    .trim_end()
                    .to_string())
                .unwrap_or_else(|| "—".into()),
            j.deviation_text(),
            mark
        );
    }
    if !notes.is_empty() {
        let _ = writeln!(out, "\n### Where ours differs\n");
        for (id, st, ex) in notes {
            let _ = writeln!(
                out,
                "<a id=\"{}\"></a>**{}** (`{}`): {}\n",
                anchor(&id),
                st,
                id,
                if ex.is_empty() {
                    "no explanation recorded yet."
                } else {
                    ex.as_str()
                }
            );
        }
    }
    let _ = writeln!(out, "## Figures\n");
    for f in &claims.figure {
        let _ = writeln!(out, "### {} — target `{}`\n", f.paper_figure, f.id);
        let _ = writeln!(out, "![{}](figures/{}.png)\n", f.id, f.id);
        for e in &f.extra {
            let _ = writeln!(out, "![{e}](figures/{e}.png)\n");
        }
        let _ = writeln!(
            out,
            "*The paper's caption, in our words:* {}\n",
            f.paper_caption
        );
        let _ = writeln!(out, "*Ours:* {}\n", f.ours);
        if let Some(s) = read_summary(root, &format!("{}/summary.json", f.id)) {
            if let Some(obj) = s.as_object() {
                let nums: Vec<String> = obj
                    .iter()
                    .filter_map(|(k, v)| v.as_f64().map(|x| format!("`{k}` = {}", fmt_value(x))))
                    .collect();
                let _ = writeln!(
                    out,
                    "Key numbers (`data/{}/summary.json`): {}\n",
                    f.id,
                    nums.join(", ")
                );
            }
            if f.id == "fig3" {
                fig3_details(&mut out, &s);
            }
        } else {
            let _ = writeln!(out, "(not built yet)\n");
        }
    }
    bench_section(&mut out, root);
    out
}

/// A JSON value as short text: numbers by [`fmt_value`], strings bare,
/// null / missing as "—".
fn jtext(v: Option<&serde_json::Value>) -> String {
    match v {
        None | Some(serde_json::Value::Null) => "—".into(),
        Some(serde_json::Value::Number(n)) => n.as_f64().map(fmt_value).unwrap_or_default(),
        Some(serde_json::Value::String(s)) => s.clone(),
        Some(serde_json::Value::Bool(b)) => b.to_string(),
        Some(other) => other.to_string(),
    }
}

/// Follow a dotted path into a JSON value.
fn jget<'a>(v: &'a serde_json::Value, path: &str) -> Option<&'a serde_json::Value> {
    path.split('.').try_fold(v, |cur, p| cur.get(p))
}

/// Fig. 3: definitions, class counts and robustness from its summary.
fn fig3_details(out: &mut String, s: &serde_json::Value) {
    let d = |k: &str| jtext(jget(s, &format!("definitions.{k}")));
    let _ = writeln!(
        out,
        "**Definitions** (`definitions` in `data/fig3/summary.json`; \
         `solver::spectrum::excited_modes`). Every cell whose HSS is linearly \
         unstable is run for {} s; the transient rule discards the first {} of \
         the run, so X(0,t) is analysed on the window from {} · t_end to t_end, \
         sampled every {} s. *At rest* (K = 0) if half the peak-to-peak range of \
         X(0,t) in the window is below {} µm. Otherwise the Hann-weighted mean is \
         removed, the periodic Hann window applied and the one-sided power \
         spectrum P_k taken by an exact DFT of the window (no padding); a bin is \
         excited if P_k ≥ {} · max P (k ≥ 1); a *mode* is an excited local \
         maximum, accepted from the strongest down and dropped if closer than {} \
         bins to an accepted one; K is the number of modes, the dominant period \
         that of the strongest mode. Classes: HSS (linearly stable, not \
         simulated), non-moving (K = 0), regular (1 ≤ K ≤ 4), irregular \
         (K ≥ 5), blew-up (run failed). Initial state: the HSS with symmetric \
         and antisymmetric perturbations of amplitude {} and {} (seed {}).\n",
        d("t_end_s"),
        d("transient_fraction"),
        d("transient_fraction"),
        d("sample_s"),
        d("criteria.rest_amplitude_um"),
        d("criteria.relative_power_threshold"),
        d("criteria.resolution_bins"),
        d("initial.symmetric_amplitude"),
        d("initial.antisymmetric_amplitude"),
        d("initial.seed"),
    );
    if let Some(res) = jget(s, "definitions.resolution").and_then(|v| v.as_array()) {
        let bands: Vec<String> = res
            .iter()
            .map(|b| {
                format!(
                    "Pe ≤ {}: N {}, dt {} s",
                    jtext(b.get("pe_max")),
                    jtext(b.get("n")),
                    jtext(b.get("dt_s"))
                )
            })
            .collect();
        let _ = writeln!(
            out,
            "Resolution by Pe band (first band that applies): {}.\n",
            bands.join("; ")
        );
    }
    let classes = ["HSS", "non-moving", "regular", "irregular", "blew-up"];
    let _ = writeln!(
        out,
        "**Class counts.** The paper's range is γ = 1e-7 … 1e-2 kg/s; the rows \
         at γ < 1e-7 (0, 1e-9, 1e-8 kg/s) are *beyond the paper*, which stopped \
         at 1e-7 because its equations lose full rank there; the reduced \
         formulation used here has no rank problem down to γ = 0.\n"
    );
    let _ = writeln!(
        out,
        "| cells | {} | total |\n|---|{}---|",
        classes.join(" | "),
        "---|".repeat(classes.len())
    );
    for (label, key) in [
        ("paper range (1e-7 ≤ γ ≤ 1e-2)", "class_counts_paper_range"),
        ("beyond the paper (γ < 1e-7)", "class_counts_beyond_paper"),
    ] {
        let Some(c) = s.get(key) else { continue };
        let total: f64 = classes
            .iter()
            .filter_map(|k| c.get(*k).and_then(|v| v.as_f64()))
            .sum();
        let cols: Vec<String> = classes.iter().map(|k| jtext(c.get(*k))).collect();
        let _ = writeln!(
            out,
            "| {label} | {} | {} |",
            cols.join(" | "),
            fmt_value(total)
        );
    }
    let _ = writeln!(out);
    let Some(rob) = s.get("robustness").and_then(|v| v.as_object()) else {
        let _ = writeln!(out, "(no robustness study in the summary)\n");
        return;
    };
    let _ = writeln!(
        out,
        "**Robustness** (`robustness` in the summary): how many cells change \
         class when one choice of the classification or the resolution changes, \
         everything else as defined above.\n"
    );
    let _ = writeln!(
        out,
        "| variant | changed / simulated cells | cells that change (γ kg/s, Pe: from → to) |\n|---|---|---|"
    );
    for (k, v) in rob {
        let what = match k.as_str() {
            "threshold_x10" => "spectral threshold ×10 (1e-2)".to_string(),
            "threshold_div10" => "spectral threshold ÷10 (1e-4)".to_string(),
            "window_last_quarter" => {
                "window: last quarter of the run (transient fraction 0.75)".to_string()
            }
            "window_last_three_quarters" => {
                "window: last three quarters (transient fraction 0.25)".to_string()
            }
            "resolution_bins_1" => "mode separation 1 bin".to_string(),
            "resolution_bins_4" => "mode separation 4 bins".to_string(),
            "rest_amplitude_x10" => "rest amplitude ×10 (1e-2 µm)".to_string(),
            "rest_amplitude_div10" => "rest amplitude ÷10 (1e-4 µm)".to_string(),
            "resolution_refined" => format!(
                "resolution: re-run with N + {}, dt × {} at γ = {} (largest change of the \
                 mean speed {} µm/s)",
                jtext(v.get("refined_n_add")),
                jtext(v.get("refined_dt_factor")),
                v.get("gamma_kg_s")
                    .and_then(|g| g.as_array())
                    .map(|g| g
                        .iter()
                        .map(|x| jtext(Some(x)))
                        .collect::<Vec<_>>()
                        .join(", "))
                    .unwrap_or_else(|| "—".into()),
                jtext(v.get("max_abs_mean_speed_change_um_s"))
            ),
            other => format!("`{other}`"),
        };
        let cells: Vec<String> = v
            .get("cells")
            .and_then(|c| c.as_array())
            .map(|c| {
                c.iter()
                    .map(|x| {
                        format!(
                            "{}, {}: {} → {}",
                            jtext(x.get("gamma_kg_s")),
                            jtext(x.get("pe")),
                            jtext(x.get("from")),
                            jtext(x.get("to"))
                        )
                    })
                    .collect()
            })
            .unwrap_or_default();
        let _ = writeln!(
            out,
            "| {what} | {} / {} | {} |",
            jtext(v.get("changed")),
            jtext(v.get("of_simulated")),
            if cells.is_empty() {
                "—".to_string()
            } else {
                cells.join("; ")
            }
        );
    }
    let _ = writeln!(out);
}

/// A period with nine decimals (to show how the two references differ).
fn period9(v: Option<&serde_json::Value>) -> String {
    v.and_then(|x| x.as_f64())
        .map(|x| format!("{x:.9}"))
        .unwrap_or_else(|| "—".into())
}

/// "met" / "not met" / "not evaluated" for an optional boolean.
fn met(v: Option<&serde_json::Value>) -> &'static str {
    match v.and_then(|v| v.as_bool()) {
        Some(true) => "**met**",
        Some(false) => "**not met**",
        None => "not evaluated",
    }
}

/// Step or tolerance of a bench setting object.
fn step_text(v: &serde_json::Value) -> String {
    match v.get("rtol").and_then(|r| r.as_f64()) {
        Some(r) => format!("rtol {}", fmt_value(r)),
        None => format!("dt {} s", jtext(v.get("dt_s"))),
    }
}

/// A bench setting as "scheme, N n, dt … s" from its fields, else its label.
fn setting_text(v: &serde_json::Value) -> String {
    match (v.get("scheme"), v.get("n")) {
        (Some(sc), Some(n)) if !sc.is_null() && !n.is_null() => {
            format!(
                "{}, N {}, {}",
                jtext(Some(sc)),
                jtext(Some(n)),
                step_text(v)
            )
        }
        _ => jtext(v.get("setting")),
    }
}

/// A speed-up factor: whole numbers from 100 up.
fn speedup_text(v: Option<&serde_json::Value>) -> String {
    match v.and_then(|x| x.as_f64()) {
        Some(x) if x >= 100.0 => format!("{x:.0}×"),
        Some(x) => format!("{}×", fmt_value(x)),
        None => "—".into(),
    }
}

/// "Speed against error" from `bench/summary.json`.
fn bench_section(out: &mut String, root: &Path) {
    let _ = writeln!(out, "## Speed against error\n");
    // The full bench if it has run, else the quick one (which `figures` runs).
    let found = [false, true].into_iter().find_map(|quick| {
        let dir = super::common::bench_name(quick);
        read_summary(root, &format!("{dir}/summary.json")).map(|s| (s, quick))
    });
    let Some((s, from_quick)) = found else {
        let _ = writeln!(
            out,
            "(not run yet: `data/bench/summary.json` is missing; `porodrop bench` writes it)\n"
        );
        return;
    };
    let (dir, plot) = (
        super::common::bench_name(from_quick),
        super::common::bench_plot_name(from_quick),
    );
    let quick = s.get("quick").and_then(|v| v.as_bool()).unwrap_or(false);
    if quick {
        let _ = writeln!(
            out,
            "**Quick bench** (`--quick`: N 32/48, reference N 64 at rtol 1e-8, \
             100 s windows, the paper scheme on 10 s, fewer settings): the numbers \
             below are indicative only; the full bench replaces them.\n"
        );
    }
    let _ = writeln!(out, "![work_precision](figures/{plot}.png)\n");
    let _ = writeln!(
        out,
        "Data: `data/{dir}/summary.json` and `data/{dir}/work_precision.parquet` \
         (every setting on every window); bench wall time {} s. Error against \
         the reference = max(err_c, err_u_rel, err_pos_rel): the largest error in \
         c and the relative error in u at the window's end, and the largest \
         relative error of the position X(0,t) over the window's samples; wall \
         time includes set-up (factorisations).\n",
        jtext(s.get("bench_wall_s"))
    );
    let _ = writeln!(
        out,
        "| row | scheme, N, step / tolerance | window | error | wall time (s) | speed-up vs the paper scheme |\n\
         |---|---|---|---|---|---|"
    );
    let window = jget(&s, "paper_own.window_s")
        .and_then(|w| w.as_array())
        .map(|w| format!("paper window {}–{} s", jtext(w.first()), jtext(w.get(1))))
        .unwrap_or_else(|| "paper window".into());
    match s.get("paper_own").filter(|v| !v.is_null()) {
        Some(p) => {
            let _ = writeln!(
                out,
                "| paper scheme at its own settings | paper (Appendix A), N {}, {} | {window} | {} | {} | 1 |",
                jtext(p.get("n")),
                step_text(p),
                jtext(p.get("error")),
                jtext(p.get("wall_s"))
            );
        }
        None => {
            let _ = writeln!(
                out,
                "| paper scheme at its own settings | — | — | not run | — | — |"
            );
        }
    }
    match s.get("fastest_at_paper_error").filter(|v| !v.is_null()) {
        Some(f) => {
            let _ = writeln!(
                out,
                "| fastest at equal or better error | {} | {window} | {} | {} | {} |",
                setting_text(f),
                jtext(f.get("error")),
                jtext(f.get("wall_s")),
                speedup_text(f.get("speedup"))
            );
        }
        None => {
            let _ = writeln!(
                out,
                "| fastest at equal or better error | none at or below the paper scheme's error | {window} | — | — | — |"
            );
        }
    }
    let defaults = s.get("defaults");
    for (label, key, win) in [
        (
            "fastest at error ≤ 1e-6",
            "fastest_antisymmetric_at_1e-6",
            "antisymmetric",
        ),
        (
            "fastest at error ≤ 1e-6",
            "fastest_symmetric_at_1e-6",
            "symmetric",
        ),
        (
            "fastest at error ≤ 1e-4",
            "fastest_irregular_at_1e-4",
            "irregular",
        ),
    ] {
        match defaults.and_then(|d| d.get(key)).filter(|v| !v.is_null()) {
            Some(v) => {
                let _ = writeln!(
                    out,
                    "| {label} | {} | {win} | {} | {} | — (other window) |",
                    setting_text(v),
                    jtext(v.get("error")),
                    jtext(v.get("wall_s"))
                );
            }
            None => {
                let _ = writeln!(
                    out,
                    "| {label} | no setting reached it | {win} | — | — | — |"
                );
            }
        }
    }
    let _ = writeln!(out);

    let _ = writeln!(out, "**Targets.**\n");
    let _ = writeln!(out, "| target | measured | verdict |\n|---|---|---|");
    let speedup = speedup_text(jget(&s, "fastest_at_paper_error.speedup"));
    let _ = writeln!(
        out,
        "| ≥ 1000× faster than the paper scheme at its own settings (N 120, dt 1e-3 s) at equal or better error | speed-up {speedup} ({}: error {} against the paper scheme's {}) | {} |",
        jtext(jget(&s, "fastest_at_paper_error.setting")),
        jtext(jget(&s, "fastest_at_paper_error.error")),
        jtext(jget(&s, "paper_own.error")),
        met(s.get("target_1000x_met"))
    );
    let best = jget(&s, "fig1_4000s.best").filter(|v| !v.is_null());
    let _ = writeln!(
        out,
        "| the 4000 s Fig. 1 scene at relative period error ≤ 1e-6 in ≤ 0.2 s | {} | {} |",
        match best {
            Some(b) => format!(
                "{}: {} s at period error {}",
                jtext(b.get("setting")),
                jtext(b.get("wall_s")),
                jtext(b.get("period_error_rel"))
            ),
            None => "no candidate reached period error ≤ 1e-6".into(),
        },
        met(jget(&s, "fig1_4000s.target_0_2s_met"))
    );
    // The cold `figures` target: its floor is the Fig. 3 sweep, whose cell
    // times (from the run that simulated them) are in fig3/timings.json.
    let t = read_summary(root, "fig3/timings.json");
    let cells = t
        .as_ref()
        .and_then(|t| t.get("sum_of_cell_wall_s_when_simulated"))
        .and_then(|v| v.as_f64());
    let jobs = t
        .as_ref()
        .and_then(|t| t.get("jobs"))
        .and_then(|v| v.as_f64());
    let _ = writeln!(
        out,
        "| `cargo xtask figures` cold (warm build) in ≤ 60 s | {} | {} |",
        match cells {
            Some(c) => format!(
                "the Fig. 3 sweep's cells alone took {} s of cell time when simulated, on {} thread(s); at least half that in wall time on the 2 cores of the issue's machine; see `figures/scenes/fig3_scheme_study.md`",
                fmt_value(c),
                jobs.map(fmt_value).unwrap_or_else(|| "—".into())
            ),
            None => "not evaluated (no fig3/timings.json)".into(),
        },
        match cells {
            Some(c) if c / 2.0 <= 60.0 => "**met** for the sweep's cells on 2 cores",
            Some(_) => "**not met**",
            None => "not evaluated",
        }
    );
    let _ = writeln!(out);
    if let Some(c) = jget(&s, "fig1_4000s.candidates").and_then(|v| v.as_array()) {
        let _ = writeln!(
            out,
            "The 4000 s Fig. 1 candidates (relative error of the period of X(0,t) \
             against the reference):\n\n\
             | setting | period error | wall time (s) | steps | rhs evaluations |\n|---|---|---|---|---|"
        );
        for x in c {
            let _ = writeln!(
                out,
                "| {} | {} | {} | {} | {} |",
                jtext(x.get("setting")),
                jtext(x.get("period_error_rel")),
                jtext(x.get("wall_s")),
                jtext(x.get("steps")),
                jtext(x.get("rhs_evals"))
            );
        }
        let _ = writeln!(out);
    }

    if let Some(r) = s.get("reference") {
        let _ = writeln!(
            out,
            "**Reference** {} at N {}, rtol {}; its error is estimated against a \
             second reference at N {}, rtol {} (the difference, per window). \
             Period of the 4000 s Fig. 1 scene: {} s (second reference {} s).\n",
            jtext(r.get("scheme")),
            jtext(r.get("n")),
            jtext(r.get("rtol")),
            jtext(jget(r, "second.n")),
            jtext(jget(r, "second.rtol")),
            period9(r.get("fig1_4000s_period_s")),
            period9(r.get("fig1_4000s_period_second_s"))
        );
        if let Some(w) = r
            .get("error_estimate_per_window")
            .and_then(|v| v.as_object())
        {
            let _ = writeln!(
                out,
                "| window | error | err_c | err_u_rel | err_pos_rel | err_period_rel |\n|---|---|---|---|---|---|"
            );
            for (name, e) in w {
                let _ = writeln!(
                    out,
                    "| {name} | {} | {} | {} | {} | {} |",
                    jtext(e.get("error")),
                    jtext(e.get("err_c")),
                    jtext(e.get("err_u_rel")),
                    jtext(e.get("err_pos_rel")),
                    jtext(e.get("err_period_rel"))
                );
            }
            let _ = writeln!(out);
        }
    }
    let _ = writeln!(
        out,
        "Largest Lyapunov exponent at the irregular state: {} 1/s (Lyapunov time \
         {} s).\n",
        jtext(s.get("lyapunov_exponent_per_s")),
        jtext(s.get("lyapunov_time_s"))
    );
    if let Some(rows) = s.get("linearised_vs_plain").and_then(|v| v.as_array()) {
        let _ = writeln!(
            out,
            "**Does treating the mechanics implicitly pay?** `ars443-lin` takes the step's \
             whole analytic Jacobian as the implicit part (`ars443-linc` its c–c block; \
             `solver/src/scheme/linearised.rs`), against ars443 with implicit diffusion \
             only, at the same N (— where ars443 never reached that error):\n\n\
             | window | scheme, N, dt | error | wall (s) | ars443 error, same dt | ars443 wall, same dt (s) | ars443 fastest wall at this error (s) |\n\
             |---|---|---|---|---|---|---|"
        );
        for r in rows {
            let _ = writeln!(
                out,
                "| {} | {} N{} dt {} | {} | {} | {} | {} | {} |",
                jtext(r.get("window")),
                jtext(r.get("scheme")),
                jtext(r.get("n")),
                jtext(r.get("dt_s")),
                jtext(r.get("error")),
                jtext(r.get("wall_s")),
                jtext(r.get("ars443_error_same_step")),
                jtext(r.get("ars443_wall_same_step_s")),
                jtext(r.get("ars443_fastest_wall_at_this_error_s")),
            );
        }
        let _ = writeln!(
            out,
            "\nWhy no scheme, the linearised ones included, takes larger steps in the \
             saturated and irregular cells of Fig. 3, and the full-sweep comparisons \
             behind its setting: `figures/scenes/fig3_scheme_study.md`.\n"
        );
    }
    if let Some(d) = defaults.and_then(|v| v.as_object()) {
        let _ = writeln!(
            out,
            "**Scheme of each figure** (read from its scene TOML; `defaults` in the summary):\n\n\
             | figure | in use | measured | reason |\n|---|---|---|---|"
        );
        for (k, v) in d {
            if let Some(used) = v.get("in_use") {
                let measured = match (v.get("measured"), v.get("fastest_at_1e-6")) {
                    (Some(m), Some(f)) => {
                        format!("{}; fastest at 1e-6: {}", jtext(Some(m)), jtext(Some(f)))
                    }
                    (Some(m), None) => jtext(Some(m)),
                    _ => "—".to_string(),
                };
                let _ = writeln!(
                    out,
                    "| {} | {} | {} | {} |",
                    k.replace("_fig", ", fig")
                        .replace("_appendix", ", appendix"),
                    jtext(Some(used)),
                    measured,
                    jtext(v.get("reason"))
                );
            }
        }
        let _ = writeln!(out);
    }
}

fn anchor(id: &str) -> String {
    id.replace('.', "-").to_lowercase()
}

/// Write the report from the summaries under the data root.
pub fn build() -> Result<Outcome, FigError> {
    let claims = load_claims()?;
    let text = render(&claims, &data_root());
    let path = report_path();
    write_atomic(&path, text.as_bytes())?;
    Ok(Outcome {
        numbers: BTreeMap::new(),
        runs: Vec::new(),
        paths: vec![path],
    })
}
