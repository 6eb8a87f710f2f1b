// Clippy counts a module as test code by a `cfg(test)` on the module itself (`clippy.toml`).
#![cfg(test)]
use super::*;
use crate::pipeline::Pipeline;
use crate::protocol::Message;
use crate::serial::parse_line;
use crate::ultrasonic::sonar::{ErrorBudget, Mode};
use crate::ultrasonic::sound::speed_of_sound_m_s;
use crate::ultrasonic::tof::TofGeometry;

fn simulator(config: SimConfig) -> Simulator {
    Simulator::new(
        config,
        SonarGeometry::default(),
        TofGeometry::default().layout().unwrap(),
    )
}

fn pipeline_for(sonar: SonarGeometry) -> Pipeline {
    Pipeline::new(
        sonar,
        ErrorBudget::default(),
        TofGeometry::default().layout().unwrap(),
        true,
    )
}

fn pipeline() -> Pipeline {
    pipeline_for(SonarGeometry::default())
}

/// Runs `n` lines through the parser and pipeline, as the bridge does.
fn run(config: SimConfig, n: usize) -> Vec<(Truth, Message)> {
    run_with(config, SonarGeometry::default(), n)
}

/// `run` with the pair's geometry `sonar` on both sides.
fn run_with(config: SimConfig, sonar: SonarGeometry, n: usize) -> Vec<(Truth, Message)> {
    let mut sim = Simulator::new(config, sonar, TofGeometry::default().layout().unwrap());
    let mut pipeline = pipeline_for(sonar);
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

/// The TOF lines' reported temperature field.
fn reported_temp_c(line: &SimLine) -> f64 {
    line.text
        .rsplit(',')
        .next()
        .and_then(|t| t.parse().ok())
        .expect("a temperature field")
}

#[test]
fn a_lagging_thermometer_follows_a_step_in_the_air_exponentially() {
    // A first-order lag's step response: T_air + (T_0 - T_air)·e^(-t/τ) at every reading.
    let mut thermometer = Thermometer::default();
    assert_eq!(thermometer.read_c(20.0, 0, 0.0, 30.0), 20.0);
    for n in 1..=200u64 {
        let t_s = n as f64 * 0.5;
        let read = thermometer.read_c(25.0, n * 500_000_000, 0.0, 30.0);
        let expected = 25.0 - 5.0 * (-t_s / 30.0).exp();
        assert!((read - expected).abs() < 1e-9, "{t_s} s: {read} vs {expected}");
    }
    // A bias adds to what the element senses; no lag follows the air at once.
    let mut calibrated_off = Thermometer::default();
    calibrated_off.read_c(20.0, 0, 1.5, 0.0);
    assert_eq!(calibrated_off.read_c(25.0, 1, 1.5, 0.0), 26.5);
}

#[test]
fn a_lagging_thermometer_reports_the_drifting_air_late_and_damped() {
    // The air drifts 0.5·sin(ωt) about its mean (10 minute period); a lag τ reports, once settled,
    // 0.5·sin(ωt - atan(ωτ))/sqrt(1 + (ωτ)²), to 0.1 °C.
    let tau_s = 60.0;
    let config = SimConfig {
        thermometer_lag_s: tau_s,
        ..SimConfig::default()
    };
    let omega = std::f64::consts::TAU / 600.0;
    let mut sim = simulator(config);
    let mut checked = 0;
    let mut worst_lag_error: f64 = 0.0;
    loop {
        let line = sim.next_line();
        let t_s = line.at_ns as f64 * 1e-9;
        if t_s > 1200.0 {
            break;
        }
        if t_s < 600.0 || !line.text.starts_with("TOF,") {
            continue;
        }
        let expected = 22.0
            + 0.5 * (omega * t_s - (omega * tau_s).atan()).sin() / (1.0 + (omega * tau_s).powi(2)).sqrt();
        let reported = reported_temp_c(&line);
        assert!(
            (reported - expected).abs() <= 0.05 + 1e-3,
            "{t_s} s: {reported} vs {expected}"
        );
        worst_lag_error = worst_lag_error.max((reported - sim.air_temp_c(line.at_ns)).abs());
        checked += 1;
    }
    assert!(checked > 30_000);
    // The reading's error against the air: 0.5·ωτ/sqrt(1 + (ωτ)²) = 0.27 °C (plus the resolution), a
    // distance error of 0.045 %, 0.18 mm at 400 mm; it trails by atan(ωτ) = 32°, 54 s.
    let amplitude = 0.5 * omega * tau_s / (1.0 + (omega * tau_s).powi(2)).sqrt();
    let lag_deg = (omega * tau_s).atan().to_degrees();
    assert_eq!((lag_deg.round(), (lag_deg / 360.0 * 600.0).round()), (32.0, 54.0));
    let error_pct = 100.0 * ((1.0 + amplitude / (273.15 + 22.0)).sqrt() - 1.0);
    assert_eq!((amplitude * 100.0).round() / 100.0, 0.27);
    assert_eq!((error_pct * 1000.0).round() / 1000.0, 0.045);
    assert_eq!((4.0 * error_pct * 100.0).round() / 100.0, 0.18);
    assert!(
        (worst_lag_error - amplitude).abs() < 0.06,
        "{worst_lag_error} vs {amplitude}"
    );
}

/// Mean measured z of valid TOF samples over `n` lines.
fn mean_tof_z(config: SimConfig, n: usize) -> f64 {
    let zs: Vec<f64> = run(config, n)
        .into_iter()
        .filter_map(|(_, m)| match m {
            Message::Tof(s) if s.valid => s.xyz_mm.map(|p| p[2]),
            _ => None,
        })
        .collect();
    assert!(zs.len() > n / 2, "{}", zs.len());
    zs.iter().sum::<f64>() / zs.len() as f64
}

#[test]
fn a_thermometer_reading_5_degrees_high_makes_distances_0_85_percent_long() {
    // v ∝ sqrt(273.15 K + T): reading 5 °C high at 22 °C scales every distance by
    // sqrt(300.15/295.15) = 1.00843; at 20 °C by sqrt(298.15/293.15) = 1.00849: 3.4 mm at 400 mm.
    let scale = |temp_c: f64| speed_of_sound_m_s(temp_c + 5.0) / speed_of_sound_m_s(temp_c);
    assert_eq!(((scale(20.0) - 1.0) * 1e4).round() / 100.0, 0.85);
    assert_eq!((400.0 * (scale(20.0) - 1.0) * 10.0).round() / 10.0, 3.4);
    // The linear v = 331.3 + 0.606·T m/s: 0.88 %, 3.5 mm (the seed rounds to 1 %, 4 mm).
    let linear: f64 = 0.606 * 5.0 / (331.3 + 0.606 * 20.0);
    assert_eq!(
        (
            (linear * 1e4).round() / 100.0,
            (400.0 * linear * 10.0).round() / 10.0
        ),
        (0.88, 3.5)
    );
    let config = |bias_c: f64| SimConfig {
        tof_scenario: Scenario::Static,
        thermometer_bias_c: bias_c,
        ..SimConfig::default()
    };
    let calibrated = mean_tof_z(config(0.0), 2000);
    let biased = mean_tof_z(config(5.0), 2000);
    assert!((calibrated - 400.0).abs() < 0.05, "{calibrated}");
    assert!(
        (biased - 400.0 * scale(22.0)).abs() < 0.05,
        "{biased} vs {}",
        400.0 * scale(22.0)
    );
}

#[test]
fn an_unheard_tof_channel_is_sent_as_no_edge_and_read_as_a_bad_time() {
    // Beyond the range (750 mm, the axial sweep's last distance) no channel has an edge.
    let config = SimConfig {
        tof_scenario: Scenario::AxialSweep,
        ..SimConfig::default()
    };
    let mut sim = simulator(config);
    let mut pipeline = pipeline();
    let beyond = (0..200_000)
        .map(|_| sim.next_line())
        .find(|line| matches!(line.truth, Truth::Tof(t) if t.xyz_mm[2] > 720.0))
        .expect("the sweep reaches 750 mm");
    let fields: Vec<&str> = beyond.text.split(',').collect();
    assert_eq!(&fields[2..11], &["0.00"; 9], "{}", beyond.text);
    match pipeline.sample(&parse_line(beyond.text.as_bytes()).unwrap(), beyond.at_ns) {
        Message::Tof(sample) => {
            assert!(!sample.valid);
            assert_eq!(
                sample.problem.as_deref(),
                Some("pair 11 time is missing, negative or not a number")
            );
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn the_field_of_view_is_fig_5s_angle_against_axial_distance() {
    use nalgebra::{Point3, Vector3};
    use tof_reception::{RANGE_MM, hears, max_angle_deg};
    // 71° up to 100 mm, 44° from 400 mm, linear between.
    assert_eq!(max_angle_deg(10.0), 71.0);
    assert_eq!(max_angle_deg(100.0), 71.0);
    assert!((max_angle_deg(250.0) - 57.5).abs() < 1e-12);
    assert_eq!(max_angle_deg(410.0), 44.0);
    // Parallel boards (receiver facing back along -z): heard while atan(lateral/axial) <= θ_max(axial)
    // and the path is within the range.
    let facing = -Vector3::z();
    let emitter = Point3::origin();
    for axial in [20.0, 50.0, 100.0, 250.0, 410.0, 600.0, 690.0] {
        let widest = max_angle_deg(axial).min((axial / RANGE_MM).acos().to_degrees());
        for (angle, expected) in [(widest - 0.01, true), (widest + 0.01, false)] {
            let lateral = axial * angle.to_radians().tan();
            let receiver = Point3::new(lateral, 0.0, axial);
            assert_eq!(
                hears(&emitter, &receiver, &facing),
                expected,
                "{axial} mm, {angle}°"
            );
        }
    }
    // Behind the emitter, or facing away, nothing.
    assert!(!hears(&emitter, &Point3::new(0.0, 0.0, -100.0), &facing));
    assert!(!hears(&emitter, &Point3::new(0.0, 0.0, 100.0), &Vector3::z()));
}

#[test]
fn near_field_bias_keeps_fig_4s_bounds() {
    use tof_reception::near_field_bias_mm;
    let nonlinearity_pct = |d: f64| 100.0 * near_field_bias_mm(d) / d;
    assert!((near_field_bias_mm(0.0) - 1.0).abs() < 1e-12);
    // The figures docs/ultrasonic.md quotes: b and b/d at 2, 10, 20 and 30 mm.
    let rounded = |v: f64, digits: i32| (v * 10f64.powi(digits)).round() / 10f64.powi(digits);
    // (distance mm, bias digits, bias mm, non-linearity digits, non-linearity %)
    for (d, bias_digits, bias_mm, pct_digits, pct) in [
        (2.0, 2, 0.72, 0, 36.0),
        (10.0, 2, 0.19, 1, 1.9),
        (20.0, 3, 0.036, 2, 0.18),
        (30.0, 4, 0.0067, 2, 0.02),
    ] {
        assert_eq!(
            (
                rounded(near_field_bias_mm(d), bias_digits),
                rounded(nonlinearity_pct(d), pct_digits)
            ),
            (bias_mm, pct),
            "{d} mm"
        );
    }
    assert!(nonlinearity_pct(10.0) > 1.0);
    for d in [20.0, 25.0, 100.0, 300.0] {
        assert!(nonlinearity_pct(d) < 1.0, "{d}");
    }
    assert!(nonlinearity_pct(30.0) < 0.1);
}

/// Sonar samples (truth y, measured x) of the pair's triangle motion at 0.2 m/s, with the object
/// moving away (+1) or closer (-1).
fn triangle_x_errors(stagger_ms: f64, mode: Mode) -> Vec<(f64, f64, f64)> {
    let config = SimConfig {
        sonar_scenario: Scenario::Triangle,
        sonar_stagger_ms: stagger_ms,
        sonar_dropout: 0.0,
        ..SimConfig::default()
    };
    let sonar = SonarGeometry {
        mode,
        ..SonarGeometry::default()
    };
    let samples: Vec<(f64, Option<f64>)> = run_with(config, sonar, 40_000)
        .into_iter()
        .filter_map(|(truth, m)| match (truth, m) {
            (Truth::Sonar(t), Message::Hcsr04(s)) => Some((t.y_m, s.valid.then_some(s.x_m).flatten())),
            _ => None,
        })
        .collect();
    samples
        .windows(3)
        .filter_map(|w| {
            let (before, now, after) = (w[0].0, w[1].0, w[2].0);
            // Away from the reversals: moving the same way before and after.
            let direction = (after - now).signum();
            ((now - before).signum() == direction).then_some((now, direction, w[1].1?))
        })
        .collect()
}

#[test]
fn the_pairs_30_ms_stagger_makes_a_moving_object_read_sideways() {
    // Sensor 2's echo comes from the second ping, 30 ms after sensor 1's: an object on the axis at y
    // moving at s is at y + δ then, δ = s·30 ms. With r(y) = sqrt(y² + L²/4), monostatic d1 = r(y),
    // d2 = r(y + δ), so x = (d1² - d2²)/(2L) = -(2yδ + δ²)/(2L): -15.1 mm at 0.5 m and 0.2 m/s moving
    // away, +14.9 mm coming closer. Bistatic (sensor 1 pings twice, sensor 2 times the second burst's
    // path 2·r(y + δ)): d2 = 2·r(y + δ) - r(y), about twice the monostatic x.
    let baseline = SonarGeometry::default().baseline_m;
    let r = |y: f64| y.hypot(baseline / 2.0);
    let expected_x = |y: f64, direction: f64, mode: Mode| {
        let delta = direction * 0.2 * 0.030;
        let d1 = r(y);
        let d2 = match mode {
            Mode::Monostatic => r(y + delta),
            Mode::Bistatic => 2.0 * r(y + delta) - d1,
        };
        (d1 * d1 - d2 * d2) / (2.0 * baseline)
    };
    assert!((expected_x(0.5, 1.0, Mode::Monostatic) * 1000.0 + 15.09).abs() < 0.01);
    assert!((expected_x(0.5, -1.0, Mode::Monostatic) * 1000.0 - 14.91).abs() < 0.01);
    assert!((expected_x(0.5, 1.0, Mode::Bistatic) * 1000.0 + 30.36).abs() < 0.01);
    for (stagger_ms, mode) in [
        (30.0, Mode::Monostatic),
        (0.0, Mode::Monostatic),
        (30.0, Mode::Bistatic),
    ] {
        let samples = triangle_x_errors(stagger_ms, mode);
        for direction in [1.0, -1.0] {
            let side: Vec<&(f64, f64, f64)> = samples.iter().filter(|s| s.1 == direction).collect();
            assert!(side.len() > 1500, "{}", side.len());
            let n = side.len() as f64;
            let mean_x = side.iter().map(|s| s.2).sum::<f64>() / n;
            let expected = if stagger_ms > 0.0 {
                side.iter().map(|s| expected_x(s.0, direction, mode)).sum::<f64>() / n
            } else {
                0.0
            };
            // σx ≈ sqrt(2)·3 mm·D/L per sample monostatic, 0.36 mm on a mean of 1500; bistatic
            // (d1 - d2 = 2·d1 - P) twice that.
            let tolerance = match mode {
                Mode::Monostatic => 0.0015,
                Mode::Bistatic => 0.003,
            };
            assert!(
                (mean_x - expected).abs() < tolerance,
                "{mode:?}, stagger {stagger_ms} ms, direction {direction}: mean x {mean_x} vs {expected}"
            );
        }
    }
}

#[test]
fn the_step_is_a_ramp_of_the_configured_duration() {
    let truths = |ramp_s: f64| {
        let config = SimConfig {
            sonar_scenario: Scenario::Step,
            tof_scenario: Scenario::Step,
            step_ramp_s: ramp_s,
            ..SimConfig::default()
        };
        let mut sim = simulator(config);
        let mut sonar = Vec::new();
        let mut tof = Vec::new();
        loop {
            let line = sim.next_line();
            if line.at_ns > 7_000_000_000 {
                break;
            }
            let t_s = line.at_ns as f64 * 1e-9;
            match line.truth {
                Truth::Sonar(t) => sonar.push((t_s, t.y_m)),
                Truth::Tof(t) => tof.push((t_s, t.xyz_mm[2])),
            }
        }
        (sonar, tof)
    };
    let (sonar, tof) = truths(1.0);
    for (t_s, y) in &sonar {
        let expected = 0.5 + 0.5 * ((t_s - 5.0) / 1.0).clamp(0.0, 1.0);
        assert!((y - expected).abs() < 1e-9, "{t_s}: {y}");
    }
    for (t_s, z) in &tof {
        let expected = 400.0 + 50.0 * ((t_s - 5.0) / 1.0).clamp(0.0, 1.0);
        assert!((z - expected).abs() < 1e-9, "{t_s}: {z}");
    }
    assert!(
        sonar
            .iter()
            .any(|(t, y)| *t > 5.2 && *t < 5.8 && (0.6..0.9).contains(y))
    );
    // With the default 0.5 s ramp the first ping at the new distance is the one at 5.52 s (pings every
    // 60 ms from 0): the ramp ended 20 ms before it and began 520 ms before it.
    let (sonar, _) = truths(SimConfig::default().step_ramp_s);
    let arrived = sonar.iter().find(|(_, y)| *y == 1.0).expect("the object arrives");
    assert!((arrived.0 - 5.52).abs() < 1e-9, "{arrived:?}");
    // No ramp: a jump at 5 s.
    let (sonar, _) = truths(0.0);
    assert!(sonar.iter().all(|(t, y)| *y == if *t < 5.0 { 0.5 } else { 1.0 }));
}

#[test]
fn the_older_scenarios_hear_every_channel() {
    // Their receiver stays inside the field of view and the range: no channel is ever sent as no edge.
    for scenario in [
        Scenario::Static,
        Scenario::Step,
        Scenario::Sweep,
        Scenario::Triangle,
        Scenario::RandomWalk,
    ] {
        let mut sim = simulator(SimConfig {
            tof_scenario: scenario,
            ..SimConfig::default()
        });
        let tof_lines: Vec<String> = (0..20_000)
            .map(|_| sim.next_line().text)
            .filter(|text| text.starts_with("TOF,"))
            .collect();
        assert!(tof_lines.len() > 15_000);
        for text in &tof_lines {
            assert!(
                !text.split(',').any(|field| field == "0.00"),
                "{scenario:?}: {text}"
            );
        }
    }
}
