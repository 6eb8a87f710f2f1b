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

use nalgebra::{Isometry3, Matrix6, Vector3};

pub use geometry::{GeometryError, Layout, PAIRS, TofGeometry};

use super::sound::{DEFAULT_TEMP_C, speed_of_sound_m_s};
use unwrap::{JumpHistory, jump_periods};

/// A residual RMS above this many distance sigmas means the distances do not fit a rigid pose. Nine
/// distances fit by six pose parameters leave three degrees of freedom, so independent noise of σ gives
/// an RMS of σ·sqrt(χ²₃/9): 0.3σ typically, above 2σ with probability 1e-7. One channel one period
/// off leaves 1.0-3 mm (over 300 random poses at 100-700 mm) on the pose that faces the emitters,
/// which a 5σ limit let through with the pose 10-50 mm off (`a_first_sample_jump_is_fixed_or_flagged`).
const MAX_RMS_SIGMAS: f64 = 2.0;

/// Above this residual RMS (in distance sigmas; independent noise exceeds it in 3 % of samples) a
/// sample is also tried with each channel one period back: a jump can leave as little as 1 mm.
const SEARCH_RMS_SIGMAS: f64 = 1.0;

/// A channel moved by a period is taken only when its residual sum of squares is this many σ² below
/// every other consistent choice (likelihood ratio e⁸): on a 48 mm board a jump on one channel can be
/// explained almost as well by a jump on another, and then the sample is flagged, not guessed.
const CLEAR_MARGIN_SIGMA2: f64 = 16.0;

/// Why a sample has no trustworthy pose.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum TofProblem {
    #[error("pair {pair} time is missing, negative or not a number")]
    BadTime { pair: usize },
    #[error("the distances do not fit a rigid pose (residual {rms_mm:.2} mm RMS)")]
    Inconsistent { rms_mm: f64 },
    #[error("the solution puts the receivers behind the emitters")]
    Behind,
    #[error("the solution turns the receivers' face away from the emitters")]
    FacingAway,
    #[error("a one-period jump on one of several channels explains the times about equally well")]
    AmbiguousJump,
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
    // The receivers' z axis (out of their face) must point back toward the emitters' side. A jump can
    // make the board turned over (roll near 0 instead of 180°) fit almost as well as the true pose.
    let facing = (refined.pose.rotation * Vector3::z()).z < 0.0;
    fix.problem = if refined.rms_mm > MAX_RMS_SIGMAS * layout.distance_sigma_mm || !refined.converged {
        Some(TofProblem::Inconsistent {
            rms_mm: refined.rms_mm,
        })
    } else if !receivers_in_front {
        Some(TofProblem::Behind)
    } else if !facing {
        Some(TofProblem::FacingAway)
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
        let search_above_mm = SEARCH_RMS_SIGMAS * self.layout.distance_sigma_mm;
        let needs_search = fix
            .rms_mm
            .is_some_and(|rms| !fix.valid() || rms > search_above_mm);
        if needs_search {
            let (searched, jump) = self.search_one_channel(&distances, wavelength_mm, fix);
            fix = searched;
            if let Some((k, taken)) = jump {
                periods[k] += taken;
            }
        }
        fix.corrected_periods = periods;
        // Only consistent samples feed the prediction: a bad one says nothing about the motion.
        if let (true, Some(corrected)) = (fix.valid(), fix.distances_mm) {
            self.history.push(t_s, corrected);
        }
        fix
    }

    /// Weighs the sample as measured against each channel moved by ±1 period (the consistent ones).
    /// The measured sample is kept when it fits best; a moved channel is taken only when it fits
    /// clearly better than every other consistent choice, measured one included; when two choices
    /// fit about equally the sample is `AmbiguousJump`. Returns the fix and the (channel, periods)
    /// taken off, if any.
    fn search_one_channel(
        &self,
        distances: &[f64; PAIRS],
        wavelength_mm: f64,
        measured: TofFix,
    ) -> (TofFix, Option<(usize, i32)>) {
        let sum_of_squares = |fix: &TofFix| fix.rms_mm.map_or(f64::INFINITY, |rms| rms * rms * PAIRS as f64);
        let mut best: Option<(TofFix, Option<(usize, i32)>)> =
            measured.valid().then(|| (measured.clone(), None));
        let mut rival_sum = f64::INFINITY;
        for k in 0..PAIRS {
            for jump in [1, -1] {
                let mut trial = *distances;
                trial[k] -= f64::from(jump) * wavelength_mm;
                let fix = solve_distances(&self.layout, &trial);
                if !fix.valid() {
                    continue;
                }
                let sum = sum_of_squares(&fix);
                match &best {
                    Some((current, _)) if sum >= sum_of_squares(current) => rival_sum = rival_sum.min(sum),
                    _ => {
                        rival_sum =
                            rival_sum.min(best.as_ref().map_or(f64::INFINITY, |(b, _)| sum_of_squares(b)));
                        best = Some((fix, Some((k, jump))));
                    }
                }
            }
        }
        let margin = CLEAR_MARGIN_SIGMA2 * self.layout.distance_sigma_mm.powi(2);
        match best {
            Some((fix, None)) => (fix, None),
            Some((fix, Some(jump))) if rival_sum - sum_of_squares(&fix) >= margin => (fix, Some(jump)),
            Some(_) => (
                TofFix {
                    problem: Some(TofProblem::AmbiguousJump),
                    ..measured
                },
                None,
            ),
            None => (measured, None),
        }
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
