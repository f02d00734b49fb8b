//! The Fig. 3 part of the report: the classifier's definitions, the class
//! counts and the robustness study, read from `fig3/summary.json`. Prose
//! specific to Fig. 3 lives here; the generic engine is [`super::engine`].

use super::engine::{fmt_value, jget, jtext};
use std::fmt::Write as _;

/// Fig. 3: definitions, class counts and robustness from its summary.
pub fn details(out: &mut String, s: &serde_json::Value) {
    let d = |k: &str| jtext(jget(s, &format!("definitions.{k}")));
    let _ = writeln!(
        out,
        "**Definitions** (`definitions` in `data/fig3/summary.json`; \
         `solver::spectrum::excited_modes`). Every cell whose HSS is linearly \
         unstable is run for {} s; the transient rule discards the first {} of \
         the run, so X(0,t) is analysed on the window from {} · t_end to t_end, \
         sampled every {} s. *At rest* (K = 0) if half the peak-to-peak range of \
         X(0,t) in the window is below {} µm. Otherwise the Hann-weighted mean is \
         removed, the periodic Hann window applied and the one-sided power \
         spectrum P_k taken by an exact DFT of the window (no padding); a bin is \
         excited if P_k ≥ {} · max P (k ≥ 1); a *mode* is an excited local \
         maximum, accepted from the strongest down and dropped if closer than {} \
         bins to an accepted one; K is the number of modes, the dominant period \
         that of the strongest mode. Classes: HSS (linearly stable, not \
         simulated), non-moving (K = 0), regular (1 ≤ K ≤ 4), irregular \
         (K ≥ 5), blew-up (run failed). Initial state: the HSS with symmetric \
         and antisymmetric perturbations of amplitude {} and {} (seed {}).\n",
        d("t_end_s"),
        d("transient_fraction"),
        d("transient_fraction"),
        d("sample_s"),
        d("criteria.rest_amplitude_um"),
        d("criteria.relative_power_threshold"),
        d("criteria.resolution_bins"),
        d("initial.symmetric_amplitude"),
        d("initial.antisymmetric_amplitude"),
        d("initial.seed"),
    );
    if let Some(res) = jget(s, "definitions.resolution").and_then(|v| v.as_array()) {
        let bands: Vec<String> = res
            .iter()
            .map(|b| {
                format!(
                    "Pe ≤ {}: N {}, dt {} s",
                    jtext(b.get("pe_max")),
                    jtext(b.get("n")),
                    jtext(b.get("dt_s"))
                )
            })
            .collect();
        let _ = writeln!(
            out,
            "Resolution by Pe band (first band that applies): {}.\n",
            bands.join("; ")
        );
    }
    let classes = ["HSS", "non-moving", "regular", "irregular", "blew-up"];
    let _ = writeln!(
        out,
        "**Class counts.** The paper's range is γ = 1e-7 … 1e-2 kg/s; the rows \
         at γ < 1e-7 (0, 1e-9, 1e-8 kg/s) are *beyond the paper*, which stopped \
         at 1e-7 because its equations lose full rank there; the reduced \
         formulation used here has no rank problem down to γ = 0.\n"
    );
    let _ = writeln!(
        out,
        "| cells | {} | total |\n|---|{}---|",
        classes.join(" | "),
        "---|".repeat(classes.len())
    );
    for (label, key) in [
        ("paper range (1e-7 ≤ γ ≤ 1e-2)", "class_counts_paper_range"),
        ("beyond the paper (γ < 1e-7)", "class_counts_beyond_paper"),
    ] {
        let Some(c) = s.get(key) else { continue };
        let total: f64 = classes
            .iter()
            .filter_map(|k| c.get(*k).and_then(|v| v.as_f64()))
            .sum();
        let cols: Vec<String> = classes.iter().map(|k| jtext(c.get(*k))).collect();
        let _ = writeln!(
            out,
            "| {label} | {} | {} |",
            cols.join(" | "),
            fmt_value(total)
        );
    }
    let _ = writeln!(out);
    let Some(rob) = s.get("robustness").and_then(|v| v.as_object()) else {
        let _ = writeln!(out, "(no robustness study in the summary)\n");
        return;
    };
    let _ = writeln!(
        out,
        "**Robustness** (`robustness` in the summary): how many cells change \
         class when one choice of the classification or the resolution changes, \
         everything else as defined above.\n"
    );
    let _ = writeln!(
        out,
        "| variant | changed / simulated cells | cells that change (γ kg/s, Pe: from → to) |\n|---|---|---|"
    );
    for (k, v) in rob {
        let what = match k.as_str() {
            "threshold_x10" => "spectral threshold ×10 (1e-2)".to_string(),
            "threshold_div10" => "spectral threshold ÷10 (1e-4)".to_string(),
            "window_last_quarter" => {
                "window: last quarter of the run (transient fraction 0.75)".to_string()
            }
            "window_last_three_quarters" => {
                "window: last three quarters (transient fraction 0.25)".to_string()
            }
            "resolution_bins_1" => "mode separation 1 bin".to_string(),
            "resolution_bins_4" => "mode separation 4 bins".to_string(),
            "rest_amplitude_x10" => "rest amplitude ×10 (1e-2 µm)".to_string(),
            "rest_amplitude_div10" => "rest amplitude ÷10 (1e-4 µm)".to_string(),
            "resolution_refined" => format!(
                "resolution: re-run with N + {}, dt × {} at γ = {} (largest change of the \
                 mean speed {} µm/s)",
                jtext(v.get("refined_n_add")),
                jtext(v.get("refined_dt_factor")),
                v.get("gamma_kg_s")
                    .and_then(|g| g.as_array())
                    .map(|g| g
                        .iter()
                        .map(|x| jtext(Some(x)))
                        .collect::<Vec<_>>()
                        .join(", "))
                    .unwrap_or_else(|| "—".into()),
                jtext(v.get("max_abs_mean_speed_change_um_s"))
            ),
            other => format!("`{other}`"),
        };
        let cells: Vec<String> = v
            .get("cells")
            .and_then(|c| c.as_array())
            .map(|c| {
                c.iter()
                    .map(|x| {
                        format!(
                            "{}, {}: {} → {}",
                            jtext(x.get("gamma_kg_s")),
                            jtext(x.get("pe")),
                            jtext(x.get("from")),
                            jtext(x.get("to"))
                        )
                    })
                    .collect()
            })
            .unwrap_or_default();
        let _ = writeln!(
            out,
            "| {what} | {} / {} | {} |",
            jtext(v.get("changed")),
            jtext(v.get("of_simulated")),
            if cells.is_empty() {
                "—".to_string()
            } else {
                cells.join("; ")
            }
        );
    }
    let _ = writeln!(out);
}
