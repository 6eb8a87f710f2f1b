//! The seeds' experiments as accumulators: samples in (from the simulator or live hardware, with the
//! true value where it is known), a report out: a CSV table, a chart and a one-line summary. The CLI
//! (`cobotsense experiment`) and the page's experiments panel run the same code.

mod cloud_rates;
mod kind;
mod pair_distance;
mod simulated;
pub mod sonar_accuracy;
pub mod sonar_step;
mod table;
pub mod tof_fov;
pub mod tof_histogram;
pub mod tof_linearity;
pub mod tof_noise;
pub mod tof_sawtooth;

pub use cloud_rates::{CloudRateRow, CloudRateRun, CloudRates, PER_RATE_S, RATES_FPS};
pub use kind::{Kind, SAWTOOTH_S, STATIC_NOISE_S};
pub use pair_distance::{PAIR_11, measured_distance_mm, true_distance_mm};
pub use simulated::{SimulatedRun, TofRecord, UnparsedLine};
pub use sonar_accuracy::{AccuracyStep, DISTANCES_M, PER_STEP, SonarAccuracy};
pub use sonar_step::SonarStep;
pub use table::{Table, csv_field, mean_std, median};
pub use tof_fov::TofFov;
pub use tof_histogram::TofHistogram;
pub use tof_linearity::TofLinearity;
pub use tof_noise::{FIG8_POSE, HeldPose, ON_AXIS, TofStaticNoise};
pub use tof_sawtooth::TofSawtooth;

use crate::chart::Chart;

/// What an experiment produces.
#[derive(Debug, Clone, PartialEq)]
pub struct Report {
    pub table: Table,
    pub chart: Chart,
    /// One line, starting with the experiment's name.
    pub summary: String,
}

#[cfg(all(test, not(target_arch = "wasm32")))]
mod tests;
