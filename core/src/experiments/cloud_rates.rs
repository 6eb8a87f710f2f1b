//! Seed 004 Table 1: the point cloud view at several frame rates; achieved FPS, processing time and
//! refresh delay per rate, beside the seed's Python figures.

use super::{Report, Table, low_high};
use crate::chart::{Chart, Series, Style};

/// Seed 004 Table 1 and its text: input frame rate (FPS), mean processing time (ms), image refresh delay
/// (ms) and point cloud refresh rate (FPS, not given at 40 FPS) of its Python loop.
pub(crate) const SEED_TABLE_1: [(f64, f64, f64, Option<f64>); 7] = [
    (15.0, 53.0, 72.0, Some(10.0)),
    (20.0, 62.0, 87.0, Some(13.0)),
    (25.0, 77.0, 104.0, Some(17.0)),
    (30.0, 92.0, 123.0, Some(20.0)),
    (35.0, 111.0, 141.0, Some(22.0)),
    (40.0, 136.0, 164.0, None),
    (50.0, 176.0, 203.0, Some(27.0)),
];

/// One input frame rate's measurements.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CloudRateRow {
    /// The frame rate the view was asked for (the seed's input stream rate).
    pub target_fps: f64,
    /// Point cloud refreshes per second achieved.
    pub fps: f64,
    pub build_ms: f64,
    pub render_ms: f64,
    pub refresh_delay_ms: f64,
    pub points: usize,
    /// The classifier's mean time per run during this rate (in the page's inference worker, beside the
    /// view; the seed's single Python loop ran it in its processing time), ms; `None`: it did not run.
    pub classify_ms: Option<f64>,
}

impl CloudRateRow {
    /// Build + render: the 3D view's own time per frame.
    pub(crate) fn processing_ms(&self) -> f64 {
        self.build_ms + self.render_ms
    }

    /// The seed's processing time: the view's plus the classifier's, as one loop would spend them.
    pub(crate) fn processing_with_classify_ms(&self) -> Option<f64> {
        self.classify_ms.map(|c| self.processing_ms() + c)
    }
}

#[derive(Debug, Clone, PartialEq, Default)]
pub struct CloudRates {
    rows: Vec<CloudRateRow>,
}

impl CloudRates {
    pub(crate) fn push(&mut self, row: CloudRateRow) {
        self.rows.push(row);
    }

    pub fn rows(&self) -> &[CloudRateRow] {
        &self.rows
    }

    pub fn report(&self) -> Report {
        let mut table = Table::new(&[
            "target_fps",
            "cloud_fps",
            "build_ms",
            "render_ms",
            "processing_ms",
            "refresh_delay_ms",
            "points",
            "classify_ms",
            "processing_with_classify_ms",
        ]);
        for r in &self.rows {
            table.push(vec![
                r.target_fps.to_string(),
                format!("{:.2}", r.fps),
                format!("{:.3}", r.build_ms),
                format!("{:.3}", r.render_ms),
                format!("{:.3}", r.processing_ms()),
                format!("{:.1}", r.refresh_delay_ms),
                r.points.to_string(),
                r.classify_ms.map_or(String::new(), |c| format!("{c:.3}")),
                r.processing_with_classify_ms()
                    .map_or(String::new(), |p| format!("{p:.3}")),
            ]);
        }
        let chart = Chart {
            title: "Seed 004 Table 1: processing time and refresh delay against frame rate".into(),
            x_label: "input frame rate (FPS)".into(),
            y_label: "ms".into(),
            series: vec![
                Series {
                    name: "processing (build + render, this project)".into(),
                    style: Style::Line,
                    points: self
                        .rows
                        .iter()
                        .map(|r| (r.target_fps, r.processing_ms(), 0.0))
                        .collect(),
                },
                Series {
                    name: "processing with the classifier (this project)".into(),
                    style: Style::Line,
                    points: self
                        .rows
                        .iter()
                        .filter_map(|r| Some((r.target_fps, r.processing_with_classify_ms()?, 0.0)))
                        .collect(),
                },
                Series {
                    name: "refresh delay (this project)".into(),
                    style: Style::Line,
                    points: self
                        .rows
                        .iter()
                        .map(|r| (r.target_fps, r.refresh_delay_ms, 0.0))
                        .collect(),
                },
                Series {
                    name: "processing (seed, Python)".into(),
                    style: Style::Points,
                    points: SEED_TABLE_1.iter().map(|&(f, p, _, _)| (f, p, 0.0)).collect(),
                },
                Series {
                    name: "refresh delay (seed, Python)".into(),
                    style: Style::Points,
                    points: SEED_TABLE_1.iter().map(|&(f, _, d, _)| (f, d, 0.0)).collect(),
                },
            ],
        };
        let worst = self
            .rows
            .iter()
            .map(CloudRateRow::processing_ms)
            .fold(0.0, f64::max);
        let with_classifier = self
            .rows
            .iter()
            .filter_map(CloudRateRow::processing_with_classify_ms)
            .reduce(f64::max)
            .map_or("the classifier did not run".into(), |p| {
                format!("{p:.1} ms with the classifier")
            });
        let range =
            |value: fn(&CloudRateRow) -> f64| low_high(self.rows.iter().map(value)).unwrap_or((0.0, 0.0));
        let (slowest, fastest) = range(|r| r.fps);
        let (_, longest_delay) = range(|r| r.refresh_delay_ms);
        Report {
            table,
            chart,
            summary: format!(
                "cloud-rates: {} rates, processing at most {worst:.2} ms per frame, {with_classifier} \
                 (seed 004: 53-176 ms at 15-50 FPS, classifier included); the cloud refreshed at {slowest:.1}-{fastest:.1} FPS with a refresh delay of at \
                 most {longest_delay:.0} ms (seed: 72-203 ms)",
                self.rows.len()
            ),
        }
    }
}

/// The input frame rates of seed 004 Table 1, FPS.
pub const RATES_FPS: [f64; 7] = [15.0, 20.0, 25.0, 30.0, 35.0, 40.0, 50.0];
/// Seconds the view is driven at each rate.
pub const PER_RATE_S: f64 = 3.0;

/// One rate's running sums.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
struct RateSums {
    started_ms: f64,
    /// The next frame's arrival on this rate's clock.
    next_slot_ms: f64,
    drawn: usize,
    build_ms: f64,
    render_ms: f64,
    delay_ms: f64,
    points: usize,
    classify_runs: usize,
    classify_ms: f64,
}

/// Drives a view through [`RATES_FPS`], [`PER_RATE_S`] each: a frame "arrives" every 1/FPS s (a camera
/// stream at that rate); the view takes the newest arrival when it is ready, builds and draws its cloud
/// and reports the times. Arrivals the view was too busy to take are dropped, as a live view drops stale
/// frames, so the achieved FPS falls below the input rate when processing cannot keep up (the seed's
/// point cloud refresh rate). Refresh delay = drawn - arrival. Clock: `performance.now()` ms.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct CloudRateRun {
    rate_index: usize,
    sums: Option<RateSums>,
    rates: CloudRates,
}

impl CloudRateRun {
    /// The input rate being driven (`None`: the run is over).
    pub(crate) fn target_fps(&self) -> Option<f64> {
        RATES_FPS.get(self.rate_index).copied()
    }

    pub fn is_done(&self) -> bool {
        self.target_fps().is_none()
    }

    /// Is a frame waiting at `now_ms`? If so, the arrival time of the newest one, taken: the view builds
    /// and draws it, then calls [`CloudRateRun::drawn`]. Also closes a rate whose time is up.
    pub fn take_frame(&mut self, now_ms: f64) -> Option<f64> {
        let fps = self.target_fps()?;
        let period_ms = 1e3 / fps;
        let sums = self.sums.get_or_insert(RateSums {
            started_ms: now_ms,
            next_slot_ms: now_ms,
            ..RateSums::default()
        });
        if now_ms - sums.started_ms >= PER_RATE_S * 1e3 {
            self.close_rate();
            return self.take_frame(now_ms);
        }
        if now_ms < sums.next_slot_ms {
            return None;
        }
        let behind = ((now_ms - sums.next_slot_ms) / period_ms).floor();
        let arrival_ms = sums.next_slot_ms + behind * period_ms;
        sums.next_slot_ms = arrival_ms + period_ms;
        Some(arrival_ms)
    }

    /// The frame that arrived at `arrival_ms` is on screen at `drawn_ms`.
    pub fn drawn(&mut self, arrival_ms: f64, drawn_ms: f64, build_ms: f64, render_ms: f64, points: usize) {
        if let Some(sums) = &mut self.sums {
            sums.drawn += 1;
            sums.build_ms += build_ms;
            sums.render_ms += render_ms;
            sums.delay_ms += (drawn_ms - arrival_ms).max(0.0);
            sums.points = points;
        }
    }

    /// The classifier finished a run of `ms` (in the worker) while this rate was driven.
    pub fn classified(&mut self, ms: f64) {
        if let Some(sums) = &mut self.sums {
            sums.classify_runs += 1;
            sums.classify_ms += ms;
        }
    }

    /// 0..1 for a progress bar.
    pub fn progress(&self, now_ms: f64) -> f64 {
        let within = self.sums.map_or(0.0, |s| {
            ((now_ms - s.started_ms) / (PER_RATE_S * 1e3)).clamp(0.0, 1.0)
        });
        ((self.rate_index as f64 + within) / RATES_FPS.len() as f64).min(1.0)
    }

    /// The rows measured so far.
    pub fn rates(&self) -> &CloudRates {
        &self.rates
    }

    fn close_rate(&mut self) {
        if let (Some(fps), Some(sums)) = (self.target_fps(), self.sums.take()) {
            let per = |total: f64| {
                if sums.drawn == 0 {
                    0.0
                } else {
                    total / sums.drawn as f64
                }
            };
            self.rates.push(CloudRateRow {
                target_fps: fps,
                fps: sums.drawn as f64 / PER_RATE_S,
                build_ms: per(sums.build_ms),
                render_ms: per(sums.render_ms),
                refresh_delay_ms: per(sums.delay_ms),
                points: sums.points,
                classify_ms: (sums.classify_runs > 0).then(|| sums.classify_ms / sums.classify_runs as f64),
            });
        }
        self.rate_index += 1;
    }
}

#[cfg(all(test, not(target_arch = "wasm32")))]
mod tests {
    use super::*;

    /// Runs the schedule against a view that polls every `poll_ms` (requestAnimationFrame) and takes
    /// `busy_ms` to build and draw a frame.
    fn drive(poll_ms: f64, busy_ms: f64) -> CloudRates {
        let mut run = CloudRateRun::default();
        let mut now = 0.0;
        while !run.is_done() {
            if let Some(arrival) = run.take_frame(now) {
                now += busy_ms;
                run.drawn(arrival, now, busy_ms * 0.25, busy_ms * 0.75, 100);
                // The worker's classifier, every other frame.
                if (now as u64 / 100).is_multiple_of(2) {
                    run.classified(30.0);
                }
            }
            now += poll_ms;
            assert!(now < 60e3, "the run must end");
        }
        run.rates().clone()
    }

    #[test]
    fn a_fast_view_keeps_up_with_every_rate() {
        let rates = drive(1.0, 2.0);
        assert_eq!(rates.rows().len(), RATES_FPS.len());
        for row in rates.rows() {
            assert!(
                (row.fps - row.target_fps).abs() <= 1.0 / PER_RATE_S + 1e-9,
                "{row:?}"
            );
            assert!((row.build_ms - 0.5).abs() < 1e-9 && (row.render_ms - 1.5).abs() < 1e-9);
            assert!(
                row.refresh_delay_ms >= 2.0 && row.refresh_delay_ms < 3.5,
                "{row:?}"
            );
            assert_eq!(row.points, 100);
            assert_eq!(row.classify_ms, Some(30.0), "{row:?}");
        }
    }

    #[test]
    fn a_slow_view_drops_frames_and_never_exceeds_its_own_rate() {
        // 40 ms per frame: at most 25 FPS whatever arrives.
        let rates = drive(1.0, 40.0);
        for row in rates.rows() {
            let ceiling = row.target_fps.min(25.0);
            assert!(row.fps <= ceiling + 1.0 / PER_RATE_S + 1e-9, "{row:?}");
            assert!(row.fps >= ceiling * 0.8, "{row:?}");
        }
        let fifty = rates.rows().last().map(|r| r.fps).unwrap_or_default();
        assert!(fifty < 27.0, "{fifty}");
    }

    #[test]
    fn a_view_polling_at_60_hz_waits_for_its_next_frame() {
        // requestAnimationFrame at 60 Hz: the delay includes the wait for the next poll.
        let rates = drive(1e3 / 60.0, 1.0);
        for row in rates.rows() {
            assert!(
                row.refresh_delay_ms >= 1.0 && row.refresh_delay_ms <= 1.0 + 1e3 / 60.0,
                "{row:?}"
            );
            assert!(row.fps <= row.target_fps + 1.0 / PER_RATE_S + 1e-9, "{row:?}");
        }
        let report = rates.report();
        assert_eq!(report.table.to_csv().lines().count(), 1 + RATES_FPS.len());
    }

    #[test]
    fn progress_runs_from_zero_to_one() {
        let mut run = CloudRateRun::default();
        assert_eq!(run.progress(0.0), 0.0);
        run.take_frame(0.0);
        assert!((run.progress(1.5e3) - 0.5 / RATES_FPS.len() as f64).abs() < 1e-9);
        let mut now = 0.0;
        while !run.is_done() {
            run.take_frame(now);
            now += 10.0;
        }
        assert_eq!(run.progress(now), 1.0);
    }
}
