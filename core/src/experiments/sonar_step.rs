//! Seed 000 exp. 2: the object steps from one distance to another; distance against time (seed Fig. 4),
//! the mean update time, and how long after the step the reading is within 2ΔD of the new distance.

use super::simulated::{SimulatedRun, UnparsedLine};
use super::{Report, Table, csv_field, mean_std};
use crate::chart::{Chart, Series, Style};
use crate::protocol::{Hcsr04Sample, Message};
use crate::sim::Truth;

/// Seconds of the simulated run: the `step` scenario moves the object at 5 s.
pub(crate) const STEP_RUN_S: f64 = 10.0;
/// Where the `step` scenario's object ends up, m.
pub(crate) const STEP_TO_M: f64 = 1.0;

#[derive(Debug, Clone, PartialEq)]
pub struct SonarStep {
    /// The distance after the step, m.
    after_m: f64,
    table: Table,
    measured: Vec<(f64, f64, f64)>,
    truth: Vec<(f64, f64, f64)>,
    valid_times: Vec<f64>,
    /// When the step happened, s: the truth changing (simulator) or `mark_step` (by hand).
    step_at_s: Option<f64>,
    settled_after_s: Option<f64>,
}

impl SonarStep {
    pub fn new(after_m: f64) -> Self {
        Self {
            after_m,
            table: Table::new(&["t_s", "D_m", "dD_m", "valid", "true_D_m"]),
            measured: Vec::new(),
            truth: Vec::new(),
            valid_times: Vec::new(),
            step_at_s: None,
            settled_after_s: None,
        }
    }

    /// The object was moved at `t_s` (live hardware, no truth in the samples).
    pub fn mark_step(&mut self, t_s: f64) {
        self.step_at_s.get_or_insert(t_s);
    }

    pub fn step_at_s(&self) -> Option<f64> {
        self.step_at_s
    }

    /// Adds the sample seen at `t_s` (s from the experiment's start), with the true distance if known.
    pub fn push(&mut self, t_s: f64, true_m: Option<f64>, sample: &Hcsr04Sample) {
        self.table.push(vec![
            t_s.to_string(),
            csv_field(sample.distance_m),
            csv_field(sample.distance_err_m),
            sample.valid.to_string(),
            csv_field(true_m),
        ]);
        if let Some(true_m) = true_m {
            if self.step_at_s.is_none() && (true_m - self.after_m).abs() < 1e-9 {
                self.step_at_s = Some(t_s);
            }
            self.truth.push((t_s, true_m, 0.0));
        }
        if let (true, Some(d)) = (sample.valid, sample.distance_m) {
            self.measured.push((t_s, d, 0.0));
            self.valid_times.push(t_s);
            let error = sample.distance_err_m.unwrap_or(0.0);
            if let Some(step_at_s) = self.step_at_s
                && self.settled_after_s.is_none()
                && (d - self.after_m).abs() <= 2.0 * error
            {
                self.settled_after_s = Some(t_s - step_at_s);
            }
        }
    }

    pub fn report(&self) -> Report {
        let intervals: Vec<f64> = self.valid_times.windows(2).map(|w| w[1] - w[0]).collect();
        let (update_s, _) = mean_std(&intervals);
        let chart = Chart {
            title: format!("Seed 000 exp. 2: step to {:.0} cm", self.after_m * 100.0),
            x_label: "time (s)".into(),
            y_label: "D (m)".into(),
            series: vec![
                Series {
                    name: "measured D".into(),
                    style: Style::Points,
                    points: self.measured.clone(),
                },
                Series {
                    name: "true D".into(),
                    style: Style::Line,
                    points: self.truth.clone(),
                },
            ],
        };
        let settled = match (self.step_at_s, self.settled_after_s) {
            (None, _) => "no step seen".to_owned(),
            (Some(_), None) => "never".to_owned(),
            (Some(_), Some(s)) => format!("{:.0} ms", s * 1000.0),
        };
        Report {
            table: self.table.clone(),
            chart,
            summary: format!(
                "sonar-step: mean update time {:.1} ms, within 2ΔD of {:.1} m after the step: {settled}",
                update_s * 1000.0,
                self.after_m
            ),
        }
    }
}

/// `STEP_RUN_S` of the `step` scenario (0.5 m, moved to `STEP_TO_M` from 5 s on).
pub fn simulate(run: &mut SimulatedRun) -> Result<Report, UnparsedLine> {
    let mut step = SonarStep::new(STEP_TO_M);
    loop {
        let (t_s, truth, message) = run.next_sample()?;
        if t_s > STEP_RUN_S {
            return Ok(step.report());
        }
        if let (Truth::Sonar(truth), Message::Hcsr04(sample)) = (truth, message) {
            step.push(t_s, Some(truth.distance_m), &sample);
        }
    }
}
