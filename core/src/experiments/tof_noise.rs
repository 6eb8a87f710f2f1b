//! Seed 003 Fig. 8: the receiver held still; standard deviation of X, Y, Z over the run.

use super::{Report, Table, mean_std};
use crate::chart::{Chart, Series, Style};
use crate::protocol::TofSample;

/// What seed 003 measured: std of X, Y, Z, mm.
pub const SEED_STD_MM: [f64; 3] = [1.10, 0.96, 0.83];

#[derive(Debug, Clone, PartialEq, Default)]
pub struct TofStaticNoise {
    samples: Vec<(f64, [f64; 3])>,
}

impl TofStaticNoise {
    /// Adds the sample seen at `t_s`; invalid poses are left out.
    pub fn push(&mut self, t_s: f64, sample: &TofSample) {
        if let (true, Some(xyz)) = (sample.valid, sample.xyz_mm) {
            self.samples.push((t_s, xyz));
        }
    }

    pub fn len(&self) -> usize {
        self.samples.len()
    }

    pub fn is_empty(&self) -> bool {
        self.samples.is_empty()
    }

    /// (mean, std) of X, Y, Z, mm.
    pub fn stats(&self) -> [(f64, f64); 3] {
        [0, 1, 2].map(|a| mean_std(&self.samples.iter().map(|s| s.1[a]).collect::<Vec<_>>()))
    }

    pub fn report(&self) -> Report {
        let mut table = Table::new(&["t_s", "x_mm", "y_mm", "z_mm"]);
        for (t_s, xyz) in &self.samples {
            table.push(vec![
                t_s.to_string(),
                xyz[0].to_string(),
                xyz[1].to_string(),
                xyz[2].to_string(),
            ]);
        }
        let stats = self.stats();
        let series = ["X", "Y", "Z"]
            .iter()
            .enumerate()
            .map(|(a, name)| Series {
                name: format!("{name} - mean, std {:.2} mm", stats[a].1),
                style: Style::Line,
                // Shifted apart for clarity, as in the seed's figure.
                points: self
                    .samples
                    .iter()
                    .map(|s| (s.0, s.1[a] - stats[a].0 + 20.0 * (1.0 - a as f64), 0.0))
                    .collect(),
            })
            .collect();
        let chart = Chart {
            title: "Seed 003 Fig. 8: static noise of the TOF board's position".into(),
            x_label: "time (s)".into(),
            y_label: "position - mean, offset (mm)".into(),
            series,
        };
        Report {
            table,
            chart,
            summary: format!(
                "tof-static-noise: std X {:.2} mm, Y {:.2} mm, Z {:.2} mm over {} samples (seed 003 measured {:.2}, {:.2}, {:.2} mm)",
                stats[0].1,
                stats[1].1,
                stats[2].1,
                self.samples.len(),
                SEED_STD_MM[0],
                SEED_STD_MM[1],
                SEED_STD_MM[2]
            ),
        }
    }
}
