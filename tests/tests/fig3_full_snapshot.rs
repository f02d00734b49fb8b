//! The full Fig. 3 sweep's key numbers as an insta snapshot.
//!
//! The sweep (212 simulated cells of 10 000 s) takes minutes, so this test
//! does not run it: it reads `data/fig3/summary.json` written by
//! `cargo xtask figures` (or `cargo xtask fig3`) and is `#[ignore]`d by
//! default. `.ci/run` runs it right after `cargo xtask figures` with
//! `cargo test -p porodrop-tests --test fig3_full_snapshot -- --ignored`,
//! where it fails if the summary is missing or a number drifted.
//! Speeds are rounded to 0.1 µm/s, periods to 0.5 s, Pe_cr to 0.01.
//!
//! The class counts changed by one cell with ensemble stepping (regular 120
//! -> 119, irregular 35 -> 36 in the paper's range): γ 3.16e-6, Pe 9.5,
//! `K` 4 -> 5 from the summation order alone (the same with and without
//! early exit). It is borderline: in the previous sweep four of the eight
//! analysis variants of the robustness study already classed it irregular,
//! in this one three class it regular (`figures/scenes/fig3_sweep_speed.md`).
//! The sweep takes minutes even batched, so this test stays `#[ignore]`d.

use figures::figs::common::data_dir;

fn num(v: &serde_json::Value, key: &str) -> f64 {
    v[key]
        .as_f64()
        .unwrap_or_else(|| panic!("summary.json has no number `{key}`"))
}

fn round_to(x: f64, step: f64) -> f64 {
    (x / step).round() * step
}

#[test]
#[ignore = "needs data/fig3/summary.json from `cargo xtask figures` (run by .ci/run)"]
fn fig3_full_sweep_key_numbers() {
    let path = data_dir("fig3").join("summary.json");
    let text = std::fs::read_to_string(&path)
        .unwrap_or_else(|e| panic!("{}: {e}; run `cargo xtask fig3` first", path.display()));
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    let counts = |key: &str| {
        let c = &v[key];
        format!(
            "HSS {} non-moving {} regular {} irregular {} blew-up {}",
            c["HSS"], c["non-moving"], c["regular"], c["irregular"], c["blew-up"]
        )
    };
    let out = format!(
        "pe_cr_gamma_1e-5: {:.2}\n\
         pe_cr_symmetric_gamma_1e-5: {:.2}\n\
         class_counts_paper_range: {}\n\
         class_counts_beyond_paper: {}\n\
         pe6.5_mean_speed_between_1e-5_and_5e-4_um_s: {:.2}\n\
         max_speed_pe8.5_um_s: {:.2}\n\
         max_speed_pe12.5_um_s: {:.2}\n\
         gamma_1e-5_first_unstable_period_s: {:.1}\n\
         irregular_cells_gamma_gt_5e-5: {}\n\
         hss_always_stable_gamma_1e-2: {}\n",
        num(&v, "pe_cr_gamma_1e-5"),
        num(&v, "pe_cr_symmetric_gamma_1e-5"),
        counts("class_counts_paper_range"),
        counts("class_counts_beyond_paper"),
        round_to(num(&v, "pe6.5_mean_speed_between_1e-5_and_5e-4_um_s"), 0.1),
        round_to(num(&v, "max_speed_pe8.5_um_s"), 0.1),
        round_to(num(&v, "max_speed_pe12.5_um_s"), 0.1),
        round_to(num(&v, "gamma_1e-5_first_unstable_period_s"), 0.5),
        v["irregular_cells_gamma_gt_5e-5"],
        v["hss_always_stable_gamma_1e-2"],
    );
    insta::assert_snapshot!("fig3_full_sweep", out);
}
