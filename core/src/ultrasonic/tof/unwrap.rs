//! Wavelength-jump reading (seed 003 §II.A): the receiver's threshold can fire one carrier period
//! late (25 µs at 40 kHz, λ = v/f ≈ 8.6 mm at 20 °C), so one distance jumps by λ. This file reads,
//! from the history's prediction, how many whole periods each channel seems to be off, and how far
//! the history can be trusted for that; `solver` decides whether the reading is taken.
//!
//! Two parts are read separately:
//!
//! - **Between channels.** Each channel's error against its straight-line prediction, less the
//!   error all nine share (their median: motion the line missed, a reversal or a push), is read as
//!   whole periods when it lies within [`JUMP_TOLERANCE_WAVELENGTHS`] of one. Only motion that
//!   makes the channels *differ* matters here: approach and retreat at any speed (tested to
//!   2000 mm/s), steady rotation; a reversal of a tilt, which the line misses differently per
//!   channel, is what breaks it (tested to 70°/s of tilt, 900°/s about the board axis).
//! - **Common to all nine.** A shift of every channel by the same periods cannot be seen between
//!   channels, and on a single sample it looks like the board a period further away. Nor can the
//!   history tell it from motion while the board moves: a reversal of any part of the motion changes
//!   all nine distances together, by as much as a period in one sample at a few hundred mm/s, and the
//!   distances' own rates do not bound it (a sideways bounce near the edge of the range changed them
//!   by 6.8 mm in one sample while they had been changing at 122 mm/s). It is told only on a board
//!   the history shows still (every channel's line slower than [`STILL_SPEED_MM_S`]): then the
//!   channels' shared error against their newest distances must sit within a reach of
//!   2·[`STILL_SPEED_MM_S`]·Δt plus [`COMMON_SLACK_SIGMAS`]·σ of exactly one whole number of
//!   periods. Otherwise the common part is taken as motion, as without the correction
//!   ([`Common::Ambiguous`]), and a reading that shifts more than [`MAX_MINORITY_JUMPS`] channels is
//!   undecidable: the other channels shifted the other way, with the board a period further, explain
//!   the sample as well.
//!
//! The seed compares each sample with the previous one only, which limits it to λ/2 of motion per
//! sample (its 240 mm/s at 60 Hz, 257 mm/s with the true λ).

use super::geometry::PAIRS;
use super::history::{Prediction, median};

/// A channel whose error (less the common part) lies within this fraction of a period of a whole
/// number of periods is read as off by those periods. With a full history the error of a clean
/// channel has σ_e = [`FULL_HISTORY_ERROR_SIGMAS`]·σ: 0.4 λ = 3.4 mm is 5.1σ_e at
/// σ = 0.53 mm, so noise alone leaves a clean channel outside it with probability 3e-7, while a clean
/// channel would need a 7.7σ_e error (0.6 λ) to be read as jumped.
pub(crate) const JUMP_TOLERANCE_WAVELENGTHS: f64 = 0.4;

/// The error of a clean channel against a full history's line, in distance sigmas: the sample's own
/// σ and the 8-sample line's extrapolation one sample ahead, √(1 + 1/8 + 4.5²/42).
pub(crate) const FULL_HISTORY_ERROR_SIGMAS: f64 = 1.27;

/// A reading is sharp when the RMS of what is left over on the nine channels (after the common part
/// and the whole periods) is within this many sigmas σ_e of a full history
/// ([`FULL_HISTORY_ERROR_SIGMAS`]·σ, whatever the history's length): noise alone exceeds 2σ_e with
/// probability 4e-5 (χ² with 9 degrees of freedom above 36), while motion the line misses
/// differently per channel (a sideways reversal near the board, a tilt reversal) leaves more.
pub(crate) const SHARP_RMS_SIGMAS: f64 = 2.0;

/// ... and no single channel's left-over exceeds this many σ_e: noise alone exceeds 3.5σ_e on one of
/// nine channels with probability 4e-3, while a channel that motion pushed far enough to be read a
/// period off sits near the edge of the 0.4 λ tolerance (5.1σ_e with a full history).
pub(crate) const SHARP_CHANNEL_SIGMAS: f64 = 3.5;

/// A reading that is not sharp is considered at all only with at most this many channels unread
/// (they are then tried moved by a period either way, every combination): one or two channels'
/// motion the line missed (a tilt or sideways reversal) is what the history allows for; more, and
/// the prediction itself has failed.
pub(crate) const MAX_UNREAD_CHANNELS: usize = 2;

/// The most periods one channel is read as off. The threshold fires one carrier period late (seed
/// 003 §II.A, and the simulator's jumps); an error of two or more periods is motion the
/// prediction missed, or a different board position, not a jump. Reading larger jumps would also let
/// a stale prediction (after the board was carried elsewhere) find a "correction" for far more
/// samples.
pub(crate) const MAX_JUMP_PERIODS: i32 = 1;

/// Below this speed of every channel's straight-line fit the board counts as still, mm/s: the
/// 8-sample line's slope has a noise of 4.9 mm/s at σ = 0.53 mm (σ/√Σ(t - t̄)² at 60 Hz), so a still
/// board passes with a 4σ margin, and a still board that starts to move within one sample adds at
/// most 2·20 mm/s·Δt = 0.7 mm at 60 Hz.
pub(crate) const STILL_SPEED_MM_S: f64 = 20.0;

/// Noise allowance of the common part, in distance sigmas: the median over nine channels of the
/// carried prediction's error has σ ≈ 1.02σ (each channel d − 2·d₋₁ + d₋₂ has √6·σ; the median of
/// nine, 1.25/√9 of that), so 4σ leaves it outside with probability 6e-5.
pub(crate) const COMMON_SLACK_SIGMAS: f64 = 4.0;

/// A reading with more shifted channels than this, while the common part is [`Common::Ambiguous`],
/// cannot be told from the other channels shifted the other way with the board moved a period:
/// k shifted channels against 9 - k. Up to two (against seven) the fewer is taken: independent jumps
/// on 7 given channels are ((1 - p)/p)⁵ times less likely than on 2 (3e13 at p = 0.2 %, the
/// simulator's rate per channel and sample).
pub(crate) const MAX_MINORITY_JUMPS: usize = 2;

/// What the common part of the prediction error says.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Common {
    /// The board is still and exactly one whole number of periods (this many) fits it.
    Periods(i32),
    /// The board moves: a common shift cannot be told from motion, and the common part is taken as
    /// motion (0 periods).
    Ambiguous,
    /// The board is still, but no whole number of periods fits: it was bumped.
    Unexplained,
}

/// How many whole periods each channel seems off, and how far the history backs it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct JumpReading {
    /// Whole periods to take off each channel (0 where it reads clean or reads nothing).
    pub periods: [i32; PAIRS],
    /// Channels that sit between whole numbers of periods (outside the tolerance of every whole
    /// number up to [`MAX_JUMP_PERIODS`]): the history does not explain them.
    pub unread: [bool; PAIRS],
    /// The history explains every channel of the sample: each sits within the tolerance of a whole
    /// number of at most [`MAX_JUMP_PERIODS`] periods, and what is left over is what noise leaves
    /// ([`SHARP_RMS_SIGMAS`]·σ_e RMS, [`SHARP_CHANNEL_SIGMAS`]·σ_e each).
    pub sharp: bool,
    pub common: Common,
    /// The part all channels share, against the newest distances carried on at their newest
    /// velocity, is no more than a reversal of the newest motion gives (2·speed·Δt plus
    /// [`COMMON_SLACK_SIGMAS`]·σ): the board moved as the history saw it move. A board carried
    /// elsewhere with the history kept (its sample not fitting, so no pose to compare) shows here.
    pub motion_as_seen: bool,
}

impl JumpReading {
    /// Number of channels read as shifted.
    pub(crate) fn shifted_channels(&self) -> usize {
        self.periods.iter().filter(|&&p| p != 0).count()
    }

    /// The channels left unread.
    pub(crate) fn unread_channels(&self) -> Vec<usize> {
        (0..PAIRS).filter(|&k| self.unread[k]).collect()
    }

    /// The history explains the sample and tells which channels are off: its reading may outweigh a
    /// sample that fits (but not within noise).
    pub(crate) fn trusted(&self) -> bool {
        self.sharp
            && match self.common {
                Common::Periods(_) => true,
                Common::Ambiguous => self.shifted_channels() <= MAX_MINORITY_JUMPS,
                Common::Unexplained => false,
            }
    }

    /// The common part is ambiguous and so many channels are read as shifted that the other reading
    /// (the rest shifted the other way) is about as likely.
    pub(crate) fn undecidable(&self) -> bool {
        self.common == Common::Ambiguous && self.shifted_channels() > MAX_MINORITY_JUMPS
    }
}

/// Reads `distances_mm` against `prediction`, with carrier wavelength `wavelength_mm` and distance
/// noise `sigma_mm`.
pub(crate) fn read_jumps(
    distances_mm: &[f64; PAIRS],
    prediction: &Prediction,
    wavelength_mm: f64,
    sigma_mm: f64,
) -> JumpReading {
    let errors: [f64; PAIRS] = std::array::from_fn(|k| distances_mm[k] - prediction.line_mm[k]);
    let shared_mm = median(&errors);
    let common = common_periods(distances_mm, prediction, wavelength_mm, sigma_mm);
    let base = match common {
        Common::Periods(periods) => periods,
        Common::Ambiguous | Common::Unexplained => 0,
    };
    // A short history's looser line does not loosen what counts as sharp (with three samples 3.5σ_e
    // would reach the 0.4 λ tolerance itself): the full history's σ_e is the yardstick.
    let sharp_sigma_mm = FULL_HISTORY_ERROR_SIGMAS * sigma_mm;
    let mut unread = [false; PAIRS];
    let mut read = 0;
    let mut periods = [0; PAIRS];
    let mut left_over_mm2 = 0.0;
    let mut largest_left_over_mm: f64 = 0.0;
    for (k, taken) in periods.iter_mut().enumerate() {
        let differing_mm = errors[k] - shared_mm;
        match jump_periods(differing_mm, wavelength_mm).map(|p| p + base) {
            Some(p) if p.abs() <= MAX_JUMP_PERIODS => {
                *taken = p;
                let left_over_mm = differing_mm - f64::from(p - base) * wavelength_mm;
                left_over_mm2 += left_over_mm.powi(2);
                largest_left_over_mm = largest_left_over_mm.max(left_over_mm.abs());
                read += 1;
            }
            _ => unread[k] = true,
        }
    }
    let left_over_rms_mm = (left_over_mm2 / read.max(1) as f64).sqrt();
    let carried_errors: [f64; PAIRS] = std::array::from_fn(|k| distances_mm[k] - prediction.carried_mm[k]);
    let reversal_mm = 2.0 * prediction.newest_speed_mm_s * prediction.newest.since_s.max(0.0)
        + COMMON_SLACK_SIGMAS * sigma_mm;
    JumpReading {
        motion_as_seen: median(&carried_errors).abs() <= reversal_mm,
        periods,
        unread,
        sharp: read == PAIRS
            && left_over_rms_mm <= SHARP_RMS_SIGMAS * sharp_sigma_mm
            && largest_left_over_mm <= SHARP_CHANNEL_SIGMAS * sharp_sigma_mm,
        common,
    }
}

/// The whole periods the common part of the error holds, when the history shows the board still.
fn common_periods(
    distances_mm: &[f64; PAIRS],
    prediction: &Prediction,
    wavelength_mm: f64,
    sigma_mm: f64,
) -> Common {
    // An unknown (infinite or NaN) speed is not still.
    if prediction
        .line_speed_mm_s
        .partial_cmp(&STILL_SPEED_MM_S)
        .is_none_or(|order| order.is_gt())
    {
        return Common::Ambiguous;
    }
    let carried_errors: [f64; PAIRS] = std::array::from_fn(|k| distances_mm[k] - prediction.carried_mm[k]);
    let shared_mm = median(&carried_errors);
    let reach_mm =
        2.0 * STILL_SPEED_MM_S * prediction.newest.since_s.max(0.0) + COMMON_SLACK_SIGMAS * sigma_mm;
    let fitting: Vec<i32> = (-MAX_JUMP_PERIODS..=MAX_JUMP_PERIODS)
        .filter(|&p| (shared_mm - f64::from(p) * wavelength_mm).abs() <= reach_mm)
        .collect();
    match fitting.as_slice() {
        [periods] => Common::Periods(*periods),
        [] => Common::Unexplained,
        _ => Common::Ambiguous,
    }
}

/// Whole periods in a reading `error_mm` away from its prediction: `Some(k)` when it sits within
/// [`JUMP_TOLERANCE_WAVELENGTHS`] of k·λ (k = 0 included), `None` when it sits between.
pub(crate) fn jump_periods(error_mm: f64, wavelength_mm: f64) -> Option<i32> {
    let periods = (error_mm / wavelength_mm).round();
    let off = (error_mm - periods * wavelength_mm).abs();
    (off <= JUMP_TOLERANCE_WAVELENGTHS * wavelength_mm && periods.abs() <= f64::from(i32::MAX))
        .then_some(periods as i32)
}

#[cfg(all(test, not(target_arch = "wasm32")))]
mod tests {
    use super::*;
    use crate::ultrasonic::tof::history::Newest;

    const LAMBDA: f64 = 8.58;

    fn still_at(distance_mm: f64) -> Prediction {
        Prediction {
            line_mm: [distance_mm; PAIRS],
            carried_mm: [distance_mm; PAIRS],
            line_speed_mm_s: 0.0,
            newest_speed_mm_s: 0.0,
            follows_newest: true,
            line_error_sigmas: 1.27,
            differential_misfit_mm: 0.0,
            newest: Newest {
                since_s: 1.0 / 60.0,
                distances_mm: [distance_mm; PAIRS],
                pose: None,
            },
        }
    }

    #[test]
    fn jumps_are_whole_periods_near_the_prediction() {
        assert_eq!(jump_periods(8.5, LAMBDA), Some(1));
        assert_eq!(jump_periods(-8.7, LAMBDA), Some(-1));
        assert_eq!(jump_periods(17.0, LAMBDA), Some(2));
        assert_eq!(jump_periods(1.0, LAMBDA), Some(0));
        assert_eq!(jump_periods(4.3, LAMBDA), None);
        assert_eq!(jump_periods(5.5, LAMBDA), Some(1));
        assert_eq!(jump_periods(f64::NAN, LAMBDA), None);
    }

    #[test]
    fn one_jumped_channel_is_read_and_trusted() {
        let mut distances = [400.0; PAIRS];
        distances[4] += LAMBDA;
        let reading = read_jumps(&distances, &still_at(400.0), LAMBDA, 0.53);
        assert_eq!(reading.periods, [0, 0, 0, 0, 1, 0, 0, 0, 0]);
        assert_eq!(reading.common, Common::Periods(0));
        assert!(reading.trusted());
    }

    #[test]
    fn a_common_shift_is_read_on_a_still_board_only() {
        let distances = [400.0 + LAMBDA; PAIRS];
        let reading = read_jumps(&distances, &still_at(400.0), LAMBDA, 0.53);
        assert_eq!(reading.periods, [1; PAIRS]);
        assert!(reading.trusted());
        // Moving, a reversal can change all nine together by a period: not told from motion.
        let moving = Prediction {
            line_speed_mm_s: 100.0,
            ..still_at(400.0)
        };
        let reading = read_jumps(&distances, &moving, LAMBDA, 0.53);
        assert_eq!(reading.common, Common::Ambiguous);
        assert_eq!(reading.periods, [0; PAIRS]);
    }

    #[test]
    fn a_majority_shifted_while_moving_fast_is_undecidable() {
        let mut distances = [400.0; PAIRS];
        for d in distances.iter_mut().take(5) {
            *d += LAMBDA;
        }
        let moving = Prediction {
            line_speed_mm_s: 100.0,
            ..still_at(400.0)
        };
        let reading = read_jumps(&distances, &moving, LAMBDA, 0.53);
        assert!(reading.undecidable() && !reading.trusted(), "{reading:?}");
        // Still, the history tells the five jumped ones.
        let reading = read_jumps(&distances, &still_at(400.0), LAMBDA, 0.53);
        assert_eq!(reading.periods, [1, 1, 1, 1, 1, 0, 0, 0, 0]);
        assert!(reading.trusted());
    }

    #[test]
    fn a_still_board_bumped_is_unexplained() {
        // Half a period closer in one sample: neither still nor a whole period.
        let distances = [404.3; PAIRS];
        let reading = read_jumps(&distances, &still_at(400.0), LAMBDA, 0.53);
        assert_eq!(reading.common, Common::Unexplained);
        assert!(!reading.trusted());
    }
}
