//! Per-sample cost of the ultrasonic maths (issue targets: pose solve <= 5 µs native).
//! `cargo bench -p cobotsense-bridge --bench pipeline`; prints median ns per sample over repeated runs.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::let_underscore_must_use,
    reason = "tests, benches and the fuzzer: a panic is a failed run with its message; results they drop are not under test"
)]

use std::hint::black_box;
use std::time::Instant;

use cobotsense_core::serial::parse_line;
use cobotsense_core::sim::{SimConfig, Simulator};
use cobotsense_core::ultrasonic::sonar::{self, ErrorBudget, SonarGeometry};
use cobotsense_core::ultrasonic::tof::calibrate::distances_at_mm;
use cobotsense_core::ultrasonic::tof::pose::pose_from_xyz_rpy;
use cobotsense_core::ultrasonic::tof::{TofGeometry, TofSolver, analytic, solve_distances};

/// Median over 15 runs of the mean time per call over `n` calls.
fn bench(name: &str, n: u32, mut f: impl FnMut(u32)) {
    let mut runs: Vec<f64> = (0..15)
        .map(|_| {
            let start = Instant::now();
            for i in 0..n {
                f(i);
            }
            start.elapsed().as_secs_f64() * 1e9 / f64::from(n)
        })
        .collect();
    runs.sort_by(f64::total_cmp);
    println!("{name:<44} {:>10.0} ns/sample", runs[runs.len() / 2]);
}

fn main() {
    let layout = TofGeometry::default().layout().expect("default geometry");
    let truth = pose_from_xyz_rpy([12.0, -7.0, 420.0], [175.0, 4.0, 10.0]);
    let exact = distances_at_mm(&layout, &truth);
    let noisy: Vec<[f64; 9]> = (0..64)
        .map(|k| std::array::from_fn(|i| exact[i] + 0.5 * (((k * 9 + i) as f64 * 0.618).fract() - 0.5)))
        .collect();
    bench("tof: closed form only", 20_000, |i| {
        black_box(analytic::solve(&layout, black_box(&noisy[i as usize % 64]), f64::INFINITY).ok());
    });
    bench(
        "tof: closed form + damped Newton refinement + checks",
        20_000,
        |i| {
            black_box(solve_distances(&layout, black_box(&noisy[i as usize % 64])));
        },
    );
    let speed_mm_us = 0.3432;
    let times: Vec<[f64; 9]> = noisy.iter().map(|d| d.map(|l| l / speed_mm_us)).collect();
    let mut solver = TofSolver::new(layout.clone(), true);
    bench("tof: full sample (jump correction + solve)", 20_000, |i| {
        black_box(solver.solve(
            black_box(&times[i as usize % 64]),
            Some(20.0),
            f64::from(i) / 60.0,
        ));
    });
    let geometry = SonarGeometry::default();
    let budget = ErrorBudget::default();
    bench("sonar: triangulation + ΔD", 200_000, |i| {
        black_box(sonar::solve_times(
            &geometry,
            &budget,
            black_box(2971.0 + f64::from(i % 7)),
            2975.0,
            Some(21.0),
        ));
    });
    let mut simulator = Simulator::new(SimConfig::default(), geometry, layout.clone());
    let lines: Vec<String> = (0..256).map(|_| simulator.next_line().text).collect();
    let mut pipeline = cobotsense_core::pipeline::Pipeline::new(geometry, budget, layout, true);
    bench("line -> parse -> pipeline -> JSON (sim mix)", 20_000, |i| {
        let line = parse_line(lines[i as usize % 256].as_bytes()).expect("sim lines parse");
        black_box(pipeline.sample(&line, u64::from(i)).to_json());
    });
}
