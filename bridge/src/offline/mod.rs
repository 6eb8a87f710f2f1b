//! The offline subcommands: run `core` on files (serial logs, clips, images) and write CSV and plots.
//! The ones that run the image models are in builds with the `models` feature only; their arguments
//! (`model_args`, `experiment`) are in every build.

#[cfg(feature = "models")]
pub mod classify;
pub mod cloud;
pub mod csv;
#[cfg(feature = "models")]
pub mod detect;
pub mod experiment;
pub mod export;
pub mod image_file;
#[cfg(feature = "models")]
pub mod lighting;
pub mod log;
pub mod model_args;
#[cfg(feature = "models")]
pub mod model_files;
pub mod pose;
pub mod sonar;
pub mod track;
#[cfg(feature = "models")]
pub mod tracking_table;
