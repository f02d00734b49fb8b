//! A small Fig. 3 sweep through the same code path as the full target
//! (config parsing, stability, cache, classifier, Parquet, summary, plot):
//! 3 γ × 3 Pe cells, 2000 s runs at N = 24. Checks that the Parquet file is
//! byte-identical with 1 and 2 threads, that shard + merge reproduces it, that
//! a second run is all cache hits, and snapshots classes and speeds rounded
//! to what they mean (speeds to 0.1 µm/s, periods to 1 s).

use figures::figs::fig3::{self, Config, Options, Paths, Shard};
use figures::io::read_parquet;
use std::path::Path;

const CONFIG: &str = r#"
[base.initial]
symmetric_amplitude = 1e-3
antisymmetric_amplitude = 1e-3
seed = 1

[base.run]
scheme = "ars443"
dt_s = 0.1
t_end_s = 2000.0
sample_s = 1.0

[grid]
gamma_kg_s = [1e-5, 1e-3]
beyond_paper_gamma_kg_s = [0.0]
pe_min = 5.0
pe_max = 7.0
pe_step = 1.0

[[resolution]]
pe_max = 7.0
n = 24
dt_s = 0.1

[analysis]
transient_fraction = 0.5
[analysis.criteria]
relative_power_threshold = 1e-3
rest_amplitude_um = 1e-3
resolution_bins = 2.0

[stability]
n = 24
pe_lo = 0.0
pe_hi = 20.0
scan_step = 0.5
tol = 1e-3
points_per_decade = 1
gamma_min_kg_s = 1e-6
gamma_max_kg_s = 1e-2

[robustness]
refined_gamma_kg_s = []
n_add = 8
dt_factor = 0.5
"#;

fn opts(jobs: usize) -> Options {
    Options {
        jobs,
        progress: false,
        ..Options::default()
    }
}

fn run_in(root: &Path, jobs: usize) -> fig3::Report {
    let cfg = Config::from_toml(CONFIG).unwrap();
    fig3::run(&cfg, CONFIG, &Paths::under(root), &opts(jobs)).unwrap()
}

fn bytes(root: &Path) -> Vec<u8> {
    std::fs::read(root.join("fig3").join("phase_diagram.parquet")).unwrap()
}

#[test]
fn small_sweep_is_deterministic_shardable_cached_and_snapshotted() {
    let a = tempfile::tempdir().unwrap();
    let b = tempfile::tempdir().unwrap();
    let c = tempfile::tempdir().unwrap();
    let first = run_in(a.path(), 1);
    assert!(first.simulated > 0 && first.hits == 0);
    let second = run_in(b.path(), 2);
    assert_eq!(second.simulated, first.simulated);
    assert_eq!(bytes(a.path()), bytes(b.path()), "1 vs 2 threads");

    // A second run in the same place is all cache hits, same bytes.
    let again = run_in(a.path(), 2);
    assert_eq!((again.simulated, again.hits), (0, first.simulated));
    assert_eq!(bytes(a.path()), bytes(b.path()));

    // Shards 0/2 and 1/2, then merge.
    let cfg = Config::from_toml(CONFIG).unwrap();
    let pc = Paths::under(c.path());
    for index in 0..2 {
        let mut o = opts(1);
        o.shard = Some(Shard { index, count: 2 });
        let r = fig3::run(&cfg, CONFIG, &pc, &o).unwrap();
        assert!(pc.shard(Shard { index, count: 2 }).exists(), "{r:?}");
    }
    assert!(!c.path().join("fig3").join("phase_diagram.parquet").exists());
    fig3::merge_shards(&cfg, CONFIG, &pc, &opts(1), 2).unwrap();
    assert_eq!(bytes(c.path()), bytes(a.path()), "shard + merge");
    // A merge with a missing shard is refused.
    assert!(fig3::merge_shards(&cfg, CONFIG, &pc, &opts(1), 3).is_err());

    // Outputs exist; timings are kept out of the Parquet file.
    for f in ["summary.json", "timings.json", "pe_cr.parquet"] {
        assert!(a.path().join("fig3").join(f).exists(), "{f}");
    }
    assert!(a.path().join("figures").join("fig3.png").exists());
    let (df, _) = read_parquet(&a.path().join("fig3").join("phase_diagram.parquet")).unwrap();
    assert!(df.column("wall_s").is_err());
    let rows = fig3::frame_rows(&df).unwrap();
    assert_eq!(rows.len(), 9);

    let mut text = String::new();
    for r in &rows {
        text.push_str(&format!(
            "gamma {:e} pe {:.1}{}: {} K={} speed={} period={}\n",
            r.gamma_kg_s,
            r.pe,
            if r.beyond_paper {
                " (beyond paper)"
            } else {
                ""
            },
            r.class.label(),
            r.k_modes.map(|k| k.to_string()).unwrap_or("-".into()),
            r.mean_speed_um_s
                .map(|v| format!("{v:.1}"))
                .unwrap_or("-".into()),
            r.dominant_period_s
                .map(|v| format!("{v:.0}"))
                .unwrap_or("-".into()),
        ));
    }
    insta::assert_snapshot!("fig3_small_sweep", text);
}

#[test]
fn shard_parsing() {
    assert_eq!(Shard::parse("1/4").unwrap(), Shard { index: 1, count: 4 });
    assert!(Shard::parse("4/4").is_err());
    assert!(Shard::parse("x/2").is_err());
    assert!(Shard::parse("0/0").is_err());
}

#[test]
fn committed_config_has_the_required_grid() {
    let cfg = Config::load().unwrap();
    for g in [1e-7, 1e-5, 5e-5, 5e-4, 1e-2] {
        assert!(cfg.grid.gamma_kg_s.contains(&g), "{g}");
    }
    let pe = cfg.pe_values();
    assert_eq!(pe.first(), Some(&4.0));
    assert_eq!(pe.last(), Some(&13.0));
    assert_eq!(pe.len(), 19);
    assert!(cfg.base.run.t_end_s >= 10_000.0);
    assert!(cfg.grid.beyond_paper_gamma_kg_s.contains(&0.0));
}
