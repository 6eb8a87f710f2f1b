//! Seed 000 exp. 1: the object at 10..100 cm, 10 measurements at each distance; mean ± ΔD against the
//! true distance (seed Fig. 3), beside the seed's eq. 3 for comparison.

use super::simulated::{SimulatedRun, UnparsedLine};
use super::{Report, Table, csv_field, mean_std};
use crate::chart::{Chart, Series, Style};
use crate::protocol::{Hcsr04Sample, Message};
use crate::sim::Truth;
use crate::ultrasonic::sonar::seed_000;

/// The distances the seed measured at, m.
pub const DISTANCES_M: [f64; 10] = [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0];
/// Measurements per distance.
pub const PER_STEP: usize = 10;

/// One distance's measurements.
#[derive(Debug, Clone, PartialEq)]
pub struct AccuracyStep {
    pub true_m: f64,
    /// Samples taken (valid or not).
    pub pings: usize,
    /// Valid samples: (D, ΔD, seed eq. 3 D).
    pub valid: Vec<(f64, f64, f64)>,
}

#[derive(Debug, Clone, PartialEq, Default)]
pub struct SonarAccuracy {
    steps: Vec<AccuracyStep>,
}

impl SonarAccuracy {
    /// Adds a sample taken with the object at `true_m`; a new true distance starts a new step.
    pub fn push(&mut self, true_m: f64, sample: &Hcsr04Sample) {
        let step = super::step_at(
            &mut self.steps,
            true_m,
            |s| s.true_m,
            || AccuracyStep {
                true_m,
                pings: 0,
                valid: Vec::new(),
            },
        );
        step.pings += 1;
        let theta = 15f64.to_radians();
        if let (true, Some(d), Some(e), Some(d1), Some(d2)) = (
            sample.valid,
            sample.distance_m,
            sample.distance_err_m,
            sample.d1_m,
            sample.d2_m,
        ) {
            step.valid.push((d, e, seed_000::distance_eq3_m(d1, d2, theta)));
        }
    }

    pub fn steps(&self) -> &[AccuracyStep] {
        &self.steps
    }

    /// Samples taken at the current distance.
    pub fn pings_in_step(&self) -> usize {
        self.steps.last().map_or(0, |s| s.pings)
    }

    pub fn report(&self) -> Report {
        let mut table = Table::new(&["true_m", "n", "mean_m", "std_m", "dD_m", "seed_eq3_mean_m"]);
        let (mut measured, mut seed_eq3, mut ideal, mut unseen) = (vec![], vec![], vec![], vec![]);
        let mut worst_error_m: f64 = 0.0;
        for step in &self.steps {
            let samples = &step.valid;
            let n = samples.len().max(1) as f64;
            let (mean, std) = mean_std(&samples.iter().map(|s| s.0).collect::<Vec<_>>());
            let error = samples.iter().map(|s| s.1).sum::<f64>() / n;
            let eq3 = samples.iter().map(|s| s.2).sum::<f64>() / n;
            let has = !samples.is_empty();
            table.push(vec![
                step.true_m.to_string(),
                samples.len().to_string(),
                csv_field(has.then_some(mean)),
                csv_field((samples.len() > 1).then_some(std)),
                csv_field(has.then_some(error)),
                csv_field(has.then_some(eq3)),
            ]);
            if has {
                measured.push((step.true_m, mean, error));
                seed_eq3.push((step.true_m, eq3, 0.0));
                worst_error_m = worst_error_m.max((mean - step.true_m).abs());
            } else {
                unseen.push(format!("{:.1}", step.true_m));
            }
            ideal.push((step.true_m, step.true_m, 0.0));
        }
        let unseen = if unseen.is_empty() {
            String::new()
        } else {
            format!(
                "; no valid pair at {} m (the object is outside a beam there)",
                unseen.join(", ")
            )
        };
        let chart = Chart {
            title: format!("Seed 000 exp. 1: HC-SR04 pair, {PER_STEP} measurements per distance"),
            x_label: "true distance D (m)".into(),
            y_label: "measured D (m)".into(),
            series: vec![
                Series {
                    name: "mean ± ΔD (this project)".into(),
                    style: Style::ErrorBars,
                    points: measured,
                },
                Series {
                    name: "ideal".into(),
                    style: Style::Line,
                    points: ideal,
                },
                Series {
                    name: "seed eq. 3 (wrong physics)".into(),
                    style: Style::Points,
                    points: seed_eq3,
                },
            ],
        };
        Report {
            table,
            chart,
            summary: format!(
                "sonar-accuracy: worst |mean - true| = {:.1} mm over the seen distances{unseen}",
                worst_error_m * 1000.0
            ),
        }
    }
}

/// The `sweep`'s 10 distances, `PER_STEP` pings each.
pub fn simulate(run: &mut SimulatedRun) -> Result<SonarAccuracy, UnparsedLine> {
    let mut accuracy = SonarAccuracy::default();
    let mut pings = 0;
    while pings < DISTANCES_M.len() * PER_STEP {
        if let (_, Truth::Sonar(truth), Message::Hcsr04(sample)) = run.next_sample()? {
            pings += 1;
            accuracy.push(truth.distance_m, &sample);
        }
    }
    Ok(accuracy)
}
