//! The sensor simulator: physically modelled HC-SR04 pair and TOF board emitting the same serial lines
//! real boards send, with the ground truth beside each line. Deterministic for a given seed.
//!
//! Physics: echo times from the true geometry at the speed of sound of a simulated (slowly drifting)
//! air temperature, which the lines report as each board's thermometer would (with its calibration
//! bias and lag, `thermometer`); HC-SR04 3 mm range noise, times in whole µs, no echo outside the beams
//! (soft edge) and on random dropouts, one ping cycle every 60 ms with sensor 2 pinged 30 ms after
//! sensor 1 (the firmware's stagger); TOF board at 60 Hz with σ = 0.53 mm per distance (seed 003
//! Fig. 3a), occasional one-period (25 µs) jumps, and what its receivers hear (`tof_reception`: field
//! of view, range, near-field bias; seed 003 Figs. 4, 5).

mod scenario;
mod sonar;
mod thermometer;
mod tof;
pub mod tof_reception;
pub mod tof_sweeps;

pub use scenario::{
    SONAR_STATIC_M, SONAR_STEP_FROM_M, SONAR_STEP_TO_M, STEP_AT_S, Scenario, TOF_STATIC_Z_MM,
    TOF_STEP_TO_Z_MM,
};
pub use thermometer::Thermometer;

use serde::{Deserialize, Serialize};

use crate::rng::Rng;
use crate::truth::{SonarTruth, TofTruth};
use crate::ultrasonic::sonar::SonarGeometry;
use crate::ultrasonic::tof::Layout;

/// What the simulator produces next: one serial line, when, and what was true then.
#[derive(Debug, Clone, PartialEq)]
pub struct SimLine {
    /// Simulated time since the start, ns.
    pub at_ns: u64,
    /// The line as a board would send it (no line ending).
    pub text: String,
    pub truth: Truth,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Truth {
    Sonar(SonarTruth),
    Tof(TofTruth),
}

/// Simulator settings (defaults: docs/cli.md, `cobotsense bridge`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct SimConfig {
    pub seed: u64,
    /// Sonar scenario; `None` = static 0.5 m.
    pub sonar_scenario: Scenario,
    /// TOF scenario; default triangle ±100 mm along z.
    pub tof_scenario: Scenario,
    /// Samples per step of the `sweep` scenario (seed 000 exp. 1: 10).
    pub dwell: u32,
    /// Speed of the TOF `triangle` motion, mm/s.
    pub speed_mm_s: f64,
    /// Mean air temperature, °C.
    pub temp_c: f64,
    /// Probability that one sonar ping hears no echo.
    pub sonar_dropout: f64,
    /// Probability per channel and sample of a one-period TOF jump.
    pub tof_jump: f64,
    /// The thermometers' calibration error: what they read above the air, °C (0: calibrated).
    pub thermometer_bias_c: f64,
    /// The thermometers' first-order lag behind the air, s (0: none; a DS18B20 in still air is of the
    /// order of a minute).
    pub thermometer_lag_s: f64,
    /// Time between the pair's two pings in one cycle, ms (the firmware: half the 60 ms cycle). Sensor 2's
    /// echo sees the object where it is this much after sensor 1's.
    pub sonar_stagger_ms: f64,
    /// How long the `step` scenario's hand takes to move the object (or the receiver) from the first
    /// level to the second, s (0: an instantaneous jump).
    pub step_ramp_s: f64,
}

impl Default for SimConfig {
    fn default() -> Self {
        Self {
            seed: 1,
            sonar_scenario: Scenario::Static,
            tof_scenario: Scenario::Triangle,
            dwell: 10,
            speed_mm_s: 150.0,
            temp_c: 22.0,
            sonar_dropout: 0.02,
            tof_jump: 0.002,
            thermometer_bias_c: 0.0,
            thermometer_lag_s: 0.0,
            sonar_stagger_ms: 30.0,
            step_ramp_s: 0.5,
        }
    }
}

/// Both boards, interleaved in time order.
#[derive(Debug, Clone)]
pub struct Simulator {
    config: SimConfig,
    sonar: sonar::SonarBoard,
    tof: tof::TofBoard,
    /// Each board's own thermometer: sonar, TOF.
    thermometers: [Thermometer; 2],
    rng: Rng,
}

/// The air a sample is taken in: its true temperature (the physics) and what the board's thermometer
/// reports on the line.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Air {
    pub true_c: f64,
    pub reported_c: f64,
}

impl Simulator {
    pub fn new(config: SimConfig, sonar_geometry: SonarGeometry, tof_layout: Layout) -> Self {
        let rng = Rng::new(config.seed);
        Self {
            sonar: sonar::SonarBoard::new(sonar_geometry),
            tof: tof::TofBoard::new(tof_layout),
            thermometers: [Thermometer::default(); 2],
            rng,
            config,
        }
    }

    pub fn config(&self) -> &SimConfig {
        &self.config
    }

    /// Switches both boards to `scenario` from their next sample on (page control messages).
    pub fn set_scenario(&mut self, scenario: Scenario) {
        self.config.sonar_scenario = scenario;
        self.config.tof_scenario = scenario;
        self.sonar.restart_scenario();
        self.tof.restart_scenario();
    }

    /// Air temperature at `at_ns`: the mean plus a slow ±0.5 °C drift (10 minute period).
    fn air_temp_c(&self, at_ns: u64) -> f64 {
        let t_s = at_ns as f64 * 1e-9;
        self.config.temp_c + 0.5 * (std::f64::consts::TAU * t_s / 600.0).sin()
    }

    /// The air at `at_ns` and what thermometer `board` (0 sonar, 1 TOF) reports of it.
    fn air(&mut self, board: usize, at_ns: u64) -> Air {
        let true_c = self.air_temp_c(at_ns);
        let read_c = self.thermometers[board].read_c(
            true_c,
            at_ns,
            self.config.thermometer_bias_c,
            self.config.thermometer_lag_s,
        );
        Air {
            true_c,
            reported_c: thermometer::reported_c(read_c),
        }
    }

    /// The next line in time order.
    pub fn next_line(&mut self) -> SimLine {
        if self.sonar.next_at_ns() <= self.tof.next_at_ns() {
            let air = self.air(0, self.sonar.next_at_ns());
            self.sonar.step(&self.config, air, &mut self.rng)
        } else {
            let air = self.air(1, self.tof.next_at_ns());
            self.tof.step(&self.config, air, &mut self.rng)
        }
    }
}

#[cfg(all(test, not(target_arch = "wasm32")))]
mod tests;
