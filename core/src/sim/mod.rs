//! The sensor simulator: physically modelled HC-SR04 pair and TOF board emitting the same serial lines
//! real boards send, with the ground truth beside each line. Deterministic for a given seed.
//!
//! Physics: echo times from the true geometry at the speed of sound of a simulated (slowly drifting)
//! air temperature, which the lines report as a thermometer would; HC-SR04 3 mm range noise, times in
//! whole µs, no echo outside the beams (soft edge) and on random dropouts, one ping every 60 ms; TOF board at
//! 60 Hz with σ = 0.53 mm per distance (seed 003 Fig. 3a) and occasional one-period (25 µs) jumps.

mod scenario;
mod sonar;
mod tof;

pub use scenario::Scenario;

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
        }
    }
}

/// Both boards, interleaved in time order.
#[derive(Debug, Clone)]
pub struct Simulator {
    config: SimConfig,
    sonar: sonar::SonarBoard,
    tof: tof::TofBoard,
    rng: Rng,
}

impl Simulator {
    pub fn new(config: SimConfig, sonar_geometry: SonarGeometry, tof_layout: Layout) -> Self {
        let rng = Rng::new(config.seed);
        Self {
            sonar: sonar::SonarBoard::new(sonar_geometry),
            tof: tof::TofBoard::new(tof_layout),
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

    /// The next line in time order.
    pub fn next_line(&mut self) -> SimLine {
        if self.sonar.next_at_ns() <= self.tof.next_at_ns() {
            let temp_c = self.air_temp_c(self.sonar.next_at_ns());
            self.sonar.step(&self.config, temp_c, &mut self.rng)
        } else {
            let temp_c = self.air_temp_c(self.tof.next_at_ns());
            self.tof.step(&self.config, temp_c, &mut self.rng)
        }
    }
}

/// The reported temperature: the thermometer's 0.1 °C resolution.
fn thermometer_c(temp_c: f64) -> f64 {
    (temp_c * 10.0).round() / 10.0
}

#[cfg(all(test, not(target_arch = "wasm32")))]
mod tests;
