//! Depth -> coloured point cloud at 640x480 (issue 8 target: <= 1 ms native): the real bookshelf frame
//! (273 k valid pixels of 307 k, colour from its colour image) and seed 004's pseudo-depth of a 640x480
//! frame (every pixel a point). `cargo bench -p cobotsense-bridge --bench cloud`: medians and p95 of 200 runs.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::let_underscore_must_use,
    reason = "tests, benches and the fuzzer: a panic is a failed run with its message; results they drop are not under test"
)]

use std::hint::black_box;

use cobotsense_core::cloud::{ColorFrameDyn, DepthImage, Intrinsics, PointCloud, from_depth, pseudo_depth};
use cobotsense_core::vision::{PackedFrame, PixelFormat};

#[path = "../../tests/support/testdata.rs"]
mod testdata;
#[path = "common/timing.rs"]
mod timing;

fn timed(run: impl FnMut()) -> (f64, f64) {
    timing::median_p95_ms(200, 0, run)
}

fn main() {
    let dir = testdata::path("rgbd/mrpt_openni2_bookshelf");
    let intrinsics =
        Intrinsics::from_json(&std::fs::read_to_string(dir.join("intrinsics.json")).unwrap()).unwrap();
    let depth = image::open(dir.join("depth_mm.png")).unwrap().to_luma16();
    let color = image::open(dir.join("color.png")).unwrap().to_rgb8();
    let frame = PackedFrame::new(640, 480, PixelFormat::Rgb, color.as_raw()).unwrap();
    let image = DepthImage {
        width: 640,
        height: 480,
        values: depth.as_raw(),
    };
    let mut cloud = PointCloud::default();
    let (median, p95) = timed(|| {
        from_depth(
            black_box(&image),
            &intrinsics,
            Some(&frame as &dyn ColorFrameDyn),
            1,
            &mut cloud,
        )
        .unwrap();
        black_box(&cloud);
    });
    println!(
        "depth 640x480 -> {} coloured points: {median:.3} ms (p95 {p95:.3})",
        cloud.len()
    );
    let (median, p95) = timed(|| {
        pseudo_depth(black_box(&frame), 1, &mut cloud).unwrap();
        black_box(&cloud);
    });
    println!(
        "seed 004 pseudo-depth 640x480 -> {} points: {median:.3} ms (p95 {p95:.3})",
        cloud.len()
    );
}
