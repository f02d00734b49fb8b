//! The orbit section of the full bench (`figures::bench::orbit`) run alone:
//! `cargo test -p porodrop-tests --test orbit_bench_section -- --ignored
//! --nocapture` prints its markdown table. Ignored by default (it times
//! three repeats of five orbit solves and one γ row of continuation, about
//! 30 s of CPU). It checks what the table claims: every row's leading
//! moduli agree across the dense and the cheap solver within the cheap
//! one's error estimate plus 1e-8 (the two solutions' distance; see
//! `tests/tests/orbit_leading.rs`), and the continuation row has points.

use serde_json::Value;

#[test]
#[ignore]
fn orbit_bench_section_runs_and_its_rows_agree() {
    let block = figures::bench::orbit::run(&|m| eprintln!("{m}")).unwrap();
    println!("{}", figures::bench::orbit::report_table(&block));
    let rows = block["rows"].as_array().unwrap();
    let row = |name: &str| -> &Value { rows.iter().find(|r| r["row"] == name).unwrap() };
    for b in ["symmetric", "antisymmetric"] {
        let (d, c) = (row(&format!("{b}_dense")), row(&format!("{b}_leading")));
        for (dk, ck) in [
            ("lead_sym_modulus", "lead_sym"),
            ("lead_anti_modulus", "lead_anti"),
        ] {
            let dm = d[dk].as_f64().unwrap();
            let cm = c[ck]["modulus"].as_f64().unwrap();
            let err = c[ck]["error"].as_f64().unwrap();
            assert!(
                (dm - cm).abs() <= err + 1e-8,
                "{b} {dk}: {dm} vs {cm} ± {err}"
            );
        }
    }
    let full = row("antisymmetric_dense_full_period");
    let half = row("antisymmetric_dense");
    for k in ["lead_sym_modulus", "lead_anti_modulus"] {
        let (a, b) = (full[k].as_f64().unwrap(), half[k].as_f64().unwrap());
        assert!(
            (a - b).abs() <= 1e-8,
            "{k}: full period {a} vs half period {b}"
        );
    }
    assert!(row("continuation_row")["points"].as_u64().unwrap() > 10);
}
