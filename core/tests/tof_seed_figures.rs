//! Seed 003's Figs. 3a, 4, 5 and 8 as `cobotsense experiment` runs them (the simulator through the
//! parser and the pipeline, default sensors, seed 1), each checked against what the simulator's
//! physics gives in closed form; the figures docs/ultrasonic.md quotes.
#![cfg(not(target_arch = "wasm32"))]
#![cfg(test)]

use cobotsense_core::experiments::{
    Kind, Report, SimulatedRun, tof_fov, tof_histogram, tof_linearity, tof_noise,
};
use cobotsense_core::sim::tof_reception::{RANGE_MM, max_angle_deg, near_field_bias_mm};
use cobotsense_core::sim::tof_sweeps::{
    FIG8_XYZ_MM, FOV_ANGLE_STEP_DEG, FOV_DISTANCES_MM, LINEARITY_DISTANCES_MM,
};
use cobotsense_core::ultrasonic::tof::calibrate::distances_at_mm;
use cobotsense_core::ultrasonic::tof::pose::pose_from_xyz_rpy;
use cobotsense_core::ultrasonic::tof::{TofGeometry, solve_distances};

/// The run of `cobotsense experiment KIND --seed SEED`.
fn run(kind: Kind, seed: u64) -> SimulatedRun {
    SimulatedRun::with_default_sensors(kind, seed).expect("the default sensors")
}

/// The CSV's rows as numbers, header checked.
fn rows(report: &Report, header: &str) -> Vec<Vec<f64>> {
    let csv = report.table.to_csv();
    let mut lines = csv.lines();
    assert_eq!(lines.next(), Some(header));
    lines
        .map(|line| {
            line.split(',')
                .map(|f| f.parse().expect("a number in every cell"))
                .collect()
        })
        .collect()
}

#[test]
fn linearity_is_the_near_field_bias_within_the_noise_and_keeps_fig_4s_bounds() {
    let report = tof_linearity::simulate(&mut run(Kind::TofLinearity, 1)).expect("runs");
    let rows = rows(&report, "true_mm,measured_mm,error_mm,nonlinearity_pct");
    // Every distance inside the range gives a row; 750 mm (beyond it) none.
    let trues: Vec<f64> = rows.iter().map(|r| r[0]).collect();
    let inside: Vec<f64> = LINEARITY_DISTANCES_MM
        .iter()
        .copied()
        .filter(|d| *d <= RANGE_MM)
        .collect();
    assert_eq!(trues, inside);
    // The median of 200 records carries 1.25·0.53/√200 = 0.047 mm of noise; the 0.1 °C thermometer
    // up to 0.0085 % of the distance.
    let noise_mm = 1.2533 * 0.53 / 200f64.sqrt();
    for row in &rows {
        let (true_mm, error_mm, pct) = (row[0], row[2], row[3]);
        assert!((row[1] - true_mm - error_mm).abs() < 1e-3, "{row:?}");
        assert!(
            (error_mm - near_field_bias_mm(true_mm)).abs() < 4.0 * noise_mm + 8.5e-5 * true_mm,
            "{row:?}: bias {}",
            near_field_bias_mm(true_mm)
        );
        if true_mm >= 20.0 {
            assert!(pct.abs() < 1.0, "{row:?}");
        }
        if true_mm >= 300.0 {
            assert!(pct.abs() < 0.1, "{row:?}");
        }
    }
    // Close in, the bias stands out of the noise (0.72 mm at 2 mm): 33 % (0.66 mm) at 2 mm, 2.1 % at 10 mm.
    assert!(rows[0][2] > 0.5, "{:?}", rows[0]);
    assert_eq!(
        (rows[0][3].round(), (rows[0][2] * 100.0).round() / 100.0),
        (33.0, 0.66)
    );
    let at_10 = rows.iter().find(|r| r[0] == 10.0).expect("a row at 10 mm");
    assert_eq!((at_10[3] * 10.0).round() / 10.0, 2.1);
    assert!(
        report.summary.contains("nothing received at 750 mm"),
        "{}",
        report.summary
    );
}

#[test]
fn the_widest_angle_is_the_field_of_view_or_the_range_whichever_is_narrower() {
    let fov = tof_fov::simulate(&mut run(Kind::TofFov, 1)).expect("runs");
    let report = fov.report();
    let rows = rows(&report, "distance_mm,max_angle_deg");
    assert_eq!(
        rows.iter().map(|r| r[0]).collect::<Vec<_>>(),
        FOV_DISTANCES_MM.to_vec()
    );
    for row in &rows {
        let (axial, angle) = (row[0], row[1]);
        // Parallel boards, pair 11 coaxial: heard while θ <= θ_max(axial) and axial/cos θ <= range.
        let widest = max_angle_deg(axial).min((axial / RANGE_MM).acos().to_degrees());
        assert!(
            angle <= widest + 1e-6 && angle > widest - FOV_ANGLE_STEP_DEG - 1e-6,
            "{row:?}: widest {widest}"
        );
    }
    let at = |mm: f64| rows.iter().find(|r| r[0] == mm).map(|r| r[1]);
    assert_eq!(at(100.0), Some(71.0));
    assert_eq!(at(410.0), Some(44.0));
    // The figures docs/ultrasonic.md quotes.
    let widest: Vec<f64> = rows.iter().map(|r| r[1]).collect();
    assert_eq!(
        widest,
        [
            71.0, 71.0, 71.0, 66.5, 62.0, 57.0, 52.5, 48.5, 44.0, 44.0, 44.0, 38.0, 31.0, 21.5, 9.5
        ]
    );
    // A valid pose needs all nine channels: with pair 11 coaxial, the channel furthest aside is E2 -> the
    // receiver facing E3, 48 mm (the board's side) further out along x than the centre. So the centre's
    // widest angle is atan((l - 48 mm)/z), l = min(z·tan θ_max(z), sqrt(range² - z²)); a one-period jump
    // on the edge sample may take a step or two off it.
    let side_mm = TofGeometry::default().emitter_side_mm;
    let pose_rows = fov.pose_rows();
    for (axial, angle) in &pose_rows {
        let lateral =
            (axial * max_angle_deg(*axial).to_radians().tan()).min((RANGE_MM.powi(2) - axial.powi(2)).sqrt());
        let widest = ((lateral - side_mm) / axial).atan().to_degrees();
        assert!(
            *angle <= widest + 1e-6 && *angle > widest - 3.0 * FOV_ANGLE_STEP_DEG - 1e-6,
            "pose at {axial} mm: {angle}° vs {widest}°"
        );
    }
    let pose_widest: Vec<f64> = pose_rows.iter().map(|r| r.1).collect();
    assert_eq!(
        pose_widest,
        [
            26.5, 62.5, 67.5, 63.0, 58.5, 54.0, 49.0, 44.5, 40.0, 40.5, 41.0, 34.5, 27.5, 18.0, 5.5
        ]
    );
    // The figures docs/ultrasonic.md quotes.
    assert!(
        report
            .summary
            .contains("a valid pose's 67.5° at 100 mm, 40.0° at 410 mm"),
        "{}",
        report.summary
    );
}

#[test]
fn the_histogram_holds_4200_records_and_the_seeds_sigma() {
    let report = tof_histogram::simulate(&mut run(Kind::TofHistogram, 1)).expect("runs");
    let rows = rows(&report, "bin_mm,count");
    let total: f64 = rows.iter().map(|r| r[1]).sum();
    assert_eq!(total, 4200.0);
    // Consecutive 0.2 mm bins.
    assert!(rows.windows(2).all(|w| (w[1][0] - w[0][0] - 0.2).abs() < 1e-9));
    // Pair 11 at (0, 0, 400) mm facing: sqrt(400² + (48/√3·2)²) = 403.82 mm, σ 0.53 mm per record:
    // the estimate's own spread over ~4200 is 0.53/sqrt(2·4200) = 0.006 mm.
    let layout = TofGeometry::default().layout().expect("default layout");
    let true_mm = distances_at_mm(&layout, &pose_from_xyz_rpy([0.0, 0.0, 400.0], [180.0, 0.0, 0.0]))[0];
    assert!((true_mm - 403.82).abs() < 0.01, "{true_mm}");
    let summary = &report.summary;
    let sigma: f64 = summary
        .split("σ ")
        .nth(1)
        .and_then(|s| s.split(' ').next())
        .and_then(|s| s.parse().ok())
        .expect("σ in the summary");
    assert!((sigma - 0.53).abs() < 0.025, "{summary}");
    // The records' mean on the truth within the 0.1 °C thermometer's 0.0085 % (0.03 mm).
    let mean_mm: f64 = summary
        .split(" at ")
        .nth(1)
        .and_then(|s| s.split(' ').next())
        .and_then(|s| s.parse().ok())
        .expect("the mean in the summary");
    assert!((mean_mm - true_mm).abs() < 0.04, "{summary}");
    // The figures docs/ultrasonic.md quotes (seed 1).
    assert!(
        summary.contains(
            "σ 0.536 mm over the 4195 within 4 mm of the median, 0.613 mm over all (one-period jumps: 5)"
        ),
        "{summary}"
    );
}

#[test]
fn static_noise_at_fig_8s_pose_is_its_covariances() {
    let noise = tof_noise::simulate(&mut run(Kind::TofStaticNoise, 1)).expect("runs");
    let [on_axis, fig8] = noise.poses() else {
        panic!("two poses: {:?}", noise.poses().len());
    };
    assert_eq!((on_axis.name, fig8.name), ("on-axis", "fig8"));
    let layout = TofGeometry::default().layout().expect("default layout");
    for (pose, xyz) in [(on_axis, [0.0, 0.0, 400.0]), (fig8, FIG8_XYZ_MM)] {
        let truth = pose_from_xyz_rpy(xyz, [180.0, 0.0, 0.0]);
        let sigma = solve_distances(&layout, &distances_at_mm(&layout, &truth))
            .position_sigma_mm()
            .expect("solved");
        assert!(pose.len() > 590, "{}: {}", pose.name, pose.len());
        let stats = pose.stats();
        for axis in 0..3 {
            // Mean on the truth (4σ of a mean of 600, and 0.1 mm of second-order bias: the fit's
            // curvature, the thermometer's resolution); std within 15 % of the covariance's (600
            // samples: 3 % spread).
            let mean_tolerance = 4.0 * sigma[axis] / 24.0 + 0.1;
            assert!(
                (stats[axis].0 - xyz[axis]).abs() < mean_tolerance,
                "{}: {stats:?}",
                pose.name
            );
            assert!(
                (stats[axis].1 / sigma[axis] - 1.0).abs() < 0.15,
                "{}: {stats:?} vs {sigma:?}",
                pose.name
            );
        }
    }
    // The figures docs/ultrasonic.md quotes: covariance at Fig. 8's pose X 4.01, Y 3.96, Z 1.59 mm;
    // the run (seed 1) 3.76, 3.89, 1.50 mm over 598 samples.
    let two_decimals = |v: [f64; 3]| v.map(|x| (x * 100.0).round() / 100.0);
    let truth = pose_from_xyz_rpy(FIG8_XYZ_MM, [180.0, 0.0, 0.0]);
    let fig8_sigma = solve_distances(&layout, &distances_at_mm(&layout, &truth)).position_sigma_mm();
    assert_eq!(fig8_sigma.map(two_decimals), Some([4.01, 3.96, 1.59]));
    assert_eq!(two_decimals(fig8.stats().map(|s| s.1)), [3.76, 3.89, 1.5]);
    assert_eq!((on_axis.len(), fig8.len()), (599, 598));
    let report = noise.report();
    assert!(report.table.to_csv().starts_with("t_s,x_mm,y_mm,z_mm,pose\n"));
    assert!(report.summary.contains("; fig8: std X"), "{}", report.summary);
}
