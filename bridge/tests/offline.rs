//! The offline subcommands on real files: `sonar` and `pose` on serial logs, `experiment` outputs.
#![cfg(test)]

use std::path::Path;
use std::process::Command;

use cobotsense_core::ultrasonic::sound::speed_of_sound_m_s;
use cobotsense_core::ultrasonic::tof::TofGeometry;
use cobotsense_core::ultrasonic::tof::calibrate::distances_at_mm;
use cobotsense_core::ultrasonic::tof::pose::pose_from_xyz_rpy;

#[path = "../../tests/support/scratch.rs"]
mod scratch;

fn cobotsense(args: &[&str]) -> std::process::Output {
    let output = Command::new(env!("CARGO_BIN_EXE_cobotsense"))
        .args(args)
        .output()
        .unwrap();
    assert!(
        output.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&output.stderr)
    );
    output
}

/// `cobotsense args...`, which must fail; its stderr.
fn cobotsense_fails(args: &[&str]) -> String {
    let output = Command::new(env!("CARGO_BIN_EXE_cobotsense"))
        .args(args)
        .output()
        .unwrap();
    assert!(!output.status.success(), "{args:?} succeeded");
    String::from_utf8_lossy(&output.stderr).into_owned()
}

fn rows(path: &Path) -> Vec<Vec<String>> {
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .map(|l| l.split(',').map(str::to_owned).collect())
        .collect()
}

/// `cobotsense sonar --input LOG --csv CSV`; its stderr.
fn sonar(log: &Path, csv: &Path) -> String {
    let output = cobotsense(&[
        "sonar",
        "--input",
        log.to_str().unwrap(),
        "--csv",
        csv.to_str().unwrap(),
    ]);
    String::from_utf8_lossy(&output.stderr).into_owned()
}

#[test]
fn sonar_log_to_csv() {
    let dir = scratch::dir("offline", "sonar");
    let log = dir.join("serial.log");
    // (0, 0.5) at 20 °C: d = 0.509902 m, t = 2·d / 343.2146 m/s = 2971.3 µs; then no echo, junk, plain cm.
    std::fs::write(
        &log,
        "HC,1,2971.3,2971.3\r\nHC,2,0,2971\nhello world\nTOF,1,2,3\n50.9,51.0\nHC,3,-4,1\n",
    )
    .unwrap();
    let csv = dir.join("out.csv");
    let stderr = sonar(&log, &csv);
    assert!(stderr.contains("3 other lines skipped, 1 malformed"), "{stderr}");
    let rows = rows(&csv);
    assert_eq!(rows[0].join(","), "seq,d1_m,d2_m,x_m,y_m,D_m,dD_m,valid");
    assert_eq!(rows.len(), 3);
    let distance: f64 = rows[1][5].parse().unwrap();
    assert!((distance - 0.5).abs() < 1e-4, "{distance}");
    assert_eq!(rows[1][7], "true");
    assert_eq!(&rows[2][3..], ["", "", "", "", "false"]);
}

#[test]
fn the_offline_tools_read_lines_by_the_live_bridges_rules() {
    // A line the bridge drops (over 256 bytes, here an HC line padded with spaces before its newline) is
    // malformed offline too, counted, and the count line names the kind without a stray comma.
    let dir = scratch::dir("offline", "line-rules");
    let log = dir.join("serial.log");
    let long = format!("HC,2,2971.3,2971.3{}\n", " ".repeat(300));
    std::fs::write(
        &log,
        format!("HC,1,2971.3,2971.3\n{long}TOF,1,2,3\nHC,3,2971.3,2971.3"),
    )
    .unwrap();
    let csv = dir.join("out.csv");
    let stderr = sonar(&log, &csv);
    assert!(stderr.contains("line longer than 256 bytes"), "{stderr}");
    assert!(
        stderr.contains(": 2 HC lines used, 1 other lines skipped, 1 malformed"),
        "{stderr}"
    );
    // The last line, without its newline, is read.
    let seqs: Vec<String> = rows(&csv).iter().skip(1).map(|row| row[0].clone()).collect();
    assert_eq!(seqs, ["1", "3"]);
}

/// `cobotsense sonar --input log --csv dir/out.csv flags...`: column `column` of the first data row.
fn sonar_first_row(dir: &Path, log: &Path, flags: &[&str], column: usize) -> f64 {
    let csv = dir.join("out.csv");
    let mut args = vec![
        "sonar",
        "--input",
        log.to_str().unwrap(),
        "--csv",
        csv.to_str().unwrap(),
    ];
    args.extend_from_slice(flags);
    cobotsense(&args);
    rows(&csv)[1][column].parse().unwrap()
}

#[test]
fn sonar_takes_the_issues_mode_flag() {
    let dir = scratch::dir("offline", "sonar-mode");
    let log = dir.join("serial.log");
    // Object at (0.1, 0.5) m, 20 °C, sensor 2's TRIG blocked: t1 = 2·d1/v, t2 = (d1 + d2)/v.
    std::fs::write(&log, "HC,1,3138.07,3025.85\n").unwrap();
    let x_m = |flags: &[&str]| sonar_first_row(&dir, &log, flags, 3);
    let bistatic = x_m(&["--mode", "bistatic"]);
    assert!((bistatic - 0.1).abs() < 1e-4, "{bistatic}");
    assert_eq!(x_m(&["--hcsr04-mode", "bistatic"]), bistatic);
    assert!((x_m(&[]) - 0.1).abs() > 0.01, "monostatic is the default");
    let help = cobotsense(&["sonar", "--help"]);
    let help = String::from_utf8_lossy(&help.stdout);
    assert!(
        help.contains("--hcsr04-mode") && help.contains("--mode"),
        "{help}"
    );
}

#[test]
fn sonar_reads_a_plate_with_the_plane_target() {
    let dir = scratch::dir("offline", "sonar-target");
    let log = dir.join("serial.log");
    // A plate 0.3 m ahead, facing the pair, 20 °C: each sensor hears its perpendicular, d1 = d2 = 0.3 m,
    // t = 2·0.3 m / 343.2146 m/s = 1748.18 µs.
    std::fs::write(&log, "HC,1,1748.18,1748.18\n").unwrap();
    let distance_m = |flags: &[&str]| sonar_first_row(&dir, &log, flags, 5);
    let plane = distance_m(&["--target", "plane"]);
    assert!((plane - 0.3).abs() < 1e-4, "{plane}");
    // The point model puts the echo where the two 0.3 m circles meet: sqrt(0.3² - 0.1²) = 0.2828 m.
    let point = distance_m(&[]);
    assert!((point - 0.28284).abs() < 1e-4, "{point}");
    assert_eq!(distance_m(&["--target", "point"]), point);
    let output = cobotsense_fails(&[
        "sonar",
        "--input",
        "/dev/null",
        "--target",
        "wall",
        "--csv",
        "x.csv",
    ]);
    assert!(output.contains("point, plane"), "{output}");
}

#[test]
fn sonar_error_budget_from_a_file() {
    let dir = scratch::dir("offline", "sonar-budget");
    let log = dir.join("serial.log");
    std::fs::write(&log, "HC,1,2971.3,2971.3\n").unwrap();
    let d_d_m = |flags: &[&str]| sonar_first_row(&dir, &log, flags, 6);
    let default = d_d_m(&[]);
    // Only the 3 mm resolution left: ΔD = sqrt((d1/2D)² + (d2/2D)²)·3 mm = 2.16 mm at (0, 0.5).
    let budget = dir.join("budget.json");
    std::fs::write(
        &budget,
        r#"{"timing_us": 0, "baseline_m": 0, "axis_angle_deg": 0, "temp_c": 0}"#,
    )
    .unwrap();
    let resolution_only = d_d_m(&["--error-budget", budget.to_str().unwrap()]);
    assert!(
        (resolution_only - 0.003 * 0.509902 / 0.5 / 2f64.sqrt()).abs() < 1e-6,
        "{resolution_only}"
    );
    assert!(resolution_only < default, "{resolution_only} vs {default}");
    std::fs::write(&budget, r#"{"timing_us": -1}"#).unwrap();
    let refused_csv = dir.join("refused.csv");
    let output = Command::new(env!("CARGO_BIN_EXE_cobotsense"))
        .args([
            "sonar",
            "--input",
            log.to_str().unwrap(),
            "--csv",
            refused_csv.to_str().unwrap(),
        ])
        .args(["--error-budget", budget.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(!output.status.success());
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(
        stderr.contains("timing_us must be a finite number >= 0"),
        "{stderr}"
    );
}

#[test]
fn pose_log_to_csv_with_and_without_jump_correction() {
    let dir = scratch::dir("offline", "pose");
    // Facing boards 400 mm apart at 20 °C: t_ij from the geometry, to 0.01 µs as boards send them;
    // a one-period jump (25 µs) on pair 22 of sample 30.
    let layout = TofGeometry::default().layout().unwrap();
    let truth = pose_from_xyz_rpy([10.0, -5.0, 400.0], [180.0, 0.0, 0.0]);
    let speed_mm_us = speed_of_sound_m_s(20.0) / 1000.0;
    let times = distances_at_mm(&layout, &truth).map(|l| l / speed_mm_us);
    let mut lines = Vec::new();
    for seq in 0..60 {
        let mut t = times;
        if seq == 30 {
            t[4] += 25.0;
        }
        let fields: Vec<String> = t.iter().map(|v| format!("{v:.2}")).collect();
        lines.push(format!("TOF,{seq},{},20.0", fields.join(",")));
        lines.push(format!("HC,{seq},2971,2971"));
    }
    let log = dir.join("serial.log");
    std::fs::write(&log, lines.join("\n")).unwrap();
    let csv = dir.join("pose.csv");
    cobotsense(&[
        "pose",
        "--input",
        log.to_str().unwrap(),
        "--csv",
        csv.to_str().unwrap(),
    ]);
    let corrected = rows(&csv);
    assert_eq!(
        corrected[0].join(","),
        "seq,x_mm,y_mm,z_mm,roll_deg,pitch_deg,yaw_deg,rms_mm,valid"
    );
    assert_eq!(corrected.len(), 61);
    let error_mm = |row: &Vec<String>| {
        let xyz: Vec<f64> = row[1..4].iter().map(|v| v.parse().unwrap()).collect();
        ((xyz[0] - 10.0).powi(2) + (xyz[1] + 5.0).powi(2) + (xyz[2] - 400.0).powi(2)).sqrt()
    };
    assert!(
        corrected[1..]
            .iter()
            .all(|r| r[8] == "true" && error_mm(r) < 0.05),
        "jump not corrected"
    );

    let raw = dir.join("raw.csv");
    cobotsense(&[
        "pose",
        "--input",
        log.to_str().unwrap(),
        "--csv",
        raw.to_str().unwrap(),
        "--no-unwrap",
    ]);
    let raw = rows(&raw);
    let disturbed = raw[31][8] == "false" || error_mm(&raw[31]) > 2.0;
    assert!(disturbed, "without correction the jump must show: {:?}", raw[31]);
}

#[test]
fn pose_in_the_parts_frames_applies_the_geometry_files_transforms() {
    let dir = scratch::dir("offline", "pose-parts");
    let layout = TofGeometry::default().layout().unwrap();
    let truth = pose_from_xyz_rpy([10.0, -5.0, 400.0], [180.0, 0.0, 0.0]);
    let speed_mm_us = speed_of_sound_m_s(20.0) / 1000.0;
    let times: Vec<String> = distances_at_mm(&layout, &truth)
        .iter()
        .map(|l| format!("{:.4}", l / speed_mm_us))
        .collect();
    let log = dir.join("serial.log");
    std::fs::write(&log, format!("TOF,1,{},20.0\n", times.join(","))).unwrap();
    // T^EB: the emitter board's origin at x = +100 mm in part E's frame.
    let geometry = dir.join("board.json");
    std::fs::write(
        &geometry,
        r#"{"part_e_from_emitter": [1,0,0,100, 0,1,0,0, 0,0,1,0, 0,0,0,1]}"#,
    )
    .unwrap();
    let pose_row = |frame: &str| {
        let csv = dir.join(format!("{frame}.csv"));
        cobotsense(&[
            "pose",
            "--input",
            log.to_str().unwrap(),
            "--geometry",
            geometry.to_str().unwrap(),
            "--frame",
            frame,
            "--csv",
            csv.to_str().unwrap(),
        ]);
        let row = rows(&csv).remove(1);
        assert_eq!(row[8], "true");
        row[1..7]
            .iter()
            .map(|v| v.parse::<f64>().unwrap())
            .collect::<Vec<_>>()
    };
    let (board, parts) = (pose_row("board"), pose_row("parts"));
    assert!((board[0] - 10.0).abs() < 0.01, "{board:?}");
    assert!(
        (parts[0] - board[0] - 100.0).abs() < 1e-6,
        "{parts:?} vs {board:?}"
    );
    for c in 1..6 {
        assert!((parts[c] - board[c]).abs() < 1e-6, "{parts:?} vs {board:?}");
    }
}

#[test]
fn experiments_write_csv_svg_and_summary() {
    let dir = scratch::dir("offline", "experiments");
    for (name, header) in [
        ("sonar-accuracy", "true_m,n,mean_m,std_m,dD_m,seed_eq3_mean_m"),
        ("sonar-step", "t_s,D_m,dD_m,valid,true_D_m"),
        ("tof-static-noise", "t_s,x_mm,y_mm,z_mm,pose"),
        ("tof-sawtooth", "t_s,z_mm,true_z_mm"),
        ("tof-linearity", "true_mm,measured_mm,error_mm,nonlinearity_pct"),
        ("tof-fov", "distance_mm,max_angle_deg"),
        ("tof-histogram", "bin_mm,count"),
    ] {
        let output = cobotsense(&["experiment", name, "--out", dir.to_str().unwrap()]);
        let stdout = String::from_utf8_lossy(&output.stdout);
        assert!(stdout.starts_with(name), "{stdout}");
        let svg = std::fs::read_to_string(dir.join(format!("{name}.svg"))).unwrap();
        assert!(svg.starts_with("<svg") && !svg.contains("NaN"));
        let summary = std::fs::read_to_string(dir.join(format!("{name}.summary.txt"))).unwrap();
        assert!(summary.starts_with(name), "{summary}");
        let table = rows(&dir.join(format!("{name}.csv")));
        assert_eq!(table[0].join(","), header);
        assert!(table.len() > 5);
        // No empty cells in the TOF board's tables.
        if name.starts_with("tof-") {
            assert!(table.iter().all(|r| r.iter().all(|f| !f.is_empty())), "{name}");
        }
    }
    // Fig. 3a: the histogram's counts are its 4200 records.
    let histogram = rows(&dir.join("tof-histogram.csv"));
    let records: u64 = histogram
        .iter()
        .skip(1)
        .map(|r| r[1].parse::<u64>().unwrap())
        .sum();
    assert_eq!(records, 4200);
    // Fig. 8: both poses.
    let noise = rows(&dir.join("tof-static-noise.csv"));
    for pose in ["on-axis", "fig8"] {
        assert!(noise.iter().filter(|r| r[4] == pose).count() > 500, "{pose}");
    }
    let accuracy = rows(&dir.join("sonar-accuracy.csv"));
    for row in accuracy.iter().skip(1).filter(|r| !r[2].is_empty()) {
        let (truth, mean, error): (f64, f64, f64) = (
            row[0].parse().unwrap(),
            row[2].parse().unwrap(),
            row[4].parse().unwrap(),
        );
        assert!((mean - truth).abs() < 3.0 * error, "{row:?}");
    }
    // The seed's flat object: the simulator's plate, read by the plane model, lands on the truth too.
    let plate = dir.join("plate");
    let plate_arg = plate.to_str().unwrap();
    cobotsense(&[
        "experiment",
        "sonar-accuracy",
        "--target",
        "plane",
        "--out",
        plate_arg,
    ]);
    let accuracy = rows(&plate.join("sonar-accuracy.csv"));
    let rows_with_data = accuracy.iter().skip(1).filter(|r| !r[2].is_empty()).count();
    assert!(rows_with_data >= 8, "{accuracy:?}");
    for row in accuracy.iter().skip(1).filter(|r| !r[2].is_empty()) {
        let (truth, mean): (f64, f64) = (row[0].parse().unwrap(), row[2].parse().unwrap());
        assert!((mean - truth).abs() < 0.003, "{row:?}");
    }
}

#[test]
fn bad_arguments_are_clear_errors_and_write_nothing() {
    let csv = scratch::dir("offline", "bad-arguments").join("out.csv");
    let csv_arg = csv.to_str().unwrap();
    let stderr = cobotsense_fails(&["sonar", "--input", "/nonexistent.log", "--csv", csv_arg]);
    assert!(stderr.contains("cannot open /nonexistent.log"), "{stderr}");
    let stderr = cobotsense_fails(&[
        "pose",
        "--input",
        "/dev/null",
        "--baseline-m=-1",
        "--csv",
        csv_arg,
    ]);
    assert!(stderr.contains("--baseline-m must be a positive"), "{stderr}");
    assert!(!csv.exists(), "a refused run wrote {}", csv.display());
}
