//! Time schemes: a registry by name, and one [`Stepper`] that dispatches to
//! the family loop ([`imex_rk`] for every IMEX Runge–Kutta tableau, [`paper`]
//! for the paper's Appendix A scheme).
//!
//! Adding an IMEX RK scheme adds a tableau to [`tableau`] and a line to
//! [`imex_tableau`]: no control flow.

pub mod imex_rk;
pub mod paper;
pub mod tableau;

use crate::error::{Error, Result};
use crate::model::{Model, State};

/// Family of a scheme.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Family {
    /// The paper's Appendix A scheme (Euler, monolithic mechanics).
    Paper,
    /// IMEX Runge–Kutta on the reduced model.
    ImexRk,
}

/// What the registry knows of a scheme.
#[derive(Debug, Clone, PartialEq)]
pub struct SchemeInfo {
    /// Registry name.
    pub name: &'static str,
    /// Design order.
    pub order: u32,
    /// Family.
    pub family: Family,
}

/// Every IMEX RK tableau, by name, in registry order.
pub fn imex_tableaux() -> Vec<tableau::ImexTableau> {
    vec![tableau::ars111(), tableau::ars222(), tableau::ars443()]
}

/// The IMEX RK tableau named `name`, checked.
pub fn imex_tableau(name: &str) -> Option<Result<tableau::ImexTableau>> {
    imex_tableaux()
        .into_iter()
        .find(|t| t.name == name)
        .map(|t| t.checked())
}

/// The ordered registry of all schemes.
pub fn registry() -> Vec<SchemeInfo> {
    let mut v = vec![SchemeInfo {
        name: "paper",
        order: 1,
        family: Family::Paper,
    }];
    v.extend(imex_tableaux().into_iter().map(|t| SchemeInfo {
        name: t.name,
        order: t.order,
        family: Family::ImexRk,
    }));
    v
}

/// Names of all schemes, comma separated (for error messages and help).
pub fn names() -> String {
    registry()
        .iter()
        .map(|s| s.name)
        .collect::<Vec<_>>()
        .join(", ")
}

/// The default scheme of the reduced model.
pub const DEFAULT_SCHEME: &str = "ars443";

/// A scheme ready to step one model with one fixed step.
pub enum Stepper {
    /// The paper's scheme.
    Paper(paper::PaperScheme),
    /// An IMEX Runge–Kutta scheme.
    ImexRk(Box<imex_rk::ImexRk>),
}

impl Stepper {
    /// Build the scheme `name` for `model` and the step `dt` (s).
    pub fn new(name: &str, model: &Model, dt: f64) -> Result<Self> {
        if !(dt.is_finite() && dt > 0.0) {
            return Err(Error::InvalidParameter {
                field: "dt_s",
                value: dt.to_string(),
                reason: "must be positive and finite",
            });
        }
        if name == "paper" {
            return Ok(Stepper::Paper(paper::PaperScheme::new(model, dt)?));
        }
        match imex_tableau(name) {
            Some(t) => {
                let mut s = imex_rk::ImexRk::new(model, t?);
                s.prepare(model, dt)?;
                Ok(Stepper::ImexRk(Box::new(s)))
            }
            None => Err(Error::UnknownScheme(name.to_string(), names())),
        }
    }

    /// Advance by one step `dt` (must be the step given to [`Stepper::new`]
    /// for the paper scheme).
    pub fn step(&mut self, model: &Model, state: &mut State, dt: f64) -> Result<()> {
        match self {
            Stepper::Paper(p) => {
                debug_assert_eq!(p.dt(), dt);
                p.step(model, state)
            }
            Stepper::ImexRk(s) => s.step(model, state, dt),
        }
    }

    /// Explicit right-hand-side evaluations (paper: one mechanics solve per step).
    pub fn rhs_evals(&self) -> u64 {
        match self {
            Stepper::Paper(p) => p.steps(),
            Stepper::ImexRk(s) => s.rhs_evals(),
        }
    }
}
