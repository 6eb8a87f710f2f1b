//! The tracker compiled to wasm32 and run in headless Chromium: it follows a synthetic moving blob, it
//! reproduces cv2's reference track on real frames (a crop of the reference clip small enough to embed),
//! and the 640x480 step is timed there.
//! `wasm-pack test --release --headless --chrome --chromedriver /usr/bin/chromedriver --mode no-install
//! core --test vision_browser`
#![cfg(target_arch = "wasm32")]
#![cfg(test)]

use std::hint::black_box;

use cobotsense_core::vision::y4m::Y4m;
use cobotsense_core::vision::{
    ColorFrame, I420Frame, PackedFrame, PixelFormat, Rect, Tracker, TrackerConfig, rgb_from_yuv,
};
use wasm_bindgen_test::*;

wasm_bindgen_test_configure!(run_in_browser);

/// Frames 0..=4 of `vtest_f030-129_640x480.y4m`, columns 488..640 and rows 184..336: every window the
/// reference track looks at in those frames (padding included) lies inside, so the track is the same.
/// `bridge/tests/track.rs` checks the crop against the clip and the track against cv2's.
const CROP: &[u8] = include_bytes!("fixtures/vtest_f030-034_crop488x184.y4m");

#[path = "common/tiled.rs"]
mod tiled;
use tiled::tiled_frame;
const CROP_ORIGIN: (i32, i32) = (488, 184);

/// cv2's reference track for frames 0..=4, rows of `vtest_f030_camshift_cv4.csv` (full-frame pixels):
/// frame, cx, cy, w, h, angle, window x, y, w, h, back-projection sum in the window.
const REFERENCE: [&str; 5] = [
    "0,544.500000,250.500000,45.652225,83.706665,161.735779,522,210,45,81,164639",
    "1,534.500000,245.000000,28.705185,71.680588,177.034729,519,208,31,74,150270",
    "2,531.000000,245.500000,30.205809,77.507217,174.365173,515,206,32,79,158414",
    "3,528.500000,244.500000,30.710142,79.127899,175.751770,512,204,33,81,160076",
    "4,526.500000,242.000000,35.330177,78.624634,171.284592,508,202,37,80,165043",
];

#[wasm_bindgen_test]
fn reproduces_the_cv2_reference_track_on_real_frames() {
    let clip = Y4m::parse(CROP).unwrap();
    let frames = clip.frames();
    let (ox, oy) = CROP_ORIGIN;
    let start = Rect::new(512 - ox, 199 - oy, 55, 111);
    let mut tracker = Tracker::start(&frames[0], start, TrackerConfig::default()).unwrap();
    for (i, (frame, want)) in frames.iter().zip(REFERENCE).enumerate() {
        let step = tracker.step(frame).unwrap();
        let r = step.shift.rect().unwrap();
        let w = step.shift.window();
        // Back in full-frame pixels, printed as the reference CSV is.
        let (cx, cy) = (r.center_x + ox as f32, r.center_y + oy as f32);
        let got = format!(
            "{i},{cx:.6},{cy:.6},{:.6},{:.6},{:.6},{},{},{},{},{}",
            r.width,
            r.height,
            r.angle_deg,
            w.x + ox,
            w.y + oy,
            w.width,
            w.height,
            step.mass
        );
        assert_eq!(got, want, "frame {i}");
    }
}

/// A 160x120 I420 clip: a saturated orange ellipse (12 x 20 px semi-axes) moving over a grey,
/// slightly textured background, 4 px right and 1 px down per frame.
fn blob_clip(frames: usize) -> (Vec<Vec<u8>>, Vec<(f64, f64)>) {
    let (width, height) = (160usize, 120usize);
    let centres: Vec<(f64, f64)> = (0..frames)
        .map(|t| (40.0 + 4.0 * t as f64, 50.0 + t as f64))
        .collect();
    let clip = centres
        .iter()
        .map(|&(cx, cy)| {
            let inside = |x: f64, y: f64| ((x - cx) / 12.0).powi(2) + ((y - cy) / 20.0).powi(2) <= 1.0;
            let mut bytes = vec![0u8; width * height * 3 / 2];
            let (luma, chroma) = bytes.split_at_mut(width * height);
            let (u, v) = chroma.split_at_mut(width * height / 4);
            for (i, l) in luma.iter_mut().enumerate() {
                let (x, y) = ((i % width) as f64, (i / width) as f64);
                *l = if inside(x, y) {
                    140
                } else {
                    110 + ((i * 7919) % 23) as u8
                };
            }
            for i in 0..width * height / 4 {
                let (x, y) = (
                    (2 * (i % (width / 2))) as f64 + 0.5,
                    (2 * (i / (width / 2))) as f64 + 0.5,
                );
                (u[i], v[i]) = if inside(x, y) { (90, 180) } else { (128, 128) };
            }
            bytes
        })
        .collect();
    (clip, centres)
}

#[wasm_bindgen_test]
fn follows_a_moving_blob() {
    assert_eq!(rgb_from_yuv(140, 90, 180), [227, 117, 68], "the blob is orange");
    let (clip, centres) = blob_clip(20);
    let frames: Vec<I420Frame> = clip
        .iter()
        .map(|b| I420Frame::from_bytes(160, 120, b).unwrap())
        .collect();
    let mut tracker =
        Tracker::start(&frames[0], Rect::new(26, 28, 28, 44), TrackerConfig::default()).unwrap();
    for (i, (frame, (cx, cy))) in frames.iter().zip(centres).enumerate() {
        let step = tracker.step(frame).unwrap();
        let rect = step.shift.rect().unwrap();
        let error_px = (f64::from(rect.center_x) - cx).hypot(f64::from(rect.center_y) - cy);
        assert!(error_px <= 1.5, "frame {i}: {rect:?} vs ({cx}, {cy})");
        assert!(
            (rect.height - 40.0).abs() < 4.0 && (rect.width - 24.0).abs() < 4.0,
            "frame {i}: {rect:?}"
        );
        assert!(!step.lost && step.quality.score > 0.8, "frame {i}: {step:?}");
    }
}

/// Median milliseconds of `runs` calls, after as many unmeasured ones (V8 first runs wasm in its
/// baseline compiler and tiers up to the optimising one while it runs).
fn median_ms<T>(runs: usize, mut f: impl FnMut() -> T) -> f64 {
    for _ in 0..runs {
        black_box(f());
    }
    let mut times: Vec<f64> = (0..runs)
        .map(|_| {
            let started = Instant::now();
            black_box(f());
            started.elapsed().as_secs_f64() * 1e3
        })
        .collect();
    times.sort_by(f64::total_cmp);
    times[runs / 2]
}

/// Times the 640x480 step in the browser for BENCHMARKS.md (printed with `-- --nocapture`; timings are
/// never asserted) from I420, BGR and RGBA (a canvas), on the real crop tiled to full size so the work
/// per pixel is the real one, back-projecting the whole frame (as cv2's recipe) and only around the
/// search (the tracker's default); and checks all give the same track.
#[wasm_bindgen_test]
fn times_the_640x480_step_from_each_format() {
    let i420 = tiled_frame(CROP);
    let i420 = I420Frame::from_bytes(640, 480, &i420).unwrap();
    let (mut bgr, mut rgba) = (Vec::new(), Vec::new());
    i420.to_packed(PixelFormat::Bgr, &mut bgr);
    i420.to_packed(PixelFormat::Rgba, &mut rgba);
    let bgr = PackedFrame::new(640, 480, PixelFormat::Bgr, &bgr).unwrap();
    let rgba = PackedFrame::new(640, 480, PixelFormat::Rgba, &rgba).unwrap();
    let start = Rect::new(512 - 488, 199 - 184, 55, 111);
    let around = Tracker::start(&i420, start, TrackerConfig::default()).unwrap();
    let mut whole = around.clone();
    whole.set_whole_probability(true);
    let mut shifts = Vec::new();
    for (name, tracker) in [("whole frame", whole), ("around the search", around)] {
        let (mut from_i420, mut from_bgr, mut from_rgba) = (tracker.clone(), tracker.clone(), tracker);
        let i420_ms = median_ms(101, || from_i420.step(&i420).unwrap());
        let bgr_ms = median_ms(101, || from_bgr.step(&bgr).unwrap());
        let rgba_ms = median_ms(101, || from_rgba.step(&rgba).unwrap());
        console_log!(
            "wasm32 640x480 tracker step ({name}), median of 101: from BGR {bgr_ms:.3} ms, RGBA {rgba_ms:.3} ms, I420 {i420_ms:.3} ms"
        );
        shifts.extend(
            [from_i420.step(&i420), from_bgr.step(&bgr), from_rgba.step(&rgba)].map(|s| s.unwrap().shift),
        );
    }
    assert!(shifts.windows(2).all(|w| w[0] == w[1]), "{shifts:?}");
}
