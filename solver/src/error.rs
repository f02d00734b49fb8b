//! Error type of the solver: every failure names what is wrong.

use thiserror::Error;

/// Everything that can go wrong in the solver, each with enough context to
/// act on without a backtrace.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum Error {
    /// A parameter is outside its valid range; `field` is its TOML key.
    #[error("invalid parameter `{field}` = {value}: {reason}")]
    InvalidParameter {
        field: &'static str,
        value: String,
        reason: &'static str,
    },
    /// The TOML text could not be parsed or has unknown keys.
    #[error("invalid configuration: {0}")]
    Config(String),
    /// The run blew up: a non-finite value or `c <= -1` where `T(c)` is singular.
    #[error("run blew up at t = {t_s} s: {cause}")]
    BlowUp { t_s: f64, cause: String },
    /// A scheme name that is not in the registry.
    #[error("unknown scheme `{0}` (known: {1})")]
    UnknownScheme(String, String),
    /// A scheme's coefficient table is inconsistent.
    #[error("invalid scheme `{name}`: {reason}")]
    InvalidScheme { name: String, reason: String },
    /// A dense linear-algebra step failed (singular matrix, no convergence).
    #[error("linear algebra: {0}")]
    LinearAlgebra(String),
    /// Anything else the caller asked that cannot be done.
    #[error("{0}")]
    Invalid(String),
}

/// Shorthand for `Result<T, solver::Error>`.
pub type Result<T> = std::result::Result<T, Error>;
