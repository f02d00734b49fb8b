//! Study: the Fig. 3 sweep at another scheme / resolution, written to a
//! separate data root, for comparing classes against the committed sweep.
//! `cargo run --example fig3_study -- SCHEME N_LO DT_LO N_HI DT_HI ROOT JOBS`
use figures::figs::fig3::{rows_frame, sweep, Config, Options};
use std::path::PathBuf;

fn main() {
    let a: Vec<String> = std::env::args().collect();
    let mut cfg = Config::load().expect("fig3.toml");
    cfg.base.run.scheme = a[1].clone();
    cfg.resolution[0].n = a[2].parse().unwrap();
    cfg.resolution[0].dt_s = a[3].parse().unwrap();
    cfg.resolution[1].n = a[4].parse().unwrap();
    cfg.resolution[1].dt_s = a[5].parse().unwrap();
    if let Some(r) = a.get(8) {
        cfg.base.run.rtol = r.parse().unwrap();
        cfg.base.run.atol = r.parse().unwrap();
    }
    let root = PathBuf::from(&a[6]);
    let opts = Options {
        jobs: a[7].parse().unwrap(),
        progress: false,
        refined: false,
        ..Default::default()
    };
    let cells = cfg.cells();
    let sw = sweep(&cfg, &cells, &root.join("cache"), &opts).expect("sweep");
    let mut df = rows_frame(&sw.rows).unwrap();
    figures::io::write_parquet_atomic(&root.join("rows.parquet"), &mut df, &[]).unwrap();
    let cpu: f64 = sw.runs.values().map(|r| r.wall_s).sum();
    println!(
        "wall {:.2} s, cpu {:.2} s, simulated {}",
        sw.wall_s, cpu, sw.simulated
    );
}
