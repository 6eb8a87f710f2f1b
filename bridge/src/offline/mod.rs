//! The offline subcommands: run `core` on files (serial logs, clips, images) and write CSV and plots.

pub mod classify;
pub mod cloud;
pub mod csv;
pub mod detect;
pub mod experiment;
pub mod export;
pub mod lighting;
pub mod log;
pub mod model_files;
pub mod pose;
pub mod sonar;
pub mod track;
pub mod tracking_table;
