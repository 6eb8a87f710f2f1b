//! How well a solved sample explains its distances, and when one explanation is clearly better than
//! another: the yardsticks the jump correction decides by.

use super::{PAIRS, TofFix, TofProblem};

/// A residual RMS up to this many distance sigmas is what noise alone gives (it exceeds σ·1 in 3 %
/// of samples: 9·RMS²/σ² is χ² with 3 degrees of freedom). A sample that fits within it is never
/// shifted by whole periods, whatever the history says.
pub(crate) const WITHIN_NOISE_RMS_SIGMAS: f64 = 1.0;

/// A set corrected without the history's full backing (a blurred reading, the one-channel search) is
/// taken only when its residual RMS is within this many distance sigmas: noise alone exceeds it in
/// 1.5e-4 of samples (χ²₃ above 20), while a second jump left in it rarely hides so well.
pub(crate) const CORRECTED_FIT_RMS_SIGMAS: f64 = 1.5;

/// One explanation is taken over another only when its residual sum of squares is this many σ² lower
/// (likelihood ratio e⁸): on a 48 mm board a jump on one channel can be explained almost as well by
/// a jump on another, and then the sample is flagged, not guessed.
pub(crate) const CLEAR_MARGIN_SIGMA2: f64 = 16.0;

/// Residual sum of squares of the nine distances, mm² (infinite when unsolved).
pub(crate) fn sum_of_squares_mm2(fix: &TofFix) -> f64 {
    fix.rms_mm.map_or(f64::INFINITY, |rms| rms * rms * PAIRS as f64)
}

/// Valid, with a residual noise alone would give.
pub(crate) fn within_noise(fix: &TofFix, sigma_mm: f64) -> bool {
    fix.valid()
        && fix
            .rms_mm
            .is_some_and(|rms| rms <= WITHIN_NOISE_RMS_SIGMAS * sigma_mm)
}

/// Valid, with a residual a correct correction leaves ([`CORRECTED_FIT_RMS_SIGMAS`]).
pub(crate) fn fits_as_corrected(fix: &TofFix, sigma_mm: f64) -> bool {
    fix.valid()
        && fix
            .rms_mm
            .is_some_and(|rms| rms <= CORRECTED_FIT_RMS_SIGMAS * sigma_mm)
}

/// The residual sum of squares a fix competes with: infinite when its pose is impossible (turned
/// away, behind) however small its residual, or when it has none.
fn competing_sum_mm2(fix: &TofFix) -> f64 {
    match fix.problem {
        None | Some(TofProblem::Inconsistent { .. }) => sum_of_squares_mm2(fix),
        Some(_) => f64::INFINITY,
    }
}

/// `candidate` is a valid pose and explains the distances clearly better than `other`.
pub(crate) fn clearly_better(candidate: &TofFix, other: &TofFix, sigma_mm: f64) -> bool {
    candidate.valid()
        && competing_sum_mm2(other) - sum_of_squares_mm2(candidate)
            >= CLEAR_MARGIN_SIGMA2 * sigma_mm * sigma_mm
}

/// `candidate` is a valid pose and explains the distances better than `other` at all.
pub(crate) fn fits_better(candidate: &TofFix, other: &TofFix) -> bool {
    candidate.valid() && sum_of_squares_mm2(candidate) < competing_sum_mm2(other)
}
