//! The camera panel's numbers (seeds 002 and 004): per-stage milliseconds (smoothed), frames and
//! model runs per second, main-thread time per frame and frame-to-overlay latency. Plain state.

use std::collections::BTreeMap;

use crate::live::Rate;

/// Weight of the newest value in the smoothed timings.
const SMOOTHING: f64 = 0.2;

/// Moves a smoothed figure towards `new` (exponential moving average).
pub fn smooth(value: &mut f64, new: f64) {
    *value += SMOOTHING * (new - *value);
}

#[derive(Debug, Clone, Default, PartialEq)]
pub struct Stats {
    /// Stage -> smoothed ms: capture, backproject, camshift, overlay, main_thread, and per model role.
    pub timings_ms: BTreeMap<&'static str, f64>,
    frames: Rate,
    models: BTreeMap<&'static str, Rate>,
    /// Runs of each model role since the page loaded.
    pub model_runs: BTreeMap<&'static str, u64>,
    /// Frame presented -> its overlay drawn, ms (smoothed).
    pub overlay_latency_ms: Option<f64>,
    /// Frame posted to the person detector's worker -> its boxes back on the page, ms (the last answer).
    pub detect_latency_ms: Option<f64>,
    /// The first frame on which a detection was wanted (by the track or an experiment) -> the boxes back
    /// on the page, ms (the last answer): with the wait for a free worker and the next frame.
    pub detect_delay_ms: Option<f64>,
    /// The tracker's time on the last frame (back-projection + CAMShift), ms; `None`: no track.
    pub last_track_ms: Option<f64>,
    /// Set on the frame a person detection came back: whether the track of the frame the detector saw
    /// was on one of the people it found (`tracking_table::on_reference`); `None` on other frames or with
    /// no track then. Seed 002 Table 1's accuracy on the page.
    pub track_on_person: Option<bool>,
    /// How frames reach the page's thread ("video frame (I420)" or "canvas (RGBA)").
    pub capture_path: Option<&'static str>,
}

impl Stats {
    /// Adds a measurement of `stage`.
    pub fn record(&mut self, stage: &'static str, ms: f64) {
        smooth(self.timings_ms.entry(stage).or_insert(ms), ms);
    }

    pub fn record_latency(&mut self, ms: f64) {
        smooth(self.overlay_latency_ms.get_or_insert(ms), ms);
    }

    /// A processed video frame at `t_s`.
    pub fn frame(&mut self, t_s: f64) {
        self.frames.tick(t_s);
    }

    /// A model run of `role` finished at `t_s`: `ms` in the worker for the whole role, `model_ms`
    /// (recorded as `model_key`) for the model alone.
    pub fn model_run(
        &mut self,
        (role, model_key): (&'static str, &'static str),
        t_s: f64,
        ms: f64,
        model_ms: f64,
    ) {
        self.models.entry(role).or_default().tick(t_s);
        *self.model_runs.entry(role).or_default() += 1;
        self.record(role, ms);
        self.record(model_key, model_ms);
    }

    /// Processed video frames per second.
    pub fn fps(&self) -> f64 {
        self.frames.hz()
    }

    /// Runs per second of each model role.
    pub fn model_fps(&self) -> BTreeMap<&'static str, f64> {
        self.models
            .iter()
            .map(|(role, rate)| (*role, rate.hz()))
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn timings_are_smoothed_and_rates_counted() {
        let mut stats = Stats::default();
        stats.record("camshift", 1.0);
        stats.record("camshift", 2.0);
        assert!((stats.timings_ms["camshift"] - 1.2).abs() < 1e-12);
        for n in 0..31 {
            stats.frame(f64::from(n) / 30.0);
        }
        assert!((stats.fps() - 30.0).abs() < 0.5);
        stats.model_run(("detect", "detect_model"), 0.0, 90.0, 80.0);
        stats.model_run(("detect", "detect_model"), 0.5, 110.0, 100.0);
        assert!((stats.model_fps()["detect"] - 2.0).abs() < 1e-9);
        assert_eq!(stats.model_runs["detect"], 2);
        assert!((stats.timings_ms["detect_model"] - 84.0).abs() < 1e-9);
    }
}
