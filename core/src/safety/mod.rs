//! The cell's safety view (beyond the seeds): how close the person is to the robot, and which zone that
//! puts the cell in: `safe`, `warning` or `protective_stop`.
//!
//! Inputs are the sonar pair's range (the pair sits at the robot base, so its D is the person–robot
//! separation) and the camera's estimate of the tracked person's distance (from the person's height in
//! pixels). The protective distance is either fixed or the ISO/TS 15066 speed-and-separation monitoring
//! (SSM) formula with the person's approach speed estimated from the inputs. Every decision says which
//! input decided it and by what margin.
//!
//! This is a monitoring aid, not a certified safety function: the inputs are not safety-rated sensors and
//! nothing here is validated to ISO 13849 / IEC 62061. `docs/safety.md` lists what it does not guarantee.

mod camera_range;
mod config;
mod monitor;
mod speed;
mod ssm;

pub use camera_range::{PERSON_HEIGHT_M, focal_px_from_hfov, person_distance_m};
pub use config::{SafetyConfig, ZoneModel};
pub use monitor::{Decision, InputKind, RangeInput, Zone, ZoneChange, ZoneMonitor};
pub use speed::ApproachSpeed;
pub use ssm::{Separation, protective_separation};

#[cfg(all(test, not(target_arch = "wasm32")))]
mod tests;
