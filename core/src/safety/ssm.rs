//! ISO/TS 15066 (5.5.4) speed and separation monitoring: the protective separation distance
//!
//! S_p = S_h + S_r + S_s + C + Z_d + Z_r
//!
//! with S_h = v_h·(T_r + T_s) the person's travel while the robot reacts and stops, S_r = v_r·T_r the
//! robot's travel while it reacts, S_s the robot's stopping distance (v_r·T_s/2 for a constant
//! deceleration), C the intrusion distance, Z_d the person's position uncertainty (the sensor's) and Z_r
//! the robot's.

use serde::Serialize;

use super::SafetyConfig;

/// The protective distance and its terms, m, so the view can show where it comes from.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Separation {
    pub person_m: f64,
    pub robot_reaction_m: f64,
    pub robot_stopping_m: f64,
    pub intrusion_m: f64,
    pub sensor_uncertainty_m: f64,
    pub robot_uncertainty_m: f64,
    pub total_m: f64,
    /// The approach speed used, m/s.
    pub person_speed_m_s: f64,
}

/// S_p for a person approaching at `person_speed_m_s` (measured, or `None` for the assumed speed), seen
/// by a sensor with `sensor_uncertainty_m`.
pub fn protective_separation(
    config: &SafetyConfig,
    person_speed_m_s: Option<f64>,
    sensor_uncertainty_m: f64,
) -> Separation {
    let v_h = person_speed_m_s
        .map_or(config.person_speed_assumed_m_s, |v| {
            v.max(config.person_speed_floor_m_s)
        })
        .max(0.0);
    let v_r = config.robot_speed_m_s.max(0.0);
    let (t_r, t_s) = (config.reaction_time_s.max(0.0), config.stopping_time_s.max(0.0));
    let person_m = v_h * (t_r + t_s);
    let robot_reaction_m = v_r * t_r;
    let robot_stopping_m = 0.5 * v_r * t_s;
    let intrusion_m = config.intrusion_m.max(0.0);
    let sensor_uncertainty_m = sensor_uncertainty_m.max(0.0);
    let robot_uncertainty_m = config.robot_uncertainty_m.max(0.0);
    Separation {
        person_m,
        robot_reaction_m,
        robot_stopping_m,
        intrusion_m,
        sensor_uncertainty_m,
        robot_uncertainty_m,
        total_m: person_m
            + robot_reaction_m
            + robot_stopping_m
            + intrusion_m
            + sensor_uncertainty_m
            + robot_uncertainty_m,
        person_speed_m_s: v_h,
    }
}
