//! The cell's zone model and the assumptions behind it, with the project's defaults and those of the
//! standards (documented in `docs/safety.md`). Serde, so the page can save and load it as JSON.

use serde::{Deserialize, Serialize};

/// How the protective distance is found.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum ZoneModel {
    /// Fixed distances from the robot, m.
    Fixed { protective_m: f64, warning_m: f64 },
    /// ISO/TS 15066 speed and separation monitoring: the protective distance follows from the speeds
    /// and times in the config; the warning zone extends it by `warning_margin_m`.
    Ssm,
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct SafetyConfig {
    pub model: ZoneModel,
    /// Robot speed toward the person, m/s (default 0.25, docs/safety.md).
    pub robot_speed_m_s: f64,
    /// Person approach speed used while none is measured, m/s (ISO 13855's 1.6 m/s walking speed).
    pub person_speed_assumed_m_s: f64,
    /// Never use a measured approach speed below this, m/s (0: trust the measurement).
    pub person_speed_floor_m_s: f64,
    /// Time from the person entering to the robot starting to stop (sensing + processing + controller), s.
    pub reaction_time_s: f64,
    /// Time the robot takes to stop from `robot_speed_m_s`, s.
    pub stopping_time_s: f64,
    /// Intrusion distance C (reach of a body part before detection), m.
    pub intrusion_m: f64,
    /// Robot position uncertainty Z_r, m.
    pub robot_uncertainty_m: f64,
    /// Warning zone beyond the protective distance (SSM model), m.
    pub warning_margin_m: f64,
    /// A zone is left for a less strict one only this far past its boundary (no flicker), m.
    pub hysteresis_m: f64,
    /// Inputs older than this are ignored; with no fresh input the view fails safe (protective stop), s.
    pub stale_after_s: f64,
    /// Relative uncertainty of the camera's distance (person height and box fit), e.g. 0.2 = ±20 %.
    pub camera_rel_uncertainty: f64,
}

impl Default for SafetyConfig {
    fn default() -> Self {
        Self {
            model: ZoneModel::Ssm,
            robot_speed_m_s: 0.25,
            person_speed_assumed_m_s: 1.6,
            person_speed_floor_m_s: 0.0,
            reaction_time_s: 0.1,
            stopping_time_s: 0.3,
            intrusion_m: 0.1,
            robot_uncertainty_m: 0.01,
            warning_margin_m: 0.5,
            hysteresis_m: 0.05,
            stale_after_s: 1.0,
            camera_rel_uncertainty: 0.2,
        }
    }
}
