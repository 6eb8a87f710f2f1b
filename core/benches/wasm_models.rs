//! The three image models on wasm32 + SIMD128 (the worker's build), each with our 1x1 convolution op
//! (`models::pointwise`) and GEMM kernel (`models::wasm_gemm`), with our kernel alone and with tract's
//! own, side by side in one V8, with wasm-bindgen-test's Criterion:
//! `cargo bench -p cobotsense-core --target wasm32-unknown-unknown --bench wasm_models` (runs in Node).
//! The browser figures against onnxruntime-web are `scripts/bench_models_browser.sh`'s; natively this
//! file is empty.
#![cfg(all(target_arch = "wasm32", target_feature = "simd128", feature = "models"))]
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::let_underscore_must_use,
    reason = "tests, benches and the fuzzer: a panic is a failed run with its message; results they drop are not under test"
)]

#[path = "../tests/common/public_models.rs"]
mod public_models;

mod wasm {
    use std::hint::black_box;
    use std::time::Duration;

    use super::public_models::{Kernels, Models};
    use wasm_bindgen_test::{Criterion, wasm_bindgen_bench};

    /// Each model loaded three times, then timed with our 1x1 op and our kernel (the worker's), with our
    /// kernel in tract's products, and with tract's own, in turn, on a fixed input of its shape.
    #[wasm_bindgen_bench]
    fn models(c: &mut Criterion) {
        *c = std::mem::take(c)
            .sample_size(10)
            .warm_up_time(Duration::from_secs(1))
            .measurement_time(Duration::from_secs(8));
        let runs = [
            (Kernels::OURS, "our 1x1 op + 4x8 kernel"),
            (Kernels::GEMM, "our 4x8 kernel"),
            (Kernels::TRACTS, "tract's kernel"),
        ];
        for (kernels, kernel) in runs {
            let models = Models::load(kernels);
            for (name, network, shape) in models.networks() {
                let input: Vec<f32> = (0..shape.iter().product::<usize>())
                    .map(|i| ((i * 7919) % 255) as f32 / 127.5 - 1.0)
                    .collect();
                c.bench_function(&format!("{name}, {kernel}"), |b| {
                    b.iter(|| black_box(network.run(black_box(&input))))
                });
            }
        }
    }
}
