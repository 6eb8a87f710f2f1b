#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::let_underscore_must_use,
    reason = "tests, benches and the fuzzer: a panic is a failed run with its message; results they drop are not under test"
)]
use super::*;
use crate::pipeline::Pipeline;
use crate::protocol::Message;
use crate::serial::parse_line;
use crate::ultrasonic::sonar::ErrorBudget;
use crate::ultrasonic::tof::TofGeometry;

fn simulator(config: SimConfig) -> Simulator {
    Simulator::new(
        config,
        SonarGeometry::default(),
        TofGeometry::default().layout().unwrap(),
    )
}

fn pipeline() -> Pipeline {
    Pipeline::new(
        SonarGeometry::default(),
        ErrorBudget::default(),
        TofGeometry::default().layout().unwrap(),
        true,
    )
}

/// Runs `n` lines through the parser and pipeline, as the bridge does.
fn run(config: SimConfig, n: usize) -> Vec<(Truth, Message)> {
    let mut sim = simulator(config);
    let mut pipeline = pipeline();
    (0..n)
        .map(|_| {
            let line = sim.next_line();
            let parsed = parse_line(line.text.as_bytes()).expect("simulator lines parse");
            (line.truth, pipeline.sample(&parsed, line.at_ns))
        })
        .collect()
}

#[test]
fn lines_come_in_time_order_at_the_board_rates() {
    let mut sim = simulator(SimConfig::default());
    let lines: Vec<SimLine> = (0..200).map(|_| sim.next_line()).collect();
    assert!(lines.windows(2).all(|w| w[0].at_ns <= w[1].at_ns));
    let sonar = lines.iter().filter(|l| l.text.starts_with("HC,")).count();
    let tof = lines.iter().filter(|l| l.text.starts_with("TOF,")).count();
    // 60 Hz vs one ping per 60 ms: 3.6 TOF lines per sonar line.
    assert!(
        (3.3..3.9).contains(&(tof as f64 / sonar as f64)),
        "{tof} / {sonar}"
    );
}

#[test]
fn same_seed_same_lines() {
    let a: Vec<String> = {
        let mut s = simulator(SimConfig::default());
        (0..50).map(|_| s.next_line().text).collect()
    };
    let b: Vec<String> = {
        let mut s = simulator(SimConfig::default());
        (0..50).map(|_| s.next_line().text).collect()
    };
    assert_eq!(a, b);
}

#[test]
fn static_sonar_measures_half_a_metre_within_its_error() {
    let samples = run(SimConfig::default(), 2000);
    let distances: Vec<f64> = samples
        .iter()
        .filter_map(|(_, m)| match m {
            Message::Hcsr04(s) if s.valid => s.distance_m,
            _ => None,
        })
        .collect();
    assert!(distances.len() > 350, "{}", distances.len());
    let mean = distances.iter().sum::<f64>() / distances.len() as f64;
    let std = (distances.iter().map(|d| (d - mean).powi(2)).sum::<f64>() / distances.len() as f64).sqrt();
    assert!((mean - 0.5).abs() < 0.002, "mean {mean}");
    // ΔD at 0.5 m is ~2.2 mm (3 mm per sensor); the simulated scatter must agree.
    assert!((0.0015..0.0030).contains(&std), "std {std}");
}

#[test]
fn tof_triangle_is_tracked_through_noise_and_jumps() {
    let config = SimConfig {
        tof_jump: 0.01,
        ..SimConfig::default()
    };
    let samples = run(config, 3000);
    let mut checked = 0;
    for (n, (truth, message)) in samples
        .iter()
        .filter(|(truth, _)| matches!(truth, Truth::Tof(_)))
        .enumerate()
    {
        // The jump history needs its first samples (133 ms) before it corrects every jump.
        if n < crate::ultrasonic::tof::history::HISTORY {
            continue;
        }
        if let (Truth::Tof(truth), Message::Tof(sample)) = (truth, message) {
            assert!(sample.valid, "TOF sample {n}: {:?}", sample.problem);
            let z = sample.xyz_mm.unwrap()[2];
            // z is well conditioned (σ ≈ 0.4 mm); x and y are not (a 48 mm board at 400 mm).
            assert!((z - truth.xyz_mm[2]).abs() < 3.0, "z {z} vs {}", truth.xyz_mm[2]);
            checked += 1;
        }
    }
    assert!(checked > 2000);
}

#[test]
fn sweep_steps_through_ten_distances() {
    let config = SimConfig {
        sonar_scenario: Scenario::Sweep,
        ..SimConfig::default()
    };
    let mut sim = simulator(config);
    let truths: Vec<f64> = (0..2000)
        .filter_map(|_| match sim.next_line().truth {
            Truth::Sonar(t) => Some(t.distance_m),
            Truth::Tof(_) => None,
        })
        .take(100)
        .collect();
    assert_eq!(truths[0], 0.1);
    assert_eq!(truths[9], 0.1);
    assert_eq!(truths[10], 0.2);
    assert!((truths[99] - 1.0).abs() < 1e-12);
}
