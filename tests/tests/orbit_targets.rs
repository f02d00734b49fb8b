//! The `bifurcation` and `transition` targets' key numbers against
//! `tests/expected/bifurcation.toml` and `tests/expected/transition.toml`
//! (`porodrop_tests::assert_numbers`; each key's tolerance and its basis —
//! the error estimate of that number — are written in the TOML files).
//!
//! Both targets are built cold into a temporary data root, so the numbers
//! are this build's, never a stale cache's.

use figures::figs::common::{Ctx, DATA_DIR_ENV, FIGURE_DIR_ENV, REPORT_ENV};
use figures::targets::build_target;
use porodrop_tests::assert_numbers;

#[test]
fn bifurcation_and_transition_numbers_within_their_error_estimates() {
    let dir = tempfile::tempdir().unwrap();
    let root = dir.path().to_path_buf();
    // Set once, before any target runs, in this test binary only.
    std::env::set_var(DATA_DIR_ENV, root.join("data"));
    std::env::set_var(FIGURE_DIR_ENV, root.join("figures"));
    std::env::set_var(REPORT_ENV, root.join("REPRODUCTION.md"));
    let ctx = Ctx::new(false, 2, false);
    for id in ["bifurcation", "transition"] {
        let out = build_target(id, &ctx).unwrap();
        let checked = assert_numbers(id, &out.numbers);
        assert!(checked >= 5, "{id}: only {checked} keys checked");
    }
}
