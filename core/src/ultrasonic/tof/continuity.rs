//! When the jump history no longer describes the board: a gap or restart in the board's counter, a
//! gap in time, time running backwards, or distances that changed faster than the board can move
//! (a log that joins recordings, a board carried elsewhere during a gap, a reconnect).

use super::TofFix;
use super::geometry::{Layout, PAIRS};
use super::history::Newest;
use super::unwrap::MAX_JUMP_PERIODS;

/// The fastest the receiver board is taken to move, mm/s. No distance can change faster than the
/// receivers move, so a larger change since the newest history sample is a different recording or a
/// board carried elsewhere, not motion. 3 m/s is above the fastest motion the jump correction is
/// documented and tested for (2000 mm/s, docs/ultrasonic.md) and above ISO 13855's 2 m/s hand speed.
pub(crate) const MAX_BOARD_SPEED_MM_S: f64 = 3000.0;

/// A longer time than this since the newest history sample ends the history, s: the prediction is
/// a straight line through the last 8 samples (0.13 s at 60 Hz), and carrying it further than the
/// span it was fitted on is guessing.
pub(crate) const MAX_GAP_S: f64 = 0.1;

/// Lines read together carry the same host time, so the time between two samples can read 0: the
/// speed limit then allows for at least one sample period of the board's 60 Hz, s.
const MIN_SAMPLE_INTERVAL_S: f64 = 1.0 / 60.0;

/// Noise allowance on a distance's change, in distance sigmas (two samples' noise, √2·σ, at 4.2σ).
const CHANGE_NOISE_SIGMAS: f64 = 6.0;

/// Noise allowance on a receiver's move between two poses, in their position sigmas (each pose's
/// sqrt of the trace of its position covariance).
const MOVE_NOISE_SIGMAS: f64 = 3.0;

/// How far the board can move in `since_last_s`, mm.
fn board_reach_mm(since_last_s: f64) -> f64 {
    MAX_BOARD_SPEED_MM_S * since_last_s.max(MIN_SAMPLE_INTERVAL_S)
}

/// Why the history was dropped before a sample.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum HistoryBreak {
    /// More than [`MAX_GAP_S`] since the newest history sample, or time went backwards.
    TimeGap,
    /// A distance changed faster than [`MAX_BOARD_SPEED_MM_S`] allows.
    TooFast,
}

/// The board's counter, checked from sample to sample.
#[derive(Debug, Clone, Default)]
pub(crate) struct SeqTracker {
    last: Option<u32>,
}

impl SeqTracker {
    /// Whether `seq` does not follow the previous one; remembers it.
    pub(crate) fn breaks(&mut self, seq: u32) -> bool {
        let broken = self.last.is_some_and(|last| seq != last.wrapping_add(1));
        self.last = Some(seq);
        broken
    }

    pub(crate) fn clear(&mut self) {
        self.last = None;
    }
}

/// Whether a history whose newest sample is `newest` still describes a sample of `distances_mm`.
pub(crate) fn history_break(
    distances_mm: &[f64; PAIRS],
    newest: &Newest,
    wavelength_mm: f64,
    sigma_mm: f64,
) -> Option<HistoryBreak> {
    let since_last_s = newest.since_s;
    if !(0.0..=MAX_GAP_S).contains(&since_last_s) {
        return Some(HistoryBreak::TimeGap);
    }
    let reach_mm = board_reach_mm(since_last_s)
        + f64::from(MAX_JUMP_PERIODS) * wavelength_mm
        + CHANGE_NOISE_SIGMAS * sigma_mm;
    let moved_mm = distances_mm
        .iter()
        .zip(&newest.distances_mm)
        .map(|(d, last)| (d - last).abs())
        .fold(0.0, f64::max);
    (moved_mm > reach_mm).then_some(HistoryBreak::TooFast)
}

/// Whether the pose of `fix` is one the board can have reached from the newest accepted pose: no
/// receiver moved further than the board can move in the time, plus the two poses' noise. `true`
/// when there is no accepted pose to compare with.
pub(crate) fn reachable(layout: &Layout, fix: &TofFix, newest: &Newest) -> bool {
    let (Some(pose), Some(spread_mm), Some(last)) =
        (fix.emitter_from_receiver, fix.position_spread_mm(), newest.pose)
    else {
        return true;
    };
    let reach_mm = board_reach_mm(newest.since_s) + MOVE_NOISE_SIGMAS * (spread_mm + last.position_spread_mm);
    layout
        .receivers
        .iter()
        .all(|receiver| (pose * receiver - last.emitter_from_receiver * receiver).norm() <= reach_mm)
}

#[cfg(all(test, not(target_arch = "wasm32")))]
mod tests {
    use super::*;

    fn prediction(since_s: f64) -> Newest {
        Newest {
            since_s,
            distances_mm: [400.0; PAIRS],
            pose: None,
        }
    }

    #[test]
    fn the_counter_must_count_up_by_one() {
        let mut seq = SeqTracker::default();
        assert!(!seq.breaks(7));
        assert!(!seq.breaks(8));
        assert!(seq.breaks(10), "a lost line");
        assert!(seq.breaks(0), "a restart");
        assert!(!seq.breaks(1));
        let mut wrapping = SeqTracker::default();
        wrapping.breaks(u32::MAX);
        assert!(!wrapping.breaks(0), "the counter wraps");
    }

    #[test]
    fn gaps_and_backward_time_break_the_history() {
        let here = [400.0; PAIRS];
        assert_eq!(history_break(&here, &prediction(1.0 / 60.0), 8.58, 0.53), None);
        assert_eq!(history_break(&here, &prediction(0.0), 8.58, 0.53), None);
        assert_eq!(
            history_break(&here, &prediction(0.2), 8.58, 0.53),
            Some(HistoryBreak::TimeGap)
        );
        assert_eq!(
            history_break(&here, &prediction(-0.01), 8.58, 0.53),
            Some(HistoryBreak::TimeGap)
        );
        assert_eq!(
            history_break(&here, &prediction(f64::NAN), 8.58, 0.53),
            Some(HistoryBreak::TimeGap)
        );
    }

    #[test]
    fn distances_faster_than_the_board_break_the_history() {
        // At 60 Hz the board moves at most 50 mm, plus a period and noise.
        let mut there = [400.0; PAIRS];
        there[3] = 455.0;
        assert_eq!(history_break(&there, &prediction(1.0 / 60.0), 8.58, 0.53), None);
        there[3] = 470.0;
        assert_eq!(
            history_break(&there, &prediction(1.0 / 60.0), 8.58, 0.53),
            Some(HistoryBreak::TooFast)
        );
    }
}
