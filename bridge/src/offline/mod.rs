//! The offline subcommands: run `core` on files (serial logs) and write CSV and plots.

pub mod csv;
pub mod experiment;
pub mod export;
pub mod log;
pub mod pose;
pub mod sonar;
pub mod track;
