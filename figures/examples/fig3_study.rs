//! Study: the Fig. 3 sweep at another scheme, resolution or tolerance,
//! written to a separate data root, and its class changes against the
//! committed sweep (`data/fig3/phase_diagram.parquet`, from `cargo xtask
//! fig3`).
//!
//! ```text
//! cargo run --example fig3_study -- SCHEME N_LO DT_LO N_HI DT_HI ROOT JOBS [RTOL]
//! ```
//!
//! `N_LO, DT_LO` replace the first resolution band of
//! `figures/scenes/fig3.toml` (Pe <= 10), `N_HI, DT_HI` the second; `RTOL`
//! (also used as `atol`) sets the tolerance of adaptive schemes. Prints the
//! wall time, the summed cell time (CPU seconds), the class counts and every
//! cell whose class differs from the committed sweep, with `K`.

use figures::figs::fig3::{frame_rows, rows_frame, sweep, Class, Config, Options};
use figures::io::{read_parquet, write_parquet_atomic};
use std::collections::BTreeMap;
use std::path::PathBuf;

fn arg<T: std::str::FromStr>(a: &[String], i: usize, what: &str) -> T {
    a.get(i)
        .and_then(|s| s.parse().ok())
        .unwrap_or_else(|| panic!("argument {i} ({what}) missing or malformed"))
}

fn main() {
    let a: Vec<String> = std::env::args().collect();
    let mut cfg = Config::load().expect("figures/scenes/fig3.toml");
    cfg.base.run.scheme = a.get(1).expect("SCHEME").clone();
    cfg.resolution[0].n = arg(&a, 2, "N_LO");
    cfg.resolution[0].dt_s = arg(&a, 3, "DT_LO");
    cfg.resolution[1].n = arg(&a, 4, "N_HI");
    cfg.resolution[1].dt_s = arg(&a, 5, "DT_HI");
    if a.len() > 8 {
        let r: f64 = arg(&a, 8, "RTOL");
        cfg.base.run.rtol = r;
        cfg.base.run.atol = r;
    }
    let root = PathBuf::from(a.get(6).expect("ROOT"));
    let opts = Options {
        jobs: arg(&a, 7, "JOBS"),
        progress: false,
        refined: false,
        ..Default::default()
    };
    let cells = cfg.cells();
    let sw = sweep(&cfg, &cells, &root.join("cache"), &opts).expect("sweep");
    let mut df = rows_frame(&sw.rows).expect("rows");
    write_parquet_atomic(&root.join("rows.parquet"), &mut df, &[]).expect("write");
    let cpu: f64 = sw.runs.values().map(|r| r.wall_s).sum();
    println!(
        "wall {:.1} s, summed cell time {cpu:.1} s, simulated {}",
        sw.wall_s, sw.simulated
    );
    let mut counts: BTreeMap<&str, usize> = BTreeMap::new();
    for r in &sw.rows {
        *counts.entry(r.class.label()).or_default() += 1;
    }
    println!("classes {counts:?}");
    let committed = figures::figs::common::data_dir("fig3").join("phase_diagram.parquet");
    let Ok((df, _)) = read_parquet(&committed) else {
        println!("no {} to compare with", committed.display());
        return;
    };
    let old = frame_rows(&df).expect("committed rows");
    let mut changes = 0;
    for (o, r) in old.iter().zip(&sw.rows) {
        assert_eq!((o.gamma_kg_s, o.pe), (r.gamma_kg_s, r.pe), "cell order");
        if o.class != r.class {
            changes += 1;
            println!(
                "  gamma {:.3e} Pe {}: {} (K {:?}) -> {} (K {:?})",
                o.gamma_kg_s,
                o.pe,
                o.class.label(),
                o.k_modes,
                r.class.label(),
                r.k_modes
            );
        }
    }
    let blew = sw.rows.iter().filter(|r| r.class == Class::BlewUp).count();
    println!(
        "{changes} class changes of {} cells ({blew} blew up)",
        old.len()
    );
}
