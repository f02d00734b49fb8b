//! The sweep description `figures/scenes/fig3.toml`: the `(γ, Pe)` grid,
//! resolution bands, analysis thresholds, the stability line and the
//! robustness settings; the cells it implies.

use super::*;

/// The sweep description `figures/scenes/fig3.toml`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Config {
    /// Scene of every cell before `pe`, `gamma`, `n`, `dt_s` are set.
    pub base: Scene,
    /// The `(γ, Pe)` grid.
    pub grid: GridSpec,
    /// Resolution bands by Pe.
    pub resolution: Vec<Band>,
    /// Transient rule and classifier thresholds.
    pub analysis: Analysis,
    /// The `Pe_cr(γ)` line.
    pub stability: StabilitySpec,
    /// Resolution robustness.
    pub robustness: RobustnessSpec,
    /// Stop a cell once its orbit is certified periodic (absent: every cell
    /// runs to `t_end_s`).
    #[serde(default)]
    pub early_exit: Option<CycleCriteria>,
}

/// The `(γ, Pe)` grid.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GridSpec {
    /// γ values of the paper's range (kg/s).
    pub gamma_kg_s: Vec<f64>,
    /// γ values below the paper's range (kg/s), marked `beyond_paper`.
    pub beyond_paper_gamma_kg_s: Vec<f64>,
    /// Smallest Pe.
    pub pe_min: f64,
    /// Largest Pe.
    pub pe_max: f64,
    /// Pe step.
    pub pe_step: f64,
}

/// A resolution band: cells with `pe <= pe_max` (first match) use `n`, `dt_s`.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Band {
    /// Upper Pe of the band.
    pub pe_max: f64,
    /// Chebyshev nodes.
    pub n: usize,
    /// Time step (s).
    pub dt_s: f64,
}

/// Transient rule and classifier.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Analysis {
    /// Fraction of the run discarded as transient.
    pub transient_fraction: f64,
    /// Classifier thresholds.
    pub criteria: Criteria,
}

/// The stability line.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StabilitySpec {
    /// Nodes of the stability problem.
    pub n: usize,
    /// Lower Pe bracket.
    pub pe_lo: f64,
    /// Upper Pe bracket.
    pub pe_hi: f64,
    /// Scan step in Pe.
    pub scan_step: f64,
    /// Bisection tolerance in Pe.
    pub tol: f64,
    /// γ points per decade of the line.
    pub points_per_decade: usize,
    /// Smallest positive γ of the line (kg/s); γ = 0 is added.
    pub gamma_min_kg_s: f64,
    /// Largest γ of the line (kg/s).
    pub gamma_max_kg_s: f64,
}

/// Resolution robustness: rows re-run at a finer resolution.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RobustnessSpec {
    /// γ rows re-run (kg/s).
    pub refined_gamma_kg_s: Vec<f64>,
    /// Nodes added.
    pub n_add: usize,
    /// Step multiplier.
    pub dt_factor: f64,
}

impl Config {
    /// Parse and validate.
    pub fn from_toml(text: &str) -> Result<Self, FigError> {
        let c: Config = toml::from_str(text).map_err(|e| FigError::Other(format!("fig3: {e}")))?;
        c.base.validate()?;
        let bad = |m: &str| Err(FigError::Other(format!("fig3 config: {m}")));
        if c.grid.gamma_kg_s.is_empty() || c.grid.pe_step.is_nan() || c.grid.pe_step <= 0.0 {
            return bad("empty grid or non-positive pe_step");
        }
        if c.resolution.is_empty() {
            return bad("no [[resolution]] band");
        }
        if c.resolution.last().map(|b| b.pe_max).unwrap_or(0.0) < c.grid.pe_max {
            return bad("the last resolution band must cover pe_max");
        }
        if !(0.0..1.0).contains(&c.analysis.transient_fraction) {
            return bad("transient_fraction must lie in [0, 1)");
        }
        Ok(c)
    }

    /// The committed `figures/scenes/fig3.toml`.
    pub fn load() -> Result<Self, FigError> {
        let p = scene_path(ID);
        let text = std::fs::read_to_string(&p)
            .map_err(|e| FigError::Other(format!("cannot read {}: {e}", p.display())))?;
        Self::from_toml(&text)
    }

    /// The Pe values of the grid.
    pub fn pe_values(&self) -> Vec<f64> {
        let g = &self.grid;
        let steps = ((g.pe_max - g.pe_min) / g.pe_step + 1e-9).floor() as usize;
        (0..=steps)
            .map(|i| ((g.pe_min + i as f64 * g.pe_step) * 1e9).round() / 1e9)
            .collect()
    }

    /// The resolution band of `pe`.
    pub fn band(&self, pe: f64) -> Band {
        *self
            .resolution
            .iter()
            .find(|b| pe <= b.pe_max + 1e-12)
            .unwrap_or_else(|| self.resolution.last().expect("validated non-empty"))
    }

    /// The scene of one cell.
    pub fn cell_scene(&self, gamma: f64, pe: f64) -> Scene {
        let b = self.band(pe);
        let mut s = self.base.clone();
        s.params.pe = pe;
        s.params.gamma = gamma;
        s.params.n = b.n;
        s.run.dt_s = b.dt_s;
        s
    }

    /// Every cell, sorted by `(γ, Pe)`.
    pub fn cells(&self) -> Vec<Cell> {
        let mut out = Vec::new();
        let mut gs: Vec<(f64, bool)> = self
            .grid
            .gamma_kg_s
            .iter()
            .map(|&g| (g, false))
            .chain(self.grid.beyond_paper_gamma_kg_s.iter().map(|&g| (g, true)))
            .collect();
        gs.sort_by(|a, b| a.0.total_cmp(&b.0));
        gs.dedup_by(|a, b| a.0 == b.0);
        for (g, beyond) in gs {
            for pe in self.pe_values() {
                out.push(Cell {
                    gamma_kg_s: g,
                    pe,
                    beyond_paper: beyond,
                    scene: self.cell_scene(g, pe),
                });
            }
        }
        out
    }
}

/// One `(γ, Pe)` cell.
#[derive(Debug, Clone, PartialEq)]
pub struct Cell {
    /// Substrate friction (kg/s).
    pub gamma_kg_s: f64,
    /// Péclet number.
    pub pe: f64,
    /// Below the paper's γ range.
    pub beyond_paper: bool,
    /// Its scene.
    pub scene: Scene,
}
