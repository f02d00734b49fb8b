//! Time schemes: a registry by name, and one [`Stepper`] that dispatches to
//! the family loop ([`imex_rk`] for every IMEX Runge–Kutta tableau,
//! [`multistep`] for every SBDF table, [`etd`] for ETDRK4, [`paper`] for the
//! paper's Appendix A scheme). Tableaux with an embedded pair are run
//! adaptively by the driver ([`adaptive`]).
//!
//! Adding an IMEX RK scheme adds a tableau to [`tableau`] and a line to
//! [`imex_tableaux`]; an SBDF scheme a table to [`multistep::tables`]: no
//! control flow.

pub mod adaptive;
pub mod etd;
pub mod imex_rk;
pub mod linearised;
pub mod multistep;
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
    /// IMEX multistep (SBDF) on the reduced model.
    Multistep,
    /// Exponential time differencing (ETDRK4) on the reduced model.
    Exponential,
    /// IMEX RK with the step's frozen Jacobian as the implicit part.
    Linearised,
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
    /// Step-size controlled (uses `rtol`/`atol`, `dt_s` is the initial step).
    pub adaptive: bool,
}

/// Every IMEX RK tableau, by name, in registry order.
pub fn imex_tableaux() -> Vec<tableau::ImexTableau> {
    vec![
        tableau::ars111(),
        tableau::ars222(),
        tableau::ars443(),
        tableau::ark436l2sa(),
    ]
}

/// The IMEX RK tableau named `name`, checked.
pub fn imex_tableau(name: &str) -> Option<Result<tableau::ImexTableau>> {
    imex_tableaux()
        .into_iter()
        .find(|t| t.name == name)
        .map(|t| t.checked())
}

/// Every linearised IMEX scheme: `(name, tableau, implicit blocks)`.
pub fn linearised_schemes() -> Vec<(&'static str, &'static str, linearised::Coupling)> {
    vec![
        ("ars443-lin", "ars443", linearised::Coupling::Full),
        ("ars443-linc", "ars443", linearised::Coupling::Regulator),
    ]
}

/// The ordered registry of all schemes.
pub fn registry() -> Vec<SchemeInfo> {
    let mut v = vec![SchemeInfo {
        name: "paper",
        order: 1,
        family: Family::Paper,
        adaptive: false,
    }];
    v.extend(imex_tableaux().into_iter().map(|t| SchemeInfo {
        name: t.name,
        order: t.order,
        family: Family::ImexRk,
        adaptive: t.embedded_order.is_some(),
    }));
    v.extend(multistep::tables().into_iter().map(|t| SchemeInfo {
        name: t.name,
        order: t.order,
        family: Family::Multistep,
        adaptive: false,
    }));
    v.push(SchemeInfo {
        name: ETDRK4,
        order: 4,
        family: Family::Exponential,
        adaptive: false,
    });
    v.extend(linearised_schemes().into_iter().map(|(name, t, _)| {
        SchemeInfo {
            name,
            order: imex_tableaux()
                .iter()
                .find(|x| x.name == t)
                .map_or(0, |x| x.order),
            family: Family::Linearised,
            adaptive: false,
        }
    }));
    v
}

/// Registry name of the exponential integrator.
pub const ETDRK4: &str = "etdrk4";

/// The registry entry named `name`.
pub fn info(name: &str) -> Option<SchemeInfo> {
    registry().into_iter().find(|s| s.name == name)
}

/// The SBDF table named `name`, checked.
pub fn multistep_table(name: &str) -> Option<Result<multistep::MultistepTable>> {
    multistep::tables()
        .into_iter()
        .find(|t| t.name == name)
        .map(|t| t.checked())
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
    /// An IMEX Runge–Kutta scheme (an embedded pair run at a fixed step).
    ImexRk(Box<imex_rk::ImexRk>),
    /// An SBDF scheme (keeps a history: one stepper per trajectory).
    Multistep(Box<multistep::Multistep>),
    /// ETDRK4.
    Exponential(Box<etd::Etdrk4>),
    /// A linearised IMEX RK scheme.
    Linearised(Box<linearised::LinearisedImex>),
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
        if name == ETDRK4 {
            return Ok(Stepper::Exponential(Box::new(etd::Etdrk4::new(model, dt)?)));
        }
        if let Some((_, t, coupling)) = linearised_schemes().into_iter().find(|l| l.0 == name) {
            let tab = imex_tableau(t).expect("registered tableau")?;
            return Ok(Stepper::Linearised(Box::new(
                linearised::LinearisedImex::new(model, tab, coupling)?,
            )));
        }
        if let Some(t) = multistep_table(name) {
            return Ok(Stepper::Multistep(Box::new(multistep::Multistep::new(
                model, t?, dt,
            )?)));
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
            Stepper::Multistep(s) => {
                debug_assert_eq!(s.dt(), dt);
                s.step(model, state)
            }
            Stepper::Exponential(s) => {
                debug_assert_eq!(s.dt(), dt);
                s.step(model, state)
            }
            Stepper::Linearised(s) => s.step(model, state, dt),
        }
    }

    /// Explicit right-hand-side evaluations (paper: one mechanics solve per step).
    pub fn rhs_evals(&self) -> u64 {
        match self {
            Stepper::Paper(p) => p.steps(),
            Stepper::ImexRk(s) => s.rhs_evals(),
            Stepper::Multistep(s) => s.rhs_evals(),
            Stepper::Exponential(s) => s.rhs_evals(),
            Stepper::Linearised(s) => s.rhs_evals(),
        }
    }
}
