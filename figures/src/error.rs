//! The error of the figure pipeline.

use polars::prelude::PolarsError;

/// Errors of a figure target, each naming what went wrong.
#[derive(Debug, thiserror::Error)]
pub enum FigError {
    /// The solver refused or failed.
    #[error(transparent)]
    Solver(#[from] solver::Error),
    /// Reading or writing a file failed.
    #[error(transparent)]
    Io(#[from] crate::io::IoError),
    /// Building a data frame failed.
    #[error("data frame: {0}")]
    Polars(#[from] PolarsError),
    /// Plotting failed.
    #[error("plot: {0}")]
    Plot(String),
    /// What was asked for does not exist where it was asked, with the
    /// computed reason (exit code 3; not bad input).
    #[error("{0}")]
    NotFound(String),
    /// Anything else.
    #[error("{0}")]
    Other(String),
}
