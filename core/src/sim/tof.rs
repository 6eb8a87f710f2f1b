//! The simulated TOF board: a receiver moving per scenario in front of the emitters, sampled at 60 Hz;
//! each channel heard or not, and biased close in, as `tof_reception` says.

use nalgebra::Isometry3;

use super::scenario::{
    STEP_AT_S, Scenario, TOF_STATIC_Z_MM, TOF_STEP_TO_Z_MM, step_level, sweep_step, triangle,
};
use super::tof_reception::{heard_channels, near_field_bias_mm};
use super::tof_sweeps::{COAXIAL_RPY_DEG, FIG8_XYZ_MM, axial_sweep_mm, lateral_sweep};
use super::{Air, SimConfig, SimLine, Truth};
use crate::rng::Rng;
use crate::truth::TofTruth;
use crate::ultrasonic::sound::speed_of_sound_m_s;
use crate::ultrasonic::tof::calibrate::distances_at_mm;
use crate::ultrasonic::tof::pose::{pose_from_xyz_rpy, wrap_deg};
use crate::ultrasonic::tof::{Layout, PAIRS};

/// 60 Hz, the seed's top sampling rate.
pub(crate) const PERIOD_NS: u64 = 16_666_667;
/// One-sigma noise of one distance (seed 003 Fig. 3a).
const DISTANCE_NOISE_MM: f64 = 0.53;
/// Facing boards: the receiver turned half a turn about x (docs/ultrasonic.md).
const FACING_RPY_DEG: [f64; 3] = [180.0, 0.0, 0.0];

#[derive(Debug, Clone)]
pub(crate) struct TofBoard {
    layout: Layout,
    next_at_ns: u64,
    seq: u32,
    scenario_samples: u64,
    scenario_start_ns: u64,
    walk: ([f64; 3], [f64; 3]),
}

impl TofBoard {
    pub(crate) fn new(layout: Layout) -> Self {
        Self {
            layout,
            next_at_ns: PERIOD_NS / 2,
            seq: 0,
            scenario_samples: 0,
            scenario_start_ns: 0,
            walk: ([0.0, 0.0, TOF_STATIC_Z_MM], FACING_RPY_DEG),
        }
    }

    pub(crate) fn next_at_ns(&self) -> u64 {
        self.next_at_ns
    }

    pub(crate) fn restart_scenario(&mut self) {
        self.scenario_samples = 0;
        self.scenario_start_ns = self.next_at_ns;
        self.walk = ([0.0, 0.0, TOF_STATIC_Z_MM], FACING_RPY_DEG);
    }

    /// The receiver's true pose now (xyz mm, rpy degrees).
    fn pose(&mut self, config: &SimConfig, rng: &mut Rng) -> ([f64; 3], [f64; 3]) {
        let t_s = (self.next_at_ns - self.scenario_start_ns) as f64 * 1e-9;
        let at_z = |z: f64| ([0.0, 0.0, z], FACING_RPY_DEG);
        match config.tof_scenario {
            Scenario::Static => at_z(TOF_STATIC_Z_MM),
            Scenario::Step => at_z(step_level(
                t_s,
                TOF_STATIC_Z_MM,
                TOF_STEP_TO_Z_MM,
                STEP_AT_S,
                config.step_ramp_s,
            )),
            Scenario::Sweep => at_z(100.0 + 500.0 * sweep_step(self.scenario_samples, config.dwell)),
            Scenario::Triangle => at_z(triangle(t_s, 300.0, 500.0, config.speed_mm_s)),
            Scenario::RandomWalk => {
                let ([x, y, z], [roll, pitch, yaw]) = self.walk;
                let mut walk = |value: f64, sigma: f64, low: f64, high: f64| {
                    (value + rng.normal() * sigma).clamp(low, high)
                };
                self.walk = (
                    [
                        walk(x, 0.5, -50.0, 50.0),
                        walk(y, 0.5, -50.0, 50.0),
                        walk(z, 1.0, 300.0, 500.0),
                    ],
                    [
                        walk(roll, 0.1, 170.0, 190.0),
                        walk(pitch, 0.1, -10.0, 10.0),
                        walk(yaw, 0.1, -10.0, 10.0),
                    ],
                );
                self.walk
            }
            Scenario::AxialSweep => ([0.0, 0.0, axial_sweep_mm(self.scenario_samples)], COAXIAL_RPY_DEG),
            Scenario::LateralSweep => {
                let (z, angle_deg) = lateral_sweep(self.scenario_samples);
                ([z * angle_deg.to_radians().tan(), 0.0, z], COAXIAL_RPY_DEG)
            }
            Scenario::OffsetStatic => (FIG8_XYZ_MM, FACING_RPY_DEG),
        }
    }

    pub(crate) fn step(&mut self, config: &SimConfig, air: Air, rng: &mut Rng) -> SimLine {
        let (xyz_mm, rpy_deg) = self.pose(config, rng);
        let pose: Isometry3<f64> = pose_from_xyz_rpy(xyz_mm, rpy_deg);
        let speed_mm_us = speed_of_sound_m_s(air.true_c) / 1000.0;
        let period_us = 1e6 / self.layout.carrier_hz;
        let distances = distances_at_mm(&self.layout, &pose);
        let heard = heard_channels(&self.layout, &pose);
        let times_us: [f64; PAIRS] = std::array::from_fn(|k| {
            // Drawn for every channel, heard or not, so the noise does not depend on what is heard.
            let noise_mm = rng.normal() * DISTANCE_NOISE_MM;
            let jump_us = if rng.chance(config.tof_jump) {
                period_us
            } else {
                0.0
            };
            let flight_us = (distances[k] + near_field_bias_mm(distances[k]) + noise_mm) / speed_mm_us;
            // An unheard channel: the firmware's "no edge".
            if heard[k] {
                flight_us + jump_us + self.layout.dead_times_us[k]
            } else {
                0.0
            }
        });
        let fields: Vec<String> = times_us.iter().map(|t| format!("{t:.2}")).collect();
        let line = SimLine {
            at_ns: self.next_at_ns,
            text: format!("TOF,{},{},{:.1}", self.seq, fields.join(","), air.reported_c),
            truth: Truth::Tof(TofTruth {
                xyz_mm,
                rpy_deg: rpy_deg.map(wrap_deg),
            }),
        };
        self.seq = self.seq.wrapping_add(1);
        self.scenario_samples += 1;
        self.next_at_ns += PERIOD_NS;
        line
    }
}
