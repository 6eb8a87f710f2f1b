//! The ultrasonic maths per sample on wasm32 (the browser's build), with wasm-bindgen-test's Criterion:
//! `cargo bench -p cobotsense-core --target wasm32-unknown-unknown --bench wasm_pose` (runs in Node's V8).
//! Native figures: `cargo bench -p cobotsense-bridge --bench pipeline`; natively this file is empty.
#![cfg(target_arch = "wasm32")]
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::let_underscore_must_use,
    reason = "tests, benches and the fuzzer: a panic is a failed run with its message; results they drop are not under test"
)]

mod wasm {
    use std::hint::black_box;

    use cobotsense_core::ultrasonic::sonar::{self, ErrorBudget, SonarGeometry};
    use cobotsense_core::ultrasonic::tof::calibrate::distances_at_mm;
    use cobotsense_core::ultrasonic::tof::pose::pose_from_xyz_rpy;
    use cobotsense_core::ultrasonic::tof::{TofGeometry, solve_distances};
    use wasm_bindgen_test::{Criterion, wasm_bindgen_bench};

    #[wasm_bindgen_bench]
    fn pose_solve(c: &mut Criterion) {
        let layout = TofGeometry::default().layout().expect("default geometry");
        let truth = pose_from_xyz_rpy([12.0, -7.0, 420.0], [175.0, 4.0, 10.0]);
        let exact = distances_at_mm(&layout, &truth);
        let noisy: Vec<[f64; 9]> = (0..64)
            .map(|k| std::array::from_fn(|i| exact[i] + 0.5 * (((k * 9 + i) as f64 * 0.618).fract() - 0.5)))
            .collect();
        let mut n = 0;
        c.bench_function("tof: closed form + refinement + checks", |b| {
            b.iter(|| {
                n = (n + 1) % 64;
                black_box(solve_distances(&layout, black_box(&noisy[n])))
            })
        });
    }

    #[wasm_bindgen_bench]
    fn sonar_solve(c: &mut Criterion) {
        let geometry = SonarGeometry::default();
        let budget = ErrorBudget::default();
        c.bench_function("sonar: triangulation + error", |b| {
            b.iter(|| {
                black_box(sonar::solve_times(
                    &geometry,
                    &budget,
                    black_box(2971.0),
                    2975.0,
                    Some(21.0),
                ))
            })
        });
    }
}
