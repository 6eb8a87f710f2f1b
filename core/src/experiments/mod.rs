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
pub mod tracking_table;

pub use cloud_rates::{CloudRateRow, CloudRateRun, CloudRates, PER_RATE_S, RATES_FPS};
pub use kind::{Kind, SAWTOOTH_S, STATIC_NOISE_S, Venue};
pub use pair_distance::{PAIR_11, measured_distance_mm, true_distance_mm};
pub use simulated::{SimulatedRun, TofRecord, UnparsedLine};
pub use sonar_accuracy::{AccuracyStep, DISTANCES_M, PER_STEP, SonarAccuracy};
pub use sonar_step::SonarStep;
pub use table::{Table, csv_field, low_high, mean_std, median};
pub use tof_fov::TofFov;
pub use tof_histogram::TofHistogram;
pub use tof_linearity::TofLinearity;
pub use tof_noise::{FIG8_POSE, HeldPose, ON_AXIS, TofStaticNoise};
pub use tof_sawtooth::TofSawtooth;
pub use tracking_table::{TrackedFrame, TrackingRuns, TrackingTable};

use crate::chart::Chart;

/// Two true levels (distances) closer than this are the same step.
const SAME_LEVEL: f64 = 1e-9;

/// The step samples at `level` go to: the last of `steps` while it is at that level, else a new one made
/// by `start` (samples arrive grouped by true level; a change of level starts the next step).
fn step_at<T>(
    steps: &mut Vec<T>,
    level: f64,
    level_of: impl Fn(&T) -> f64,
    start: impl FnOnce() -> T,
) -> &mut T {
    if steps
        .last()
        .is_none_or(|step| (level_of(step) - level).abs() > SAME_LEVEL)
    {
        steps.push(start());
    }
    let last = steps.len() - 1;
    &mut steps[last]
}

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
