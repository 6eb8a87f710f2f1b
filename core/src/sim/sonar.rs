//! The simulated HC-SR04 pair: a point-like object (a pole, an arm), or a flat plate facing the pair
//! when the geometry's target is `plane`, moving per scenario, pinged every 60 ms. The range noise is
//! each sensor's echo-time error (the module's 3 mm, as a monostatic range): in bistatic mode sensor
//! 2 times the whole path, so its path carries twice it.
//!
//! Stagger: the firmware pings sensor 1, then (half a cycle later, `sonar_stagger_ms`) sensor 2 in
//! monostatic mode or sensor 1 again in bistatic mode, whose burst sensor 2 times; so t2 sees the object
//! where it is then, and a moving object gives the two readings of two positions. The truth is where
//! the object is at the cycle's first ping. The random walk moves once per cycle, between cycles.

use super::scenario::{
    SONAR_STATIC_M, SONAR_STEP_FROM_M, SONAR_STEP_TO_M, STEP_AT_S, Scenario, step_level, sweep_step, triangle,
};
use super::{Air, SimConfig, SimLine, Truth};
use crate::rng::Rng;
use crate::truth::SonarTruth;
use crate::ultrasonic::sonar::{Mode, SonarGeometry, Target};
use crate::ultrasonic::sound::speed_of_sound_m_s;

/// One ping cycle (the HC-SR04 datasheet asks for at least 60 ms between triggers).
pub(crate) const CYCLE_NS: u64 = 60_000_000;
/// One-sigma range noise (the module's 3 mm resolution).
const RANGE_NOISE_M: f64 = 0.003;

#[derive(Debug, Clone)]
pub(crate) struct SonarBoard {
    geometry: SonarGeometry,
    next_at_ns: u64,
    seq: u32,
    /// Samples and time since the scenario started.
    scenario_samples: u64,
    scenario_start_ns: u64,
    walk: (f64, f64),
}

impl SonarBoard {
    pub(crate) fn new(geometry: SonarGeometry) -> Self {
        Self {
            geometry,
            next_at_ns: 0,
            seq: 0,
            scenario_samples: 0,
            scenario_start_ns: 0,
            walk: (0.0, SONAR_STATIC_M),
        }
    }

    pub(crate) fn next_at_ns(&self) -> u64 {
        self.next_at_ns
    }

    pub(crate) fn restart_scenario(&mut self) {
        self.scenario_samples = 0;
        self.scenario_start_ns = self.next_at_ns;
        self.walk = (0.0, SONAR_STATIC_M);
    }

    /// Where the object is at this cycle's first ping and `stagger_s` later.
    fn object_m(&mut self, config: &SimConfig, stagger_s: f64, rng: &mut Rng) -> [(f64, f64); 2] {
        let t_s = (self.next_at_ns - self.scenario_start_ns) as f64 * 1e-9;
        let pings_s = [t_s, t_s + stagger_s];
        match config.sonar_scenario {
            Scenario::Step => pings_s.map(|t| {
                let y_m = step_level(
                    t,
                    SONAR_STEP_FROM_M,
                    SONAR_STEP_TO_M,
                    STEP_AT_S,
                    config.step_ramp_s,
                );
                (0.0, y_m)
            }),
            Scenario::Sweep => [(0.0, sweep_step(self.scenario_samples, config.dwell)); 2],
            Scenario::Triangle => pings_s.map(|t| (0.0, triangle(t, 0.3, 1.0, 0.2))),
            Scenario::RandomWalk => {
                let (x, y) = self.walk;
                self.walk = (
                    (x + rng.normal() * 0.005).clamp(-0.1, 0.1),
                    (y + rng.normal() * 0.01).clamp(0.2, 1.5),
                );
                [self.walk; 2]
            }
            // The TOF board's scenarios leave the object where `static` has it.
            Scenario::Static | Scenario::AxialSweep | Scenario::LateralSweep | Scenario::OffsetStatic => {
                [(0.0, SONAR_STATIC_M); 2]
            }
        }
    }

    /// Whether a sensor at `sensor_x_m` hears an echo arriving along `direction_rad` (from +y toward
    /// +x) from `range_m` away: always inside its nominal beam, with a chance falling linearly to 0
    /// over the next 10° (the HC-SR04's beam edge is soft), never beyond 4 m.
    fn hears(&self, direction_rad: f64, range_m: f64, tilt_sign: f64, rng: &mut Rng) -> bool {
        const EDGE_DEG: f64 = 10.0;
        let off_axis = direction_rad - tilt_sign * self.geometry.axis_tilt_deg.to_radians();
        let beyond_deg = off_axis.to_degrees().abs() - self.geometry.beam_half_angle_deg;
        range_m <= self.geometry.max_range_m && (beyond_deg <= 0.0 || rng.chance(1.0 - beyond_deg / EDGE_DEG))
    }

    /// Each sensor's own echo for the object at (x, y): its range and direction (the line to a
    /// point; the perpendicular to a plate through y facing the pair).
    fn echoes(&self, x_m: f64, y_m: f64) -> [(f64, f64); 2] {
        let half = self.geometry.baseline_m / 2.0;
        match self.geometry.target {
            Target::Point => {
                [-half, half].map(|sensor_x| ((x_m - sensor_x).hypot(y_m), (x_m - sensor_x).atan2(y_m)))
            }
            Target::Plane => [(y_m, 0.0); 2],
        }
    }

    /// Sensor 1 -> object -> sensor 2 (the bistatic path) without noise.
    fn bistatic_path_m(&self, x_m: f64, y_m: f64) -> f64 {
        let [(r1, _), (r2, _)] = self.echoes(x_m, y_m);
        match self.geometry.target {
            Target::Point => r1 + r2,
            // Mirror path: sensor 1's image in the plate to sensor 2.
            Target::Plane => self.geometry.baseline_m.hypot(2.0 * y_m),
        }
    }

    pub(crate) fn step(&mut self, config: &SimConfig, air: Air, rng: &mut Rng) -> SimLine {
        let stagger_s = config.sonar_stagger_ms.max(0.0) * 1e-3;
        let [(x_m, y_m), (x2_m, y2_m)] = self.object_m(config, stagger_s, rng);
        let speed_m_s = speed_of_sound_m_s(air.true_c);
        // Sensor 1's echo of the first ping; sensor 2's of the second.
        let [(r1, direction_1), _] = self.echoes(x_m, y_m);
        let [_, (r2, mut direction_2)] = self.echoes(x2_m, y2_m);
        if (self.geometry.mode, self.geometry.target) == (Mode::Bistatic, Target::Plane) {
            // Sensor 2 hears sensor 1's burst off the plate half-way between them.
            direction_2 = (-self.geometry.baseline_m / 2.0).atan2(y2_m);
        }
        // Each sensor's echo-time error, as the range it stands for.
        let e1 = rng.normal() * RANGE_NOISE_M;
        let e2 = rng.normal() * RANGE_NOISE_M;
        let heard_1 = self.hears(direction_1, r1, 1.0, rng) && !rng.chance(config.sonar_dropout);
        let heard_2 = self.hears(direction_2, r2, -1.0, rng) && !rng.chance(config.sonar_dropout);
        let to_us = |path_m: f64| (path_m / speed_m_s * 1e6).round();
        let t1_us = if heard_1 { to_us(2.0 * (r1 + e1)) } else { 0.0 };
        let t2_us = match (self.geometry.mode, heard_2) {
            (_, false) => 0.0,
            (Mode::Monostatic, true) => to_us(2.0 * (r2 + e2)),
            // Sensor 2 only hears sensor 1's burst, so it needs sensor 1's beam too.
            (Mode::Bistatic, true) if heard_1 => to_us(self.bistatic_path_m(x2_m, y2_m) + 2.0 * e2),
            (Mode::Bistatic, true) => 0.0,
        };
        let (truth_x_m, truth_distance_m) = match self.geometry.target {
            Target::Point => (x_m, x_m.hypot(y_m)),
            // A plate has no x: its nearest point to the midpoint is straight ahead.
            Target::Plane => (0.0, y_m),
        };
        let line = SimLine {
            at_ns: self.next_at_ns,
            text: format!("HC,{},{t1_us},{t2_us},{:.1}", self.seq, air.reported_c),
            truth: Truth::Sonar(SonarTruth {
                distance_m: truth_distance_m,
                x_m: truth_x_m,
                y_m,
            }),
        };
        self.seq = self.seq.wrapping_add(1);
        self.scenario_samples += 1;
        self.next_at_ns += CYCLE_NS;
        line
    }
}
