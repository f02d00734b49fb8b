//! # porodrop figures
//!
//! Figure pipeline infrastructure: deterministic Parquet/JSON [`io`] and
//! PNG/SVG [`plot`]ting with a bundled font.

pub mod bench;
pub mod cli;
pub mod curve_cmd;
pub mod error;
pub mod figs;
pub mod io;
pub mod orbit_cmd;
pub mod orbit_reach;
pub mod plot;
pub mod publish;
pub mod revision;
pub mod sweep_bench;
pub mod targets;
