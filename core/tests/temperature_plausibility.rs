//! Temperatures the serial grammar accepts (-60..100 °C) but no working thermometer means (issue 18
//! §2): outside -40..85 °C, and 85.0 exactly (a DS18B20 read before its first conversion). The
//! sample's temperature is then unknown: `temp_assumed`, the default 20 °C used, for HC-SR04 and
//! TOF samples alike; the line itself still parses.
#![cfg(not(target_arch = "wasm32"))]
#![cfg(test)]

use cobotsense_core::pipeline::Pipeline;
use cobotsense_core::protocol::Message;
use cobotsense_core::serial::{Line, parse_line};
use cobotsense_core::ultrasonic::sonar::{ErrorBudget, SonarGeometry};
use cobotsense_core::ultrasonic::sound::speed_of_sound_m_s;
use cobotsense_core::ultrasonic::tof::TofGeometry;
use cobotsense_core::ultrasonic::tof::calibrate::distances_at_mm;
use cobotsense_core::ultrasonic::tof::pose::pose_from_xyz_rpy;

fn pipeline() -> Pipeline {
    Pipeline::new(
        SonarGeometry::default(),
        ErrorBudget::default(),
        TofGeometry::default().layout().expect("default layout"),
        true,
    )
}

fn sample(text: &str) -> Message {
    let line: Line = parse_line(text.as_bytes()).expect("the grammar accepts the line");
    pipeline().sample(&line, 1_765_000_000_000_000_000)
}

/// `temp_assumed` and D of an `HC` line.
fn sonar(text: &str) -> (bool, Option<f64>, Option<f64>) {
    match sample(text) {
        Message::Hcsr04(sample) => (sample.temp_assumed, sample.temp_c, sample.distance_m),
        other => panic!("{other:?}"),
    }
}

#[test]
fn implausible_temperatures_are_assumed_for_sonar_samples() {
    let (_, _, at_default) = sonar("HC,1,2915,2920");
    let (_, _, at_21) = sonar("HC,1,2915,2920,21.4");
    assert_ne!(at_default, at_21);
    for implausible in ["85.0", "85", "99.5", "-40.5", "-60"] {
        let (assumed, reported, distance) = sonar(&format!("HC,1,2915,2920,{implausible}"));
        assert!(assumed, "{implausible}");
        // What the line said stays on the sample; the maths used the default.
        assert_eq!(reported, implausible.parse().ok());
        assert_eq!(distance, at_default, "{implausible}");
    }
    for plausible in ["-40", "-3.5", "21.4", "84.9"] {
        let (assumed, _, distance) = sonar(&format!("HC,1,2915,2920,{plausible}"));
        assert!(!assumed, "{plausible}");
        assert_ne!(distance, at_default, "{plausible}");
    }
    // Plain-cm lines need no temperature and assume none.
    assert!(matches!(sample("51.2,50.7"), Message::Hcsr04(s) if !s.temp_assumed));
}

#[test]
fn implausible_temperatures_are_assumed_for_tof_samples() {
    let layout = TofGeometry::default().layout().expect("default layout");
    let truth = pose_from_xyz_rpy([20.0, 0.0, 400.0], [180.0, 0.0, 0.0]);
    let speed_mm_us = speed_of_sound_m_s(20.0) / 1000.0;
    let times: Vec<String> = distances_at_mm(&layout, &truth)
        .iter()
        .map(|d| format!("{:.2}", d / speed_mm_us))
        .collect();
    let tof = |temp: &str| match sample(&format!("TOF,7,{}{temp}", times.join(","))) {
        Message::Tof(sample) => *sample,
        other => panic!("{other:?}"),
    };
    let without = tof("");
    assert!(without.temp_assumed && without.valid);
    for implausible in [",85.0", ",-45", ",100"] {
        let sample = tof(implausible);
        assert!(sample.temp_assumed, "{implausible}");
        assert_eq!(
            sample.xyz_mm, without.xyz_mm,
            "{implausible}: the default temperature is used"
        );
    }
    let measured = tof(",30.0");
    assert!(!measured.temp_assumed);
    assert_ne!(measured.xyz_mm, without.xyz_mm);
    // 85 °C taken at its word would have put the board 10.5 % further: 442 mm instead of 400.
    let z_at_85 = 400.0 * speed_of_sound_m_s(85.0) / speed_of_sound_m_s(20.0);
    assert!((z_at_85 - 442.1).abs() < 0.1, "{z_at_85}");
}
