//! The messages of the derived channels, typed once: Foxglove's `PoseInFrame` (with the pair's
//! distance beside it), `FrameTransform`, and the recorded serial line. Their JSON Schemas are
//! generated from these types (`schemas.rs`). Fields are declared in alphabetical order, the order
//! in which the JSON has always listed them.

use schemars::JsonSchema;
use serde::Serialize;

/// Foxglove's `{sec, nsec}` time.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, JsonSchema)]
pub struct Timestamp {
    #[schemars(range(max = 999_999_999))]
    pub nsec: u32,
    pub sec: u64,
}

impl Timestamp {
    pub fn from_ns(t_ns: u64) -> Self {
        Self {
            // The remainder is below 10^9, so it fits.
            nsec: (t_ns % 1_000_000_000) as u32,
            sec: t_ns / 1_000_000_000,
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, JsonSchema)]
pub struct Vector3 {
    pub x: f64,
    pub y: f64,
    pub z: f64,
}

/// A unit quaternion.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, JsonSchema)]
pub struct Quaternion {
    pub w: f64,
    pub x: f64,
    pub y: f64,
    pub z: f64,
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, JsonSchema)]
pub struct Pose {
    pub orientation: Quaternion,
    pub position: Vector3,
}

/// The object's position in the HC-SR04 pair's plane (frame `sonar_pair`: x along the baseline,
/// y forward, m), with D and its error.
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
pub struct PoseInFrame {
    /// Distance from the pair's midpoint, m.
    #[serde(rename = "D_m")]
    pub distance_m: Option<f64>,
    /// One-sigma error of D, m.
    #[serde(rename = "dD_m")]
    pub distance_err_m: Option<f64>,
    pub frame_id: String,
    pub in_beam: bool,
    pub pose: Pose,
    pub timestamp: Timestamp,
    pub valid: bool,
}

/// The TOF board's pose `emitter_from_receiver`: `tof_receiver` in `tof_emitter` (m, quaternion).
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
pub struct FrameTransform {
    pub child_frame_id: String,
    pub parent_frame_id: String,
    pub rotation: Quaternion,
    pub timestamp: Timestamp,
    pub translation: Vector3,
}

/// One line from a sensor board's serial port, exactly as received (line ending removed).
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
pub struct SerialLine<'a> {
    pub line: &'a str,
    /// Host receive time, ns since the Unix epoch.
    pub t_ns: u64,
}
