//! The HC-SR04 pair's target models (issue 18 §2): a point-like object against a flat plate. Seed
//! 000's accuracy instructions place a flat object in front of the pair; its echoes come back along
//! the perpendiculars, and the point model then reads the distance short.
#![cfg(not(target_arch = "wasm32"))]
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::let_underscore_must_use,
    reason = "tests, benches and the fuzzer: a panic is a failed run with its message; results they drop are not under test"
)]

use cobotsense_core::pipeline::Pipeline;
use cobotsense_core::protocol::Message;
use cobotsense_core::serial::parse_line;
use cobotsense_core::sim::{SimConfig, Simulator, Truth};
use cobotsense_core::ultrasonic::sonar::{ErrorBudget, Mode, SonarGeometry, Target, solve_times};
use cobotsense_core::ultrasonic::sound::speed_of_sound_m_s;
use cobotsense_core::ultrasonic::tof::TofGeometry;
use proptest::prelude::*;

const BASELINE_M: f64 = 0.2;

/// Echo times (µs) from a plane `h_m` from the midpoint, its normal turned `alpha_rad` toward +x.
fn plane_times_us(mode: Mode, h_m: f64, alpha_rad: f64) -> (f64, f64) {
    let v = speed_of_sound_m_s(20.0);
    let d1 = h_m + BASELINE_M / 2.0 * alpha_rad.sin();
    let d2 = h_m - BASELINE_M / 2.0 * alpha_rad.sin();
    match mode {
        Mode::Monostatic => (2.0 * d1 / v * 1e6, 2.0 * d2 / v * 1e6),
        Mode::Bistatic => {
            let path = (BASELINE_M.powi(2) - 4.0 * BASELINE_M * d1 * alpha_rad.sin() + 4.0 * d1 * d1).sqrt();
            (2.0 * d1 / v * 1e6, path / v * 1e6)
        }
    }
}

fn geometry(mode: Mode, target: Target) -> SonarGeometry {
    SonarGeometry {
        mode,
        target,
        ..SonarGeometry::default()
    }
}

fn distance_mm(mode: Mode, target: Target, times_us: (f64, f64)) -> f64 {
    let fix = solve_times(
        &geometry(mode, target),
        &ErrorBudget::default(),
        times_us.0,
        times_us.1,
        Some(20.0),
    );
    assert!(fix.valid(), "{mode:?} {target:?}: {:?}", fix.problem);
    fix.distance_m.unwrap_or(f64::NAN) * 1e3
}

#[test]
fn a_flat_plate_reads_short_with_the_point_model() {
    // A plate perpendicular to the pair's bisector: both monostatic readings are its perpendicular
    // distance Y, and the point model puts the object at D = sqrt(Y² - L²/4).
    for (plate_m, expected_bias_mm) in [(0.3, -17.2), (0.5, -10.1)] {
        let times = plane_times_us(Mode::Monostatic, plate_m, 0.0);
        let as_point = distance_mm(Mode::Monostatic, Target::Point, times) - plate_m * 1e3;
        let as_plane = distance_mm(Mode::Monostatic, Target::Plane, times) - plate_m * 1e3;
        let fix = solve_times(
            &geometry(Mode::Monostatic, Target::Point),
            &ErrorBudget::default(),
            times.0,
            times.1,
            Some(20.0),
        );
        let delta_d_mm = fix.distance_error.map_or(f64::NAN, |e| e.total_m * 1e3);
        println!(
            "plate at {plate_m} m, monostatic: point model {as_point:+.2} mm ({:.1} ΔD, ΔD {delta_d_mm:.2} mm), plane model {as_plane:+.1e} mm",
            as_point.abs() / delta_d_mm
        );
        assert!((as_point - expected_bias_mm).abs() < 0.05, "{as_point}");
        assert!(as_plane.abs() < 1e-6, "{as_plane}");
        // Bistatic, the point model happens to land close (the ellipse meets the circle near the
        // plate): +0.44 mm at 0.3 m, +0.10 mm at 0.5 m; the plane model is exact.
        let times = plane_times_us(Mode::Bistatic, plate_m, 0.0);
        let as_point = distance_mm(Mode::Bistatic, Target::Point, times) - plate_m * 1e3;
        let as_plane = distance_mm(Mode::Bistatic, Target::Plane, times) - plate_m * 1e3;
        println!(
            "plate at {plate_m} m, bistatic: point model {as_point:+.2} mm, plane model {as_plane:+.1e} mm"
        );
        assert!(as_point > 0.0 && as_point < 0.5, "{as_point}");
        assert!(as_plane.abs() < 1e-6, "{as_plane}");
    }
}

#[test]
fn target_names_are_point_and_plane() {
    for (target, name) in [(Target::Point, "point"), (Target::Plane, "plane")] {
        assert_eq!(target.name(), name);
        assert_eq!(name.parse::<Target>(), Ok(target));
        assert_eq!(serde_json::to_string(&target).ok(), Some(format!("\"{name}\"")));
        assert_eq!(
            serde_json::from_str::<Target>(&format!("\"{name}\"")).ok(),
            Some(target)
        );
    }
    assert!("Plane".parse::<Target>().is_err() && "wall".parse::<Target>().is_err());
    assert_eq!(SonarGeometry::default().target, Target::Point);
    // A geometry without the field keeps the point model.
    let geometry: SonarGeometry = serde_json::from_str(r#"{"mode":"bistatic"}"#).expect("parses");
    assert_eq!((geometry.mode, geometry.target), (Mode::Bistatic, Target::Point));
}

proptest! {
    #![proptest_config(ProptestConfig { failure_persistence: None, ..ProptestConfig::default() })]

    /// Any plane the pair can hear (its normal within the beams) is recovered exactly, in both
    /// wirings: distance, and the nearest point h·(sin α, cos α).
    #[test]
    fn planes_round_trip(h_m in 0.05f64..3.5, alpha_deg in -7.0f64..7.0, bistatic: bool) {
        let mode = if bistatic { Mode::Bistatic } else { Mode::Monostatic };
        let alpha = alpha_deg.to_radians();
        let (t1, t2) = plane_times_us(mode, h_m, alpha);
        let fix = solve_times(&geometry(mode, Target::Plane), &ErrorBudget::default(), t1, t2, Some(20.0));
        prop_assume!(fix.d1_m.is_some_and(|d| d <= 4.0) && fix.d2_m.is_some_and(|d| d <= 4.0));
        prop_assert!(fix.valid(), "{:?}", fix.problem);
        prop_assert!((fix.distance_m.unwrap() - h_m).abs() < 1e-9);
        prop_assert!((fix.x_m.unwrap() - h_m * alpha.sin()).abs() < 1e-9);
        prop_assert!((fix.y_m.unwrap() - h_m * alpha.cos()).abs() < 1e-9);
    }
}

#[test]
fn a_plane_turned_past_the_beams_is_flagged_out_of_beam() {
    // Axes tilted 7.5° toward the midline, beams ±15°: both sensors hear a plane along its
    // perpendicular only while it is turned less than 7.5° from the bisector; at 10° sensor 2 does
    // not (17.5° off its axis).
    let times = plane_times_us(Mode::Monostatic, 0.5, 10f64.to_radians());
    let fix = solve_times(
        &geometry(Mode::Monostatic, Target::Plane),
        &ErrorBudget::default(),
        times.0,
        times.1,
        Some(20.0),
    );
    assert!(fix.valid() && !fix.in_beam);
}

/// The simulator's plate (the geometry's target) through the parser and the pipeline: the sweep of
/// seed 000 exp. 1 read by each model.
fn swept_plate_errors_mm(model: Target) -> Vec<(f64, f64)> {
    let config = SimConfig {
        sonar_scenario: cobotsense_core::sim::Scenario::Sweep,
        ..SimConfig::default()
    };
    let plate = geometry(Mode::Monostatic, Target::Plane);
    let layout = TofGeometry::default().layout().expect("default layout");
    let mut simulator = Simulator::new(config, plate, layout.clone());
    let mut pipeline = Pipeline::new(
        geometry(Mode::Monostatic, model),
        ErrorBudget::default(),
        layout,
        true,
    );
    let mut errors = Vec::new();
    for _ in 0..8000 {
        let line = simulator.next_line();
        let Truth::Sonar(truth) = line.truth else {
            continue;
        };
        let parsed = parse_line(line.text.as_bytes()).expect("simulator lines parse");
        if let Message::Hcsr04(sample) = pipeline.sample(&parsed, line.at_ns)
            && let (true, Some(distance_m)) = (sample.valid, sample.distance_m)
        {
            errors.push((truth.distance_m, (distance_m - truth.distance_m) * 1e3));
        }
    }
    errors
}

#[test]
fn the_simulated_plate_is_read_right_by_the_plane_model_only() {
    let mean_at = |errors: &[(f64, f64)], at_m: f64| {
        let here: Vec<f64> = errors
            .iter()
            .filter(|(d, _)| (d - at_m).abs() < 1e-9)
            .map(|(_, e)| *e)
            .collect();
        here.iter().sum::<f64>() / here.len().max(1) as f64
    };
    let (plane, point) = (
        swept_plate_errors_mm(Target::Plane),
        swept_plate_errors_mm(Target::Point),
    );
    assert!(plane.len() > 1000, "{}", plane.len());
    for at_m in [0.3, 0.5, 1.0] {
        let (by_plane, by_point) = (mean_at(&plane, at_m), mean_at(&point, at_m));
        println!(
            "simulated plate at {at_m} m: mean error {by_plane:+.2} mm (plane model), {by_point:+.2} mm (point model)"
        );
        assert!(by_plane.abs() < 1.5, "{at_m} m: {by_plane}");
        let expected = ((at_m * at_m - BASELINE_M * BASELINE_M / 4.0).sqrt() - at_m) * 1e3;
        assert!(
            (by_point - expected).abs() < 1.5,
            "{at_m} m: {by_point} vs {expected}"
        );
    }
}
