//! One byte source (serial port, simulator, replay) -> framed lines -> parsed readings -> samples.
//! Bad lines are counted and reported (at most once a second per source), never forwarded.

use std::sync::Arc;

use cobotsense_core::pipeline::Pipeline;
use cobotsense_core::protocol::{Level, Message};
use cobotsense_core::serial::{LineFramer, parse_line};

use crate::fanout::Fanout;

/// Minimum time between two bad-line reports from one source.
const REPORT_EVERY_NS: u64 = 1_000_000_000;

pub struct Ingest {
    name: String,
    framer: LineFramer,
    pipeline: Pipeline,
    fanout: Arc<Fanout>,
    last_report_ns: Option<u64>,
}

impl Ingest {
    pub fn new(name: String, pipeline: Pipeline, fanout: Arc<Fanout>) -> Self {
        Self {
            name,
            framer: LineFramer::new(),
            pipeline,
            fanout,
            last_report_ns: None,
        }
    }

    /// Feeds bytes received at `t_ns`; `emit` gets one sample per complete good line.
    pub fn feed(&mut self, bytes: &[u8], t_ns: u64, mut emit: impl FnMut(Message)) {
        let mut problems = Vec::new();
        let (pipeline, fanout) = (&mut self.pipeline, &self.fanout);
        let name = &self.name;
        self.framer.push(bytes, |framed| {
            if let Ok(line) = framed {
                fanout.record_raw(name, line, t_ns);
            }
            let parsed = framed
                .map_err(|error| (error.to_string(), error.code()))
                .and_then(|line| parse_line(line).map_err(|e| (e.to_string(), e.code())));
            fanout.count_line(parsed.is_ok());
            match parsed {
                Ok(line) => emit(pipeline.sample(&line, t_ns)),
                Err(problem) => problems.push(problem),
            }
        });
        if let Some((problem, code)) = problems.last() {
            self.report(t_ns, problem, code);
        }
    }

    /// Forgets a half-received line (after a disconnect it would never complete).
    pub fn reset(&mut self) {
        self.framer.reset();
    }

    fn report(&mut self, t_ns: u64, problem: &str, code: &str) {
        if self
            .last_report_ns
            .is_some_and(|last| t_ns.saturating_sub(last) < REPORT_EVERY_NS)
        {
            return;
        }
        self.last_report_ns = Some(t_ns);
        tracing::warn!(source = %self.name, problem, "bad serial line");
        let status = self.fanout.coded_status(
            Level::Warning,
            format!("{}: bad line: {problem}", self.name),
            None,
            Some(self.name.clone()),
            0,
            Some(code),
        );
        self.fanout.publish(status);
    }
}
