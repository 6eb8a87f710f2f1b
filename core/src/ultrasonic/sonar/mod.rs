//! The HC-SR04 pair (seed 000): echo times -> two distances -> object position in the pair's plane,
//! distance from the midpoint D and its uncertainty ΔD.
//!
//! Frame: sensor 1 at (-L/2, 0), sensor 2 at (+L/2, 0), y forward, origin at the midpoint. A point-like
//! object is where the circle of radius d1 around sensor 1 meets the circle of radius d2 around
//! sensor 2 (y >= 0). That gives `D² = (d1² + d2²)/2 - L²/4` (Apollonius), which replaces the seed's
//! eq. 3: see [`seed_000`] and `docs/ultrasonic.md` for why and by how much they differ. A flat target
//! (a plate, a wall) echoes along the perpendiculars instead: [`Target`].

mod error;
mod median;
pub mod seed_000;
mod target;

pub use error::{BudgetError, DistanceError, ErrorBudget};
pub use median::ping_median;
pub use target::{EchoDirections, Located, Target, locate};

use serde::{Deserialize, Serialize};

use super::sound::{air_temp_c, speed_of_sound_m_s};
use crate::shown::shown;

crate::named_enum! {
    /// How the two sensors are wired.
    #[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
    #[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
    pub enum Mode("HC-SR04 mode") {
        /// Each sensor pings and hears its own echo: d1 = v·t1/2, d2 = v·t2/2.
        #[default]
        Monostatic = "monostatic",
        /// Sensor 2's TRIG is blocked: it only hears sensor 1's burst, so v·t2 is the path
        /// sensor 1 -> object -> sensor 2 and d2 = v·t2 - d1 (the circle-ellipse intersection).
        Bistatic = "bistatic",
    }
}

/// Where the sensors are and what they can see.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(default)]
pub struct SonarGeometry {
    pub mode: Mode,
    /// What the echoes come from (default a point-like object).
    pub target: Target,
    /// Distance between the two sensors, L.
    pub baseline_m: f64,
    /// Each axis tilted from +y toward the midline by this angle (0 = parallel axes). Default 7.5°:
    /// the 15° between the two axes (docs/ultrasonic.md).
    pub axis_tilt_deg: f64,
    /// Half-angle of each sensor's beam (HC-SR04 datasheet: 15°).
    pub beam_half_angle_deg: f64,
    /// The HC-SR04's rated range, 2 cm to 4 m.
    pub min_range_m: f64,
    pub max_range_m: f64,
}

impl Default for SonarGeometry {
    fn default() -> Self {
        Self {
            mode: Mode::Monostatic,
            target: Target::Point,
            baseline_m: 0.2,
            axis_tilt_deg: 7.5,
            beam_half_angle_deg: 15.0,
            min_range_m: 0.02,
            max_range_m: 4.0,
        }
    }
}

impl SonarGeometry {
    /// Where sensor `sensor` (1 or 2) sits on the baseline, m (sensor 1 at -L/2).
    pub fn sensor_x_m(&self, sensor: u8) -> f64 {
        let half = self.baseline_m / 2.0;
        if sensor == 1 { -half } else { half }
    }

    /// The outline of sensor `sensor`'s beam out to `reach_m` along its axis, in the pair's frame (x
    /// along the baseline, y forward, m): the sensor, then the two edges' ends (axis tilted toward the
    /// midline by `axis_tilt_deg`, edges `beam_half_angle_deg` either side). What the page draws.
    pub fn beam_outline_m(&self, sensor: u8, reach_m: f64) -> [(f64, f64); 3] {
        let x = self.sensor_x_m(sensor);
        // Sensor 1's axis leans to +x, sensor 2's to -x (both toward the midline).
        let lean = if sensor == 1 { 1.0 } else { -1.0 };
        let axis = lean * self.axis_tilt_deg.to_radians();
        let half = self.beam_half_angle_deg.to_radians();
        let edge = |angle: f64| {
            (
                x + reach_m * angle.sin() / half.cos(),
                reach_m * angle.cos() / half.cos(),
            )
        };
        [(x, 0.0), edge(axis - half), edge(axis + half)]
    }
}

/// Why a sample has no (trustworthy) position.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, thiserror::Error)]
#[serde(tag = "problem", rename_all = "snake_case")]
pub enum SonarProblem {
    #[error("sensor {sensor} heard no echo")]
    NoEcho { sensor: u8 },
    #[error("sensor {sensor} reads {} m, outside the 2 cm - 4 m range", shown(.distance_m, 3))]
    OutOfRange { sensor: u8, distance_m: f64 },
    #[error("the two distances are inconsistent: no point is at both (|d1 - d2| > L or d1 + d2 < L)")]
    NoIntersection,
    #[error("the object is on the sensors' baseline: position and error are undefined")]
    OnBaseline,
    #[error("input is not a finite number")]
    NotFinite,
}

impl SonarProblem {
    /// Its stable code on the wire (`problem_code`), for tools; the same word as its serde tag.
    pub(crate) fn code(&self) -> &'static str {
        match self {
            SonarProblem::NoEcho { .. } => "no_echo",
            SonarProblem::OutOfRange { .. } => "out_of_range",
            SonarProblem::NoIntersection => "no_intersection",
            SonarProblem::OnBaseline => "on_baseline",
            SonarProblem::NotFinite => "not_finite",
        }
    }
}

/// One solved sample. Values that cannot be computed are `None`, never NaN.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SonarFix {
    pub d1_m: Option<f64>,
    pub d2_m: Option<f64>,
    pub x_m: Option<f64>,
    pub y_m: Option<f64>,
    /// D, distance of the object from the midpoint between the sensors.
    pub distance_m: Option<f64>,
    /// ΔD by first-order propagation, with the contribution of each error source.
    pub distance_error: Option<DistanceError>,
    /// The object lies inside both sensors' beams.
    pub in_beam: bool,
    /// `None` when the sample is geometrically consistent.
    pub problem: Option<SonarProblem>,
}

impl SonarFix {
    pub fn valid(&self) -> bool {
        self.problem.is_none()
    }

    fn rejected(d1_m: Option<f64>, d2_m: Option<f64>, problem: SonarProblem) -> Self {
        let finite = |d: Option<f64>| d.filter(|d| d.is_finite());
        Self {
            d1_m: finite(d1_m),
            d2_m: finite(d2_m),
            x_m: None,
            y_m: None,
            distance_m: None,
            distance_error: None,
            in_beam: false,
            problem: Some(problem),
        }
    }
}

/// The two distances the echo times stand for, in `mode`, at speed of sound `speed_m_s`.
pub(crate) fn distances_m(mode: Mode, t1_us: f64, t2_us: f64, speed_m_s: f64) -> (f64, f64) {
    let d1_m = speed_m_s * t1_us * 1e-6 / 2.0;
    let d2_m = match mode {
        Mode::Monostatic => speed_m_s * t2_us * 1e-6 / 2.0,
        Mode::Bistatic => speed_m_s * t2_us * 1e-6 - d1_m,
    };
    (d1_m, d2_m)
}

/// Solves a sample of echo times (µs, 0 = no echo) at `temp_c` (the default temperature when it is
/// `None` or no working thermometer can mean it: `sound::air_temp_c`).
pub fn solve_times(
    geometry: &SonarGeometry,
    budget: &ErrorBudget,
    t1_us: f64,
    t2_us: f64,
    temp_c: Option<f64>,
) -> SonarFix {
    let temp_c = air_temp_c(temp_c);
    if !(t1_us.is_finite() && t2_us.is_finite()) || t1_us < 0.0 || t2_us < 0.0 {
        return SonarFix::rejected(None, None, SonarProblem::NotFinite);
    }
    let speed_m_s = speed_of_sound_m_s(temp_c);
    let (d1_m, d2_m) = distances_m(geometry.mode, t1_us, t2_us, speed_m_s);
    for (sensor, t_us) in [(1, t1_us), (2, t2_us)] {
        if t_us == 0.0 {
            let known = |d: f64, t: f64| (t > 0.0 && geometry.mode == Mode::Monostatic).then_some(d);
            return SonarFix::rejected(
                known(d1_m, t1_us),
                known(d2_m, t2_us),
                SonarProblem::NoEcho { sensor },
            );
        }
    }
    solve(geometry, d1_m, d2_m, |position| {
        error::from_times(geometry, budget, position, t1_us, t2_us, temp_c)
    })
}

/// Solves a sample that already holds two distances (the plain-cm serial lines).
pub(crate) fn solve_distances(
    geometry: &SonarGeometry,
    budget: &ErrorBudget,
    d1_m: f64,
    d2_m: f64,
) -> SonarFix {
    if !(d1_m.is_finite() && d2_m.is_finite()) || d1_m < 0.0 || d2_m < 0.0 {
        return SonarFix::rejected(None, None, SonarProblem::NotFinite);
    }
    solve(geometry, d1_m, d2_m, |position| {
        error::from_distances(budget, position)
    })
}

/// Range checks, the target's position ([`locate`]), then the error estimate by `propagate`.
fn solve(
    geometry: &SonarGeometry,
    d1_m: f64,
    d2_m: f64,
    propagate: impl FnOnce(&Located) -> DistanceError,
) -> SonarFix {
    for (sensor, distance_m) in [(1, d1_m), (2, d2_m)] {
        if !(geometry.min_range_m..=geometry.max_range_m).contains(&distance_m) {
            return SonarFix::rejected(
                Some(d1_m),
                Some(d2_m),
                SonarProblem::OutOfRange { sensor, distance_m },
            );
        }
    }
    let located = match locate(geometry.target, geometry.mode, geometry.baseline_m, d1_m, d2_m) {
        Ok(located) => located,
        Err(problem) => return SonarFix::rejected(Some(d1_m), Some(d2_m), problem),
    };
    SonarFix {
        d1_m: Some(d1_m),
        d2_m: Some(d2_m),
        x_m: Some(located.x_m),
        y_m: Some(located.y_m),
        distance_m: Some(located.distance_m),
        distance_error: Some(propagate(&located)),
        in_beam: in_beam(geometry, &located.echo_directions_rad),
        problem: None,
    }
}

/// Whether every echo direction is inside its sensor's beam (axes tilted toward the midline by
/// `axis_tilt_deg`: sensor 1's leans to +x, sensor 2's to -x).
fn in_beam(geometry: &SonarGeometry, echoes: &EchoDirections) -> bool {
    let tilt = geometry.axis_tilt_deg.to_radians();
    let limit = geometry.beam_half_angle_deg.to_radians();
    echoes
        .sensor_1
        .iter()
        .all(|direction| (direction - tilt).abs() <= limit)
        && (echoes.sensor_2 + tilt).abs() <= limit
}

#[cfg(all(test, not(target_arch = "wasm32")))]
mod tests;
