//! The full Fig. 3 sweep's key numbers, as an ordinary test of
//! `cargo test --workspace`.
//!
//! **What runs.** The committed sweep itself (`figures::figs::fig3::build`,
//! 304 cells, 212 of them simulated for 10 000 s in ensemble batches, on all
//! CPUs), writing `data/fig3/` as `cargo xtask fig3` does. It shares the
//! figures' caches under `data/cache/`: a cell is keyed by the SHA-256 of its
//! stepping path, the early-exit criteria, the solver's *source hash*
//! (`solver::SOLVER_REVISION`, taken at build time) and the cell scene, and
//! the derived rows, line and robustness study by the same hash and the
//! sweep's TOML, so a cache hit is always a result of this code. Cold it is
//! the sweep's cost (about a minute on 2 cores); after `cargo xtask figures`
//! or a previous test run it is a few tenths of a second, and a later
//! `cargo xtask figures` re-uses what this test computed.
//!
//! **What is checked** (`tests/expected/fig3_full.toml`, one tolerance per
//! key with its basis, `porodrop_tests::assert_numbers`):
//! - the class counts in and beyond the paper's range with the listed
//!   borderline cells left out, exactly (any other class change fails);
//! - every listed borderline cell still moves and still straddles the
//!   regular/irregular boundary (below);
//! - Pe_cr at γ 1e-5 (overall, symmetric, antisymmetric) within the
//!   bisection tolerance of `[stability]`;
//! - the speeds and period the paper's claims cite, each within the spread
//!   measured between builds that differ only in summation order.
//!
//! **Borderline cells** ([`BORDERLINE`]). γ 3.16e-6, Pe 9.5 has `K` on the
//! boundary between regular (`K <= 4`) and irregular (`K >= 5`), and its
//! `K` is not a reproducible number: builds that differ only in summation
//! order gave `K` 4 (main's one-cell driver of stop 13, the merged build),
//! 5 (the ensemble build of stop 13) and 6 (faer's mat-vec in
//! `solver::linalg::Dense::apply_into`), and the robustness study's
//! analysis variants give `K` 1 to 21 on one series. No tolerance on `K`
//! can come from an error estimate, so the test checks what the exclusion
//! rests on: the cell moves (`K >= 1` under the committed analysis) and it
//! straddles the boundary (among the analysis variants of the robustness
//! study, re-analysed from the cached series, at least one gives regular
//! and one irregular). It prints its `K` and class under each variant, is
//! left out of the exact class counts, and must return to them if it stops
//! straddling.

use figures::figs::common::{data_dir, Ctx};
use figures::figs::fig3::{self, analyse, frame_rows, load_cell, Analysis, Class, Config};
use std::collections::BTreeMap;

/// Cells whose `K` sits on the regular/irregular boundary: `(γ kg/s, Pe)`.
const BORDERLINE: [(f64, f64); 1] = [(3.1622776601683795e-6, 9.5)];

fn is_borderline(gamma: f64, pe: f64) -> bool {
    BORDERLINE
        .iter()
        .any(|&(g, p)| (gamma - g).abs() <= 1e-9 * g && (pe - p).abs() < 1e-9)
}

fn num(v: &serde_json::Value, key: &str) -> f64 {
    v[key]
        .as_f64()
        .unwrap_or_else(|| panic!("summary.json has no number `{key}`"))
}

/// The robustness study's analysis variants (as in
/// `figures/src/figs/fig3/robustness.rs`), by name.
fn variants(base: Analysis) -> Vec<(&'static str, Analysis)> {
    let c = base.criteria;
    let with = |f: &dyn Fn(&mut Analysis)| {
        let mut a = base;
        f(&mut a);
        a
    };
    vec![
        ("committed", base),
        (
            "threshold_x10",
            with(&|a| a.criteria.relative_power_threshold = 10.0 * c.relative_power_threshold),
        ),
        (
            "threshold_div10",
            with(&|a| a.criteria.relative_power_threshold = 0.1 * c.relative_power_threshold),
        ),
        (
            "rest_amplitude_x10",
            with(&|a| a.criteria.rest_amplitude_um = 10.0 * c.rest_amplitude_um),
        ),
        (
            "rest_amplitude_div10",
            with(&|a| a.criteria.rest_amplitude_um = 0.1 * c.rest_amplitude_um),
        ),
        (
            "resolution_bins_1",
            with(&|a| a.criteria.resolution_bins = 1.0),
        ),
        (
            "resolution_bins_4",
            with(&|a| a.criteria.resolution_bins = 4.0),
        ),
        (
            "window_last_quarter",
            with(&|a| a.transient_fraction = 0.75),
        ),
        (
            "window_last_three_quarters",
            with(&|a| a.transient_fraction = 0.25),
        ),
    ]
}

#[test]
fn fig3_full_sweep_key_numbers() {
    let jobs = std::thread::available_parallelism().map_or(1, |n| n.get());
    let out = fig3::build(&Ctx::new(false, jobs, false)).expect("the Fig. 3 sweep runs");
    let simulated = out.runs.iter().filter(|r| !r.1).count();
    eprintln!(
        "fig3 sweep: {} simulated now, {} from the cache",
        simulated,
        out.runs.len() - simulated
    );

    let dir = data_dir("fig3");
    let text = std::fs::read_to_string(dir.join("summary.json")).expect("summary.json");
    let v: serde_json::Value = serde_json::from_str(&text).expect("summary.json parses");
    let (df, _) = figures::io::read_parquet(&dir.join("phase_diagram.parquet")).expect("rows");
    let rows = frame_rows(&df).expect("phase_diagram.parquet has the documented schema");
    assert_eq!(rows.len(), 304, "the committed grid has 304 cells");

    let mut ours = BTreeMap::new();
    // Class counts without the borderline cells.
    for paper in [true, false] {
        for k in Class::ALL {
            let n = rows
                .iter()
                .filter(|r| r.class == k && r.beyond_paper != paper)
                .filter(|r| !is_borderline(r.gamma_kg_s, r.pe))
                .count();
            let range = if paper { "paper_range" } else { "beyond_paper" };
            ours.insert(format!("count_{range}_{}", k.label()), n as f64);
        }
    }
    // The borderline cells: K and class, under every analysis variant.
    let cfg = Config::load().expect("fig3 config");
    let cache = figures::figs::common::data_root()
        .join("cache")
        .join("fig3");
    for &(g, pe) in &BORDERLINE {
        let row = rows
            .iter()
            .find(|r| is_borderline(r.gamma_kg_s, r.pe) && (r.gamma_kg_s - g).abs() <= 1e-9 * g)
            .expect("borderline cell in the grid");
        assert!(
            row.pe == pe,
            "borderline cell γ {g:e} Pe {pe}: found Pe {}",
            row.pe
        );
        let key = format!("borderline.gamma_{g:.3e}_pe_{pe}");
        ours.insert(
            format!("{key}.moving"),
            f64::from(u8::from(matches!(
                row.class,
                Class::Regular | Class::Irregular
            ))),
        );
        let run = load_cell(
            &cache,
            &cfg.cell_scene(row.gamma_kg_s, row.pe),
            cfg.early_exit.as_ref(),
        )
        .expect("the borderline cell's series is in the cell cache");
        let (mut regular, mut irregular) = (false, false);
        for (name, a) in variants(cfg.analysis) {
            let n = analyse(&run, cfg.base.run.t_end_s, &a).expect("analysis");
            eprintln!(
                "borderline γ {g:.3e} Pe {pe}: {name:<28} K {:?} class {}",
                n.k_modes,
                n.class.label()
            );
            regular |= n.class == Class::Regular;
            irregular |= n.class == Class::Irregular;
        }
        ours.insert(
            format!("{key}.straddles"),
            f64::from(u8::from(regular && irregular)),
        );
    }
    for key in [
        "pe_cr_gamma_1e-5",
        "pe_cr_symmetric_gamma_1e-5",
        "pe_cr_antisymmetric_gamma_1e-5",
        "pe6.5_mean_speed_between_1e-5_and_5e-4_um_s",
        "max_speed_pe8.5_um_s",
        "max_speed_pe12.5_um_s",
        "gamma_1e-5_first_unstable_period_s",
        "irregular_cells_gamma_gt_5e-5",
    ] {
        ours.insert(key.to_string(), num(&v, key));
    }
    // The speed and period tolerances are those of regular cells: check the
    // cells they come from are regular.
    let class_at = |g: f64, pe: f64| {
        rows.iter()
            .find(|r| (r.gamma_kg_s - g).abs() <= 1e-9 * g && (r.pe - pe).abs() < 1e-9)
            .map(|r| r.class)
    };
    for pe in [8.5, 12.5] {
        let g = num(&v, &format!("max_speed_pe{pe}_at_gamma_kg_s"));
        assert_eq!(
            class_at(g, pe),
            Some(Class::Regular),
            "max speed at Pe {pe} (γ {g:e}): the tolerance assumes a regular cell"
        );
    }
    let pe1 = num(&v, "gamma_1e-5_first_unstable_pe");
    assert_eq!(class_at(1e-5, pe1), Some(Class::Regular), "γ 1e-5 Pe {pe1}");
    let hss = v["hss_always_stable_gamma_1e-2"]
        .as_bool()
        .expect("hss_always_stable_gamma_1e-2 is a bool");
    ours.insert(
        "hss_always_stable_gamma_1e-2".into(),
        f64::from(u8::from(hss)),
    );
    for (k, x) in &ours {
        eprintln!("{k:<56} {x:.12e}");
    }
    let checked = porodrop_tests::assert_numbers("fig3_full", &ours);
    assert!(
        checked >= 20,
        "only {checked} keys in tests/expected/fig3_full.toml"
    );
}
