//! File output: atomic, deterministic writes of Parquet tables and text/JSON.

pub mod parquet;

pub use parquet::{read_parquet, write_atomic, write_parquet_atomic, IoError};
