//! The person's approach speed from a series of distances: the least-squares slope over the last
//! half second, positive when the distance shrinks.

use std::collections::VecDeque;

/// Seconds of distances the slope is fitted over.
const WINDOW_S: f64 = 0.5;
/// Fewest points for a slope (fewer: no estimate, the assumed speed is used).
const MIN_POINTS: usize = 3;

#[derive(Debug, Clone, Default, PartialEq)]
pub struct ApproachSpeed {
    points: VecDeque<(f64, f64)>,
}

impl ApproachSpeed {
    /// Adds the distance `distance_m` seen at `t_s`. The same time again is ignored (the same reading
    /// seen twice); an older time restarts the series.
    pub(crate) fn push(&mut self, t_s: f64, distance_m: f64) {
        if !(t_s.is_finite() && distance_m.is_finite()) {
            return;
        }
        match self.points.back() {
            Some(&(t, _)) if t_s == t => return,
            Some(&(t, _)) if t_s < t => self.points.clear(),
            _ => {}
        }
        self.points.push_back((t_s, distance_m));
        while self.points.front().is_some_and(|&(t, _)| t_s - t > WINDOW_S) {
            self.points.pop_front();
        }
    }

    /// Forgets the series (the input went away).
    pub(crate) fn clear(&mut self) {
        self.points.clear();
    }

    /// Approach speed, m/s (negative: moving away); `None` until there are enough points.
    pub(crate) fn m_s(&self) -> Option<f64> {
        let n = self.points.len();
        if n < MIN_POINTS {
            return None;
        }
        let (t0, _) = self.points[0];
        let mean_t = self.points.iter().map(|&(t, _)| t - t0).sum::<f64>() / n as f64;
        let mean_d = self.points.iter().map(|&(_, d)| d).sum::<f64>() / n as f64;
        let (mut stt, mut std) = (0.0, 0.0);
        for &(t, d) in &self.points {
            let dt = t - t0 - mean_t;
            stt += dt * dt;
            std += dt * (d - mean_d);
        }
        (stt > 0.0).then(|| -std / stt)
    }
}
