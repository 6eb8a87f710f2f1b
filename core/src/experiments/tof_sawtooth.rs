//! Seed 003 Fig. 6: the receiver moved back and forth along the axis; measured z against the truth.

use super::simulated::{SimulatedRun, UnparsedLine};
use super::{Report, SAWTOOTH_S, Table, mean_std};
use crate::chart::{Chart, Series, Style};
use crate::protocol::TofSample;

#[derive(Debug, Clone, PartialEq, Default)]
pub struct TofSawtooth {
    /// (t, measured z, true z), mm.
    samples: Vec<(f64, f64, f64)>,
}

impl TofSawtooth {
    /// Adds the sample seen at `t_s` with its true z (mm); invalid poses are left out.
    pub fn push(&mut self, t_s: f64, true_z_mm: f64, sample: &TofSample) {
        if let (true, Some(xyz)) = (sample.valid, sample.xyz_mm) {
            self.samples.push((t_s, xyz[2], true_z_mm));
        }
    }

    pub fn report(&self) -> Report {
        let mut table = Table::new(&["t_s", "z_mm", "true_z_mm"]);
        for (t_s, z, truth) in &self.samples {
            table.push(vec![t_s.to_string(), z.to_string(), truth.to_string()]);
        }
        let errors: Vec<f64> = self.samples.iter().map(|s| s.1 - s.2).collect();
        let (bias, std) = mean_std(&errors);
        let chart = Chart {
            title: "Seed 003 Fig. 6: triangle motion along the axis".into(),
            x_label: "time (s)".into(),
            y_label: "z (mm)".into(),
            series: vec![
                Series {
                    name: "measured z".into(),
                    style: Style::Line,
                    points: self.samples.iter().map(|s| (s.0, s.1, 0.0)).collect(),
                },
                Series {
                    name: "true z".into(),
                    style: Style::Line,
                    points: self.samples.iter().map(|s| (s.0, s.2, 0.0)).collect(),
                },
            ],
        };
        Report {
            table,
            chart,
            summary: format!(
                "tof-sawtooth: z error {bias:.2} ± {std:.2} mm over {} samples",
                self.samples.len()
            ),
        }
    }
}

/// `SAWTOOTH_S` of the `triangle` motion, measured z against the true z.
pub fn simulate(run: &mut SimulatedRun) -> Result<Report, UnparsedLine> {
    let mut sawtooth = TofSawtooth::default();
    loop {
        let record = run.next_tof()?;
        if record.t_s > SAWTOOTH_S {
            return Ok(sawtooth.report());
        }
        sawtooth.push(record.t_s, record.truth.xyz_mm[2], &record.sample);
    }
}
