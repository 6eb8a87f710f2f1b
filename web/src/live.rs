//! The live sensor data the page shows: latest samples, short histories for the plots, update rates.
//! Plain state, updated per message and testable natively; on wasm32, `Live` holds it as the page's
//! signals and routes each message from the bridge into it (`live/signals.rs`).

use std::collections::VecDeque;

use cobotsense_core::protocol::{Hcsr04Sample, Status, TofSample};

#[cfg(target_arch = "wasm32")]
mod signals;
#[cfg(target_arch = "wasm32")]
pub use signals::Live;

/// Seconds of history the scrolling plots keep.
pub const HISTORY_S: f64 = 10.0;

/// A value over time (t in seconds), oldest first, trimmed to a window.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct History {
    points: VecDeque<(f64, f64)>,
}

impl History {
    pub fn push(&mut self, t_s: f64, value: f64) {
        self.points.push_back((t_s, value));
        while self.points.front().is_some_and(|(t, _)| t_s - t > HISTORY_S) {
            self.points.pop_front();
        }
    }

    pub fn points(&self) -> impl Iterator<Item = (f64, f64)> + '_ {
        self.points.iter().copied()
    }

    pub fn last_t(&self) -> Option<f64> {
        self.points.back().map(|(t, _)| *t)
    }

    /// (min, max) of the values, `None` when empty.
    pub fn range(&self) -> Option<(f64, f64)> {
        self.points.iter().fold(None, |range, &(_, v)| match range {
            None => Some((v, v)),
            Some((lo, hi)) => Some((lo.min(v), hi.max(v))),
        })
    }

    /// Standard deviation of the values in the window (seed 003 Fig. 8), `None` below 2 points.
    pub fn std(&self) -> Option<f64> {
        let n = self.points.len();
        if n < 2 {
            return None;
        }
        let mean = self.points.iter().map(|(_, v)| v).sum::<f64>() / n as f64;
        Some((self.points.iter().map(|(_, v)| (v - mean).powi(2)).sum::<f64>() / (n - 1) as f64).sqrt())
    }
}

/// Messages per second over the last two seconds.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Rate {
    times: VecDeque<f64>,
}

impl Rate {
    pub fn tick(&mut self, t_s: f64) {
        self.times.push_back(t_s);
        while self.times.front().is_some_and(|t| t_s - t > 2.0) {
            self.times.pop_front();
        }
    }

    pub fn hz(&self) -> f64 {
        match (self.times.front(), self.times.back()) {
            (Some(first), Some(last)) if last > first => (self.times.len() - 1) as f64 / (last - first),
            _ => 0.0,
        }
    }
}

fn seconds(t_ns: u64) -> f64 {
    t_ns as f64 * 1e-9
}

#[derive(Debug, Clone, Default, PartialEq)]
pub struct SonarView {
    pub latest: Option<Hcsr04Sample>,
    /// The last sample with a position, so one missed echo does not blank the readout.
    pub last_valid: Option<Hcsr04Sample>,
    pub distance_m: History,
    pub rate: Rate,
    pub samples: u64,
    pub no_echo: u64,
}

impl SonarView {
    pub fn push(&mut self, sample: Hcsr04Sample) {
        let t_s = seconds(sample.t_ns);
        self.samples += 1;
        self.rate.tick(t_s);
        if sample.t1_us == Some(0.0) || sample.t2_us == Some(0.0) {
            self.no_echo += 1;
        }
        if let (true, Some(distance)) = (sample.valid, sample.distance_m) {
            self.distance_m.push(t_s, distance);
            self.last_valid = Some(sample.clone());
        }
        self.latest = Some(sample);
    }
}

#[derive(Debug, Clone, Default, PartialEq)]
pub struct TofView {
    pub latest: Option<TofSample>,
    /// The last sample with a valid pose, so one bad frame does not blank the readout.
    pub last_valid: Option<TofSample>,
    /// x, y, z in mm.
    pub position_mm: [History; 3],
    pub rate: Rate,
    pub samples: u64,
    pub invalid: u64,
    pub jumps_corrected: u64,
}

impl TofView {
    pub fn push(&mut self, sample: TofSample) {
        let t_s = seconds(sample.t_ns);
        self.samples += 1;
        self.rate.tick(t_s);
        self.jumps_corrected += sample.corrected_periods.iter().filter(|p| **p != 0).count() as u64;
        match (sample.valid, sample.xyz_mm) {
            (true, Some(xyz)) => {
                for (history, value) in self.position_mm.iter_mut().zip(xyz) {
                    history.push(t_s, value);
                }
                self.last_valid = Some(sample.clone());
            }
            _ => self.invalid += 1,
        }
        self.latest = Some(sample);
    }
}

/// The last status line from the bridge.
pub type LastStatus = Option<Status>;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn history_keeps_ten_seconds_and_measures_spread() {
        let mut history = History::default();
        for n in 0..2000 {
            history.push(f64::from(n) * 0.01, if n % 2 == 0 { 1.0 } else { 3.0 });
        }
        let first = history.points().next().unwrap().0;
        assert!((history.last_t().unwrap() - first - HISTORY_S).abs() < 0.011);
        assert_eq!(history.range(), Some((1.0, 3.0)));
        assert!((history.std().unwrap() - 1.0).abs() < 0.01);
    }

    #[test]
    fn a_missed_echo_keeps_the_last_valid_reading() {
        use cobotsense_core::pipeline::Pipeline;
        use cobotsense_core::protocol::Message;
        use cobotsense_core::serial::parse_line;
        let layout = cobotsense_core::ultrasonic::tof::TofGeometry::default()
            .layout()
            .unwrap();
        let mut pipeline = Pipeline::new(Default::default(), Default::default(), layout, true);
        let mut view = SonarView::default();
        for (n, line) in ["HC,1,2915,2915,20", "HC,2,0,2915,20"].iter().enumerate() {
            let Message::Hcsr04(sample) = pipeline.sample(&parse_line(line.as_bytes()).unwrap(), n as u64)
            else {
                panic!("not a sonar sample");
            };
            view.push(sample);
        }
        assert_eq!((view.samples, view.no_echo), (2, 1));
        assert!(!view.latest.as_ref().unwrap().valid);
        let held = view.last_valid.as_ref().unwrap();
        assert_eq!(held.seq, Some(1));
        assert!(
            (held.distance_m.unwrap() - 0.5).abs() < 0.01,
            "{:?}",
            held.distance_m
        );
    }

    #[test]
    fn rate_counts_messages_per_second() {
        let mut rate = Rate::default();
        for n in 0..300 {
            rate.tick(f64::from(n) / 60.0);
        }
        assert!((rate.hz() - 60.0).abs() < 0.5, "{}", rate.hz());
    }
}
