//! Recording to MCAP (Foxglove opens it) and to a plain serial log, and replaying a recording through the
//! live pipeline.
//!
//! Channels (docs/recordings.md): `/serial/<port>` carries every raw line as received (`{"line","t_ns"}`);
//! `/hcsr04`, `/tof`, `/status` carry the `/ws` JSON, `/sonar/position` and `/tof/transform` the
//! Foxglove views of them ([`crate::channels`]). Each has a JSON Schema. Replay re-parses the raw
//! channels, so a replay is computed exactly as the live run was.

mod mcap_file;
mod raw_lines;
mod raw_log;
mod replay;

pub use raw_lines::read_raw_lines;
pub use replay::Replay;

use std::path::Path;

use anyhow::Result;
use cobotsense_core::protocol::Message;

/// The topic of a source's raw lines: `/serial/` and the port's file name (`ttyUSB0`, `simulator`).
pub fn raw_topic(source: &str) -> String {
    let name = Path::new(source)
        .file_name()
        .map_or(source.into(), |n| n.to_string_lossy());
    format!("/serial/{name}")
}

/// Everything `--record` and `--raw-log` write; each sink is optional.
pub struct Recorder {
    mcap: Option<mcap_file::McapRecording>,
    raw_log: Option<raw_log::RawLog>,
}

impl Recorder {
    /// `None` when neither file is asked for.
    pub fn create(mcap: Option<&Path>, raw_log: Option<&Path>) -> Result<Option<Self>> {
        if mcap.is_none() && raw_log.is_none() {
            return Ok(None);
        }
        Ok(Some(Self {
            mcap: mcap.map(mcap_file::McapRecording::create).transpose()?,
            raw_log: raw_log.map(raw_log::RawLog::create).transpose()?,
        }))
    }

    /// One raw line from `source` as received at `t_ns`.
    pub fn raw_line(&mut self, source: &str, line: &[u8], t_ns: u64) -> Result<()> {
        if let Some(log) = &mut self.raw_log {
            log.line(line)?;
        }
        match &mut self.mcap {
            Some(mcap) => mcap.raw_line(source, line, t_ns),
            None => Ok(()),
        }
    }

    /// A derived message (sample or status) as sent on `/ws`.
    pub fn message(&mut self, message: &Message, json: &str) -> Result<()> {
        match &mut self.mcap {
            Some(mcap) => mcap.message(message, json),
            None => Ok(()),
        }
    }

    /// Completes the files (MCAP summary and footer).
    pub fn finish(&mut self) -> Result<()> {
        if let Some(log) = &mut self.raw_log {
            log.flush()?;
        }
        match &mut self.mcap {
            Some(mcap) => mcap.finish(),
            None => Ok(()),
        }
    }
}
