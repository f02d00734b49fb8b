//! A scene: everything that defines one run — parameters, initial state,
//! scheme and step, time span and what to record — as one TOML document.
//! Unknown keys are rejected at every level; every value is validated.
//!
//! ```toml
//! [params]            # solver::Params; omitted keys take the paper's values
//! pe = 6.0
//! [initial]           # solver::initial::Perturbation
//! symmetric_amplitude = 1e-3
//! [run]
//! scheme = "ars443"
//! dt_s = 0.05
//! t_end_s = 4000.0
//! sample_s = 0.5
//! rtol = 1e-6         # adaptive schemes only (e.g. "ark436l2sa");
//! atol = 1e-8         # dt_s is then the initial step
//! [record]
//! field_points = 64
//! field_sample_s = 5.0
//! ```

use crate::error::{Error, Result};
use crate::initial::Perturbation;
use crate::params::Params;
use crate::scheme;
use serde::{Deserialize, Serialize};

/// Time stepping of a scene.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RunSpec {
    /// Scheme name from the registry (`solver::scheme::names()`).
    pub scheme: String,
    /// Time step (s); reduced if needed so that it divides `sample_s`.
    pub dt_s: f64,
    /// End time (s).
    pub t_end_s: f64,
    /// Interval of the scalar time series (s).
    pub sample_s: f64,
    /// Relative tolerance of adaptive schemes (ignored by fixed-step ones).
    pub rtol: f64,
    /// Absolute tolerance of adaptive schemes (µm for `u`; `c` is dimensionless).
    pub atol: f64,
}

/// Default relative tolerance of adaptive schemes.
pub const DEFAULT_RTOL: f64 = 1e-6;
/// Default absolute tolerance of adaptive schemes (µm for `u`, `c` dimensionless).
pub const DEFAULT_ATOL: f64 = 1e-8;

impl RunSpec {
    /// A configuration with the default tolerances.
    pub fn new(scheme: &str, dt_s: f64, t_end_s: f64, sample_s: f64) -> Self {
        RunSpec {
            scheme: scheme.to_string(),
            dt_s,
            t_end_s,
            sample_s,
            rtol: DEFAULT_RTOL,
            atol: DEFAULT_ATOL,
        }
    }
}

fn default_scheme() -> String {
    scheme::DEFAULT_SCHEME.to_string()
}

impl Default for RunSpec {
    /// The default scheme, `dt = 0.05 s`, 1000 s, sampled every 0.5 s.
    fn default() -> Self {
        RunSpec {
            scheme: default_scheme(),
            dt_s: 0.05,
            t_end_s: 1000.0,
            sample_s: 0.5,
            rtol: DEFAULT_RTOL,
            atol: DEFAULT_ATOL,
        }
    }
}

/// Which fields to record, and how densely.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct RecordSpec {
    /// Number of uniformly spaced points on `[0, L]` at which fields are
    /// interpolated (0: no fields).
    pub field_points: usize,
    /// Interval between field snapshots (s); a multiple of `run.sample_s`.
    pub field_sample_s: f64,
    /// Record fields only from this time on (s).
    pub field_from_s: f64,
}

/// One complete, validated run description.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scene {
    /// Model parameters.
    #[serde(default)]
    pub params: Params,
    /// Initial perturbation of the HSS.
    #[serde(default)]
    pub initial: Perturbation,
    /// Time stepping.
    #[serde(default)]
    pub run: RunSpec,
    /// Field recording.
    #[serde(default)]
    pub record: RecordSpec,
}

impl Scene {
    /// Parse and validate a scene from TOML text.
    pub fn from_toml(text: &str) -> Result<Self> {
        let s: Scene = toml::from_str(text).map_err(|e| Error::Config(e.to_string()))?;
        s.validate()?;
        Ok(s)
    }

    /// The scene as canonical TOML (used for hashing and provenance).
    pub fn to_toml(&self) -> String {
        toml::to_string(self).expect("Scene always serialises")
    }

    /// Check every value, naming the first that is wrong.
    pub fn validate(&self) -> Result<()> {
        self.params.validate()?;
        let r = &self.run;
        if !scheme::registry().iter().any(|s| s.name == r.scheme) {
            return Err(Error::UnknownScheme(r.scheme.clone(), scheme::names()));
        }
        let pos = |field: &'static str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(Error::InvalidParameter {
                    field,
                    value: v.to_string(),
                    reason: "must be positive and finite",
                })
            }
        };
        pos("run.dt_s", r.dt_s)?;
        pos("run.t_end_s", r.t_end_s)?;
        pos("run.sample_s", r.sample_s)?;
        pos("run.rtol", r.rtol)?;
        pos("run.atol", r.atol)?;
        if r.rtol >= 1.0 {
            return Err(Error::InvalidParameter {
                field: "run.rtol",
                value: r.rtol.to_string(),
                reason: "must be below 1",
            });
        }
        if r.dt_s > r.sample_s * (1.0 + 1e-12) {
            return Err(Error::InvalidParameter {
                field: "run.dt_s",
                value: r.dt_s.to_string(),
                reason: "must not exceed run.sample_s",
            });
        }
        let i = &self.initial;
        for (field, v) in [
            ("initial.symmetric_amplitude", i.symmetric_amplitude),
            ("initial.antisymmetric_amplitude", i.antisymmetric_amplitude),
        ] {
            if !v.is_finite() || v.abs() >= 0.5 * self.params.c0 {
                return Err(Error::InvalidParameter {
                    field,
                    value: v.to_string(),
                    reason: "must be finite and well below c0 (a weak perturbation)",
                });
            }
        }
        let rec = &self.record;
        if rec.field_points > 0 {
            if rec.field_points < 2 {
                return Err(Error::InvalidParameter {
                    field: "record.field_points",
                    value: rec.field_points.to_string(),
                    reason: "need 0 (no fields) or at least 2 points",
                });
            }
            pos("record.field_sample_s", rec.field_sample_s)?;
            let ratio = rec.field_sample_s / r.sample_s;
            if (ratio - ratio.round()).abs() > 1e-9 || ratio.round() < 1.0 {
                return Err(Error::InvalidParameter {
                    field: "record.field_sample_s",
                    value: rec.field_sample_s.to_string(),
                    reason: "must be a whole multiple of run.sample_s",
                });
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const OK: &str = "[run]\ndt_s = 0.05\nt_end_s = 10.0\nsample_s = 0.5\n";

    #[test]
    fn round_trip_and_defaults() {
        let s = Scene::from_toml(OK).unwrap();
        assert_eq!(s.params, Params::default());
        assert_eq!(s.run.scheme, "ars443");
        assert_eq!(Scene::from_toml(&s.to_toml()).unwrap(), s);
    }

    /// Every error names its key in full and has the documented shape: a
    /// range error is ``invalid parameter `KEY` = VALUE: REASON`` (nested
    /// keys with their table, `run.dt_s`), an unknown key is serde's
    /// ``unknown field `KEY` ``, an unknown scheme ``unknown scheme `NAME` ``.
    #[test]
    fn errors_name_the_key() {
        for (extra, expected) in [
            (
                "[params]\neta_g = -1.0\n",
                "invalid parameter `eta_g` = -1: ",
            ),
            ("[initial]\nnoise = 1.0\n", "unknown field `noise`"),
            (
                "[initial]\nantisymmetric_amplitude = 0.9\n",
                "invalid parameter `initial.antisymmetric_amplitude` = 0.9: ",
            ),
            (
                "[record]\nfield_points = 1\nfield_sample_s = 1.0\n",
                "invalid parameter `record.field_points` = 1: ",
            ),
            (
                "[record]\nfield_points = 8\nfield_sample_s = 0.75\n",
                "invalid parameter `record.field_sample_s` = 0.75: ",
            ),
            ("[bogus]\nx = 1\n", "unknown field `bogus`"),
        ] {
            let e = Scene::from_toml(&format!("{OK}{extra}"))
                .unwrap_err()
                .to_string();
            assert!(e.contains(expected), "{extra}: `{e}` lacks `{expected}`");
        }
        for (from, to, expected) in [
            (
                "dt_s = 0.05",
                "dt_s = -1.0",
                "invalid parameter `run.dt_s` = -1: ",
            ),
            (
                "dt_s = 0.05",
                "dt_s = 0.75",
                "invalid parameter `run.dt_s` = 0.75: ",
            ),
            (
                "t_end_s = 10.0",
                "t_end_s = 0.0",
                "invalid parameter `run.t_end_s` = 0: ",
            ),
            (
                "sample_s = 0.5",
                "sample_s = inf",
                "invalid parameter `run.sample_s` = inf: ",
            ),
        ] {
            let e = Scene::from_toml(&OK.replace(from, to))
                .unwrap_err()
                .to_string();
            assert!(e.starts_with(expected), "{to}: `{e}` lacks `{expected}`");
        }
        let e = Scene::from_toml(
            &OK.to_string()
                .replace("[run]\n", "[run]\nscheme = \"rk99\"\n"),
        )
        .unwrap_err()
        .to_string();
        assert!(e.starts_with("unknown scheme `rk99` (known: "), "{e}");
        for (bad, value) in [
            ("rtol = 0.0", "0"),
            ("rtol = 2.0", "2"),
            ("atol = -1e-9", "-0.000000001"),
            ("atol = nan", "NaN"),
        ] {
            let key = bad.split(' ').next().unwrap();
            let e = Scene::from_toml(&OK.replace("[run]\n", &format!("[run]\n{bad}\n")))
                .unwrap_err()
                .to_string();
            let expected = format!("invalid parameter `run.{key}` = {value}: ");
            assert!(e.starts_with(&expected), "{bad}: `{e}` lacks `{expected}`");
        }
    }
}
