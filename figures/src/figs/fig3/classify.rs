//! Classes of motion and the per-cell analysis of a simulated series.

use super::*;

/// Class of a cell.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Class {
    /// The HSS is linearly stable.
    Hss,
    /// Unstable HSS, `K = 0`.
    NonMoving,
    /// `1 <= K <= 4`.
    Regular,
    /// `K >= 5`.
    Irregular,
    /// The run failed.
    BlewUp,
}

impl Class {
    /// Every class, in legend order.
    pub const ALL: [Class; 5] = [
        Class::Hss,
        Class::NonMoving,
        Class::Regular,
        Class::Irregular,
        Class::BlewUp,
    ];

    /// The label in the Parquet file and the legend.
    pub fn label(self) -> &'static str {
        match self {
            Class::Hss => "HSS",
            Class::NonMoving => "non-moving",
            Class::Regular => "regular",
            Class::Irregular => "irregular",
            Class::BlewUp => "blew-up",
        }
    }

    /// Inverse of [`Class::label`].
    pub fn from_label(s: &str) -> Option<Class> {
        Class::ALL.into_iter().find(|c| c.label() == s)
    }

    pub(super) fn of_motion(m: Motion) -> Class {
        match m {
            Motion::Rest => Class::NonMoving,
            Motion::Regular => Class::Regular,
            Motion::Irregular => Class::Irregular,
        }
    }
}

/// One row of `phase_diagram.parquet`.
#[derive(Debug, Clone, PartialEq)]
pub struct CellResult {
    /// Substrate friction (kg/s).
    pub gamma_kg_s: f64,
    /// Péclet number.
    pub pe: f64,
    /// Below the paper's γ range.
    pub beyond_paper: bool,
    /// Class.
    pub class: Class,
    /// Excited modes `K` (null for HSS / blew-up).
    pub k_modes: Option<u32>,
    /// Mean `|U(0, t)|` after the transient (µm/s).
    pub mean_speed_um_s: Option<f64>,
    /// Half peak-to-peak of `X(0, t)` after the transient (µm).
    pub amplitude_um: Option<f64>,
    /// Period of the strongest mode (s).
    pub dominant_period_s: Option<f64>,
    /// Start of the analysis window (s).
    pub transient_cut_s: Option<f64>,
    /// Largest HSS growth rate `max Re λ` (1/s).
    pub hss_growth_rate_1_s: f64,
    /// Nodes.
    pub n: u32,
    /// Time step (s).
    pub dt_s: f64,
    /// Cache key of the run (null when not simulated).
    pub cache_key: Option<String>,
}

/// The largest growth rate of the HSS (1/s) at a cell's parameters.
pub fn hss_growth(scene: &Scene) -> Result<f64, FigError> {
    Ok(max_growth_rate(&scene.params)?)
}

/// What the analysis of one simulated cell gives (over its analysis window).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CellNumbers {
    /// Class of motion.
    pub class: Class,
    /// Excited modes `K` (None if the run blew up).
    pub k_modes: Option<u32>,
    /// Mean `|U(0, t)|` over the window (µm/s).
    pub mean_speed_um_s: Option<f64>,
    /// Half peak-to-peak of `X(0, t)` over the window (µm).
    pub amplitude_um: Option<f64>,
    /// Period of the strongest spectral mode (s; None when not moving).
    pub dominant_period_s: Option<f64>,
    /// Start of the analysis window (s).
    pub transient_cut_s: Option<f64>,
}

impl CellNumbers {
    /// The numbers of a run that blew up.
    pub const BLEW_UP: CellNumbers = CellNumbers {
        class: Class::BlewUp,
        k_modes: None,
        mean_speed_um_s: None,
        amplitude_um: None,
        dominant_period_s: None,
        transient_cut_s: None,
    };
}

/// Classify a simulated cell's series: the window is `[t0 + f (t_end - t0),
/// t_end]` with `f = analysis.transient_fraction` and `t0` the first sample.
pub fn analyse(run: &CellRun, t_end_s: f64, analysis: &Analysis) -> Result<CellNumbers, FigError> {
    if run.error.is_some() || run.t_s.is_empty() {
        return Ok(CellNumbers::BLEW_UP);
    }
    let t0 = run.t_s[0];
    let cut = t0 + analysis.transient_fraction * (t_end_s - t0);
    let m = excited_modes_after(&run.t_s, &run.position_um, cut, &analysis.criteria)?;
    let first = run.t_s.iter().position(|&t| t >= cut).unwrap_or(0);
    let v = &run.velocity_um_s[first..];
    let speed = v.iter().map(|a| a.abs()).sum::<f64>() / v.len() as f64;
    Ok(CellNumbers {
        class: Class::of_motion(m.motion()),
        k_modes: Some(m.k as u32),
        mean_speed_um_s: Some(speed),
        amplitude_um: Some(m.amplitude_um),
        dominant_period_s: m.dominant_period_s,
        transient_cut_s: Some(cut),
    })
}
