//! Seed 002 Table 1: CAMShift person tracking per test run: processing time per frame, the frame rate
//! that time allows, the tracking window's size and the tracking accuracy (% of frames whose track lies
//! on a reference person), beside the seed's five tests. `cobotsense experiment tracking-table` runs it
//! on a clip (one run per person the detector finds at the start, each over the whole clip); the page
//! runs it on its live track ([`TrackingRuns`]: [`TRACKING_RUNS`] runs of [`TRACKING_RUN_S`] each).

use super::{Report, Table, low_high};
use crate::chart::{Chart, Series, Style};
use crate::vision::Rect;

/// One of seed 002 Table 1's test cases.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct SeedTest {
    pub ms: f64,
    /// The tracking area, width x height px.
    pub window_px: (u32, u32),
    pub fps: f64,
    /// The seed's "assessment of tracking accuracy", %.
    pub accuracy_pct: f64,
}

impl SeedTest {
    /// A row as the seed prints it: ms, width x height px, FPS, accuracy %.
    const fn row(ms: f64, window_px: (u32, u32), fps: f64, accuracy_pct: f64) -> Self {
        Self {
            ms,
            window_px,
            fps,
            accuracy_pct,
        }
    }
}

/// Seed 002 Table 1, tests 1-5.
pub(crate) const SEED_TABLE_1: [SeedTest; 5] = [
    SeedTest::row(45.0, (200, 150), 22.0, 95.0),
    SeedTest::row(50.0, (250, 200), 20.0, 92.0),
    SeedTest::row(40.0, (180, 130), 25.0, 97.0),
    SeedTest::row(55.0, (220, 180), 18.0, 90.0),
    SeedTest::row(48.0, (210, 160), 21.0, 94.0),
];

/// The page's runs: this many, one after the other.
pub const TRACKING_RUNS: usize = 5;
/// ... each this long, s (of the page's clock).
pub const TRACKING_RUN_S: f64 = 6.0;

/// Whether a track is on a reference person in a frame: not flagged lost, and its window overlaps (shares at
/// least one pixel with) one of the frame's reference boxes.
/// (CAMShift's window follows the target's hues, often the clothes: a sub-box of the person, so an
/// overlap ratio such as IoU would call a good track poor.)
pub fn on_reference(window: Rect, lost: bool, references: &[Rect]) -> bool {
    !lost && references.iter().any(|r| !window.intersect(*r).is_empty())
}

/// One frame of a run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackedFrame {
    /// The tracker's time on the frame (colour conversion, back-projection, CAMShift), ms.
    pub ms: f64,
    /// The search window after the frame's step.
    pub window: Rect,
    /// See [`on_reference`]; `None` where the frame has no reference to check against (the page: frames the
    /// detector did not see). The accuracy counts the frames that have one.
    pub on_reference: Option<bool>,
}

/// One run's running sums.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
struct RunSums {
    frames: usize,
    ms: f64,
    width_px: f64,
    height_px: f64,
    /// Frames with a reference, and of those the ones on it.
    referenced: usize,
    on_reference: usize,
}

/// The table's accumulator: frames in, by run; the report out.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct TrackingTable {
    runs: Vec<RunSums>,
}

impl TrackingTable {
    /// Adds `frame` to run `run` (from 0).
    pub fn push(&mut self, run: usize, frame: TrackedFrame) {
        if self.runs.len() <= run {
            self.runs.resize(run + 1, RunSums::default());
        }
        let sums = &mut self.runs[run];
        sums.frames += 1;
        sums.ms += frame.ms;
        sums.width_px += f64::from(frame.window.width);
        sums.height_px += f64::from(frame.window.height);
        sums.referenced += usize::from(frame.on_reference.is_some());
        sums.on_reference += usize::from(frame.on_reference == Some(true));
    }

    /// Runs with at least one frame: the table's rows.
    fn rows(&self) -> impl Iterator<Item = (usize, &RunSums)> + '_ {
        self.runs.iter().enumerate().filter(|(_, r)| r.frames > 0)
    }

    /// How many runs have frames.
    pub fn runs(&self) -> usize {
        self.rows().count()
    }

    pub fn report(&self) -> Report {
        let mut table = Table::new(&[
            "run",
            "frames",
            "ms_per_frame",
            "fps",
            "window_w_px",
            "window_h_px",
            "accuracy_pct",
        ]);
        let mut measured = Vec::new();
        for (index, sums) in self.rows() {
            let n = sums.frames as f64;
            let row = Row {
                run: index + 1,
                ms: sums.ms / n,
                width_px: sums.width_px / n,
                height_px: sums.height_px / n,
                accuracy_pct: (sums.referenced > 0)
                    .then(|| 100.0 * sums.on_reference as f64 / sums.referenced as f64),
            };
            table.push(vec![
                row.run.to_string(),
                sums.frames.to_string(),
                format!("{:.3}", row.ms),
                format!("{:.1}", row.fps()),
                format!("{:.0}", row.width_px),
                format!("{:.0}", row.height_px),
                row.accuracy_pct.map_or(String::new(), |a| format!("{a:.1}")),
            ]);
            measured.push(row);
        }
        Report {
            table,
            chart: chart(&measured),
            summary: summary(&measured, self.rows().map(|(_, r)| r.frames).sum()),
        }
    }
}

/// A row's figures.
#[derive(Debug, Clone, Copy)]
struct Row {
    run: usize,
    ms: f64,
    width_px: f64,
    height_px: f64,
    /// `None`: no frame of the run had a reference.
    accuracy_pct: Option<f64>,
}

impl Row {
    /// The frame rate the tracker's time allows (the seed's FPS is 1000 / its processing ms).
    fn fps(&self) -> f64 {
        if self.ms > 0.0 { 1e3 / self.ms } else { 0.0 }
    }
}

fn chart(rows: &[Row]) -> Chart {
    let ours = |value: fn(&Row) -> f64| rows.iter().map(|r| (r.run as f64, value(r), 0.0)).collect();
    let seed = |value: fn(&SeedTest) -> f64| {
        (1..)
            .zip(&SEED_TABLE_1)
            .map(|(run, test)| (f64::from(run), value(test), 0.0))
            .collect()
    };
    Chart {
        title: "Seed 002 Table 1: CAMShift tracking, processing time and accuracy per run".into(),
        x_label: "run (seed: test case)".into(),
        y_label: "ms per frame / accuracy %".into(),
        series: vec![
            Series {
                name: "processing ms per frame (this project)".into(),
                style: Style::Line,
                points: ours(|r| r.ms),
            },
            Series {
                name: "accuracy % (this project)".into(),
                style: Style::Line,
                points: rows
                    .iter()
                    .filter_map(|r| Some((r.run as f64, r.accuracy_pct?, 0.0)))
                    .collect(),
            },
            Series {
                name: "processing ms (seed, Python)".into(),
                style: Style::Points,
                points: seed(|t| t.ms),
            },
            Series {
                name: "accuracy % (seed)".into(),
                style: Style::Points,
                points: seed(|t| t.accuracy_pct),
            },
        ],
    }
}

/// `low-high` of `values`, with `decimals`.
fn span(values: impl Iterator<Item = f64>, decimals: usize) -> String {
    low_high(values).map_or(String::new(), |(low, high)| {
        format!("{low:.decimals$}-{high:.decimals$}")
    })
}

/// The smallest and the largest window (by area) of `sizes`, as `WxH-WxH`.
fn window_span(sizes: impl Iterator<Item = (f64, f64)> + Clone) -> String {
    let area = |(w, h): &(f64, f64)| w * h;
    let smallest = sizes.clone().min_by(|a, b| area(a).total_cmp(&area(b)));
    let largest = sizes.max_by(|a, b| area(a).total_cmp(&area(b)));
    let size = |s: Option<(f64, f64)>| s.map_or(String::new(), |(w, h)| format!("{w:.0}x{h:.0}"));
    format!("{}-{}", size(smallest), size(largest))
}

/// One line: our ranges, the seed's beside them (from [`SEED_TABLE_1`]).
fn summary(rows: &[Row], frames: usize) -> String {
    if rows.is_empty() {
        return "tracking-table: no run tracked a frame".into();
    }
    let ours = |value: fn(&Row) -> f64| rows.iter().map(value);
    let seed = |value: fn(&SeedTest) -> f64| SEED_TABLE_1.iter().map(value);
    let seed_window = |t: &SeedTest| (f64::from(t.window_px.0), f64::from(t.window_px.1));
    format!(
        "tracking-table: {} runs, {frames} frames: {} ms per frame ({} FPS; seed 002: {} ms, {} FPS), \
         windows {} px (seed: {}), accuracy {} % (seed: {} %)",
        rows.len(),
        span(ours(|r| r.ms), 2),
        span(ours(Row::fps), 0),
        span(seed(|t| t.ms), 0),
        span(seed(|t| t.fps), 0),
        window_span(rows.iter().map(|r| (r.width_px, r.height_px))),
        window_span(SEED_TABLE_1.iter().map(seed_window)),
        span(rows.iter().filter_map(|r| r.accuracy_pct), 1),
        span(seed(|t| t.accuracy_pct), 0),
    )
}

/// The page's schedule: the live track's frames go to run 0 for [`TRACKING_RUN_S`], then run 1, and so
/// on up to [`TRACKING_RUNS`]; frames without a track are not part of any run. Clock: the page's, ms.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct TrackingRuns {
    started_ms: Option<f64>,
    now_ms: f64,
    table: TrackingTable,
}

impl TrackingRuns {
    /// A frame the page processed at `now_ms` (`None`: it had no track). True once the runs are over.
    pub fn push(&mut self, now_ms: f64, frame: Option<TrackedFrame>) -> bool {
        let started = *self.started_ms.get_or_insert(now_ms);
        self.now_ms = now_ms;
        let run = ((now_ms - started).max(0.0) / (TRACKING_RUN_S * 1e3)).floor() as usize;
        if run >= TRACKING_RUNS {
            return true;
        }
        if let Some(frame) = frame {
            self.table.push(run, frame);
        }
        false
    }

    /// 0..1 for a progress bar.
    pub fn progress(&self) -> f64 {
        self.started_ms.map_or(0.0, |started| {
            ((self.now_ms - started) / (TRACKING_RUNS as f64 * TRACKING_RUN_S * 1e3)).clamp(0.0, 1.0)
        })
    }

    pub fn table(&self) -> &TrackingTable {
        &self.table
    }
}

#[cfg(all(test, not(target_arch = "wasm32")))]
mod tests {
    use super::*;

    fn frame(ms: f64, window: Rect, on_reference: Option<bool>) -> TrackedFrame {
        TrackedFrame {
            ms,
            window,
            on_reference,
        }
    }

    #[test]
    fn an_overlap_decides_whether_the_track_is_on_a_person() {
        let person = Rect::new(100, 50, 60, 160);
        // A torso-sized window inside: on the person.
        assert!(on_reference(Rect::new(115, 80, 30, 80), false, &[person]));
        // Half outside; one column in common (x = 159).
        assert!(on_reference(Rect::new(140, 60, 30, 40), false, &[person]));
        assert!(on_reference(Rect::new(159, 60, 30, 40), false, &[person]));
        // Touching the box's edge is no overlap (x = 160 is outside it).
        assert!(!on_reference(Rect::new(160, 60, 30, 40), false, &[person]));
        // Lost, an empty window, or no reference: never.
        assert!(!on_reference(Rect::new(115, 80, 30, 80), true, &[person]));
        assert!(!on_reference(Rect::new(115, 80, 0, 80), false, &[person]));
        assert!(!on_reference(Rect::new(115, 80, 30, 80), false, &[]));
        // Any of several people.
        let other = Rect::new(300, 50, 60, 160);
        assert!(on_reference(Rect::new(310, 100, 40, 40), false, &[person, other]));
    }

    #[test]
    fn rows_average_each_run_and_fps_follows_from_the_time() {
        let mut table = TrackingTable::default();
        for i in 0..10 {
            table.push(0, frame(2.0, Rect::new(0, 0, 40, 80), Some(i < 9)));
            table.push(2, frame(4.0, Rect::new(0, 0, 50 + 2 * (i % 2), 100), Some(true)));
        }
        assert_eq!(table.runs(), 2);
        let report = table.report();
        let csv = report.table.to_csv();
        assert_eq!(
            csv,
            "run,frames,ms_per_frame,fps,window_w_px,window_h_px,accuracy_pct\n\
             1,10,2.000,500.0,40,80,90.0\n\
             3,10,4.000,250.0,51,100,100.0\n",
        );
        assert!(
            report.summary.starts_with(
                "tracking-table: 2 runs, 20 frames: 2.00-4.00 ms per frame (250-500 FPS; seed 002:"
            ),
            "{}",
            report.summary
        );
        assert!(
            report.summary.contains("windows 40x80-51x100 px"),
            "{}",
            report.summary
        );
        assert!(report.summary.ends_with("accuracy 90.0-100.0 % (seed: 90-97 %)"));
        // The seed's ranges, from its table.
        assert!(
            report.summary.contains("seed 002: 40-55 ms, 18-25 FPS"),
            "{}",
            report.summary
        );
        assert!(
            report.summary.contains("(seed: 180x130-250x200)"),
            "{}",
            report.summary
        );
        // The seed's five tests beside ours.
        assert_eq!(report.chart.series[2].points.len(), 5);
        assert_eq!(report.chart.series[3].points[2], (3.0, 97.0, 0.0));
    }

    #[test]
    fn the_accuracy_counts_only_the_frames_with_a_reference() {
        let mut table = TrackingTable::default();
        // Run 1: 30 frames, a reference every third, 8 of those 10 on it; run 2: never a reference.
        for i in 0..30 {
            let checked = (i % 3 == 0).then_some(i < 24);
            table.push(0, frame(1.0, Rect::new(0, 0, 20, 40), checked));
            table.push(1, frame(1.0, Rect::new(0, 0, 20, 40), None));
        }
        let report = table.report();
        let rows: Vec<Vec<&str>> = report
            .table
            .rows
            .iter()
            .map(|r| r.iter().map(String::as_str).collect())
            .collect();
        assert_eq!(rows[0][1..], ["30", "1.000", "1000.0", "20", "40", "80.0"]);
        // Unknown, not 0 %: nothing to check against is not a wrong track.
        assert_eq!(rows[1][1..], ["30", "1.000", "1000.0", "20", "40", ""]);
        assert_eq!(report.chart.series[1].points, [(1.0, 80.0, 0.0)]);
        assert!(
            report.summary.contains("accuracy 80.0-80.0 %"),
            "{}",
            report.summary
        );
    }

    #[test]
    fn no_frames_no_rows() {
        let report = TrackingTable::default().report();
        assert_eq!(report.table.rows.len(), 0);
        assert_eq!(report.summary, "tracking-table: no run tracked a frame");
    }

    #[test]
    fn the_pages_runs_follow_the_clock() {
        let mut runs = TrackingRuns::default();
        let window = Rect::new(0, 0, 10, 10);
        let mut now = 1000.0;
        let mut done = false;
        while !done {
            // A frame every 33 ms, no track in the third run.
            let in_third =
                (now - 1000.0) >= 2.0 * TRACKING_RUN_S * 1e3 && (now - 1000.0) < 3.0 * TRACKING_RUN_S * 1e3;
            done = runs.push(now, (!in_third).then_some(frame(1.0, window, Some(true))));
            now += 33.0;
        }
        assert_eq!(runs.progress(), 1.0);
        let report = runs.table().report();
        let ran: Vec<&str> = report.table.rows.iter().map(|r| r[0].as_str()).collect();
        assert_eq!(ran, ["1", "2", "4", "5"]);
        let frames: usize = report.table.rows[0][1].parse().unwrap();
        assert!((181..=183).contains(&frames), "{frames}");
    }
}
