//! The content-addressed run cache on short scenes in a temporary folder:
//! a second run is all hits and returns the same data; the key changes
//! with every leaf of the scene; changing one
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

/// Every leaf of the scene's canonical TOML (the list comes from
/// serialising `Scene` itself, so a field added to `Params`, `Perturbation`,
/// `RunSpec` or `RecordSpec` is covered without editing this test): changed
/// to another valid value, it changes the key. Equal scenes give equal keys
/// whatever the formatting and key order of the text they were read from.
#[test]
fn key_depends_on_every_part_of_the_scene() {
    let base = short(6.0);
    let k0 = cache_key(&base);
    assert_eq!(k0.len(), 64);
    // The same scene from differently written text: same key.
    let reordered = Scene::from_toml(
        "[record]\nfield_sample_s = 5.0 # comment\nfield_points = 8\n\
         [run]\nsample_s = 1.0\nt_end_s = 20.0\ndt_s = 0.1\n\
         [params]\ngamma = 0.00001\npe = 6\nn = 16\n",
    )
    .unwrap();
    assert_eq!(reordered, base);
    assert_eq!(cache_key(&reordered), k0);

    let tree = toml::Value::try_from(&base).unwrap();
    let leaves = leaf_paths(&tree, &mut Vec::new());
    // params (12), initial (3), run (6), record (3).
    assert!(
        leaves.len() >= 24,
        "only {} leaves: {leaves:?}",
        leaves.len()
    );
    for path in &leaves {
        let changed = perturbed(&tree, path)
            .unwrap_or_else(|| panic!("no valid change found for {}", path.join(".")));
        assert_ne!(changed, base, "{}", path.join("."));
        assert_ne!(cache_key(&changed), k0, "key ignores {}", path.join("."));
    }
}

/// Dotted paths of every non-table value of `v`.
fn leaf_paths(v: &toml::Value, prefix: &mut Vec<String>) -> Vec<Vec<String>> {
    match v {
        toml::Value::Table(t) => {
            let mut out = Vec::new();
            for (k, x) in t {
                prefix.push(k.clone());
                out.extend(leaf_paths(x, prefix));
                prefix.pop();
            }
            out
        }
        _ => vec![prefix.clone()],
    }
}

/// The scene with the leaf at `path` replaced by the first candidate value
/// that makes a valid scene differing from the original.
fn perturbed(tree: &toml::Value, path: &[String]) -> Option<Scene> {
    let mut leaf = tree;
    for p in path {
        leaf = &leaf[p.as_str()];
    }
    let candidates: Vec<toml::Value> = match leaf {
        toml::Value::Float(x) => [1.5 * x, 0.5 * x, x + 1.0, x + 1e-3, x - 1e-3]
            .into_iter()
            .map(toml::Value::Float)
            .collect(),
        toml::Value::Integer(i) => vec![toml::Value::Integer(i + 1)],
        toml::Value::String(_) => solver::scheme::registry()
            .iter()
            .map(|s| toml::Value::String(s.name.to_string()))
            .collect(),
        toml::Value::Boolean(b) => vec![toml::Value::Boolean(!b)],
        other => panic!("unexpected leaf type at {}: {other:?}", path.join(".")),
    };
    let base: Scene = tree.clone().try_into().unwrap();
    candidates.into_iter().find_map(|c| {
        let mut t = tree.clone();
        let mut slot = &mut t;
        for p in path {
            slot = slot.get_mut(p.as_str()).unwrap();
        }
        *slot = c;
        Scene::from_toml(&toml::to_string(&t).unwrap())
            .ok()
            .filter(|s| *s != base)
    })
}
