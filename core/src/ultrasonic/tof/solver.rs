//! A stream of samples from one board: the jump history kept between samples, and the rule that
//! decides, per sample, between the distances as measured and the history's reading of whole-period
//! jumps. It never makes a pose worse than solving the sample as measured (`--no-unwrap`):
//!
//! - a sample that fits within noise ([`within_noise`]) is never shifted; when a sharp reading's
//!   shifted set would fit within noise too, at a reachable pose, the two explanations (another pose,
//!   or jumps) cannot be told apart and the sample is `AmbiguousJump`; either way it does not feed
//!   the history;
//! - a shifted set at a pose the board cannot have reached ([`reachable`]) is never taken;
//! - a reading the history backs ([`JumpReading::trusted`]) is taken when it fits better
//!   ([`fits_better`]); an undecidable one ([`JumpReading::undecidable`]) flags the sample; any other
//!   only when it explains the distances clearly better ([`clearly_better`]), fits as a correction
//!   should ([`fits_as_corrected`]), and comes from a fresh history;
//! - without a usable reading the sample is taken as measured, but for a search over the channels
//!   a fresh history could not read ([`TofSolver::settle_alone`]);
//! - the history is dropped on a gap or restart of the board's counter, a gap in time, a distance
//!   changed faster than the board can move, and an unshifted pose the board cannot have reached
//!   ([`continuity`](super::continuity)); it learns only from samples that fit as a correction
//!   should, or that a backed reading corrected.

use super::continuity::{SeqTracker, history_break, reachable};
use super::fit_quality::{clearly_better, fits_as_corrected, fits_better, within_noise};
use super::history::{AcceptedPose, JumpHistory, Newest, Prediction};
use super::search::{clearly_best_shift, with_channels_moved};
use super::unwrap::{JumpReading, MAX_JUMP_PERIODS, MAX_MINORITY_JUMPS, MAX_UNREAD_CHANNELS, read_jumps};
use super::{Layout, PAIRS, TofFix, TofProblem, distances_from_times_mm, solve_distances};
use crate::ultrasonic::sound::{air_temp_c, speed_of_sound_m_s};

/// Streams of samples from one board: keeps the jump-correction history between samples.
#[derive(Debug, Clone)]
pub struct TofSolver {
    layout: Layout,
    unwrap: bool,
    history: JumpHistory,
    seq: SeqTracker,
}

/// A solved sample, the whole periods taken off each channel, and what it means for the history.
struct Settled {
    fix: TofFix,
    periods: [i32; PAIRS],
    /// A reading the history backs ([`JumpReading::trusted`]) gave the periods.
    backed: bool,
    /// The sample fits within noise as measured, yet the history read it as jumped: one of the two
    /// is wrong (this sample fitted another pose, or the history missed the motion), and the sample
    /// does not feed the history.
    contradicts_history: bool,
}

impl Settled {
    /// `fix` as it is (nothing taken off).
    fn as_measured(fix: TofFix) -> Self {
        Self {
            fix,
            periods: [0; PAIRS],
            backed: false,
            contradicts_history: false,
        }
    }

    fn corrected(fix: TofFix, periods: [i32; PAIRS], backed: bool) -> Self {
        Self {
            fix,
            periods,
            backed,
            contradicts_history: false,
        }
    }

    /// `fix`, which fits within noise, against a history that reads it as jumped.
    fn contradicting(fix: TofFix) -> Self {
        Self {
            contradicts_history: true,
            ..Self::as_measured(fix)
        }
    }
}

impl TofSolver {
    /// `unwrap`: correct one-period jumps (on by default in the CLI and the bridge).
    pub fn new(layout: Layout, unwrap: bool) -> Self {
        Self {
            layout,
            unwrap,
            history: JumpHistory::default(),
            seq: SeqTracker::default(),
        }
    }

    pub fn layout(&self) -> &Layout {
        &self.layout
    }

    /// Forgets the history and the board's counter (after a reconnect, or between recordings).
    pub fn reset(&mut self) {
        self.history.clear();
        self.seq.clear();
    }

    /// Solves one sample of raw times (µs) received at `t_s` seconds. Without the board's counter
    /// only time and motion can end the history: prefer [`Self::solve_in_sequence`].
    pub fn solve(&mut self, raw_times_us: &[f64; PAIRS], temp_c: Option<f64>, t_s: f64) -> TofFix {
        self.solve_sample(raw_times_us, temp_c, t_s)
    }

    /// Solves sample number `seq` (the line's counter): a counter that does not count up by one
    /// (lost lines, a reconnect, a joined log) also ends the history.
    pub fn solve_in_sequence(
        &mut self,
        seq: u32,
        raw_times_us: &[f64; PAIRS],
        temp_c: Option<f64>,
        t_s: f64,
    ) -> TofFix {
        if self.seq.breaks(seq) {
            self.history.clear();
        }
        self.solve_sample(raw_times_us, temp_c, t_s)
    }

    fn solve_sample(&mut self, raw_times_us: &[f64; PAIRS], temp_c: Option<f64>, t_s: f64) -> TofFix {
        let distances = match distances_from_times_mm(&self.layout, raw_times_us, temp_c) {
            Ok(distances) => distances,
            Err(problem) => return super::unsolved(None, Some(problem)),
        };
        let measured = solve_distances(&self.layout, &distances);
        if !self.unwrap {
            return measured;
        }
        let wavelength_mm = speed_of_sound_m_s(air_temp_c(temp_c)) * 1e3 / self.layout.carrier_hz;
        if let Some(newest) = self.history.newest(t_s)
            && !self.describes(&distances, &measured, &newest, wavelength_mm)
        {
            self.history.clear();
        }
        let sigma_mm = self.layout.distance_sigma_mm;
        let prediction = self
            .history
            .predict(t_s)
            .filter(|prediction| prediction.coherent(sigma_mm));
        let reading = prediction
            .as_ref()
            .map(|prediction| read_jumps(&distances, prediction, wavelength_mm, sigma_mm));
        // When a fresh history reads no channel as shifted, a jump can only hide in the channels it
        // could not read.
        let unread = match (&reading, &prediction) {
            (Some(reading), Some(prediction))
                if prediction.follows_newest
                    && reading.motion_as_seen
                    && reading.periods == [0; PAIRS]
                    && reading.unread_channels().len() <= MAX_UNREAD_CHANNELS =>
            {
                reading.unread_channels()
            }
            _ => Vec::new(),
        };
        let settled = match (&reading, &prediction) {
            (Some(reading), Some(prediction)) if reading.periods != [0; PAIRS] => {
                self.settle_with_history(&distances, wavelength_mm, measured, reading, prediction)
            }
            _ => self.settle_alone(
                &distances,
                wavelength_mm,
                measured,
                &unread,
                prediction.as_ref().map(|prediction| &prediction.newest),
            ),
        };
        let mut fix = settled.fix;
        fix.corrected_periods = settled.periods;
        // Only samples that fit as well as a correct correction would, or that the history's own
        // reading corrected, feed the prediction: a bad one says nothing about the motion, and a
        // valid one with a larger residual may hold a jump that another pose absorbed.
        let learned_from = fix.valid()
            && !settled.contradicts_history
            && (settled.backed || fits_as_corrected(&fix, self.layout.distance_sigma_mm));
        if let (true, Some(corrected)) = (learned_from, fix.distances_mm) {
            let pose = fix
                .emitter_from_receiver
                .zip(fix.position_spread_mm())
                .map(|(pose, spread_mm)| AcceptedPose {
                    emitter_from_receiver: pose,
                    position_spread_mm: spread_mm,
                });
            self.history.push(t_s, corrected, pose);
        }
        fix
    }

    /// Whether a history whose newest sample is `newest` still describes a sample of `distances_mm`
    /// whose unshifted solve is `measured`: no gap, no distance changed faster than the board moves,
    /// and a measured pose that fits within noise is one the board can have reached.
    fn describes(
        &self,
        distances_mm: &[f64; PAIRS],
        measured: &TofFix,
        newest: &Newest,
        wavelength_mm: f64,
    ) -> bool {
        let sigma_mm = self.layout.distance_sigma_mm;
        history_break(distances_mm, newest, wavelength_mm, sigma_mm).is_none()
            && (!within_noise(measured, sigma_mm) || reachable(&self.layout, measured, newest))
    }

    /// The sample without a usable reading: as measured, except that when a fresh history read none
    /// of its channels as shifted but left some `unread`, a jump can only hide there
    /// ([`Self::settle_unread`]). Without such a history nothing is moved: on one sample a second
    /// jump can be absorbed in a wrong pose that a moved channel makes fit, and a valid pose that
    /// does not fit within noise stays what `--no-unwrap` gives.
    fn settle_alone(
        &self,
        distances_mm: &[f64; PAIRS],
        wavelength_mm: f64,
        measured: TofFix,
        unread: &[usize],
        newest: Option<&Newest>,
    ) -> Settled {
        match newest {
            Some(newest) if !unread.is_empty() && !within_noise(&measured, self.layout.distance_sigma_mm) => {
                self.settle_unread(distances_mm, wavelength_mm, measured, [0; PAIRS], unread, newest)
            }
            _ => Settled::as_measured(measured),
        }
    }

    /// `periods` off the channels the history read, and the channels it left `unread` moved by a
    /// period either way or not, every combination: the set that fits clearly best of these
    /// ([`clearly_best_shift`]) is taken when it also explains the distances clearly better than the
    /// sample as measured, fits as a correction should, and is a pose the board can have reached
    /// from the `newest` accepted one. A jump hidden in an unread channel then shows as the set that
    /// moves it; when moving it or not fits about equally, nothing is taken.
    fn settle_unread(
        &self,
        distances_mm: &[f64; PAIRS],
        wavelength_mm: f64,
        measured: TofFix,
        periods: [i32; PAIRS],
        unread: &[usize],
        newest: &Newest,
    ) -> Settled {
        let sigma_mm = self.layout.distance_sigma_mm;
        let mut sets = with_channels_moved(periods, unread, MAX_JUMP_PERIODS);
        sets.retain(|set| *set != [0; PAIRS]);
        match clearly_best_shift(&self.layout, distances_mm, wavelength_mm, &sets) {
            Some((fix, taken))
                if clearly_better(&fix, &measured, sigma_mm)
                    && fits_as_corrected(&fix, sigma_mm)
                    && reachable(&self.layout, &fix, newest) =>
            {
                Settled::corrected(fix, taken, false)
            }
            _ => Settled::as_measured(measured),
        }
    }

    /// The sample against the history's `reading` (which shifts at least one channel).
    fn settle_with_history(
        &self,
        distances_mm: &[f64; PAIRS],
        wavelength_mm: f64,
        measured: TofFix,
        reading: &JumpReading,
        prediction: &Prediction,
    ) -> Settled {
        let sigma_mm = self.layout.distance_sigma_mm;
        let shifted_distances: [f64; PAIRS] =
            std::array::from_fn(|k| distances_mm[k] - f64::from(reading.periods[k]) * wavelength_mm);
        let shifted = solve_distances(&self.layout, &shifted_distances);
        let shifted_reachable = reachable(&self.layout, &shifted, &prediction.newest);
        if within_noise(&measured, sigma_mm) {
            // Never shifted. When the reading fits within noise too (a common shift, or a shift
            // that moves the pose within reach), the two cannot be told apart: flagged.
            if reading.sharp && within_noise(&shifted, sigma_mm) && shifted_reachable {
                return Settled::contradicting(ambiguous(measured));
            }
            return Settled::contradicting(measured);
        }
        let alone = |measured| self.settle_alone(distances_mm, wavelength_mm, measured, &[], None);
        if !shifted_reachable {
            return alone(measured);
        }
        if reading.trusted() {
            // Where the measured sample is no pose at all (turned away, behind) its residual says
            // nothing, and the shifted set must fit within noise on its own.
            let fits_enough = measured_is_a_pose(&measured) || within_noise(&shifted, sigma_mm);
            return if fits_better(&shifted, &measured) && fits_enough {
                Settled::corrected(shifted, reading.periods, true)
            } else {
                alone(measured)
            };
        }
        if reading.undecidable() {
            return if fits_better(&shifted, &measured) {
                Settled::as_measured(ambiguous(measured))
            } else {
                alone(measured)
            };
        }
        // Not backed by a sharp reading: only from a fresh prediction (made from the previous sample),
        // with at most two channels shifted and two unread, and against the unread ones moved.
        let unread = reading.unread_channels();
        if prediction.follows_newest
            && reading.motion_as_seen
            && reading.shifted_channels() <= MAX_MINORITY_JUMPS
            && unread.len() <= MAX_UNREAD_CHANNELS
        {
            return self.settle_unread(
                distances_mm,
                wavelength_mm,
                measured,
                reading.periods,
                &unread,
                &prediction.newest,
            );
        }
        alone(measured)
    }
}

/// Valid, or only inconsistent: a pose whose residual measures how well the distances fit.
fn measured_is_a_pose(fix: &TofFix) -> bool {
    matches!(fix.problem, None | Some(TofProblem::Inconsistent { .. }))
}

/// `fix` flagged: jumps on different channels (or none) explain it about equally well.
fn ambiguous(fix: TofFix) -> TofFix {
    TofFix {
        problem: Some(TofProblem::AmbiguousJump),
        ..fix
    }
}
