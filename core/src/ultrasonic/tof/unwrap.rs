//! Wavelength-jump correction (seed 003 §II.A): the receiver's threshold can fire one carrier period
//! late (25 µs at 40 kHz, λ = v/f ≈ 8.6 mm at 20 °C), so one distance jumps by λ.
//!
//! Per channel, the next distance is predicted by a straight-line fit to the last few corrected
//! distances, and the part of the prediction error that all nine channels share (their median) is
//! taken as motion the prediction missed (a reversal, a push). A channel whose own error is then
//! within 0.4 λ of a whole number of periods (0.4 λ = 3.4 mm is 4σ of
//! the prediction error at σ = 0.53 mm, while a clean channel would need a 6σ error to be mistaken) is moved back by those periods.
//!
//! The seed compares each sample with the previous one only, which limits it to λ/2 of motion per
//! sample (its 240 mm/s at 60 Hz, 257 mm/s with the true λ = 8.58 mm). Here only the motion that makes
//! the channels *differ* counts: pure approach/retreat at any speed is handled (tested to 2000 mm/s),
//! and so is steady rotation; what breaks it is a reversal of a tilt, which the straight-line fit
//! misses differently per channel. Tested at 400 mm with ±20° triangles: tilts (roll, pitch) up to
//! 70°/s (1.2° per sample at 60 Hz), turns about the axis (yaw) to 900°/s
//! (`one_period_jumps_are_corrected_while_tilting_and_turning`). Jumps of a single channel are also
//! looked for in the nine-channel residual by the solver (`TofSolver`), which needs no history.

use super::geometry::PAIRS;

/// Samples kept per channel for the prediction.
const HISTORY: usize = 8;

/// The last corrected distances of the nine channels, with their times.
#[derive(Debug, Clone, Default)]
pub struct JumpHistory {
    samples: Vec<(f64, [f64; PAIRS])>,
}

impl JumpHistory {
    /// The predicted distances at `t_s`, `None` until two samples are known.
    pub fn predict(&self, t_s: f64) -> Option<[f64; PAIRS]> {
        if self.samples.len() < 2 {
            return None;
        }
        let n = self.samples.len() as f64;
        let mean_t = self.samples.iter().map(|(t, _)| t).sum::<f64>() / n;
        let spread: f64 = self.samples.iter().map(|(t, _)| (t - mean_t).powi(2)).sum();
        Some(std::array::from_fn(|k| {
            let mean_d = self.samples.iter().map(|(_, d)| d[k]).sum::<f64>() / n;
            if spread <= 0.0 {
                return mean_d;
            }
            let slope = self
                .samples
                .iter()
                .map(|(t, d)| (t - mean_t) * (d[k] - mean_d))
                .sum::<f64>()
                / spread;
            mean_d + slope * (t_s - mean_t)
        }))
    }

    pub fn push(&mut self, t_s: f64, distances_mm: [f64; PAIRS]) {
        if self.samples.len() == HISTORY {
            self.samples.remove(0);
        }
        self.samples.push((t_s, distances_mm));
    }

    pub fn clear(&mut self) {
        self.samples.clear();
    }
}

/// Median of the nine values (the upper middle is the middle: nine is odd).
pub fn median(values: &[f64; PAIRS]) -> f64 {
    let mut sorted = *values;
    sorted.sort_by(f64::total_cmp);
    sorted[PAIRS / 2]
}

/// Whole periods to take off a reading `error_mm` away from its prediction, if it is a jump:
/// `Some(k)` with k != 0 when the reading sits within 0.4 λ of prediction + k·λ.
pub fn jump_periods(error_mm: f64, wavelength_mm: f64) -> Option<i32> {
    let periods = (error_mm / wavelength_mm).round();
    let off = (error_mm - periods * wavelength_mm).abs();
    (periods != 0.0 && off < 0.4 * wavelength_mm && periods.abs() <= 3.0).then_some(periods as i32)
}

#[cfg(all(test, not(target_arch = "wasm32")))]
mod tests {
    use super::*;

    #[test]
    fn prediction_follows_steady_motion() {
        let mut history = JumpHistory::default();
        assert!(history.predict(0.0).is_none());
        for step in 0..5 {
            history.push(step as f64 / 60.0, [300.0 + 5.0 * step as f64; PAIRS]);
        }
        let predicted = history.predict(5.0 / 60.0).unwrap();
        assert!((predicted[0] - 325.0).abs() < 1e-9);
    }

    #[test]
    fn jumps_are_whole_periods_near_the_prediction() {
        assert_eq!(jump_periods(8.5, 8.58), Some(1));
        assert_eq!(jump_periods(-8.7, 8.58), Some(-1));
        assert_eq!(jump_periods(17.0, 8.58), Some(2));
        assert_eq!(jump_periods(1.0, 8.58), None);
        assert_eq!(jump_periods(4.3, 8.58), None);
        assert_eq!(jump_periods(5.5, 8.58), Some(1));
        assert_eq!(jump_periods(100.0, 8.58), None);
    }
}
