//! Seed 004 Table 1: the point cloud view at several frame rates; achieved FPS, processing time and
//! refresh delay per rate, beside the seed's Python figures.

use super::{Report, Table};
use crate::chart::{Chart, Series, Style};

/// Seed 004 Table 1 and its text: input frame rate (FPS), mean processing time (ms), image refresh delay
/// (ms) and point cloud refresh rate (FPS, not given at 40 FPS) of its Python loop.
pub const SEED_TABLE_1: [(f64, f64, f64, Option<f64>); 7] = [
    (15.0, 53.0, 72.0, Some(10.0)),
    (20.0, 62.0, 87.0, Some(13.0)),
    (25.0, 77.0, 104.0, Some(17.0)),
    (30.0, 92.0, 123.0, Some(20.0)),
    (35.0, 111.0, 141.0, Some(22.0)),
    (40.0, 136.0, 164.0, None),
    (50.0, 176.0, 203.0, Some(27.0)),
];

/// One input frame rate's measurements.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CloudRateRow {
    /// The frame rate the view was asked for (the seed's input stream rate).
    pub target_fps: f64,
    /// Point cloud refreshes per second achieved.
    pub fps: f64,
    pub build_ms: f64,
    pub render_ms: f64,
    pub refresh_delay_ms: f64,
    pub points: usize,
}

#[derive(Debug, Clone, PartialEq, Default)]
pub struct CloudRates {
    rows: Vec<CloudRateRow>,
}

impl CloudRates {
    pub fn push(&mut self, row: CloudRateRow) {
        self.rows.push(row);
    }

    pub fn rows(&self) -> &[CloudRateRow] {
        &self.rows
    }

    pub fn report(&self) -> Report {
        let mut table = Table::new(&[
            "target_fps",
            "cloud_fps",
            "build_ms",
            "render_ms",
            "processing_ms",
            "refresh_delay_ms",
            "points",
        ]);
        for r in &self.rows {
            table.push(vec![
                r.target_fps.to_string(),
                format!("{:.2}", r.fps),
                format!("{:.3}", r.build_ms),
                format!("{:.3}", r.render_ms),
                format!("{:.3}", r.build_ms + r.render_ms),
                format!("{:.1}", r.refresh_delay_ms),
                r.points.to_string(),
            ]);
        }
        let chart = Chart {
            title: "Seed 004 Table 1: processing time and refresh delay against frame rate".into(),
            x_label: "input frame rate (FPS)".into(),
            y_label: "ms".into(),
            series: vec![
                Series {
                    name: "processing (build + render, this project)".into(),
                    style: Style::Line,
                    points: self
                        .rows
                        .iter()
                        .map(|r| (r.target_fps, r.build_ms + r.render_ms, 0.0))
                        .collect(),
                },
                Series {
                    name: "refresh delay (this project)".into(),
                    style: Style::Line,
                    points: self
                        .rows
                        .iter()
                        .map(|r| (r.target_fps, r.refresh_delay_ms, 0.0))
                        .collect(),
                },
                Series {
                    name: "processing (seed, Python)".into(),
                    style: Style::Points,
                    points: SEED_TABLE_1.iter().map(|&(f, p, _, _)| (f, p, 0.0)).collect(),
                },
                Series {
                    name: "refresh delay (seed, Python)".into(),
                    style: Style::Points,
                    points: SEED_TABLE_1.iter().map(|&(f, _, d, _)| (f, d, 0.0)).collect(),
                },
            ],
        };
        let worst = self
            .rows
            .iter()
            .map(|r| r.build_ms + r.render_ms)
            .fold(0.0, f64::max);
        Report {
            table,
            chart,
            summary: format!(
                "cloud-rates: {} rates, processing at most {worst:.2} ms per frame (seed 004: 53-176 ms at 15-50 FPS)",
                self.rows.len()
            ),
        }
    }
}
