//! The key numbers of `summary.json` (the paper's claims about Fig. 3).

use super::*;

pub(super) fn near(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * b.abs().max(1e-300)
}

pub(super) fn row_at(rows: &[CellResult], gamma: f64, pe: f64) -> Option<&CellResult> {
    rows.iter()
        .find(|r| near(r.gamma_kg_s, gamma) && (r.pe - pe).abs() < 1e-9)
}

/// The key numbers of `summary.json` (see `figures/scenes/fig3_claims_note.md`).
pub fn summary(
    rows: &[CellResult],
    line: &[PeCr],
    pe_cr_cells: &BTreeMap<String, PeCr>,
) -> BTreeMap<String, serde_json::Value> {
    use serde_json::json;
    let mut m = BTreeMap::new();
    let count = |paper: bool| {
        let mut c = BTreeMap::new();
        for k in Class::ALL {
            let n = rows
                .iter()
                .filter(|r| r.class == k && r.beyond_paper != paper)
                .count();
            c.insert(k.label().to_string(), n);
        }
        c
    };
    m.insert("class_counts_paper_range".into(), json!(count(true)));
    m.insert("class_counts_beyond_paper".into(), json!(count(false)));
    m.insert("cells".into(), json!(rows.len()));
    if let Some(p) = pe_cr_cells.get("1e-5") {
        m.insert("pe_cr_gamma_1e-5".into(), json!(p.overall()));
        m.insert("pe_cr_symmetric_gamma_1e-5".into(), json!(p.symmetric));
        m.insert(
            "pe_cr_antisymmetric_gamma_1e-5".into(),
            json!(p.antisymmetric),
        );
    }
    if let Some(p) = pe_cr_cells.get("1e-2") {
        m.insert("pe_cr_gamma_1e-2".into(), json!(p.overall()));
    }
    let g2 = rows
        .iter()
        .filter(|r| near(r.gamma_kg_s, 1e-2))
        .collect::<Vec<_>>();
    m.insert(
        "hss_always_stable_gamma_1e-2".into(),
        json!(!g2.is_empty() && g2.iter().all(|r| r.class == Class::Hss)),
    );
    m.insert(
        "pe_cr_line".into(),
        json!(line
            .iter()
            .map(|p| json!({"gamma_kg_s": p.gamma_kg_s, "pe_cr": p.overall()}))
            .collect::<Vec<_>>()),
    );
    // Pe 6.5: speeds over γ; paper: at rest for γ <= 1e-5 and γ >= 5e-4,
    // ≈ 2 µm/s in between.
    let speeds = |pe: f64| {
        rows.iter()
            .filter(|r| (r.pe - pe).abs() < 1e-9 && !r.beyond_paper)
            .map(|r| (r.gamma_kg_s, r.mean_speed_um_s.unwrap_or(0.0), r.class))
            .collect::<Vec<_>>()
    };
    let s65 = speeds(6.5);
    let between: Vec<f64> = s65
        .iter()
        .filter(|(g, _, _)| *g > 1e-5 * 1.0001 && *g < 5e-4 * 0.9999)
        .map(|(_, s, _)| *s)
        .collect();
    m.insert(
        "pe6.5_speed_by_gamma".into(),
        json!(s65
            .iter()
            .map(|(g, s, c)| json!({"gamma_kg_s": g, "mean_speed_um_s": s, "class": c.label()}))
            .collect::<Vec<_>>()),
    );
    m.insert(
        "pe6.5_mean_speed_between_1e-5_and_5e-4_um_s".into(),
        json!(if between.is_empty() {
            None
        } else {
            Some(between.iter().sum::<f64>() / between.len() as f64)
        }),
    );
    m.insert(
        "pe6.5_rest_at_gamma_le_1e-5_and_ge_5e-4".into(),
        json!(s65
            .iter()
            .filter(|(g, _, _)| *g <= 1e-5 * 1.0001 || *g >= 5e-4 * 0.9999)
            .all(|(_, _, c)| matches!(c, Class::Hss | Class::NonMoving))),
    );
    m.insert(
        "pe6.5_moving_strictly_between_1e-5_and_5e-4".into(),
        json!(s65
            .iter()
            .filter(|(g, _, _)| *g > 1e-5 * 1.0001 && *g < 5e-4 * 0.9999)
            .all(|(_, _, c)| matches!(c, Class::Regular | Class::Irregular))),
    );
    for pe in [8.5, 12.5] {
        let s = speeds(pe);
        if let Some((g, v, _)) = s.iter().cloned().max_by(|a, b| a.1.total_cmp(&b.1)) {
            m.insert(format!("max_speed_pe{pe}_um_s"), json!(v));
            m.insert(format!("max_speed_pe{pe}_at_gamma_kg_s"), json!(g));
        }
    }
    // Irregular band: at γ = 5e-5 for Pe >= 11; none at larger γ.
    let at = |g: f64| {
        rows.iter()
            .filter(move |r| near(r.gamma_kg_s, g))
            .collect::<Vec<_>>()
    };
    let r5 = at(5e-5);
    let hi: Vec<_> = r5.iter().filter(|r| r.pe >= 11.0 - 1e-9).collect();
    m.insert(
        "gamma_5e-5_irregular_fraction_pe_ge_11".into(),
        json!(
            hi.iter().filter(|r| r.class == Class::Irregular).count() as f64
                / hi.len().max(1) as f64
        ),
    );
    m.insert(
        "irregular_cells_gamma_gt_5e-5".into(),
        json!(rows
            .iter()
            .filter(|r| r.gamma_kg_s > 5e-5 * 1.0001 && r.class == Class::Irregular)
            .count()),
    );
    m.insert(
        "lowest_irregular_pe_by_gamma".into(),
        json!(rows.iter().filter(|r| r.class == Class::Irregular).fold(
            BTreeMap::<String, f64>::new(),
            |mut acc, r| {
                let e = acc.entry(format!("{:e}", r.gamma_kg_s)).or_insert(r.pe);
                *e = e.min(r.pe);
                acc
            }
        )),
    );
    // γ = 1e-5 column in detail.
    let r1 = at(1e-5);
    m.insert(
        "gamma_1e-5_by_pe".into(),
        json!(r1
            .iter()
            .map(|r| json!({
                "pe": r.pe, "class": r.class.label(), "k_modes": r.k_modes,
                "mean_speed_um_s": r.mean_speed_um_s,
                "dominant_period_s": r.dominant_period_s,
                "amplitude_um": r.amplitude_um,
            }))
            .collect::<Vec<_>>()),
    );
    let cls = |pe: f64| row_at(rows, 1e-5, pe).map(|r| r.class);
    let first_unstable = r1.iter().find(|r| r.class != Class::Hss);
    m.insert(
        "gamma_1e-5_first_unstable_pe".into(),
        json!(first_unstable.map(|r| r.pe)),
    );
    m.insert(
        "gamma_1e-5_regular_just_above_pe_cr".into(),
        json!(first_unstable.map(|r| r.class == Class::Regular)),
    );
    m.insert(
        "gamma_1e-5_first_unstable_period_s".into(),
        json!(first_unstable.and_then(|r| r.dominant_period_s)),
    );
    let lo_moving_end = 7.5;
    m.insert(
        "gamma_1e-5_non_moving_between_pe_cr_and_7.5".into(),
        json!(r1
            .iter()
            .any(|r| r.pe < lo_moving_end && r.class == Class::NonMoving)),
    );
    m.insert(
        "gamma_1e-5_moving_for_all_pe_ge_7.5".into(),
        json!(r1
            .iter()
            .filter(|r| r.pe >= lo_moving_end - 1e-9)
            .all(|r| matches!(r.class, Class::Regular | Class::Irregular))),
    );
    m.insert(
        "gamma_1e-5_regular_pe_8.5_and_9".into(),
        json!(cls(8.5) == Some(Class::Regular) && cls(9.0) == Some(Class::Regular)),
    );
    for pe in [8.5, 9.0, 11.5, 12.0, 12.5, 13.0] {
        m.insert(
            format!("gamma_1e-5_pe{pe}_dominant_period_s"),
            json!(row_at(rows, 1e-5, pe).and_then(|r| r.dominant_period_s)),
        );
    }
    m.insert(
        "gamma_1e-5_irregular_pe_9.5_to_11".into(),
        json!([9.5, 10.0, 10.5, 11.0]
            .iter()
            .all(|&p| cls(p) == Some(Class::Irregular))),
    );
    m.insert(
        "gamma_1e-5_regular_pe_ge_11.5".into(),
        json!(r1
            .iter()
            .filter(|r| r.pe >= 11.5 - 1e-9)
            .all(|r| r.class == Class::Regular)),
    );
    m
}

/// The flat key numbers of a summary: its top-level numbers, and booleans
/// as 1 / 0 (nested values are left to `summary.json`).
pub fn flat_numbers(sum: &BTreeMap<String, serde_json::Value>) -> BTreeMap<String, f64> {
    sum.iter()
        .filter_map(|(k, v)| match v {
            serde_json::Value::Number(n) => n.as_f64().map(|x| (k.clone(), x)),
            serde_json::Value::Bool(b) => Some((k.clone(), if *b { 1.0 } else { 0.0 })),
            _ => None,
        })
        .collect()
}
