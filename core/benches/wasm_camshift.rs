//! The CAMShift step at 640x480 on wasm32 (the page's build), with wasm-bindgen-test's Criterion:
//! `cargo bench -p cobotsense-core --target wasm32-unknown-unknown --bench wasm_camshift` (runs in Node's
//! V8, the engine of Chromium). The full step (HSV + mask + back-projection + AND + CAMShift) from BGR,
//! RGBA (a canvas) and I420 (a webcam), on the whole frame as cv2's recipe and around the search as the
//! tracker runs; real pixels: the reference clip's crop tiled to 640x480. Natively this file is empty
//! (`cargo bench -p cobotsense-bridge --bench camshift` times the native step beside OpenCV).
#![cfg(target_arch = "wasm32")]
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::let_underscore_must_use,
    reason = "tests, benches and the fuzzer: a panic is a failed run with its message; results they drop are not under test"
)]

#[path = "../tests/common/tiled.rs"]
mod tiled;

mod wasm {
    use std::hint::black_box;

    use cobotsense_core::vision::{
        ColorFrame, I420Frame, PackedFrame, PixelFormat, Rect, Tracker, TrackerConfig,
    };
    use wasm_bindgen_test::{Criterion, wasm_bindgen_bench};

    const CROP: &[u8] = include_bytes!("../tests/fixtures/vtest_f030-034_crop488x184.y4m");
    /// The reference start window, moved into the crop's tiling.
    const START: Rect = Rect::new(512 - 488, 199 - 184, 55, 111);

    fn bench_step(c: &mut Criterion, name: &str, frame: &impl ColorFrame, whole: bool) {
        let mut tracker =
            Tracker::start(frame, START, TrackerConfig::default()).expect("start inside the frame");
        tracker.set_whole_probability(whole);
        c.bench_function(name, |b| {
            b.iter(|| black_box(tracker.step(black_box(frame)).expect("same size")))
        });
    }

    #[wasm_bindgen_bench]
    fn steps(c: &mut Criterion) {
        let i420 = super::tiled::tiled_frame(CROP);
        let i420 = I420Frame::from_bytes(640, 480, &i420).expect("640x480 I420");
        let (mut bgr, mut rgba) = (Vec::new(), Vec::new());
        i420.to_packed(PixelFormat::Bgr, &mut bgr);
        i420.to_packed(PixelFormat::Rgba, &mut rgba);
        let bgr = PackedFrame::new(640, 480, PixelFormat::Bgr, &bgr).expect("640x480 BGR");
        let rgba = PackedFrame::new(640, 480, PixelFormat::Rgba, &rgba).expect("640x480 RGBA");
        bench_step(c, "640x480 full step from BGR, whole frame", &bgr, true);
        bench_step(c, "640x480 full step from RGBA, whole frame", &rgba, true);
        bench_step(c, "640x480 full step from I420, whole frame", &i420, true);
        bench_step(c, "640x480 tracker step from BGR, around the search", &bgr, false);
        bench_step(
            c,
            "640x480 tracker step from I420, around the search",
            &i420,
            false,
        );
    }
}
