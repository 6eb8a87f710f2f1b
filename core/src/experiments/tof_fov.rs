//! Seed 003 Fig. 5: at each initial distance the receiver is moved sideways without re-orientation; the
//! widest angle (of the receiver seen from the emitters, off the axis) at which pair 11 still hears its
//! emitter. Only distances where something was received make rows. The summary and the chart give the
//! widest angle of a valid pose too (all nine channels heard and fitted), which the board's size narrows.

use super::pair_distance::{PAIR_11, measured_distance_mm};
use super::simulated::{SimulatedRun, UnparsedLine};
use super::{Report, Table};
use crate::chart::{Chart, Series, Style};
use crate::protocol::{TofSample, TofTruth};
use crate::sim::tof_sweeps::LATERAL_SWEEP_SAMPLES;
use crate::ultrasonic::tof::Layout;

/// What seed 003 reads off Fig. 5: (distance mm, widest angle degrees).
pub(crate) const SEED_ANGLES: [(f64, f64); 2] = [(100.0, 71.0), (410.0, 45.0)];

/// One initial distance's widest angles so far, degrees.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Widest {
    distance_mm: f64,
    /// Pair 11 received.
    pair_deg: Option<f64>,
    /// A valid pose.
    pose_deg: Option<f64>,
}

#[derive(Debug, Clone, PartialEq, Default)]
pub struct TofFov {
    /// In the order met.
    widest: Vec<Widest>,
}

/// The wider of a widest angle so far and `angle_deg`, when `seen`.
fn widen(widest: Option<f64>, angle_deg: f64, seen: bool) -> Option<f64> {
    match (widest, seen) {
        (Some(a), true) => Some(a.max(angle_deg)),
        (None, true) => Some(angle_deg),
        (widest, false) => widest,
    }
}

impl TofFov {
    /// Adds a sample with the receiver `angle_deg` off the axis at `distance_mm` (axial): pair 11
    /// `received` or not, the pose `valid` or not; a new distance starts a new row.
    pub(crate) fn push(&mut self, distance_mm: f64, angle_deg: f64, received: bool, valid: bool) {
        let last = super::step_at(
            &mut self.widest,
            distance_mm,
            |w| w.distance_mm,
            || Widest {
                distance_mm,
                pair_deg: None,
                pose_deg: None,
            },
        );
        last.pair_deg = widen(last.pair_deg, angle_deg, received);
        last.pose_deg = widen(last.pose_deg, angle_deg, valid);
    }

    /// Adds `sample`, taken with the receiver at `truth`: its axial distance, its angle off the axis
    /// (to a thousandth of a degree, the scenario's angles off the pose's rounding), pair 11 heard or not.
    pub fn push_sample(&mut self, layout: &Layout, truth: &TofTruth, sample: &TofSample) {
        let [x, y, z] = truth.xyz_mm;
        let angle_deg = (x.hypot(y).atan2(z).to_degrees() * 1e3).round() / 1e3;
        let received = measured_distance_mm(layout, sample, PAIR_11).is_some();
        self.push((z * 1e3).round() / 1e3, angle_deg, received, sample.valid);
    }

    /// (distance mm, widest angle degrees) where pair 11 received something.
    pub(crate) fn rows(&self) -> Vec<(f64, f64)> {
        self.widest
            .iter()
            .filter_map(|w| w.pair_deg.map(|a| (w.distance_mm, a)))
            .collect()
    }

    /// (distance mm, widest angle degrees) where a pose was valid.
    pub fn pose_rows(&self) -> Vec<(f64, f64)> {
        self.widest
            .iter()
            .filter_map(|w| w.pose_deg.map(|a| (w.distance_mm, a)))
            .collect()
    }

    pub fn report(&self) -> Report {
        let rows = self.rows();
        let mut table = Table::new(&["distance_mm", "max_angle_deg"]);
        for (distance, angle) in &rows {
            table.push(vec![distance.to_string(), angle.to_string()]);
        }
        let pose_rows = self.pose_rows();
        let at = |rows: &[(f64, f64)], mm: f64| {
            rows.iter()
                .find(|r| (r.0 - mm).abs() < 1e-9)
                .map_or("nothing".to_owned(), |r| format!("{:.1}°", r.1))
        };
        let seed: Vec<String> = SEED_ANGLES
            .iter()
            .map(|(mm, deg)| format!("{deg}° at {mm} mm"))
            .collect();
        let chart = Chart {
            title: "Seed 003 Fig. 5: widest receiving angle, receiver moved sideways".into(),
            x_label: "initial (axial) distance (mm)".into(),
            y_label: "widest angle (degrees)".into(),
            series: vec![
                Series {
                    name: "pair 11".into(),
                    style: Style::Line,
                    points: rows.iter().map(|r| (r.0, r.1, 0.0)).collect(),
                },
                Series {
                    name: "a valid pose".into(),
                    style: Style::Line,
                    points: pose_rows.iter().map(|r| (r.0, r.1, 0.0)).collect(),
                },
            ],
        };
        Report {
            table,
            chart,
            summary: format!(
                "tof-fov: pair 11's widest angle {} at 100 mm, {} at 410 mm, over {} distances; a valid pose's {} at 100 mm, {} at 410 mm (seed 003 Fig. 5: {}, under 44° for longer distances)",
                at(&rows, 100.0),
                at(&rows, 410.0),
                rows.len(),
                at(&pose_rows, 100.0),
                at(&pose_rows, 410.0),
                seed.join(", ")
            ),
        }
    }
}

/// One pass of the lateral sweep (`tof_sweeps`): whether pair 11 hears, and the pose is valid, at each
/// distance and angle.
pub fn simulate(run: &mut SimulatedRun) -> Result<TofFov, UnparsedLine> {
    let mut fov = TofFov::default();
    for _ in 0..LATERAL_SWEEP_SAMPLES {
        let record = run.next_tof()?;
        fov.push_sample(run.layout(), &record.truth, &record.sample);
    }
    Ok(fov)
}
