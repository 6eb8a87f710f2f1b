//! Per-frame cost of CAMShift tracking at 640x480 on the real clip, timed as
//! `tests/data/camshift/bench_camshift.py` times cv2 (issue target: full step <= OpenCV's).
//! `cargo bench -p cobotsense-bridge --bench camshift [-- CLIP.y4m]`; `scripts/bench_camshift.sh` runs
//! both and prints the ratio. Prints medians and p95 over 20 passes of the clip, then one JSON line.
//!
//! Stages timed, as the cv2 script: from BGR frames decoded beforehand, HSV + mask + back-projection +
//! AND + CAMShift ("full step"), and CAMShift alone on back-projections made beforehand. Also the
//! tracker's own step, which back-projects only around its search (the same answer, see
//! `core::vision::tracker`), from the BGR frames and from the clip's I420 frames (no BGR pass), which is
//! what `cobotsense track` and the page run.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::let_underscore_must_use,
    reason = "tests, benches and the fuzzer: a panic is a failed run with its message; results they drop are not under test"
)]

use std::hint::black_box;
use std::time::Instant;

use cobotsense_core::vision::y4m::Y4m;
use cobotsense_core::vision::{
    ColorFrame, PackedFrame, PixelFormat, Plane, Rect, TermCriteria, Tracker, TrackerConfig,
    back_project_frame, cam_shift,
};

#[path = "../../tests/support/testdata.rs"]
mod testdata;

const DEFAULT_CLIP: &str = "video/vtest_f030-129_640x480.y4m";
const START: Rect = Rect::new(512, 199, 55, 111);
const PASSES: usize = 20;

/// Median and 95th percentile of per-call times, in the unit `scale` converts seconds to.
fn stats(mut seconds: Vec<f64>, scale: f64) -> (f64, f64) {
    seconds.sort_by(f64::total_cmp);
    let at = |q: f64| seconds[((seconds.len() - 1) as f64 * q).round() as usize] * scale;
    (at(0.5), at(0.95))
}

/// Runs `step(frame, window) -> next window` over the clip `PASSES` times from the start window,
/// timing each call.
fn time_passes<F>(frames: &[F], mut step: impl FnMut(&F, Rect) -> Rect) -> Vec<f64> {
    let mut times = Vec::with_capacity(PASSES * frames.len());
    for _ in 0..PASSES {
        let mut window = START;
        for frame in frames {
            let started = Instant::now();
            window = black_box(step(black_box(frame), window));
            times.push(started.elapsed().as_secs_f64());
        }
    }
    times
}

/// The tracker's own step over the clip `PASSES` times, each pass from a fresh copy of `tracker` (started
/// on the first frame at the start window), timing each step.
fn time_tracker<F: ColorFrame>(frames: &[F], tracker: &Tracker) -> Vec<f64> {
    let mut times = Vec::with_capacity(PASSES * frames.len());
    for _ in 0..PASSES {
        let mut tracking = tracker.clone();
        for frame in frames {
            let started = Instant::now();
            black_box(tracking.step(black_box(frame)).expect("same size"));
            times.push(started.elapsed().as_secs_f64());
        }
    }
    times
}

fn main() {
    let path = std::env::args()
        .skip(1)
        .find(|a| !a.starts_with('-'))
        .unwrap_or_else(|| testdata::path(DEFAULT_CLIP).display().to_string());
    let bytes = std::fs::read(&path).unwrap_or_else(|e| panic!("cannot read {path}: {e}"));
    let clip = Y4m::parse(&bytes).expect("a Y4M clip");
    let i420 = clip.frames();
    let (width, height) = (clip.width(), clip.height());
    let bgr: Vec<Vec<u8>> = i420
        .iter()
        .map(|f| {
            let mut out = Vec::new();
            f.to_packed(PixelFormat::Bgr, &mut out);
            out
        })
        .collect();
    let bgr: Vec<PackedFrame> = bgr
        .iter()
        .map(|p| PackedFrame::new(width, height, PixelFormat::Bgr, p).expect("frame"))
        .collect();
    let config = TrackerConfig::default();
    let criteria = TermCriteria::default();
    let tracker = Tracker::start(&bgr[0], START, config).expect("start window inside the frame");
    let lut = tracker.lut().clone();

    let probs: Vec<Plane> = bgr
        .iter()
        .map(|f| {
            let mut prob = Plane::default();
            back_project_frame(f, &lut, config.mask, &mut prob);
            prob
        })
        .collect();
    let camshift = time_passes(&probs, |prob, window| {
        cam_shift(prob, window, criteria).expect("ok").window()
    });
    let mut prob = Plane::new(width, height);
    let full = time_passes(&bgr, |frame, window| {
        back_project_frame(frame, &lut, config.mask, &mut prob);
        cam_shift(&prob, window, criteria).expect("ok").window()
    });
    let around = time_tracker(&bgr, &tracker);
    let from_i420 = time_tracker(i420, &tracker);

    let (cs, cs95) = stats(camshift, 1e6);
    let (fs, fs95) = stats(full, 1e3);
    let (is, is95) = stats(from_i420, 1e3);
    let (ar, ar95) = stats(around, 1e3);
    println!("frames {} x {PASSES} passes, {width}x{height}", i420.len());
    println!("{:<52} {cs:>8.1} us (p95 {cs95:.1})", "CAMShift only");
    println!(
        "{:<52} {fs:>8.3} ms (p95 {fs95:.3})",
        "full step from BGR (HSV+mask+backproject+CAMShift)"
    );
    println!(
        "{:<52} {ar:>8.3} ms (p95 {ar95:.3})",
        "tracker step from BGR (around the search)"
    );
    println!(
        "{:<52} {is:>8.3} ms (p95 {is95:.3})",
        "tracker step from I420 (around the search)"
    );
    println!(
        r#"{{"camshift_only_us": {{"median": {cs}, "p95": {cs95}}}, "full_step_ms": {{"median": {fs}, "p95": {fs95}}}, "around_step_ms": {{"median": {ar}, "p95": {ar95}}}, "i420_step_ms": {{"median": {is}, "p95": {is95}}}, "n": {}}}"#,
        i420.len() * PASSES
    );
}
