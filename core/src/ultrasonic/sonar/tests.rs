use proptest::prelude::*;

use super::*;
use crate::rng::Rng;

fn geometry(mode: Mode) -> SonarGeometry {
    SonarGeometry {
        mode,
        ..SonarGeometry::default()
    }
}

/// Echo times (µs) an ideal pair would measure for an object at (x, y), at `temp_c`.
fn ideal_times_us(mode: Mode, baseline_m: f64, x_m: f64, y_m: f64, temp_c: f64) -> (f64, f64) {
    let v = speed_of_sound_m_s(temp_c);
    let d1 = (x_m + baseline_m / 2.0).hypot(y_m);
    let d2 = (x_m - baseline_m / 2.0).hypot(y_m);
    match mode {
        Mode::Monostatic => (2.0 * d1 / v * 1e6, 2.0 * d2 / v * 1e6),
        Mode::Bistatic => (2.0 * d1 / v * 1e6, (d1 + d2) / v * 1e6),
    }
}

#[test]
fn hand_checked_object_straight_ahead() {
    // Object at (0, 0.5): d1 = d2 = sqrt(0.1² + 0.5²) = 0.509902 m.
    let fix = solve_distances(
        &SonarGeometry::default(),
        &ErrorBudget::default(),
        0.509902,
        0.509902,
    );
    assert!(fix.valid());
    assert!(fix.x_m.unwrap().abs() < 1e-9);
    assert!((fix.y_m.unwrap() - 0.5).abs() < 1e-6);
    assert!((fix.distance_m.unwrap() - 0.5).abs() < 1e-6);
    assert!(fix.in_beam);
    // ∂D/∂d1 = ∂D/∂d2 = d/(2D) = 0.509902; resolution term = sqrt(2)·0.509902·3 mm = 2.1633 mm.
    let error = fix.distance_error.unwrap();
    assert!((error.resolution_m - 0.0021633).abs() < 1e-6, "{error:?}");
    // ∂D/∂L = -L/(4D) = -0.1; baseline term 0.1 mm.
    assert!((error.baseline_m - 0.0001).abs() < 1e-9);
}

#[test]
fn the_documented_error_figures() {
    // docs/ultrasonic.md: ΔD straight ahead at 0.5 m and 1 m (monostatic, 20 °C, default budget),
    // and over 0.3-1 m.
    let delta_d_mm = |mode: Mode, y_m: f64| {
        let (t1, t2) = ideal_times_us(mode, 0.2, 0.0, y_m, 20.0);
        1e3 * solve_times(&geometry(mode), &ErrorBudget::default(), t1, t2, Some(20.0))
            .distance_error
            .unwrap()
            .total_m
    };
    let rounded = |value: f64| (value * 10.0).round() / 10.0;
    assert_eq!(rounded(delta_d_mm(Mode::Monostatic, 0.5)), 2.3);
    assert_eq!(rounded(delta_d_mm(Mode::Monostatic, 1.0)), 2.7);
    let over_the_range: Vec<f64> = [0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0]
        .map(|y| rounded(delta_d_mm(Mode::Monostatic, y)))
        .to_vec();
    assert_eq!(over_the_range.iter().copied().fold(f64::INFINITY, f64::min), 2.3);
    assert_eq!(over_the_range.iter().copied().fold(0.0, f64::max), 2.7);
    // Bistatic: sensor 2's echo times the whole path (twice the range error), and d2 = v·t2 - d1.
    assert_eq!(rounded(delta_d_mm(Mode::Bistatic, 0.5)), 3.2);
    assert_eq!(rounded(delta_d_mm(Mode::Bistatic, 1.0)), 3.5);
}

#[test]
fn hand_checked_offset_object_from_times() {
    // (0.1, 0.3) at 20 °C: d1 = sqrt(0.2² + 0.3²) = 0.360555, d2 = 0.3; v = 343.2146 m/s.
    let (t1, t2) = ideal_times_us(Mode::Monostatic, 0.2, 0.1, 0.3, 20.0);
    assert!((t1 - 2101.05).abs() < 0.01, "{t1}");
    let fix = solve_times(&SonarGeometry::default(), &ErrorBudget::default(), t1, t2, None);
    assert!((fix.x_m.unwrap() - 0.1).abs() < 1e-9 && (fix.y_m.unwrap() - 0.3).abs() < 1e-9);
    assert!((fix.distance_m.unwrap() - 0.1f64.hypot(0.3)).abs() < 1e-9);
}

#[test]
fn bistatic_path_is_circle_and_ellipse() {
    let (t1, t2) = ideal_times_us(Mode::Bistatic, 0.2, -0.05, 0.8, 25.0);
    let fix = solve_times(
        &geometry(Mode::Bistatic),
        &ErrorBudget::default(),
        t1,
        t2,
        Some(25.0),
    );
    assert!((fix.x_m.unwrap() + 0.05).abs() < 1e-9);
    assert!((fix.y_m.unwrap() - 0.8).abs() < 1e-9);
}

#[test]
fn temperature_changes_distances() {
    let (t1, t2) = ideal_times_us(Mode::Monostatic, 0.2, 0.0, 1.0, 35.0);
    let right = solve_times(
        &SonarGeometry::default(),
        &ErrorBudget::default(),
        t1,
        t2,
        Some(35.0),
    );
    let assumed = solve_times(&SonarGeometry::default(), &ErrorBudget::default(), t1, t2, None);
    assert!((right.distance_m.unwrap() - 1.0).abs() < 1e-9);
    // At 20 °C assumed instead of 35 °C, the distance reads ~2.5 % short.
    assert!(
        (assumed.distance_m.unwrap() - 0.9746).abs() < 1e-3,
        "{:?}",
        assumed.distance_m
    );
}

#[test]
fn problems_are_flagged_never_nan() {
    let g = SonarGeometry::default();
    let b = ErrorBudget::default();
    assert_eq!(
        solve_times(&g, &b, 0.0, 1000.0, None).problem,
        Some(SonarProblem::NoEcho { sensor: 1 })
    );
    assert_eq!(
        solve_times(&g, &b, 1000.0, 0.0, None).problem,
        Some(SonarProblem::NoEcho { sensor: 2 })
    );
    assert_eq!(
        solve_distances(&g, &b, 0.5, 0.9).problem,
        Some(SonarProblem::NoIntersection)
    );
    assert_eq!(
        solve_distances(&g, &b, 0.05, 0.04).problem,
        Some(SonarProblem::NoIntersection)
    );
    assert!(matches!(
        solve_distances(&g, &b, 0.01, 0.01).problem,
        Some(SonarProblem::OutOfRange { sensor: 1, .. })
    ));
    assert!(matches!(
        solve_distances(&g, &b, 4.5, 4.5).problem,
        Some(SonarProblem::OutOfRange { .. })
    ));
    assert_eq!(
        solve_times(&g, &b, f64::NAN, 1.0, None).problem,
        Some(SonarProblem::NotFinite)
    );
    assert_eq!(
        solve_times(&g, &b, -5.0, 1.0, None).problem,
        Some(SonarProblem::NotFinite)
    );
    assert_eq!(
        solve_distances(&g, &b, 0.1, 0.1).problem,
        Some(SonarProblem::OnBaseline)
    );
}

#[test]
fn outside_the_beams_is_computed_but_flagged() {
    // 0.5 m to the side at 0.5 m forward: 45° off both axes.
    let (t1, t2) = ideal_times_us(Mode::Monostatic, 0.2, 0.5, 0.5, 20.0);
    let fix = solve_times(&SonarGeometry::default(), &ErrorBudget::default(), t1, t2, None);
    assert!(fix.valid() && !fix.in_beam);
    // Tilting the axes toward the midline does not move the position.
    let tilted = SonarGeometry {
        axis_tilt_deg: 7.5,
        ..SonarGeometry::default()
    };
    let again = solve_times(&tilted, &ErrorBudget::default(), t1, t2, None);
    assert_eq!(again.distance_m, fix.distance_m);
}

/// Echo times (µs) an ideal pair would measure from a plane at distance `h_m` from the midpoint,
/// its normal turned `alpha_rad` from +y toward +x, at `temp_c`.
fn plane_times_us(mode: Mode, baseline_m: f64, h_m: f64, alpha_rad: f64, temp_c: f64) -> (f64, f64) {
    let v = speed_of_sound_m_s(temp_c);
    let d1 = h_m + baseline_m / 2.0 * alpha_rad.sin();
    let d2 = h_m - baseline_m / 2.0 * alpha_rad.sin();
    match mode {
        Mode::Monostatic => (2.0 * d1 / v * 1e6, 2.0 * d2 / v * 1e6),
        Mode::Bistatic => {
            let path = (baseline_m.powi(2) - 4.0 * baseline_m * d1 * alpha_rad.sin() + 4.0 * d1 * d1).sqrt();
            (2.0 * d1 / v * 1e6, path / v * 1e6)
        }
    }
}

/// Monte Carlo: every input perturbed by its budget (Gaussian, one sigma) where it enters the
/// measurement: each echo time by the timing error and by the resolution (each sensor's echo-time
/// error, 2·resolution/v), the temperature the speed of sound is taken at, and the baseline. The
/// spread of D, against the first-order ΔD.
fn monte_carlo_std_m(
    geometry: &SonarGeometry,
    ideal_us: (f64, f64),
    budget: &ErrorBudget,
    draws: usize,
) -> f64 {
    let temp_c = 20.0;
    let resolution_us = 2.0 * budget.resolution_m / speed_of_sound_m_s(temp_c) * 1e6;
    let mut rng = Rng::new(42);
    let mut values = Vec::with_capacity(draws);
    while values.len() < draws {
        let perturbed = SonarGeometry {
            baseline_m: geometry.baseline_m + rng.normal() * budget.baseline_m,
            ..*geometry
        };
        let measured_temp_c = temp_c + rng.normal() * budget.temp_c;
        let mut echo = |t_us: f64| t_us + rng.normal() * budget.timing_us + rng.normal() * resolution_us;
        let (t1, t2) = (echo(ideal_us.0), echo(ideal_us.1));
        if let Some(distance) = solve_times(&perturbed, budget, t1, t2, Some(measured_temp_c)).distance_m {
            values.push(distance);
        }
    }
    let mean = values.iter().sum::<f64>() / draws as f64;
    (values.iter().map(|d| (d - mean).powi(2)).sum::<f64>() / (draws - 1) as f64).sqrt()
}

#[test]
fn first_order_error_matches_monte_carlo() {
    // Both wirings and both target models, 40 000 draws each: within 0.5 %. In bistatic mode
    // d2 = v·t2 - d1 inherits sensor 1's error with the opposite sign, and sensor 2's echo times the
    // whole path: taking the two readings as independent 3 mm errors (as ΔD did before) under-states
    // the Monte Carlo spread by 13-39 % (3.23 against 2.32 mm at 0.3 m straight ahead).
    let budget = ErrorBudget::default();
    for mode in [Mode::Monostatic, Mode::Bistatic] {
        let mut cases: Vec<(Target, (f64, f64), String)> = [(0.0, 0.3), (0.05, 0.6), (-0.1, 1.0), (0.0, 2.0)]
            .into_iter()
            .map(|(x, y)| {
                (
                    Target::Point,
                    ideal_times_us(mode, 0.2, x, y, 20.0),
                    format!("point ({x}, {y})"),
                )
            })
            .collect();
        for (h, alpha_deg) in [(0.3, 0.0), (0.5, 4.0), (1.0, -6.0)] {
            cases.push((
                Target::Plane,
                plane_times_us(mode, 0.2, h, f64::to_radians(alpha_deg), 20.0),
                format!("plane {h} m {alpha_deg}°"),
            ));
        }
        for (target, ideal_us, name) in cases {
            let geometry = SonarGeometry {
                mode,
                target,
                ..SonarGeometry::default()
            };
            let fix = solve_times(&geometry, &budget, ideal_us.0, ideal_us.1, Some(20.0));
            let error = fix.distance_error.unwrap();
            let simulated = monte_carlo_std_m(&geometry, ideal_us, &budget, 40_000);
            let ratio = simulated / error.total_m;
            assert!(
                (0.95..1.05).contains(&ratio),
                "{mode:?} {name}: MC {simulated} vs ΔD {}",
                error.total_m
            );
            // The same budget with the two readings' resolution errors taken as independent.
            let (dd1, dd2, _) = locate(target, mode, 0.2, fix.d1_m.unwrap(), fix.d2_m.unwrap())
                .unwrap()
                .partials;
            let independent = (error.total_m.powi(2) - error.resolution_m.powi(2)
                + (dd1.hypot(dd2) * budget.resolution_m).powi(2))
            .sqrt();
            println!(
                "{mode:?} {name}: ΔD {:.3} mm, MC {:.3} mm, independent readings {:.3} mm",
                error.total_m * 1e3,
                simulated * 1e3,
                independent * 1e3
            );
            if mode == Mode::Bistatic {
                let miss = (simulated / independent - 1.0).abs();
                assert!(
                    miss > 0.05,
                    "{name}: the independent-readings ΔD {independent} is within 5 % of MC {simulated}"
                );
            }
        }
    }
}

#[test]
fn seed_formulas_with_the_seed_constants() {
    let theta = 15f64.to_radians();
    let d = 0.1f64.hypot(0.5);
    // Eq. 3 for an object 0.5 m ahead: d·sqrt(1 - cos 15°) = 0.094123 m, not 0.5 m.
    assert!((seed_000::distance_eq3_m(d, d, theta) - 0.094123).abs() < 1e-5);
    // deltaD = sqrt(0.003² + (0.2·sin 15°)²) = 0.051850 m, at every distance.
    assert!((seed_000::delta_d_code_m(0.003, 0.2, theta) - 0.051850).abs() < 1e-5);
    let eq4 = seed_000::delta_d_eq4_m(d, d, theta, 0.003, 1.5f64.to_radians()).unwrap();
    assert!(eq4.is_finite() && eq4 > 0.0);
    assert_eq!(seed_000::delta_d_eq4_m(0.3, 0.3, 0.0, 0.003, 0.01), None);
}

#[test]
fn problem_codes_are_the_serde_tags() {
    let problems = [
        SonarProblem::NoEcho { sensor: 1 },
        SonarProblem::OutOfRange {
            sensor: 2,
            distance_m: 5.0,
        },
        SonarProblem::NoIntersection,
        SonarProblem::OnBaseline,
        SonarProblem::NotFinite,
    ];
    for problem in problems {
        let tagged = serde_json::to_value(problem).expect("serialisable");
        assert_eq!(tagged["problem"], problem.code(), "{problem:?}");
    }
}

#[test]
fn a_huge_time_gives_a_short_message() {
    let fix = solve_times(
        &SonarGeometry::default(),
        &ErrorBudget::default(),
        1e300,
        2971.3,
        None,
    );
    let message = fix.problem.expect("out of range").to_string();
    assert_eq!(
        message,
        "sensor 1 reads 1.716e296 m, outside the 2 cm - 4 m range"
    );
}

proptest! {
    #[test]
    fn any_input_is_a_fix_or_a_flag_never_nan(
        t1 in proptest::num::f64::ANY, t2 in proptest::num::f64::ANY,
        temp in proptest::option::of(proptest::num::f64::ANY),
        bistatic: bool, baseline_m in proptest::num::f64::ANY,
    ) {
        let mode = if bistatic { Mode::Bistatic } else { Mode::Monostatic };
        let g = SonarGeometry { mode, baseline_m, ..SonarGeometry::default() };
        let fix = solve_times(&g, &ErrorBudget::default(), t1, t2, temp);
        let values = [fix.d1_m, fix.d2_m, fix.x_m, fix.y_m, fix.distance_m, fix.distance_error.map(|e| e.total_m)];
        prop_assert!(values.iter().flatten().all(|v| v.is_finite()));
        prop_assert_eq!(fix.valid(), fix.distance_m.is_some());
        // The message stays short whatever the input (the value itself is not rejected for its size).
        let message = fix.problem.map(|problem| problem.to_string()).unwrap_or_default();
        prop_assert!(message.len() <= 100, "{message}");
    }

    #[test]
    fn positions_in_front_round_trip(x_m in -1.5f64..1.5, y_m in 0.05f64..3.5, temp_c in -10f64..40.0, bistatic: bool) {
        let mode = if bistatic { Mode::Bistatic } else { Mode::Monostatic };
        let (t1, t2) = ideal_times_us(mode, 0.2, x_m, y_m, temp_c);
        let fix = solve_times(&geometry(mode), &ErrorBudget::default(), t1, t2, Some(temp_c));
        let d1 = (x_m + 0.1).hypot(y_m);
        let d2 = (x_m - 0.1).hypot(y_m);
        prop_assume!(d1 <= 4.0 && d2 <= 4.0);
        prop_assert!(fix.valid(), "{:?}", fix.problem);
        prop_assert!((fix.x_m.unwrap() - x_m).abs() < 1e-6);
        prop_assert!((fix.y_m.unwrap() - y_m).abs() < 1e-6);
    }
}

#[test]
fn beam_outlines_follow_the_tilted_axes() {
    let geometry = SonarGeometry {
        baseline_m: 0.3,
        ..SonarGeometry::default()
    };
    for (sensor, lean) in [(1u8, 1.0), (2, -1.0)] {
        let [apex, a, b] = geometry.beam_outline_m(sensor, 2.0);
        assert_eq!(apex, (lean * -0.15, 0.0));
        let angle_deg = |(x, y): (f64, f64)| (x - apex.0).atan2(y - apex.1).to_degrees();
        // Edges 15° either side of an axis tilted 7.5° toward the midline.
        assert!(
            (angle_deg(a) - (lean * 7.5 - 15.0)).abs() < 1e-9,
            "{}",
            angle_deg(a)
        );
        assert!(
            (angle_deg(b) - (lean * 7.5 + 15.0)).abs() < 1e-9,
            "{}",
            angle_deg(b)
        );
        // The far chord's middle is on the axis, 2 m from the sensor.
        let middle = ((a.0 + b.0) / 2.0, (a.1 + b.1) / 2.0);
        assert!(((middle.0 - apex.0).hypot(middle.1) - 2.0).abs() < 1e-9);
        assert!((angle_deg(middle) - lean * 7.5).abs() < 1e-9);
    }
}
