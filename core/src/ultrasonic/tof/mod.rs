//! The 3-emitter / 3-receiver TOF board (seed 003): nine times of flight -> `emitter_from_receiver`.
//!
//! Per sample: dead times off, times to distances at v(T) ([`distances_from_times_mm`]), the seed's
//! closed form ([`analytic`]) as the start, least-squares refinement over all nine distances
//! ([`refine`]) and the validity checks ([`solve_distances`]). A stream of samples goes through
//! [`TofSolver`], which also corrects one-period (wavelength) jumps from the history ([`history`],
//! [`unwrap`], [`continuity`]) without ever making a pose worse than the sample as measured. Every way
//! of failing ends in a [`TofProblem`], never a NaN.

pub mod analytic;
pub mod calibrate;
pub(crate) mod continuity;
pub(crate) mod fit_quality;
pub(crate) mod geometry;
pub mod history;
pub mod pose;
pub mod refine;
mod search;
mod solver;
pub(crate) mod unwrap;

use nalgebra::{Isometry3, Matrix6, Vector3};

pub use geometry::{GeometryError, Layout, PAIRS, TofGeometry};
pub use solver::TofSolver;

use super::sound::{air_temp_c, speed_of_sound_m_s};
use crate::shown::shown;

/// A residual RMS above this many distance sigmas means the distances do not fit a rigid pose. Nine
/// distances fit by six pose parameters leave three degrees of freedom, so independent noise of σ gives
/// an RMS of σ·sqrt(χ²₃/9): 0.3σ typically, above 2σ with probability 1e-7. One channel one period
/// off leaves 0.04-3.8 mm on the pose that faces the emitters (300 random poses at 100-700 mm): a 5σ
/// limit would pass 81 % of such samples, up to 51 mm off; at 2σ 0.3 % pass
/// (`a_5_sigma_residual_limit_would_pass_most_single_jumps`).
const MAX_RMS_SIGMAS: f64 = 2.0;

/// Why a sample has no trustworthy pose.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum TofProblem {
    #[error("pair {pair} time is missing, negative or not a number")]
    BadTime { pair: usize },
    #[error("the distances do not fit a rigid pose (residual {} mm RMS)", shown(.rms_mm, 2))]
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

impl TofProblem {
    /// Its stable code on the wire (`problem_code`), for tools.
    pub(crate) fn code(&self) -> &'static str {
        match self {
            TofProblem::BadTime { .. } => "bad_time",
            TofProblem::Inconsistent { .. } => "inconsistent",
            TofProblem::Behind => "behind",
            TofProblem::FacingAway => "facing_away",
            TofProblem::AmbiguousJump => "ambiguous_jump",
            TofProblem::Analytic(error) => error.code(),
        }
    }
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

    /// The position's overall one-sigma spread, √(σx² + σy² + σz²), mm.
    pub(crate) fn position_spread_mm(&self) -> Option<f64> {
        self.covariance
            .map(|c| (c[(3, 3)] + c[(4, 4)] + c[(5, 5)]).sqrt())
    }
}

/// Distances (mm) from raw times (µs) at `temp_c` (the default temperature when it is `None` or no
/// working thermometer can mean it: `sound::air_temp_c`), dead times off.
pub(crate) fn distances_from_times_mm(
    layout: &Layout,
    raw_times_us: &[f64; PAIRS],
    temp_c: Option<f64>,
) -> Result<[f64; PAIRS], TofProblem> {
    let mut distances = [0.0; PAIRS];
    for (k, distance) in distances.iter_mut().enumerate() {
        *distance = distance_from_time_mm(layout, k, raw_times_us[k], temp_c)
            .ok_or(TofProblem::BadTime { pair: pair_number(k) })?;
    }
    Ok(distances)
}

/// Channel `k`'s distance (mm, line order) from its raw time (µs) at `temp_c` (as for
/// [`distances_from_times_mm`]), its dead time off; `None` when the time is missing (`0`: no edge),
/// not after the dead time or not a number.
pub(crate) fn distance_from_time_mm(
    layout: &Layout,
    k: usize,
    raw_time_us: f64,
    temp_c: Option<f64>,
) -> Option<f64> {
    let flight_us = raw_time_us - layout.dead_times_us.get(k)?;
    let speed_mm_us = speed_of_sound_m_s(air_temp_c(temp_c)) / 1000.0;
    (flight_us.is_finite() && flight_us > 0.0).then_some(flight_us * speed_mm_us)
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

/// A fix with no pose yet.
pub(crate) fn unsolved(distances_mm: Option<[f64; PAIRS]>, problem: Option<TofProblem>) -> TofFix {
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
