//! The last corrected distances of the nine channels and what they predict for the next sample: a
//! straight-line fit per channel (for telling the channels apart) and the newest distances carried on
//! at their newest velocity (for the part all channels share), how fast the fits change, and the
//! newest accepted pose.

use std::collections::VecDeque;

use nalgebra::Isometry3;

use super::geometry::PAIRS;

/// Samples kept per channel for the prediction (133 ms at 60 Hz).
pub const HISTORY: usize = 8;

/// Samples needed before the history predicts: all [`HISTORY`] of them. A line through fewer runs
/// (nearly) through them, so a history joining two recordings, holding one sample that fitted
/// another pose, or spanning a reversal, can be off by periods on some channels and still look
/// consistent; and a short line's extrapolation is noisier (σ_e = 1.83σ with three samples, against
/// 1.27σ with eight), which lets a misread pass as sharp.
pub(crate) const MIN_SAMPLES_TO_PREDICT: usize = HISTORY;

/// The history describes the motion only when its samples lie on their lines up to what noise and
/// the motion all channels share leave: for every sample, the RMS over its nine channels of its
/// misfit from the channel's line, less the misfit all nine share (their median), within this many
/// distance sigmas. Noise alone gives about 1.1σ for a sample of the eight (at most 1.7σ in the
/// moving-board tests), a tilt reversal at 70°/s up to 2.5σ; two recordings joined, or one sample that
/// fitted another pose, leave periods of misfit on some of its channels (3.4σ and more).
pub(crate) const MAX_DIFFERENTIAL_MISFIT_SIGMAS: f64 = 3.0;

/// A sample up to this many of the history's newest sample intervals after its newest sample is the
/// next one (timing jitter allowed for); later, samples were flagged or lost in between.
const NEXT_SAMPLE_STEPS: f64 = 1.5;

/// The newest accepted sample, seen from a sample `since_s` later.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Newest {
    /// Time from the newest accepted sample to the sample, s.
    pub since_s: f64,
    /// Its corrected distances, mm.
    pub distances_mm: [f64; PAIRS],
    /// Its pose, if solved.
    pub pose: Option<AcceptedPose>,
}

/// What the history expects of a sample.
#[derive(Debug, Clone, PartialEq)]
pub struct Prediction {
    /// Each channel's straight-line fit to the history, evaluated at the sample's time, mm.
    pub line_mm: [f64; PAIRS],
    /// Each channel's newest distance carried on at its newest velocity (the two newest samples), mm.
    pub carried_mm: [f64; PAIRS],
    /// The fastest any channel changed between the two newest samples, mm/s (infinite when they
    /// share a time).
    pub newest_speed_mm_s: f64,
    /// The fastest any channel changes along its straight-line fit, mm/s; infinite when two history
    /// samples share a time (lines read together carry the same host time).
    pub line_speed_mm_s: f64,
    /// The sample is the one after the newest accepted sample (no flagged or lost one between).
    pub follows_newest: bool,
    /// The worst history sample's RMS misfit from its channels' lines, less the misfit it shares over
    /// its nine channels, mm ([`MAX_DIFFERENTIAL_MISFIT_SIGMAS`]).
    pub differential_misfit_mm: f64,
    /// One-sigma error of a clean channel against `line_mm`, in distance sigmas: the sample's own
    /// noise and the line's extrapolation, √(1 + 1/n + (t - t̄)²/Σ(tᵢ - t̄)²) (1.27 for 8 samples
    /// one step ahead, 1.83 for 3).
    pub line_error_sigmas: f64,
    pub newest: Newest,
}

/// An accepted pose and its position spread.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AcceptedPose {
    pub emitter_from_receiver: Isometry3<f64>,
    /// √trace of the position covariance, mm ([`TofFix::position_spread_mm`](super::TofFix)).
    pub position_spread_mm: f64,
}

impl Prediction {
    /// The history's samples lie on their lines ([`MAX_DIFFERENTIAL_MISFIT_SIGMAS`]) for distance
    /// noise `sigma_mm`.
    pub(crate) fn coherent(&self, sigma_mm: f64) -> bool {
        self.differential_misfit_mm <= MAX_DIFFERENTIAL_MISFIT_SIGMAS * sigma_mm
    }
}

/// The newest corrected distances of the nine channels, with their times.
#[derive(Debug, Clone, Default)]
pub(crate) struct JumpHistory {
    samples: VecDeque<(f64, [f64; PAIRS])>,
    newest_pose: Option<AcceptedPose>,
}

impl JumpHistory {
    /// The newest accepted sample as seen from a sample at `t_s`, `None` when the history is empty.
    pub(crate) fn newest(&self, t_s: f64) -> Option<Newest> {
        self.samples.back().map(|(t, distances_mm)| Newest {
            since_s: t_s - t,
            distances_mm: *distances_mm,
            pose: self.newest_pose,
        })
    }

    /// The prediction for a sample at `t_s`, `None` until [`MIN_SAMPLES_TO_PREDICT`] samples are
    /// known.
    pub(crate) fn predict(&self, t_s: f64) -> Option<Prediction> {
        let n = self.samples.len();
        if n < MIN_SAMPLES_TO_PREDICT {
            return None;
        }
        let newest = self.newest(t_s)?;
        let (last_t, last) = self.samples[n - 1];
        let (previous_t, previous) = self.samples[n - 2];
        let since_last_s = newest.since_s;
        let step_s = last_t - previous_t;
        let carried_mm = std::array::from_fn(|k| {
            let velocity = if step_s > 0.0 {
                (last[k] - previous[k]) / step_s
            } else {
                0.0
            };
            last[k] + velocity * since_last_s
        });
        let newest_speed_mm_s = if step_s > 0.0 {
            (0..PAIRS)
                .map(|k| (last[k] - previous[k]).abs() / step_s)
                .fold(0.0, f64::max)
        } else {
            f64::INFINITY
        };
        Some(Prediction {
            line_mm: self.line_fit_at(t_s).map(|(at, _)| at),
            carried_mm,
            newest_speed_mm_s,
            line_speed_mm_s: self.line_speed_mm_s(t_s),
            follows_newest: step_s > 0.0 && since_last_s <= NEXT_SAMPLE_STEPS * step_s,
            line_error_sigmas: self.line_error_sigmas(t_s),
            differential_misfit_mm: self.differential_misfit_mm(),
            newest,
        })
    }

    /// Least-squares straight line per channel through the history: its value at `t_s` and its slope.
    fn line_fit_at(&self, t_s: f64) -> [(f64, f64); PAIRS] {
        let n = self.samples.len() as f64;
        let mean_t = self.samples.iter().map(|(t, _)| t).sum::<f64>() / n;
        let spread: f64 = self.samples.iter().map(|(t, _)| (t - mean_t).powi(2)).sum();
        std::array::from_fn(|k| {
            let mean_d = self.samples.iter().map(|(_, d)| d[k]).sum::<f64>() / n;
            if spread <= 0.0 {
                return (mean_d, f64::INFINITY);
            }
            let slope = self
                .samples
                .iter()
                .map(|(t, d)| (t - mean_t) * (d[k] - mean_d))
                .sum::<f64>()
                / spread;
            (mean_d + slope * (t_s - mean_t), slope)
        })
    }

    /// The largest, over the samples, RMS over the nine channels of a sample's misfit from its
    /// channel's line less the median of its nine misfits, mm.
    fn differential_misfit_mm(&self) -> f64 {
        self.samples
            .iter()
            .map(|(t, distances)| {
                let line = self.line_fit_at(*t);
                let misfits: [f64; PAIRS] = std::array::from_fn(|k| distances[k] - line[k].0);
                let shared_mm = median(&misfits);
                (misfits.iter().map(|m| (m - shared_mm).powi(2)).sum::<f64>() / PAIRS as f64).sqrt()
            })
            .fold(0.0, f64::max)
    }

    /// The line's extrapolation error at `t_s` with the sample's own noise, in distance sigmas.
    fn line_error_sigmas(&self, t_s: f64) -> f64 {
        let n = self.samples.len() as f64;
        let mean_t = self.samples.iter().map(|(t, _)| t).sum::<f64>() / n;
        let spread: f64 = self.samples.iter().map(|(t, _)| (t - mean_t).powi(2)).sum();
        if spread <= 0.0 {
            return f64::INFINITY;
        }
        (1.0 + 1.0 / n + (t_s - mean_t).powi(2) / spread).sqrt()
    }

    /// The largest |slope| of the channels' line fits, mm/s (infinite when two samples share a time).
    fn line_speed_mm_s(&self, t_s: f64) -> f64 {
        let distinct_times = self
            .samples
            .iter()
            .zip(self.samples.iter().skip(1))
            .all(|((t0, _), (t1, _))| t1 > t0);
        if !distinct_times {
            return f64::INFINITY;
        }
        self.line_fit_at(t_s)
            .iter()
            .map(|(_, slope)| slope.abs())
            .fold(0.0, f64::max)
    }

    /// Adds an accepted sample: its corrected distances and, when solved, its pose.
    pub(crate) fn push(&mut self, t_s: f64, distances_mm: [f64; PAIRS], pose: Option<AcceptedPose>) {
        if self.samples.len() == HISTORY {
            self.samples.pop_front();
        }
        self.samples.push_back((t_s, distances_mm));
        self.newest_pose = pose;
    }

    pub(crate) fn clear(&mut self) {
        self.samples.clear();
        self.newest_pose = None;
    }
}

/// Median of the nine values (nine is odd: the middle one).
pub fn median(values: &[f64; PAIRS]) -> f64 {
    let mut sorted = *values;
    sorted.sort_by(f64::total_cmp);
    sorted[PAIRS / 2]
}

#[cfg(all(test, not(target_arch = "wasm32")))]
mod tests {
    use super::*;

    #[test]
    fn prediction_follows_steady_motion() {
        let mut history = JumpHistory::default();
        for step in 0..HISTORY {
            assert!(
                history.predict(step as f64 / 60.0).is_none(),
                "{step} samples are too few"
            );
            history.push(step as f64 / 60.0, [300.0 + 5.0 * step as f64; PAIRS], None);
        }
        let predicted = history.predict(8.0 / 60.0).unwrap();
        assert!((predicted.line_mm[0] - 340.0).abs() < 1e-9);
        assert!((predicted.carried_mm[0] - 340.0).abs() < 1e-9);
        // Eight samples, one step ahead: √(1 + 1/8 + 4.5²/42).
        assert!((predicted.line_error_sigmas - 1.2677).abs() < 1e-4);
        assert!((predicted.line_speed_mm_s - 300.0).abs() < 1e-9);
        assert!((predicted.newest_speed_mm_s - 300.0).abs() < 1e-9);
        assert!((predicted.newest.since_s - 1.0 / 60.0).abs() < 1e-12);
        assert!(predicted.follows_newest && predicted.differential_misfit_mm < 1e-9);
        assert!(
            !history.predict(10.0 / 60.0).unwrap().follows_newest,
            "a sample skipped"
        );
    }

    #[test]
    fn the_newest_velocity_is_carried_on_after_a_reversal() {
        let mut history = JumpHistory::default();
        let path = [280.0, 285.0, 290.0, 295.0, 300.0, 305.0, 310.0, 305.0];
        for (step, d) in path.into_iter().enumerate() {
            history.push(step as f64, [d; PAIRS], None);
        }
        let predicted = history.predict(8.0).unwrap();
        assert!((predicted.carried_mm[0] - 300.0).abs() < 1e-9);
        // The line still leans the old way.
        assert!(predicted.line_mm[0] > 305.0);
    }

    #[test]
    fn lines_read_together_make_the_speed_unknown() {
        let mut history = JumpHistory::default();
        for step in 0..HISTORY {
            history.push((step / 2) as f64, [300.0; PAIRS], None);
        }
        assert_eq!(history.predict(10.0).unwrap().line_speed_mm_s, f64::INFINITY);
    }
}
