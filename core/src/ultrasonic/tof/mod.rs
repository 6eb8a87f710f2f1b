//! The 3-emitter / 3-receiver TOF board (seed 003): nine times of flight -> `emitter_from_receiver`.
//!
//! Pipeline per sample: dead times off, times to distances at v(T), wavelength-jump correction against
//! the prediction, the seed's closed form ([`analytic`]) as the start, least-squares refinement over all
//! nine distances ([`refine`]), then a residual check that also finds and fixes a single jumping
//! channel. Every way of failing ends in a [`TofProblem`], never a NaN.

pub mod analytic;
pub mod calibrate;
pub mod geometry;
pub mod pose;
pub mod refine;
pub mod unwrap;

use nalgebra::{Isometry3, Matrix6};

pub use geometry::{GeometryError, Layout, PAIRS, TofGeometry};

use super::sound::{DEFAULT_TEMP_C, speed_of_sound_m_s};
use unwrap::{JumpHistory, jump_periods};

/// A residual RMS above this many distance sigmas means the distances do not fit a rigid pose.
const MAX_RMS_SIGMAS: f64 = 5.0;

/// Why a sample has no trustworthy pose.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum TofProblem {
    #[error("pair {pair} time is missing, negative or not a number")]
    BadTime { pair: usize },
    #[error("the distances do not fit a rigid pose (residual {rms_mm:.2} mm RMS)")]
    Inconsistent { rms_mm: f64 },
    #[error("the solution puts the receivers behind the emitters")]
    Behind,
    #[error("{0}")]
    Analytic(#[from] analytic::AnalyticError),
}

/// One solved sample.
#[derive(Debug, Clone)]
pub struct TofFix {
    /// The nine distances after dead times and jump correction, mm (`None` when a time is bad).
    pub distances_mm: Option<[f64; PAIRS]>,
    /// Whole carrier periods taken off each channel (0 = untouched).
    pub corrected_periods: [i32; PAIRS],
    pub emitter_from_receiver: Option<Isometry3<f64>>,
    /// T^EB · emitter_from_receiver · T^CR (seed 003 eq. 1), the parts' frames.
    pub part_e_from_part_r: Option<Isometry3<f64>>,
    pub rms_mm: Option<f64>,
    /// Covariance of (rotation [rad], translation [mm]) in the emitter frame.
    pub covariance: Option<Matrix6<f64>>,
    pub problem: Option<TofProblem>,
}

impl TofFix {
    pub fn valid(&self) -> bool {
        self.problem.is_none()
    }

    /// One-sigma position uncertainty (x, y, z), mm.
    pub fn position_sigma_mm(&self) -> Option<[f64; 3]> {
        self.covariance
            .map(|c| [c[(3, 3)].sqrt(), c[(4, 4)].sqrt(), c[(5, 5)].sqrt()])
    }
}

/// Distances (mm) from raw times (µs) at `temp_c` (20 °C when `None`), dead times off.
pub fn distances_from_times_mm(
    layout: &Layout,
    raw_times_us: &[f64; PAIRS],
    temp_c: Option<f64>,
) -> Result<[f64; PAIRS], TofProblem> {
    let speed_mm_us = speed_of_sound_m_s(temp_c.filter(|t| t.is_finite()).unwrap_or(DEFAULT_TEMP_C)) / 1000.0;
    let mut distances = [0.0; PAIRS];
    for (k, distance) in distances.iter_mut().enumerate() {
        let flight_us = raw_times_us[k] - layout.dead_times_us[k];
        if !(flight_us.is_finite() && flight_us > 0.0) {
            return Err(TofProblem::BadTime { pair: pair_number(k) });
        }
        *distance = flight_us * speed_mm_us;
    }
    Ok(distances)
}

/// "ij" as a number (11, 12, ... 33) for messages.
fn pair_number(k: usize) -> usize {
    (k / 3 + 1) * 10 + k % 3 + 1
}

/// Solves nine distances with no history: closed form, refinement, checks.
pub fn solve_distances(layout: &Layout, distances_mm: &[f64; PAIRS]) -> TofFix {
    if let Some(k) = distances_mm.iter().position(|d| !(d.is_finite() && *d > 0.0)) {
        return unsolved(None, Some(TofProblem::BadTime { pair: pair_number(k) }));
    }
    let mut fix = unsolved(Some(*distances_mm), None);
    // Noise makes the spheres miss slightly: accept any miss here and judge the fit by the residual.
    let initial = match analytic::solve(layout, distances_mm, f64::INFINITY) {
        Ok(pose) => pose,
        Err(error) => {
            fix.problem = Some(error.into());
            return fix;
        }
    };
    let refined = refine::refine(layout, distances_mm, initial);
    let receivers_in_front = layout.receivers.iter().all(|r| (refined.pose * r).z > 0.0);
    fix.problem = if refined.rms_mm > MAX_RMS_SIGMAS * layout.distance_sigma_mm || !refined.converged {
        Some(TofProblem::Inconsistent {
            rms_mm: refined.rms_mm,
        })
    } else if !receivers_in_front {
        Some(TofProblem::Behind)
    } else {
        None
    };
    fix.rms_mm = Some(refined.rms_mm);
    fix.covariance = refined.covariance;
    fix.part_e_from_part_r = Some(layout.part_e_from_emitter * refined.pose * layout.receiver_from_part_r);
    fix.emitter_from_receiver = Some(refined.pose);
    fix
}

/// Streams of samples from one board: keeps the jump-correction history between samples.
#[derive(Debug, Clone)]
pub struct TofSolver {
    layout: Layout,
    unwrap: bool,
    history: JumpHistory,
}

impl TofSolver {
    /// `unwrap`: correct one-period jumps (on by default in the CLI and the bridge).
    pub fn new(layout: Layout, unwrap: bool) -> Self {
        Self {
            layout,
            unwrap,
            history: JumpHistory::default(),
        }
    }

    pub fn layout(&self) -> &Layout {
        &self.layout
    }

    /// Solves one sample of raw times (µs) received at `t_s` seconds.
    pub fn solve(&mut self, raw_times_us: &[f64; PAIRS], temp_c: Option<f64>, t_s: f64) -> TofFix {
        let mut distances = match distances_from_times_mm(&self.layout, raw_times_us, temp_c) {
            Ok(distances) => distances,
            Err(problem) => return unsolved(None, Some(problem)),
        };
        if !self.unwrap {
            return solve_distances(&self.layout, &distances);
        }
        let speed_mm_us =
            speed_of_sound_m_s(temp_c.filter(|t| t.is_finite()).unwrap_or(DEFAULT_TEMP_C)) / 1000.0;
        let wavelength_mm = speed_mm_us * 1e6 / self.layout.carrier_hz;
        let mut periods = [0i32; PAIRS];
        if let Some(predicted) = self.history.predict(t_s) {
            let errors: [f64; PAIRS] = std::array::from_fn(|k| distances[k] - predicted[k]);
            // What all channels share is motion the prediction missed (a reversal, a push), not a jump.
            let common_mm = unwrap::median(&errors);
            for k in 0..PAIRS {
                if let Some(jump) = jump_periods(errors[k] - common_mm, wavelength_mm) {
                    distances[k] -= f64::from(jump) * wavelength_mm;
                    periods[k] = jump;
                }
            }
        }
        let mut fix = solve_distances(&self.layout, &distances);
        if matches!(fix.problem, Some(TofProblem::Inconsistent { .. }))
            && let Some((better, k, jump)) = self.fix_one_channel(&distances, wavelength_mm)
        {
            fix = better;
            periods[k] += jump;
        }
        fix.corrected_periods = periods;
        // Only consistent samples feed the prediction: a bad one says nothing about the motion.
        if let (true, Some(corrected)) = (fix.valid(), fix.distances_mm) {
            self.history.push(t_s, corrected);
        }
        fix
    }

    /// Tries moving each channel by ±1 period; the best consistent result, if any.
    fn fix_one_channel(&self, distances: &[f64; PAIRS], wavelength_mm: f64) -> Option<(TofFix, usize, i32)> {
        let mut best: Option<(TofFix, usize, i32)> = None;
        for k in 0..PAIRS {
            for jump in [1, -1] {
                let mut trial = *distances;
                trial[k] -= f64::from(jump) * wavelength_mm;
                let fix = solve_distances(&self.layout, &trial);
                let better = match &best {
                    None => true,
                    Some((current, _, _)) => {
                        fix.rms_mm.unwrap_or(f64::INFINITY) < current.rms_mm.unwrap_or(f64::INFINITY)
                    }
                };
                if fix.valid() && better {
                    best = Some((fix, k, jump));
                }
            }
        }
        best
    }
}

/// A fix with no pose yet.
fn unsolved(distances_mm: Option<[f64; PAIRS]>, problem: Option<TofProblem>) -> TofFix {
    TofFix {
        distances_mm,
        corrected_periods: [0; PAIRS],
        emitter_from_receiver: None,
        part_e_from_part_r: None,
        rms_mm: None,
        covariance: None,
        problem,
    }
}

#[cfg(all(test, not(target_arch = "wasm32")))]
mod tests;
