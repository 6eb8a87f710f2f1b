//! One emitter-receiver pair's distance in a TOF sample: true (from the simulator's pose) and as
//! measured (its raw time at the believed temperature), for the experiments on single pairs.

use crate::protocol::{TofSample, TofTruth};
use crate::ultrasonic::tof::calibrate::distances_at_mm;
use crate::ultrasonic::tof::pose::pose_from_xyz_rpy;
use crate::ultrasonic::tof::{Layout, distance_from_time_mm};

/// The pair the single-pair experiments follow: E1 -> R1 (t11, line order 0), on the axis in the
/// simulator's axial and lateral sweeps.
pub const PAIR_11: usize = 0;

/// Pair `k`'s true distance at `truth`'s pose, mm, to the µm (the pose's rounding off the scenario's
/// distances).
pub fn true_distance_mm(layout: &Layout, truth: &TofTruth, k: usize) -> Option<f64> {
    let distances = distances_at_mm(layout, &pose_from_xyz_rpy(truth.xyz_mm, truth.rpy_deg));
    distances.get(k).map(|d| (d * 1e3).round() / 1e3)
}

/// Pair `k`'s distance as `sample` measured it, mm (`None`: no edge), at the temperature the pipeline
/// believed.
pub fn measured_distance_mm(layout: &Layout, sample: &TofSample, k: usize) -> Option<f64> {
    distance_from_time_mm(layout, k, *sample.tof_us.get(k)?, sample.temp_c)
}
