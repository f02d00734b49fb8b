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
            "| {} (`{}`) | {} | {} {} | {} | {} | {} |",
            c.statement.replace('|', "\\|"),
            c.id,
            c.quote,
            c.paper_text(),
            c.unit,
            j.ours
                .map(|v| format!("{} {}", fmt_value(v), c.unit))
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
        } else {
            let _ = writeln!(out, "(not built yet)\n");
        }
    }
    out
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
