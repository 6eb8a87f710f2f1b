//! Parsed serial readings -> `/ws` samples with their derived values. The one path every source
//! (serial port, simulator, replay) goes through, so they cannot disagree.

use crate::protocol::{Hcsr04Sample, Message, TofSample};
use crate::serial::Line;
use crate::ultrasonic::sonar::{self, ErrorBudget, SonarFix, SonarGeometry};
use crate::ultrasonic::sound::measured_air_temp_c;
use crate::ultrasonic::tof::{Layout, TofSolver, pose};

/// Sensor configuration and the state that carries from sample to sample (TOF jump history).
#[derive(Debug, Clone)]
pub struct Pipeline {
    sonar_geometry: SonarGeometry,
    budget: ErrorBudget,
    tof: TofSolver,
}

impl Pipeline {
    pub fn new(
        sonar_geometry: SonarGeometry,
        budget: ErrorBudget,
        tof_layout: Layout,
        unwrap_jumps: bool,
    ) -> Self {
        Self {
            sonar_geometry,
            budget,
            tof: TofSolver::new(tof_layout, unwrap_jumps),
        }
    }

    /// The sample for `line`, received at `t_ns` (ns since the Unix epoch).
    pub fn sample(&mut self, line: &Line, t_ns: u64) -> Message {
        match *line {
            Line::Hcsr04 {
                seq,
                t1_us,
                t2_us,
                temp_c,
            } => {
                let fix = sonar::solve_times(&self.sonar_geometry, &self.budget, t1_us, t2_us, temp_c);
                Message::Hcsr04(sonar_sample(
                    Some(seq),
                    t_ns,
                    Some(t1_us),
                    Some(t2_us),
                    temp_c,
                    &fix,
                ))
            }
            Line::PlainCm { d1_cm, d2_cm } => {
                // One plain distance is a single sensor: no position, but the distance is still shown.
                let fix = match d2_cm {
                    Some(d2_cm) => sonar::solve_distances(
                        &self.sonar_geometry,
                        &self.budget,
                        d1_cm / 100.0,
                        d2_cm / 100.0,
                    ),
                    None => single_distance(d1_cm / 100.0),
                };
                Message::Hcsr04(sonar_sample(None, t_ns, None, None, None, &fix))
            }
            Line::Tof {
                seq,
                times_us,
                temp_c,
            } => Message::Tof(Box::new(self.tof_sample(seq, t_ns, times_us, temp_c))),
        }
    }

    fn tof_sample(&mut self, seq: u32, t_ns: u64, times_us: [f64; 9], temp_c: Option<f64>) -> TofSample {
        let fix = self
            .tof
            .solve_in_sequence(seq, &times_us, temp_c, t_ns as f64 * 1e-9);
        let board = fix.emitter_from_receiver;
        TofSample {
            seq,
            t_ns,
            tof_us: times_us,
            temp_c,
            temp_assumed: measured_air_temp_c(temp_c).is_none(),
            emitter_from_receiver: board.as_ref().map(pose::row_major),
            xyz_mm: board.map(|p| p.translation.vector.into()),
            rpy_deg: board.map(|p| pose::roll_pitch_yaw_deg(&p.rotation.to_rotation_matrix())),
            rms_mm: fix.rms_mm,
            sigma_xyz_mm: fix.position_sigma_mm(),
            corrected_periods: fix.corrected_periods,
            valid: fix.valid(),
            problem: fix.problem.map(|problem| problem.to_string()),
            problem_code: fix.problem.map(|problem| problem.code().to_owned()),
            truth: None,
            cell: None,
        }
    }
}

/// A one-sensor reading: its distance only (a pair is needed for a position).
fn single_distance(d1_m: f64) -> SonarFix {
    SonarFix {
        d1_m: Some(d1_m),
        d2_m: None,
        x_m: None,
        y_m: None,
        distance_m: None,
        distance_error: None,
        in_beam: false,
        problem: Some(sonar::SonarProblem::NoEcho { sensor: 2 }),
    }
}

fn sonar_sample(
    seq: Option<u32>,
    t_ns: u64,
    t1_us: Option<f64>,
    t2_us: Option<f64>,
    temp_c: Option<f64>,
    fix: &SonarFix,
) -> Hcsr04Sample {
    Hcsr04Sample {
        seq,
        t_ns,
        t1_us,
        t2_us,
        temp_c,
        temp_assumed: measured_air_temp_c(temp_c).is_none() && t1_us.is_some(),
        d1_m: fix.d1_m,
        d2_m: fix.d2_m,
        x_m: fix.x_m,
        y_m: fix.y_m,
        distance_m: fix.distance_m,
        distance_err_m: fix.distance_error.map(|error| error.total_m),
        valid: fix.valid(),
        in_beam: fix.in_beam,
        problem: fix.problem.map(|problem| problem.to_string()),
        problem_code: fix.problem.map(|problem| problem.code().to_owned()),
        truth: None,
        cell: None,
    }
}

#[cfg(all(test, not(target_arch = "wasm32")))]
#[allow(
    clippy::unwrap_used,
    clippy::expect_used,
    reason = "tests: a panic is a failed test with its message"
)]
mod tests {
    use super::*;
    use crate::serial::parse_line;
    use crate::ultrasonic::tof::TofGeometry;

    /// The JSON with every number rounded to 1e-6: the snapshot pins the wire format and values to a
    /// micrometre, not the last bits of the solver's floating point.
    fn rounded(json: &str) -> String {
        fn round(value: &mut serde_json::Value) {
            match value {
                serde_json::Value::Number(n) if n.is_f64() => {
                    let x = n.as_f64().unwrap_or_default();
                    *value = serde_json::json!((x * 1e6).round() / 1e6 + 0.0);
                }
                serde_json::Value::Array(items) => items.iter_mut().for_each(round),
                serde_json::Value::Object(fields) => fields.values_mut().for_each(round),
                _ => {}
            }
        }
        let mut value: serde_json::Value = serde_json::from_str(json).unwrap();
        round(&mut value);
        value.to_string()
    }

    fn json_for(line: &str) -> String {
        let mut pipeline = Pipeline::new(
            SonarGeometry::default(),
            ErrorBudget::default(),
            TofGeometry::default().layout().unwrap(),
            true,
        );
        pipeline
            .sample(&parse_line(line.as_bytes()).unwrap(), 1_765_000_000_000_000_000)
            .to_json()
    }

    #[test]
    fn hcsr04_wire_format_is_pinned() {
        insta::assert_snapshot!(rounded(&json_for("HC,42,2972,2972,21.5")));
    }

    #[test]
    fn hcsr04_without_temperature_or_echo_is_null_not_nan() {
        let json = json_for("HC,43,0,2972");
        assert!(json.contains(r#""temp_c":null,"temp_assumed":true"#), "{json}");
        assert!(
            json.contains(r#""D_m":null"#) && json.contains(r#""valid":false"#),
            "{json}"
        );
        assert!(!json.contains("NaN"));
        insta::assert_snapshot!(json);
    }

    #[test]
    fn plain_cm_lines_have_distances_and_null_times() {
        let json = json_for("50.99,50.99");
        assert!(
            json.contains(r#""seq":null"#) && json.contains(r#""t1_us":null"#),
            "{json}"
        );
        assert!(json.contains(r#""d1_m":0.5099"#), "{json}");
    }

    #[test]
    fn tof_wire_format_is_pinned() {
        // The receiver 400 mm in front, facing, 20 mm to the side: times to 0.01 µs, as boards send them.
        let layout = TofGeometry::default().layout().unwrap();
        let truth = pose::pose_from_xyz_rpy([20.0, 0.0, 400.0], [180.0, 0.0, 0.0]);
        let speed_mm_us = crate::ultrasonic::sound::speed_of_sound_m_s(20.0) / 1000.0;
        let times = crate::ultrasonic::tof::calibrate::distances_at_mm(&layout, &truth)
            .map(|l| format!("{:.2}", l / speed_mm_us));
        let json = json_for(&format!("TOF,7,{},20.0", times.join(",")));
        assert!(json.contains(r#""valid":true"#), "{json}");
        insta::assert_snapshot!(rounded(&json));
    }

    #[test]
    fn tof_with_a_degenerate_layout_of_distances_is_invalid() {
        let json = json_for("TOF,8,1171,1171,1171,1171,1171,1171,1171,1171,1171");
        assert!(
            json.contains(r#""valid":false"#) && json.contains(r#""xyz_mm":null"#),
            "{json}"
        );
    }
}
