//! End to end: every figure target except the phase diagram (fig1, fig2,
//! fig4, fig5, appendix_b) and the report, built once into a temporary data
//! root (about 30 s of simulation on one core). Then: each target's key
//! numbers against `tests/expected/<target>.toml` (a tolerance per key from
//! its error estimate; `porodrop_tests::assert_numbers`); a
//! second build is all cache hits; every claim of `paper/claims.toml` whose
//! target is registered is answered by a key of its summary; every Parquet
//! file written has the provenance metadata and only columns documented in
//! `data/README.md`; the report lists every claim.

use figures::figs::common::{Ctx, Outcome, DATA_DIR_ENV, FIGURE_DIR_ENV, REPORT_ENV};
use figures::figs::{report, FIGURES, STANDALONE};
use figures::io::read_parquet;
use figures::targets::build_target;
use porodrop_tests::assert_numbers;
use std::collections::BTreeMap;
use std::path::PathBuf;
use std::sync::OnceLock;

/// Targets built here (fig3 has its own tests: its sweep is long).
const BUILT: [&str; 5] = ["fig1", "fig2", "fig4", "fig5", "appendix_b"];

struct Built {
    root: PathBuf,
    first: BTreeMap<String, Outcome>,
    second: BTreeMap<String, Outcome>,
    _dir: tempfile::TempDir,
}

fn built() -> &'static Built {
    static B: OnceLock<Built> = OnceLock::new();
    B.get_or_init(|| {
        let dir = tempfile::tempdir().unwrap();
        let root = dir.path().to_path_buf();
        // Set once, before any target runs, in this test binary only.
        std::env::set_var(DATA_DIR_ENV, root.join("data"));
        std::env::set_var(FIGURE_DIR_ENV, root.join("figures"));
        std::env::set_var(REPORT_ENV, root.join("REPRODUCTION.md"));
        let ctx = Ctx::new(false, 2, false);
        let run = |ctx: &Ctx| {
            BUILT
                .iter()
                .map(|id| (id.to_string(), build_target(id, ctx).unwrap()))
                .collect::<BTreeMap<_, _>>()
        };
        let first = run(&ctx);
        let second = run(&ctx);
        build_target("report", &ctx).unwrap();
        Built {
            root,
            first,
            second,
            _dir: dir,
        }
    })
}

#[test]
fn second_build_is_all_cache_hits_with_equal_numbers() {
    let b = built();
    for id in BUILT {
        assert!(!b.first[id].runs.is_empty(), "{id} used no run");
        assert!(b.second[id].all_hits(), "{id}: {:?}", b.second[id].runs);
        assert_eq!(b.first[id].numbers, b.second[id].numbers, "{id}");
    }
    // fig1 simulates; fig2, fig5 and appendix_b reuse its run.
    assert!(!b.first["fig1"].all_hits());
    let k1 = &b.first["fig1"].runs[0].0;
    for id in ["fig2", "fig5", "appendix_b"] {
        assert!(b.first[id].all_hits(), "{id} re-simulated Fig. 1's run");
        assert_eq!(&b.first[id].runs[0].0, k1);
    }
}

/// Each figure's key numbers against `tests/expected/<figure>.toml`: a
/// tolerance per key from that number's error estimate (the file states
/// each basis), plus the bounds the claims rest on.
#[test]
fn fig1_stability_numbers() {
    assert_numbers("fig1_stability", &built().first["fig1"].numbers);
}

#[test]
fn fig2_key_numbers() {
    let n = &built().first["fig2"].numbers;
    assert!(n["symmetric_phase_max_speed_um_s"] < 0.05);
    assert_numbers("fig2", n);
}

#[test]
fn fig4_key_numbers() {
    let n = &built().first["fig4"].numbers;
    // Chaotic: individual trajectories are not robust, so only the class,
    // statistics and the exponent's sign are guarded (tolerances in the file).
    assert!(n["excited_modes_k"] >= 5.0, "K = {}", n["excited_modes_k"]);
    assert!(n.get("lyapunov_per_s").is_some_and(|l| *l > 0.0), "{n:?}");
    assert_numbers("fig4", n);
}

#[test]
fn fig5_key_numbers() {
    let n = &built().first["fig5"].numbers;
    assert!(n["net_velocity_um_s"].abs() < 1e-3);
    assert!(n["mean_gel_velocity_um_s"].abs() < 1e-2);
    assert_numbers("fig5", n);
}

#[test]
fn appendix_b_key_numbers() {
    assert_numbers("appendix_b", &built().first["appendix_b"].numbers);
}

#[test]
fn every_claim_of_a_built_target_is_answered() {
    let b = built();
    let claims = report::load_claims().unwrap();
    let registered: Vec<&str> = FIGURES.iter().chain(STANDALONE).map(|f| f.id).collect();
    let mut checked = 0;
    for c in &claims.claim {
        assert!(
            registered.contains(&c.target.as_str()),
            "claim {} names unknown target {}",
            c.id,
            c.target
        );
        if !BUILT.contains(&c.target.as_str()) {
            continue;
        }
        let s = report::read_summary(&b.root.join("data"), &c.summary)
            .unwrap_or_else(|e| panic!("claim {}: {e}", c.id))
            .unwrap_or_else(|| panic!("claim {}: no summary {}", c.id, c.summary));
        assert!(
            report::lookup(&s, &c.key).is_some(),
            "claim {}: key {} missing from {}",
            c.id,
            c.key,
            c.summary
        );
        checked += 1;
    }
    assert!(checked >= 15, "only {checked} claims checked");
    let text = std::fs::read_to_string(b.root.join("REPRODUCTION.md")).unwrap();
    for c in &claims.claim {
        assert!(
            text.contains(&format!("`{}`", c.id)),
            "report lacks {}",
            c.id
        );
    }
}

fn documented_columns() -> Vec<String> {
    let readme = std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../data/README.md"),
    )
    .unwrap();
    readme
        .lines()
        .filter_map(|l| l.strip_prefix("- `"))
        .filter_map(|l| l.split('`').next())
        .map(str::to_string)
        .collect()
}

#[test]
fn parquet_files_have_documented_schema_and_provenance() {
    let b = built();
    let documented = documented_columns();
    let mut files = Vec::new();
    let mut stack = vec![b.root.join("data")];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else if p.extension().is_some_and(|x| x == "parquet") {
                files.push(p);
            }
        }
    }
    assert!(files.len() >= 12, "{files:?}");
    for f in &files {
        let (df, meta) = read_parquet(f).unwrap();
        for key in [
            "porodrop.figure",
            "porodrop.version",
            "porodrop.git_commit",
            "porodrop.scene_toml",
        ] {
            assert!(
                meta.iter().any(|(k, _)| k == key),
                "{}: no {key}",
                f.display()
            );
        }
        let scene = &meta
            .iter()
            .find(|(k, _)| k == "porodrop.scene_toml")
            .unwrap()
            .1;
        solver::Scene::from_toml(scene).unwrap();
        for name in df.get_column_names() {
            assert!(
                documented.iter().any(|d| d == name.as_str()),
                "{}: column `{name}` is not documented in data/README.md",
                f.display()
            );
        }
    }
    // One explicit schema: Fig. 2's snapshots.
    let (df, _) = read_parquet(&b.root.join("data/fig2/snapshots.parquet")).unwrap();
    let names: Vec<String> = df
        .get_column_names()
        .iter()
        .map(|s| s.to_string())
        .collect();
    assert_eq!(
        names,
        [
            "panel",
            "t_s",
            "x_um",
            "c",
            "tension_gradient_kg_um2_s2",
            "w_um_s",
            "droplet_velocity_um_s"
        ]
    );
    assert_eq!(df.height(), 4 * 64);
}

#[test]
fn every_figure_has_its_images() {
    let b = built();
    for id in BUILT {
        for ext in ["png", "svg"] {
            let p = b.root.join("figures").join(format!("{id}.{ext}"));
            assert!(
                p.metadata().map(|m| m.len() > 1000).unwrap_or(false),
                "{}",
                p.display()
            );
        }
    }
}

/// The report as a replication article: its sections in order, the verdict
/// counted from this build (claims of the targets not built here are not
/// yet answered, and the line names those targets), every part of the
/// paper in the coverage table, every uncovered statement and every
/// obstacle rendered.
#[test]
fn the_report_is_a_replication_article() {
    let b = built();
    let claims = report::load_claims().unwrap();
    let text = std::fs::read_to_string(b.root.join("REPRODUCTION.md")).unwrap();
    let mut at = 0;
    for heading in [
        "**A replication of** ",
        "## Verdict",
        "## Coverage",
        "### What is not reproduced",
        "## Obstacles",
        "## Method",
        "## Results",
        "### Claims",
        "### Figures",
        "### Speed against error",
        "## Computational environment",
        "## How to re-run",
    ] {
        let k = text[at..]
            .find(heading)
            .unwrap_or_else(|| panic!("`{heading}` missing or out of order"));
        at += k + heading.len();
    }
    assert!(text.contains(&claims.paper.title), "no title");
    assert!(text.contains("arXiv:1803.00337"), "no reference");
    // Counted here from the claims file and the targets this test built.
    let unbuilt: std::collections::BTreeSet<&str> = claims
        .claim
        .iter()
        .map(|c| c.target.as_str())
        .filter(|t| !BUILT.contains(t))
        .collect();
    let open = claims
        .claim
        .iter()
        .filter(|c| unbuilt.contains(c.target.as_str()))
        .count();
    let names: Vec<String> = unbuilt.iter().map(|t| format!("`{t}`")).collect();
    let expected = format!(
        "Of {} claims checked against the paper, ",
        claims.claim.len()
    );
    assert!(text.contains(&expected), "no `{expected}`");
    let expected = format!(
        "{open} not yet answered (targets not built: {})",
        names.join(", ")
    );
    assert!(text.contains(&expected), "no `{expected}`");
    assert!(text.contains("**Partial replication.**"));
    for p in &claims.part {
        assert!(
            text.contains(&format!("| {} | {} |", p.label, p.what)),
            "coverage lacks part {}",
            p.id
        );
    }
    for n in &claims.not_covered {
        assert!(text.contains(&n.statement), "lacks `{}`", n.statement);
    }
    for o in &claims.obstacle {
        assert!(
            text.contains(&format!("<a id=\"obstacle-{}\"></a>**{}.**", o.id, o.title)),
            "lacks obstacle {}",
            o.id
        );
    }
    assert!(text.contains("| licence | MIT |"));
    assert!(text.contains("| compiler of this binary | rustc "));
    assert!(text.contains("cargo xtask figures"));
}
