//! Seed 003 Fig. 4: one emitter-receiver pair moved along the axis over the board's range; the median
//! measured distance at each true distance, its error and its non-linearity (error / true distance).
//! Only distances where the pair heard something make rows.

use super::pair_distance::{PAIR_11, measured_distance_mm, true_distance_mm};
use super::simulated::{SimulatedRun, UnparsedLine};
use super::{Report, Table, median};
use crate::chart::{Chart, Series, Style};
use crate::protocol::{TofSample, TofTruth};
use crate::sim::tof_sweeps::AXIAL_SWEEP_SAMPLES;
use crate::ultrasonic::tof::Layout;
/// Seed 003's bounds: non-linearity under 1 % above 20 mm and under 0.1 % above 300 mm.
pub(crate) const SEED_BOUNDS: [(f64, f64); 2] = [(20.0, 1.0), (300.0, 0.1)];

/// One true distance's records.
#[derive(Debug, Clone, PartialEq)]
struct Step {
    true_mm: f64,
    /// The distances the pair measured (records with an edge).
    measured_mm: Vec<f64>,
}

/// One row: true, median measured, error (mm), non-linearity (%).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct LinearityRow {
    pub true_mm: f64,
    pub measured_mm: f64,
    pub error_mm: f64,
    pub nonlinearity_pct: f64,
}

#[derive(Debug, Clone, PartialEq, Default)]
pub struct TofLinearity {
    steps: Vec<Step>,
}

impl TofLinearity {
    /// Adds a record with the pair at `true_mm` (`None`: no edge); a new true distance starts a step.
    pub(crate) fn push(&mut self, true_mm: f64, measured_mm: Option<f64>) {
        let step = super::step_at(
            &mut self.steps,
            true_mm,
            |s| s.true_mm,
            || Step {
                true_mm,
                measured_mm: Vec::new(),
            },
        );
        step.measured_mm.extend(measured_mm);
    }

    /// Adds pair 11 of `sample`, taken with the receiver at `truth`.
    pub fn push_sample(&mut self, layout: &Layout, truth: &TofTruth, sample: &TofSample) {
        if let Some(true_mm) = true_distance_mm(layout, truth, PAIR_11) {
            self.push(true_mm, measured_distance_mm(layout, sample, PAIR_11));
        }
    }

    /// The distances where the pair heard something, in order.
    pub(crate) fn rows(&self) -> Vec<LinearityRow> {
        self.steps
            .iter()
            .filter_map(|step| {
                let measured_mm = median(&step.measured_mm)?;
                let error_mm = measured_mm - step.true_mm;
                Some(LinearityRow {
                    true_mm: step.true_mm,
                    measured_mm,
                    error_mm,
                    nonlinearity_pct: 100.0 * error_mm / step.true_mm,
                })
            })
            .collect()
    }

    /// The largest |non-linearity| at or above `from_mm`, %.
    pub(crate) fn worst_pct_from(&self, from_mm: f64) -> f64 {
        self.rows()
            .iter()
            .filter(|r| r.true_mm >= from_mm)
            .map(|r| r.nonlinearity_pct.abs())
            .fold(0.0, f64::max)
    }

    pub fn report(&self) -> Report {
        let rows = self.rows();
        let mut table = Table::new(&["true_mm", "measured_mm", "error_mm", "nonlinearity_pct"]);
        for row in &rows {
            table.push(vec![
                row.true_mm.to_string(),
                format!("{:.4}", row.measured_mm),
                format!("{:.4}", row.error_mm),
                format!("{:.4}", row.nonlinearity_pct),
            ]);
        }
        let unheard: Vec<String> = self
            .steps
            .iter()
            .filter(|s| s.measured_mm.is_empty())
            .map(|s| format!("{}", s.true_mm))
            .collect();
        let unheard = if unheard.is_empty() {
            String::new()
        } else {
            format!("; nothing received at {} mm", unheard.join(", "))
        };
        let chart = Chart {
            title: "Seed 003 Fig. 4: pair 11's measured distance against the true distance".into(),
            x_label: "true distance (mm)".into(),
            y_label: "measured distance (mm)".into(),
            series: vec![
                Series {
                    name: "measured (median)".into(),
                    style: Style::Points,
                    points: rows.iter().map(|r| (r.true_mm, r.measured_mm, 0.0)).collect(),
                },
                Series {
                    name: "ideal".into(),
                    style: Style::Line,
                    points: rows.iter().map(|r| (r.true_mm, r.true_mm, 0.0)).collect(),
                },
            ],
        };
        let range = match (rows.first(), rows.last()) {
            (Some(first), Some(last)) => format!("{}-{} mm", first.true_mm, last.true_mm),
            _ => "nothing received".to_owned(),
        };
        let [(near_mm, near_pct), (far_mm, far_pct)] = SEED_BOUNDS;
        Report {
            table,
            chart,
            summary: format!(
                "tof-linearity: pair 11 over {range}{unheard}: worst non-linearity {:.3} % from {near_mm} mm, {:.3} % from {far_mm} mm (seed 003 Fig. 4: under {near_pct} % above 2 cm, under {far_pct} % above 30 cm)",
                self.worst_pct_from(near_mm),
                self.worst_pct_from(far_mm),
            ),
        }
    }
}

/// One pass of the axial sweep (`tof_sweeps`): pair 11's records at each distance.
pub fn simulate(run: &mut SimulatedRun) -> Result<Report, UnparsedLine> {
    let mut linearity = TofLinearity::default();
    for _ in 0..AXIAL_SWEEP_SAMPLES {
        let record = run.next_tof()?;
        linearity.push_sample(run.layout(), &record.truth, &record.sample);
    }
    Ok(linearity.report())
}
