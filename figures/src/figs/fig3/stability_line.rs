//! The linear-stability line `Pe_cr(γ)` of the homogeneous steady state.

#[allow(unused_imports)]
use super::*;

/// `Pe_cr` of both symmetry classes at one γ.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PeCr {
    /// Substrate friction (kg/s).
    pub gamma_kg_s: f64,
    /// Symmetric class (None: stable up to `pe_hi`).
    pub symmetric: Option<f64>,
    /// Antisymmetric class.
    pub antisymmetric: Option<f64>,
}

impl PeCr {
    /// Where the HSS loses stability: the smaller of the two.
    pub fn overall(&self) -> Option<f64> {
        match (self.symmetric, self.antisymmetric) {
            (Some(a), Some(b)) => Some(a.min(b)),
            (a, b) => a.or(b),
        }
    }
}

/// `Pe_cr` at `gamma` with the `[stability]` settings.
pub fn pe_cr(cfg: &Config, gamma: f64) -> Result<PeCr, FigError> {
    let s = &cfg.stability;
    let mut p = cfg.base.params.clone();
    p.gamma = gamma;
    p.n = s.n;
    let one = |sym| -> Result<Option<f64>, FigError> {
        Ok(critical_pe(&p, sym, s.pe_lo, s.pe_hi, s.scan_step, s.tol)?.pe_cr)
    };
    Ok(PeCr {
        gamma_kg_s: gamma,
        symmetric: one(Symmetry::Symmetric)?,
        antisymmetric: one(Symmetry::Antisymmetric)?,
    })
}

/// The γ values of the line: 0, then `points_per_decade` per decade.
pub fn line_gammas(cfg: &Config) -> Vec<f64> {
    let s = &cfg.stability;
    let (a, b) = (s.gamma_min_kg_s.log10(), s.gamma_max_kg_s.log10());
    let k = ((b - a) * s.points_per_decade as f64).round() as usize;
    let mut v = vec![0.0];
    v.extend((0..=k).map(|i| 10f64.powf(a + (b - a) * i as f64 / k.max(1) as f64)));
    v
}

/// The `Pe_cr(γ)` line, on `jobs` threads.
pub fn pe_cr_line(cfg: &Config, gammas: &[f64], jobs: usize) -> Result<Vec<PeCr>, FigError> {
    pool(jobs)?.install(|| gammas.par_iter().map(|&g| pe_cr(cfg, g)).collect())
}

pub(super) fn line_frame(line: &[PeCr]) -> Result<DataFrame, FigError> {
    Ok(DataFrame::new_infer_height(vec![
        Column::new(
            "gamma_kg_s".into(),
            line.iter().map(|p| p.gamma_kg_s).collect::<Vec<f64>>(),
        ),
        Column::new(
            "pe_cr".into(),
            line.iter().map(|p| p.overall()).collect::<Vec<_>>(),
        ),
        Column::new(
            "pe_cr_symmetric".into(),
            line.iter().map(|p| p.symmetric).collect::<Vec<_>>(),
        ),
        Column::new(
            "pe_cr_antisymmetric".into(),
            line.iter().map(|p| p.antisymmetric).collect::<Vec<_>>(),
        ),
    ])?)
}
