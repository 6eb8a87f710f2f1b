//! Ground truth: where the simulator put the sonar's object and the TOF receiver when it made a
//! sample. It travels with simulated samples on the wire (`protocol`) and is what the experiments
//! compare against; it sits below both `protocol` and `sim`, so neither imports the other for it.

use serde::{Deserialize, Serialize};

/// The simulator's ground truth for a sonar sample.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct SonarTruth {
    #[serde(rename = "D_m")]
    pub distance_m: f64,
    pub x_m: f64,
    pub y_m: f64,
}

/// The simulator's ground truth for a TOF sample.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct TofTruth {
    pub xyz_mm: [f64; 3],
    pub rpy_deg: [f64; 3],
}
