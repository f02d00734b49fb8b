//! One row per point of a continued orbit branch: what the `bifurcation`
//! target caches and writes, and what `porodrop continue` writes
//! (`bifurcation/branches.parquet` in `data/README.md`).

use crate::error::FigError;
use solver::orbit::continuation::BranchRun;
use solver::orbit::floquet::Multiplier;
use solver::stability::Symmetry;

/// One branch point as stored (cache) and written (Parquet).
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct BranchRow {
    /// Substrate friction γ (kg/s).
    pub gamma_kg_s: f64,
    /// Péclet number.
    pub pe: f64,
    /// Branch name.
    pub branch: String,
    /// Period (s).
    pub period_s: f64,
    /// Half peak-to-peak of `X(0, t)` (µm).
    pub position_amplitude_um: f64,
    /// Half peak-to-peak of `c(0, t)`.
    pub c_amplitude: f64,
    /// All non-trivial multipliers inside the unit circle.
    pub stable: bool,
    /// Leading symmetric-class multiplier: modulus and argument (rad).
    pub lead_sym: (f64, f64),
    /// Leading antisymmetric-class multiplier: modulus and argument (rad).
    pub lead_anti: (f64, f64),
    /// Largest distance of a trivial multiplier from 1.
    pub trivial_distance: f64,
    /// Shooting residual.
    pub newton_residual: f64,
    /// Step of the period map (s).
    pub dt_s: f64,
}

/// The rows of a branch run at friction `gamma`.
pub fn branch_rows(gamma: f64, run: &BranchRun) -> Vec<BranchRow> {
    run.points
        .iter()
        .map(|p| {
            let o = &p.orbit;
            let l = |c| {
                o.floquet
                    .leading(c)
                    .map_or((f64::NAN, f64::NAN), |m: &Multiplier| {
                        (m.modulus, m.argument_rad)
                    })
            };
            BranchRow {
                gamma_kg_s: gamma,
                pe: p.pe,
                branch: o.branch.name().to_string(),
                period_s: o.period_s,
                position_amplitude_um: o.position_amplitude_um,
                c_amplitude: o.c_amplitude,
                stable: o.floquet.stable(),
                lead_sym: l(Symmetry::Symmetric),
                lead_anti: l(Symmetry::Antisymmetric),
                trivial_distance: o.floquet.trivial_distance,
                newton_residual: o.residual,
                dt_s: o.dt_s,
            }
        })
        .collect()
}

/// One row per branch point: the columns documented in data/README.md
/// (`bifurcation/branches.parquet`).
pub fn branch_frame(rows: &[BranchRow]) -> Result<polars::prelude::DataFrame, FigError> {
    use polars::prelude::{Column, DataFrame};
    let f = |name: &str, g: &dyn Fn(&BranchRow) -> f64| {
        Column::new(name.into(), rows.iter().map(g).collect::<Vec<f64>>())
    };
    Ok(DataFrame::new_infer_height(vec![
        f("gamma_kg_s", &|r| r.gamma_kg_s),
        f("pe", &|r| r.pe),
        Column::new(
            "branch".into(),
            rows.iter()
                .map(|r| r.branch.clone())
                .collect::<Vec<String>>(),
        ),
        f("period_s", &|r| r.period_s),
        f("position_amplitude_um", &|r| r.position_amplitude_um),
        f("c_amplitude", &|r| r.c_amplitude),
        Column::new(
            "stable".into(),
            rows.iter().map(|r| r.stable).collect::<Vec<bool>>(),
        ),
        f("lead_sym_modulus", &|r| r.lead_sym.0),
        f("lead_sym_argument_rad", &|r| r.lead_sym.1),
        f("lead_anti_modulus", &|r| r.lead_anti.0),
        f("lead_anti_argument_rad", &|r| r.lead_anti.1),
        f("trivial_distance", &|r| r.trivial_distance),
        f("newton_residual", &|r| r.newton_residual),
        f("dt_s", &|r| r.dt_s),
    ])?)
}
