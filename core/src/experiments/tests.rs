//! The experiments' reports on known inputs.

use super::*;
use crate::protocol::{Hcsr04Sample, TofSample};

fn sonar(distance_m: f64, valid: bool) -> Hcsr04Sample {
    Hcsr04Sample {
        seq: Some(1),
        t_ns: 0,
        t1_us: Some(1000.0),
        t2_us: Some(1000.0),
        temp_c: Some(20.0),
        temp_assumed: false,
        d1_m: Some(distance_m),
        d2_m: Some(distance_m),
        x_m: Some(0.0),
        y_m: Some(distance_m),
        distance_m: Some(distance_m),
        distance_err_m: Some(0.004),
        valid,
        in_beam: true,
        problem: None,
        problem_code: None,
        truth: None,
        cell: None,
    }
}

#[test]
fn accuracy_groups_by_true_distance_and_reports_mean_and_spread() {
    let mut run = SonarAccuracy::default();
    for (i, true_m) in [0.1, 0.2].iter().enumerate() {
        for k in 0..10 {
            let noise = if k % 2 == 0 { 0.002 } else { -0.002 };
            run.push(*true_m, &sonar(true_m + noise + 0.001 * i as f64, k != 3));
        }
    }
    assert_eq!(run.steps().len(), 2);
    assert_eq!(run.pings_in_step(), 10);
    let report = run.report();
    let csv = report.table.to_csv();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines[0], "true_m,n,mean_m,std_m,dD_m,seed_eq3_mean_m");
    let row: Vec<f64> = lines[2].split(',').map(|f| f.parse().unwrap()).collect();
    // 9 valid of 10 (one invalid left out): 5 at +2 mm, 4 at -2 mm, plus the 1 mm offset.
    assert_eq!(row[1], 9.0);
    assert!((row[2] - (0.2 + 0.001 + 0.002 / 9.0)).abs() < 1e-12, "{row:?}");
    assert!(
        report
            .summary
            .starts_with("sonar-accuracy: worst |mean - true| = 1.2 mm"),
        "{}",
        report.summary
    );
    assert!(report.chart.to_svg().starts_with("<svg"));
}

#[test]
fn a_distance_without_valid_samples_is_reported_not_averaged() {
    let mut run = SonarAccuracy::default();
    run.push(0.1, &sonar(0.1, false));
    let report = run.report();
    assert_eq!(report.table.rows[0], vec!["0.1", "0", "", "", "", ""]);
    assert!(
        report.summary.contains("no valid pair at 0.1 m"),
        "{}",
        report.summary
    );
}

#[test]
fn step_response_update_time_and_settling() {
    let mut run = SonarStep::new(1.0);
    for i in 0..30 {
        let t = f64::from(i) / 15.0;
        let truth = if t < 1.0 { 0.5 } else { 1.0 };
        // The reading follows one sample late.
        let reading = if t < 1.0 + 1.5 / 15.0 { 0.5 } else { 1.0 };
        run.push(t, Some(truth), &sonar(reading, true));
    }
    assert!((run.step_at_s().unwrap() - 1.0).abs() < 1e-9);
    let report = run.report();
    assert!(
        report.summary.contains("mean update time 66.7 ms"),
        "{}",
        report.summary
    );
    assert!(
        report.summary.contains("after the step: 133 ms"),
        "{}",
        report.summary
    );
    assert_eq!(report.table.rows.len(), 30);
    // By hand: no truth, the step is marked.
    let mut by_hand = SonarStep::new(1.0);
    by_hand.push(0.0, None, &sonar(0.5, true));
    by_hand.mark_step(0.05);
    by_hand.push(0.1, None, &sonar(1.0, true));
    assert!(by_hand.report().summary.ends_with("after the step: 50 ms"));
}

fn tof(z: f64, valid: bool) -> TofSample {
    TofSample {
        seq: 0,
        t_ns: 0,
        tof_us: [0.0; 9],
        temp_c: None,
        temp_assumed: true,
        emitter_from_receiver: None,
        xyz_mm: Some([1.0, -1.0, z]),
        rpy_deg: Some([180.0, 0.0, 0.0]),
        rms_mm: Some(0.1),
        sigma_xyz_mm: None,
        corrected_periods: [0; 9],
        valid,
        problem: None,
        problem_code: None,
        truth: None,
        cell: None,
    }
}

#[test]
fn static_noise_is_the_spread_of_valid_poses() {
    let mut run = TofStaticNoise::default();
    for (i, z) in [399.0, 401.0, 399.0, 401.0, 1000.0].iter().enumerate() {
        run.push(i as f64 * 0.02, &tof(*z, i < 4));
    }
    assert_eq!(run.len(), 4);
    let [x, _, z] = run.poses()[0].stats();
    assert_eq!(x, (1.0, 0.0));
    assert!((z.0 - 400.0).abs() < 1e-12 && (z.1 - (4.0f64 / 3.0).sqrt()).abs() < 1e-12);
    assert!(run.report().summary.contains("Z 1.15 mm over 4 samples"));
}

#[test]
fn sawtooth_error_is_measured_minus_true() {
    let mut run = TofSawtooth::default();
    run.push(0.0, 400.0, &tof(401.0, true));
    run.push(0.1, 410.0, &tof(411.0, true));
    assert!(
        run.report()
            .summary
            .contains("z error 1.00 ± 0.00 mm over 2 samples")
    );
}

#[test]
fn cloud_rates_table_has_processing_and_delay_per_rate() {
    let mut run = CloudRates::default();
    run.push(CloudRateRow {
        target_fps: 15.0,
        fps: 14.9,
        build_ms: 1.5,
        render_ms: 0.5,
        refresh_delay_ms: 67.2,
        points: 19200,
        classify_ms: Some(40.25),
    });
    run.push(CloudRateRow {
        target_fps: 20.0,
        fps: 19.9,
        build_ms: 1.5,
        render_ms: 0.5,
        refresh_delay_ms: 50.0,
        points: 19200,
        classify_ms: None,
    });
    let report = run.report();
    assert_eq!(
        report.table.to_csv(),
        "target_fps,cloud_fps,build_ms,render_ms,processing_ms,refresh_delay_ms,points,classify_ms,\
         processing_with_classify_ms\n\
         15,14.90,1.500,0.500,2.000,67.2,19200,40.250,42.250\n\
         20,19.90,1.500,0.500,2.000,50.0,19200,,\n"
    );
    assert!(
        report
            .summary
            .contains("at most 2.00 ms per frame, 42.2 ms with the classifier"),
        "{}",
        report.summary
    );
}

#[test]
fn linearity_rows_are_medians_of_what_was_received() {
    let mut linearity = TofLinearity::default();
    for measured in [Some(10.2), None, Some(10.4), Some(19.0)] {
        linearity.push(10.0, measured);
    }
    linearity.push(20.0, None);
    let rows = linearity.rows();
    assert_eq!(rows.len(), 1);
    assert!((rows[0].measured_mm - 10.4).abs() < 1e-12 && (rows[0].nonlinearity_pct - 4.0).abs() < 1e-9);
}

#[test]
fn fov_rows_are_the_widest_received_angle_per_distance() {
    let mut fov = TofFov::default();
    for (angle, received, valid) in [
        (0.0, true, true),
        (10.0, true, false),
        (20.0, false, false),
        (15.0, true, false),
    ] {
        fov.push(100.0, angle, received, valid);
    }
    fov.push(800.0, 0.0, false, false);
    fov.push(50.0, 0.0, true, false);
    assert_eq!(fov.rows(), vec![(100.0, 15.0), (50.0, 0.0)]);
    assert_eq!(fov.pose_rows(), vec![(100.0, 0.0)]);
    let csv = fov.report().table.to_csv();
    assert_eq!(csv, "distance_mm,max_angle_deg\n100,15\n50,0\n");
}

#[test]
fn histogram_counts_every_record_once_in_0_2_mm_bins() {
    let mut histogram = TofHistogram::default();
    for d in [400.05, 400.15, 400.19, 400.61, 409.1] {
        histogram.push(d);
    }
    // 400.0-400.2 holds three, 400.6-400.8 one, 409.0-409.2 the jump; the bins between are empty.
    let bins = histogram.bins();
    assert_eq!(bins.len(), 46);
    assert_eq!(bins.iter().map(|b| b.1).sum::<usize>(), 5);
    assert!((bins[0].0 - 400.1).abs() < 1e-9 && bins[0].1 == 3);
    assert_eq!(bins[3].1, 1);
    let (_, (mean, _), jump_free) = histogram.stats();
    assert_eq!(jump_free, 4);
    assert!((mean - 400.25).abs() < 1e-9);
    for _ in 0..5000 {
        histogram.push(400.0);
    }
    assert_eq!(histogram.len(), tof_histogram::RECORDS);
}

#[test]
fn the_tracking_tables_instructions_say_its_schedule() {
    use super::tracking_table::{TRACKING_RUN_S, TRACKING_RUNS};
    let text = Kind::TrackingTable.hardware_instructions().unwrap_or_default();
    assert!(
        text.contains(&format!("{TRACKING_RUNS} runs of {TRACKING_RUN_S} s")),
        "{text}"
    );
    assert_eq!(Kind::from_name("tracking-table"), Some(Kind::TrackingTable));
    assert_eq!(Kind::TrackingTable.scenario(), None);
}

#[test]
fn low_high_is_the_range_or_none() {
    assert_eq!(low_high([3.0, -1.0, 2.5]), Some((-1.0, 3.0)));
    assert_eq!(low_high([4.0]), Some((4.0, 4.0)));
    assert_eq!(low_high(std::iter::empty()), None);
}
