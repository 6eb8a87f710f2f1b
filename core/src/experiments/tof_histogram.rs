//! Seed 003 Fig. 3a: one pair's distance held still, 4200 records (samples in which the pair heard
//! its emitter; a sample without an edge is no record); their histogram and standard deviation, of all
//! records and of those within 4 mm of the median (the one-period jumps, 8.6 mm off, left out).

use super::pair_distance::{PAIR_11, measured_distance_mm};
use super::simulated::{SimulatedRun, UnparsedLine};
use super::{Report, Table, mean_std, median};
use crate::chart::{Chart, Series, Style};
use crate::protocol::TofSample;
use crate::ultrasonic::tof::Layout;

/// Records, as seed 003 took.
pub const RECORDS: usize = 4200;
/// The histogram's bin width, mm.
pub(crate) const BIN_MM: f64 = 0.2;
/// Records this close to the median are jump-free (7.5σ of the noise; a jump is a wavelength, 8.6 mm).
pub(crate) const JUMP_FREE_WITHIN_MM: f64 = 4.0;
/// Seed 003's standard deviation, mm.
pub(crate) const SEED_SIGMA_MM: f64 = 0.53;
/// Samples the simulated run waits for its records at most (a pair that never hears ends it).
const MAX_SAMPLES: usize = 4 * RECORDS;

#[derive(Debug, Clone, PartialEq, Default)]
pub struct TofHistogram {
    records_mm: Vec<f64>,
}

impl TofHistogram {
    /// Adds one record (ignored once `RECORDS` are in).
    pub(crate) fn push(&mut self, distance_mm: f64) {
        if !self.is_full() && distance_mm.is_finite() {
            self.records_mm.push(distance_mm);
        }
    }

    /// Adds pair 11 of `sample` when it heard its emitter (a sample without an edge is no record).
    pub fn push_sample(&mut self, layout: &Layout, sample: &TofSample) {
        if let Some(distance) = measured_distance_mm(layout, sample, PAIR_11) {
            self.push(distance);
        }
    }

    pub fn is_full(&self) -> bool {
        self.records_mm.len() >= RECORDS
    }

    pub fn len(&self) -> usize {
        self.records_mm.len()
    }

    pub fn is_empty(&self) -> bool {
        self.records_mm.is_empty()
    }

    /// (bin centre mm, count): consecutive bins of `BIN_MM` on a grid through 0, from the lowest
    /// record's to the highest's.
    pub(crate) fn bins(&self) -> Vec<(f64, usize)> {
        let index = |d: f64| (d / BIN_MM).floor() as i64;
        let (Some(low), Some(high)) = (
            self.records_mm.iter().copied().map(index).min(),
            self.records_mm.iter().copied().map(index).max(),
        ) else {
            return Vec::new();
        };
        let mut counts = vec![0; (high - low + 1) as usize];
        for d in &self.records_mm {
            counts[(index(*d) - low) as usize] += 1;
        }
        counts
            .into_iter()
            .enumerate()
            .map(|(i, count)| (((low + i as i64) as f64 + 0.5) * BIN_MM, count))
            .collect()
    }

    /// (mean, std) of all records and of the jump-free ones, with the jump-free count.
    pub(crate) fn stats(&self) -> ((f64, f64), (f64, f64), usize) {
        let centre = median(&self.records_mm).unwrap_or(0.0);
        let jump_free: Vec<f64> = self
            .records_mm
            .iter()
            .copied()
            .filter(|d| (d - centre).abs() <= JUMP_FREE_WITHIN_MM)
            .collect();
        (mean_std(&self.records_mm), mean_std(&jump_free), jump_free.len())
    }

    pub fn report(&self) -> Report {
        let bins = self.bins();
        let mut table = Table::new(&["bin_mm", "count"]);
        for (centre, count) in &bins {
            table.push(vec![format!("{centre:.1}"), count.to_string()]);
        }
        let ((mean, sigma_all), (_, sigma), jump_free) = self.stats();
        let chart = Chart {
            title: format!("Seed 003 Fig. 3a: pair 11's distance over {} records", self.len()),
            x_label: "distance (mm)".into(),
            y_label: "records per 0.2 mm".into(),
            series: vec![Series {
                name: format!("σ {sigma:.3} mm without jumps"),
                style: Style::Points,
                points: bins.iter().map(|(c, n)| (*c, *n as f64, 0.0)).collect(),
            }],
        };
        Report {
            table,
            chart,
            summary: format!(
                "tof-histogram: {} records of pair 11 at {mean:.2} mm: σ {sigma:.3} mm over the {jump_free} within {JUMP_FREE_WITHIN_MM} mm of the median, {sigma_all:.3} mm over all (one-period jumps: {}) (seed 003 Fig. 3a: σ {SEED_SIGMA_MM} mm over {RECORDS})",
                self.len(),
                self.len() - jump_free
            ),
        }
    }
}

/// The receiver held still (`static`): pair 11's first `RECORDS` records.
pub fn simulate(run: &mut SimulatedRun) -> Result<Report, UnparsedLine> {
    let mut histogram = TofHistogram::default();
    for _ in 0..MAX_SAMPLES {
        if histogram.is_full() {
            break;
        }
        let record = run.next_tof()?;
        histogram.push_sample(run.layout(), &record.sample);
    }
    Ok(histogram.report())
}
