//! The content-addressed run cache on short scenes in a temporary folder:
//! a second run is all hits and returns the same data; changing one
//! parameter of one scene re-runs only that scene; `force` re-runs; a
//! damaged entry is a miss, not an error; the thread count changes nothing.

use figures::figs::cache::{cache_key, Cache};
use solver::Scene;

fn short(pe: f64) -> Scene {
    let mut s = Scene::from_toml(
        "[params]\nn = 16\ngamma = 1e-5\n[run]\ndt_s = 0.1\nt_end_s = 20.0\nsample_s = 1.0\n\
         [record]\nfield_points = 8\nfield_sample_s = 5.0\n",
    )
    .unwrap();
    s.params.pe = pe;
    s
}

#[test]
fn second_run_hits_and_one_changed_scene_reruns_alone() {
    let dir = tempfile::tempdir().unwrap();
    let cache = Cache::new(dir.path().join("cache"));
    let scenes = [short(6.0), short(7.0)];
    let first = cache.run_many(&scenes, false, 2).unwrap();
    assert!(first.iter().all(|r| !r.hit), "cold cache must simulate");
    let second = cache.run_many(&scenes, false, 1).unwrap();
    assert!(second.iter().all(|r| r.hit), "warm cache must not simulate");
    for (a, b) in first.iter().zip(&second) {
        assert_eq!(a.key, b.key);
        assert_eq!(a.data.series, b.data.series, "Parquet round trip is exact");
        assert_eq!(a.data.fields, b.data.fields);
        assert_eq!(a.data.field_x_um, b.data.field_x_um);
        assert_eq!(a.data.final_state, b.data.final_state);
    }
    // Change one parameter of the second scene only.
    let mut changed = scenes.clone();
    changed[1].params.gamma = 2e-5;
    let third = cache.run_many(&changed, false, 2).unwrap();
    assert!(third[0].hit, "the unchanged scene is a hit");
    assert!(!third[1].hit, "the changed scene re-runs");
    assert_ne!(cache_key(&changed[1]), cache_key(&scenes[1]));
    // force re-runs even a cached scene.
    assert!(!cache.run(&scenes[0], true).unwrap().hit);
    assert!(cache.run(&scenes[0], false).unwrap().hit);
}

#[test]
fn damaged_entry_is_a_miss_and_is_repaired() {
    let dir = tempfile::tempdir().unwrap();
    let cache = Cache::new(dir.path());
    let s = short(6.0);
    let a = cache.run(&s, false).unwrap();
    let ts = cache.dir(&a.key).join("timeseries.parquet");
    std::fs::write(&ts, b"not parquet").unwrap();
    assert!(cache.load(&s).is_none());
    let b = cache.run(&s, false).unwrap();
    assert!(!b.hit);
    assert_eq!(a.data.series, b.data.series);
    assert!(cache.run(&s, false).unwrap().hit);
}

#[test]
fn key_depends_on_every_part_of_the_scene() {
    let base = short(6.0);
    let mut variants = vec![];
    let mut v = base.clone();
    v.run.dt_s = 0.05;
    variants.push(v);
    let mut v = base.clone();
    v.initial.seed = 2;
    variants.push(v);
    let mut v = base.clone();
    v.record.field_points = 9;
    variants.push(v);
    let mut v = base.clone();
    v.run.t_end_s = 30.0;
    variants.push(v);
    let k0 = cache_key(&base);
    assert_eq!(k0, cache_key(&base.clone()));
    assert_eq!(k0.len(), 64);
    for v in &variants {
        assert_ne!(cache_key(v), k0, "{v:?}");
    }
}
