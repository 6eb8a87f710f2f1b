//! Zone logic on tables of inputs -> expected state.

use super::*;

fn sonar(distance_m: f64, at_s: f64) -> RangeInput {
    RangeInput {
        kind: InputKind::Sonar,
        distance_m,
        uncertainty_m: 0.005,
        at_s,
        clear: false,
    }
}

fn camera(distance_m: f64, at_s: f64) -> RangeInput {
    RangeInput {
        kind: InputKind::Camera,
        distance_m,
        uncertainty_m: 0.2 * distance_m,
        at_s,
        clear: false,
    }
}

fn fixed(protective_m: f64, warning_m: f64) -> SafetyConfig {
    SafetyConfig {
        model: ZoneModel::Fixed {
            protective_m,
            warning_m,
        },
        hysteresis_m: 0.0,
        ..SafetyConfig::default()
    }
}

#[test]
fn fixed_zones_from_a_table_of_single_readings() {
    // (inputs at now = 10 s, expected zone, deciding input)
    let table: Vec<(Vec<RangeInput>, Zone, Option<InputKind>)> = vec![
        (vec![sonar(2.0, 10.0)], Zone::Safe, Some(InputKind::Sonar)),
        (vec![sonar(0.9, 10.0)], Zone::Warning, Some(InputKind::Sonar)),
        // 0.5 + ΔD: the uncertainty counts against the person.
        (
            vec![sonar(0.503, 10.0)],
            Zone::ProtectiveStop,
            Some(InputKind::Sonar),
        ),
        (
            vec![sonar(0.3, 10.0)],
            Zone::ProtectiveStop,
            Some(InputKind::Sonar),
        ),
        // The camera is uncertain: 1.1 m ± 22 cm may be inside 1.0 m.
        (vec![camera(1.1, 10.0)], Zone::Warning, Some(InputKind::Camera)),
        (vec![camera(1.5, 10.0)], Zone::Safe, Some(InputKind::Camera)),
        // The stricter input decides.
        (
            vec![sonar(2.0, 10.0), camera(0.4, 10.0)],
            Zone::ProtectiveStop,
            Some(InputKind::Camera),
        ),
        (
            vec![sonar(0.8, 10.0), camera(3.0, 10.0)],
            Zone::Warning,
            Some(InputKind::Sonar),
        ),
        // A stale reading is ignored; nothing fresh fails safe.
        (
            vec![sonar(0.3, 8.0), camera(3.0, 10.0)],
            Zone::Safe,
            Some(InputKind::Camera),
        ),
        (vec![sonar(3.0, 8.0)], Zone::ProtectiveStop, None),
        (vec![], Zone::ProtectiveStop, None),
        (vec![sonar(f64::NAN, 10.0)], Zone::ProtectiveStop, None),
    ];
    for (inputs, zone, input) in table {
        let mut monitor = ZoneMonitor::new(fixed(0.5, 1.0));
        let decision = monitor.update(10.0, &inputs);
        assert_eq!(
            (decision.zone, decision.input),
            (zone, input),
            "{inputs:?}: {}",
            decision.reason
        );
    }
}

#[test]
fn a_sonar_without_echo_is_a_clear_reading() {
    let mut monitor = ZoneMonitor::new(fixed(0.5, 1.0));
    let clear = RangeInput {
        clear: true,
        uncertainty_m: 0.0,
        ..sonar(4.0, 10.0)
    };
    let decision = monitor.update(10.0, &[clear]);
    assert_eq!(decision.zone, Zone::Safe);
    assert!(decision.reason.contains("no echo"), "{}", decision.reason);
}

#[test]
fn ssm_protective_distance_has_the_standard_terms() {
    let config = SafetyConfig::default();
    // v_h 1.6 m/s assumed, T_r 0.1 s, T_s 0.3 s, v_r 0.25 m/s, C 0.1 m, Z_d 0.02 m, Z_r 0.01 m.
    let s = protective_separation(&config, None, 0.02);
    assert!((s.person_m - 0.64).abs() < 1e-12);
    assert!((s.robot_reaction_m - 0.025).abs() < 1e-12);
    assert!((s.robot_stopping_m - 0.0375).abs() < 1e-12);
    assert!((s.total_m - (0.64 + 0.025 + 0.0375 + 0.1 + 0.02 + 0.01)).abs() < 1e-12);
    // A measured speed replaces the assumption; moving away counts as standing still.
    assert!((protective_separation(&config, Some(0.5), 0.0).person_m - 0.2).abs() < 1e-12);
    assert_eq!(protective_separation(&config, Some(-1.0), 0.0).person_m, 0.0);
    let floored = SafetyConfig {
        person_speed_floor_m_s: 1.6,
        ..config
    };
    assert!((protective_separation(&floored, Some(0.5), 0.0).person_m - 0.64).abs() < 1e-12);
}

/// A person walking toward the sonar at `speed` from `start_m`, 15 readings per second.
fn approach(monitor: &mut ZoneMonitor, start_m: f64, speed: f64, until_s: f64) -> Vec<Decision> {
    let mut out = Vec::new();
    let mut t = 0.0;
    while t <= until_s {
        out.push(monitor.update(t, &[sonar(start_m - speed * t, t)]));
        t += 1.0 / 15.0;
    }
    out
}

#[test]
fn ssm_zones_follow_the_measured_approach_speed() {
    // Fast approach: the protective distance grows with the speed (1.0 m/s -> 0.4 m of person travel).
    let mut monitor = ZoneMonitor::new(SafetyConfig::default());
    let decisions = approach(&mut monitor, 2.5, 1.0, 2.2);
    let first_stop = decisions
        .iter()
        .find(|d| d.zone == Zone::ProtectiveStop)
        .expect("stops");
    let s = first_stop.separation.expect("ssm terms");
    assert!((s.person_speed_m_s - 1.0).abs() < 0.05, "{}", s.person_speed_m_s);
    let expected = 0.4 + 0.025 + 0.0375 + 0.1 + 0.005 + 0.01;
    assert!((first_stop.protective_m.unwrap() - expected).abs() < 0.03);
    assert!(first_stop.distance_m.unwrap() <= first_stop.protective_m.unwrap());
    // The sequence went safe -> warning -> protective stop, and the log says so.
    let zones: Vec<(Zone, Zone)> = monitor.log().map(|c| (c.from, c.to)).collect();
    assert_eq!(
        zones,
        vec![(Zone::Safe, Zone::Warning), (Zone::Warning, Zone::ProtectiveStop)]
    );
    // Slow approach, same place: a smaller protective distance.
    let mut slow = ZoneMonitor::new(SafetyConfig::default());
    let decisions = approach(&mut slow, 0.6, 0.1, 1.0);
    let last = decisions.last().unwrap();
    assert!(last.protective_m.unwrap() < expected - 0.3, "{:?}", last);
}

#[test]
fn hysteresis_keeps_the_stricter_zone_near_the_boundary() {
    let config = SafetyConfig {
        hysteresis_m: 0.05,
        ..fixed(0.5, 1.0)
    };
    let mut monitor = ZoneMonitor::new(config);
    // (time, distance, expected): protective boundary at 0.505 with ΔD.
    let table = [
        (0.0, 0.80, Zone::Warning),
        (0.1, 0.50, Zone::ProtectiveStop),
        (0.2, 0.52, Zone::ProtectiveStop),
        (0.3, 0.55, Zone::ProtectiveStop),
        (0.4, 0.56, Zone::Warning),
        (0.5, 1.04, Zone::Warning),
        (0.6, 1.06, Zone::Safe),
        (0.7, 1.00, Zone::Warning),
    ];
    for (t, d, zone) in table {
        let decision = monitor.update(t, &[sonar(d, t)]);
        assert_eq!(decision.zone, zone, "{t} s at {d} m: {}", decision.reason);
    }
    assert_eq!(monitor.log().count(), 4);
}

#[test]
fn the_reason_names_the_input_and_the_margin() {
    let mut monitor = ZoneMonitor::new(fixed(0.5, 1.0));
    let decision = monitor.update(1.0, &[sonar(0.8, 1.0), camera(2.0, 1.0)]);
    assert_eq!(decision.zone, Zone::Warning);
    assert!(
        decision.reason.starts_with("sonar distance 0.800"),
        "{}",
        decision.reason
    );
    assert!(
        decision.reason.contains("0.295 m beyond the protective 0.505 m"),
        "{}",
        decision.reason
    );
    assert!((decision.margin_m.unwrap() - 0.295).abs() < 1e-9);
}

#[test]
fn camera_distance_by_the_pinhole_model() {
    let f = focal_px_from_hfov(640.0, 60.0);
    assert!((f - 554.256).abs() < 1e-3);
    // 1.7 m person 340 px tall on a 554 px focal length: 2.77 m.
    let z = person_distance_m(340.0, f, PERSON_HEIGHT_M).unwrap();
    assert!((z - f * 1.7 / 340.0).abs() < 1e-12 && (z - 2.7713).abs() < 1e-3);
    assert_eq!(person_distance_m(0.0, f, PERSON_HEIGHT_M), None);
    assert_eq!(person_distance_m(100.0, -1.0, PERSON_HEIGHT_M), None);
}

#[test]
fn approach_speed_is_the_fitted_slope() {
    let mut speed = ApproachSpeed::default();
    assert_eq!(speed.m_s(), None);
    for i in 0..10 {
        let t = f64::from(i) * 0.05;
        speed.push(t, 2.0 - 0.8 * t);
        speed.push(t, 2.0 - 0.8 * t);
    }
    assert!((speed.m_s().unwrap() - 0.8).abs() < 1e-9);
    // Time going backwards (a new source) restarts the fit.
    speed.push(0.0, 1.0);
    assert_eq!(speed.m_s(), None);
}
