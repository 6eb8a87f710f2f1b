//! A sensor experiment's source on the simulator: its lines through the same parser and pipeline as a
//! live port's, with the truth beside each sample (what `cobotsense experiment` and the figures in
//! docs/ultrasonic.md run).

use super::Kind;
use crate::pipeline::Pipeline;
use crate::protocol::{Message, TofSample, TofTruth};
use crate::serial::{LineError, parse_line};
use crate::sim::{Scenario, Simulator, Truth};
use crate::ultrasonic::sonar::{ErrorBudget, SonarGeometry};
use crate::ultrasonic::tof::{GeometryError, Layout, TofGeometry};

/// A simulator line the parser refused (a bug in the simulator, never bad input).
#[derive(Debug, thiserror::Error)]
#[error("simulator line {line:?}: {source}")]
pub struct UnparsedLine {
    pub line: String,
    pub source: LineError,
}

/// The simulator feeding the pipeline.
#[derive(Debug)]
pub struct SimulatedRun {
    simulator: Simulator,
    pipeline: Pipeline,
    layout: Layout,
}

/// One TOF sample of a run, with its truth.
#[derive(Debug, Clone)]
pub struct TofRecord {
    /// Simulated seconds since the simulator started.
    pub t_s: f64,
    pub truth: TofTruth,
    pub sample: TofSample,
}

impl SimulatedRun {
    /// `layout` is the TOF board's, as `simulator` and `pipeline` were made with.
    pub fn new(simulator: Simulator, pipeline: Pipeline, layout: Layout) -> Self {
        Self {
            simulator,
            pipeline,
            layout,
        }
    }

    /// `cobotsense experiment KIND --seed SEED` with the default sensors (the figures docs/ultrasonic.md
    /// quotes).
    pub fn with_default_sensors(kind: Kind, seed: u64) -> Result<Self, GeometryError> {
        let layout = TofGeometry::default().layout()?;
        let sonar = SonarGeometry::default();
        Ok(Self::new(
            Simulator::new(kind.sim_config(seed), sonar, layout.clone()),
            Pipeline::new(sonar, ErrorBudget::default(), layout.clone(), true),
            layout,
        ))
    }

    /// The next line's sample: (simulated seconds, truth, message).
    pub(crate) fn next_sample(&mut self) -> Result<(f64, Truth, Message), UnparsedLine> {
        let line = self.simulator.next_line();
        let parsed = parse_line(line.text.as_bytes()).map_err(|source| UnparsedLine {
            line: line.text.clone(),
            source,
        })?;
        Ok((
            line.at_ns as f64 * 1e-9,
            line.truth,
            self.pipeline.sample(&parsed, line.at_ns),
        ))
    }

    /// The next TOF sample (the pair's lines in between are passed over).
    pub(crate) fn next_tof(&mut self) -> Result<TofRecord, UnparsedLine> {
        loop {
            if let (t_s, Truth::Tof(truth), Message::Tof(sample)) = self.next_sample()? {
                return Ok(TofRecord {
                    t_s,
                    truth,
                    sample: *sample,
                });
            }
        }
    }

    /// Switches both boards to `scenario` from their next sample on.
    pub(crate) fn set_scenario(&mut self, scenario: Scenario) {
        self.simulator.set_scenario(scenario);
    }

    pub(crate) fn layout(&self) -> &Layout {
        &self.layout
    }
}
