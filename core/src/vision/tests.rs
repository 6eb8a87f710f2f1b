//! Tests across the vision stages: the reference clip (histogram and track against cv2's), and the
//! tracker's quality figure on synthetic drift and loss.
// Clippy counts a module as test code by a `cfg(test)` on the module itself (`clippy.toml`).
#![cfg(test)]

use super::y4m::Y4m;
use super::*;

#[path = "../../../tests/support/testdata.rs"]
mod testdata;

const CLIP: &str = "video/vtest_f030-129_640x480.y4m";
const PARAMS: &str = "camshift/vtest_f030_camshift_cv4.params.json";
const TRACK: &str = "camshift/vtest_f030_camshift_cv4.csv";
const START: Rect = Rect::new(512, 199, 55, 111);

#[test]
fn reference_histogram_of_frame_0() {
    let (clip, params) = (testdata::read(CLIP), testdata::read(PARAMS));
    let params: serde_json::Value = serde_json::from_slice(&params).unwrap();
    let want: Vec<f64> = params["hist_values"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    let y4m = Y4m::parse(&clip).unwrap();
    let (mut hsv, mut mask) = (HsvImage::default(), Plane::default());
    to_hsv(&y4m.frames()[0], &mut hsv);
    HsvMask::default().apply(&hsv, &mut mask);
    let histogram = HueHistogram::of_window(&hsv, &mask, START, 16).unwrap();
    let got = histogram.normalized();
    assert_eq!(got.len(), want.len());
    for (bin, (g, w)) in got.iter().zip(&want).enumerate() {
        assert!((f64::from(*g) - w).abs() < 1e-3, "bin {bin}: {g} vs {w}");
    }
    // In fact bit for bit: cv2's float32 values, printed as doubles in the JSON.
    assert!(got.iter().zip(&want).all(|(g, w)| *g == *w as f32), "{got:?}");
}

#[test]
fn tracker_follows_the_reference_track_exactly() {
    let (clip, track) = (testdata::read(CLIP), testdata::read(TRACK));
    let y4m = Y4m::parse(&clip).unwrap();
    let frames = y4m.frames();
    let mut tracker = Tracker::start(&frames[0], START, TrackerConfig::default()).unwrap();
    let track = String::from_utf8(track).unwrap();
    let mut scores = Vec::new();
    for (frame, row) in frames.iter().zip(track.lines().skip(1)) {
        let step = tracker.step(frame).unwrap();
        let rect = step.shift.rect().unwrap();
        let w = step.shift.window();
        let ours = format!(
            "{:.6},{:.6},{:.6},{:.6},{:.6},{},{},{},{},{}",
            rect.center_x,
            rect.center_y,
            rect.width,
            rect.height,
            rect.angle_deg,
            w.x,
            w.y,
            w.width,
            w.height,
            step.mass
        );
        let (_, theirs) = row.split_once(',').unwrap();
        assert_eq!(ours, theirs);
        assert!(!step.lost, "{step:?}");
        scores.push(step.quality.score);
    }
    assert_eq!(scores.len(), 100);
    // The person walks away from the camera (mass halves) but stays as densely coloured: no false alarm.
    let min = scores.iter().copied().fold(f32::INFINITY, f32::min);
    eprintln!(
        "quality on the reference clip: min {min:.3}, last {:.3}",
        scores[99]
    );
    assert!(min > 0.6, "{min}");
}

/// Back-projecting only around the search gives the whole frame's answer on every frame: the clip in
/// order from the reference start and from a window half outside the frame, and the clip in jumps of 37
/// frames (the person is far from where the window was: the search leaves the region and the step falls
/// back to the whole frame).
#[test]
fn searching_around_the_window_equals_the_whole_frame() {
    let clip = testdata::read(CLIP);
    let y4m = Y4m::parse(&clip).unwrap();
    let frames = y4m.frames();
    let ticks = std::cell::Cell::new(0.0);
    let clock = || {
        ticks.set(ticks.get() + 1.0);
        ticks.get()
    };
    let in_order: Vec<usize> = (0..frames.len()).collect();
    let jumping: Vec<usize> = (0..frames.len()).map(|i| i * 37 % frames.len()).collect();
    let (mut steps, mut whole_frame_steps) = (0, 0);
    for (start, order) in [
        (START, &in_order),
        (Rect::new(600, -50, 80, 120), &in_order),
        (START, &jumping),
    ] {
        let mut around = Tracker::start(&frames[order[0]], start, TrackerConfig::default()).unwrap();
        let mut whole = around.clone();
        whole.set_whole_probability(true);
        for &i in order {
            let (step, times) = around.step_timed(&frames[i], clock).unwrap();
            assert_eq!(step, whole.step(&frames[i]).unwrap(), "frame {i} from {start:?}");
            // The clock ticks once per reading: 1 per back-projection, 2 when it fell back.
            steps += 1;
            whole_frame_steps += usize::from(times.backproject_ms > 1.5);
        }
    }
    assert_eq!(steps, 300);
    assert!(
        (1..steps / 2).contains(&whole_frame_steps),
        "{whole_frame_steps} of {steps} steps needed the whole frame"
    );
}

/// A grey scene with a red "person" and, from x = 120, a red "wall" of the same hue.
fn scene(person_x: Option<usize>, wall: bool) -> Vec<u8> {
    let (width, height) = (240, 120);
    let mut rgb = vec![110u8; width * height * 3];
    for y in 0..height {
        for x in 0..width {
            let in_person = person_x.is_some_and(|px| (px..px + 16).contains(&x) && (40..80).contains(&y));
            if in_person || (wall && x >= 120) {
                rgb[(y * width + x) * 3..][..3].copy_from_slice(&[200, 30, 40]);
            }
        }
    }
    rgb
}

fn track_scene(frames: impl Iterator<Item = Vec<u8>>) -> Vec<TrackStep> {
    let first = scene(Some(20), false);
    let frame = PackedFrame::new(240, 120, PixelFormat::Rgb, &first).unwrap();
    let mut tracker = Tracker::start(&frame, Rect::new(16, 36, 24, 48), TrackerConfig::default()).unwrap();
    std::iter::once(first)
        .chain(frames)
        .map(|rgb| {
            tracker
                .step(&PackedFrame::new(240, 120, PixelFormat::Rgb, &rgb).unwrap())
                .unwrap()
        })
        .collect()
}

#[test]
fn quality_reveals_drift_onto_a_background_of_the_same_hue() {
    // The person walks right into the wall's colour; the window swells over the wall.
    let steps = track_scene((1..40).map(|i| scene(Some(20 + 3 * i), true)));
    assert!(
        steps[..3].iter().all(|s| !s.lost && s.quality.score > 0.9),
        "{:?}",
        &steps[..3]
    );
    let last = steps.last().unwrap();
    assert!(last.quality.mass_ratio > 4.0, "{last:?}");
    assert!(last.lost && last.quality.score < 0.25, "{last:?}");
}

#[test]
fn quality_reveals_a_window_collapsed_onto_a_small_patch() {
    // The person leaves, a 3x3 patch of its colour stays: the window shrinks onto it, dense and light,
    // and only the size factor says it is no longer the person.
    let mut patch = scene(None, false);
    for y in 50..53 {
        for x in 24..27 {
            patch[(y * 240 + x) * 3..][..3].copy_from_slice(&[200, 30, 40]);
        }
    }
    let steps = track_scene([patch.clone(), patch.clone(), patch].into_iter());
    let last = steps.last().unwrap();
    let window = last.shift.window();
    assert!(window.area_px() < 24 * 48 / 8, "{last:?}");
    assert!(last.quality.fill > 0.3, "dense: {last:?}");
    assert!(last.quality.area_ratio < 0.1, "{last:?}");
    assert!(last.quality.score < 0.5, "a re-detection is wanted: {last:?}");
}

#[test]
fn quality_reveals_loss() {
    // The person steps out of the scene: nothing of its colour is left.
    let steps = track_scene([scene(Some(22), false), scene(None, false)].into_iter());
    assert!(!steps[1].lost, "{:?}", steps[1]);
    assert!(
        matches!(steps[2].shift, CamShift::Lost { .. }) && steps[2].lost,
        "{:?}",
        steps[2]
    );
    assert_eq!(steps[2].quality.score, 0.0);
}
