//! Depth -> coloured point cloud at 640x480 on wasm32 (the page's build), with wasm-bindgen-test's
//! Criterion: `cargo bench -p cobotsense-core --target wasm32-unknown-unknown --bench wasm_cloud` (runs in
//! Node's V8, the engine of Chromium). The same inputs as the native `cargo bench -p cobotsense-bridge
//! --bench cloud`: MRPT's bookshelf frame (273 225 valid pixels, its colour image) and seed 004's
//! pseudo-depth of that colour frame; natively this file is empty.
#![cfg(target_arch = "wasm32")]
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::let_underscore_must_use,
    reason = "tests, benches and the fuzzer: a panic is a failed run with its message; results they drop are not under test"
)]

mod wasm {
    use std::hint::black_box;

    use cobotsense_core::cloud::{ColorFrameDyn, DepthPng, Intrinsics, PointCloud, from_depth, pseudo_depth};
    use cobotsense_core::vision::{PackedFrame, PixelFormat};
    use wasm_bindgen_test::{Criterion, wasm_bindgen_bench};

    const DEPTH_PNG: &[u8] = include_bytes!("../../tests/data/rgbd/mrpt_openni2_bookshelf/depth_mm.png");
    const COLOR_PNG: &[u8] = include_bytes!("../../tests/data/rgbd/mrpt_openni2_bookshelf/color.png");
    const INTRINSICS: &str = include_str!("../../tests/data/rgbd/mrpt_openni2_bookshelf/intrinsics.json");

    #[wasm_bindgen_bench]
    fn clouds(c: &mut Criterion) {
        let depth = DepthPng::decode(DEPTH_PNG).expect("the bookshelf depth");
        let color = image::load_from_memory(COLOR_PNG)
            .expect("the bookshelf colour")
            .to_rgb8();
        let frame = PackedFrame::new(640, 480, PixelFormat::Rgb, color.as_raw()).expect("640x480 RGB");
        let intrinsics = Intrinsics::from_json(INTRINSICS).expect("intrinsics");
        let mut cloud = PointCloud::default();
        c.bench_function("640x480 depth -> coloured points (bookshelf)", |b| {
            b.iter(|| {
                from_depth(
                    black_box(&depth.image()),
                    &intrinsics,
                    Some(&frame as &dyn ColorFrameDyn),
                    1,
                    &mut cloud,
                )
                .expect("cloud");
                black_box(cloud.len())
            })
        });
        c.bench_function("640x480 frame -> seed 004 pseudo-depth", |b| {
            b.iter(|| {
                pseudo_depth(black_box(&frame), 1, &mut cloud).expect("cloud");
                black_box(cloud.len())
            })
        });
        c.bench_function(
            "640x480 frame -> pseudo-depth, every 4th pixel (the page's default)",
            |b| {
                b.iter(|| {
                    pseudo_depth(black_box(&frame), 4, &mut cloud).expect("cloud");
                    black_box(cloud.len())
                })
            },
        );
    }
}
