//! Recording to MCAP (Foxglove opens it) and to a plain serial log, and replaying a recording through the
//! live pipeline.
//!
//! Channels (docs/recordings.md): `/serial/<port>` carries every raw line as received (`{"line","t_ns"}`);
//! `/hcsr04`, `/tof`, `/status` carry the `/ws` JSON, `/sonar/position` and `/tof/transform` the
//! Foxglove views of them ([`crate::channels`]). Each has a JSON Schema. Replay re-parses the raw
//! channels, so a replay is computed exactly as the live run was.
//!
//! `--record-profile ros2` writes MCAP's ROS 2 profile instead ([`ros2`]): the samples and statuses as
//! ROS 2 messages (CDR), no raw lines and no JSON channel.

mod mcap_file;
mod mcap_writer;
mod raw_lines;
mod raw_log;
mod recorded_messages;
mod replay;
pub mod ros2;

pub use raw_lines::read_raw_lines;
pub use recorded_messages::read_recorded_messages;
pub use replay::Replay;

use std::path::Path;

use anyhow::Result;
use cobotsense_core::protocol::Message;
use cobotsense_core::ultrasonic::sonar::SonarGeometry;

/// What `--record` writes (`--record-profile`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, clap::ValueEnum)]
pub enum RecordProfile {
    /// Raw lines and the `/ws` JSON with JSON Schemas (replays; opens in Foxglove).
    #[default]
    Json,
    /// MCAP's ROS 2 profile: ROS 2 messages in CDR (`ros2 bag play`, Foxglove); does not replay.
    Ros2,
}

/// The MCAP file of `--record`, in its profile.
enum McapSink {
    Json(mcap_file::McapRecording),
    Ros2(ros2::Ros2Recording),
}

/// The topic of a source's raw lines: `/serial/` and the port's file name (`ttyUSB0`, `simulator`).
pub fn raw_topic(source: &str) -> String {
    let name = Path::new(source)
        .file_name()
        .map_or(source.into(), |n| n.to_string_lossy());
    format!("/serial/{name}")
}

/// Everything `--record` and `--raw-log` write; each sink is optional.
pub struct Recorder {
    mcap: Option<McapSink>,
    raw_log: Option<raw_log::RawLog>,
}

impl Recorder {
    /// `None` when neither file is asked for. `sonar` gives the ROS 2 profile's `Range` its cone and
    /// rated range.
    pub fn create(
        mcap: Option<&Path>,
        profile: RecordProfile,
        sonar: &SonarGeometry,
        raw_log: Option<&Path>,
    ) -> Result<Option<Self>> {
        if mcap.is_none() && raw_log.is_none() {
            return Ok(None);
        }
        let mcap = match (mcap, profile) {
            (None, _) => None,
            (Some(path), RecordProfile::Json) => {
                Some(McapSink::Json(mcap_file::McapRecording::create(path)?))
            }
            (Some(path), RecordProfile::Ros2) => Some(McapSink::Ros2(ros2::Ros2Recording::create(
                path,
                ros2::RangeSpec::of(sonar),
            )?)),
        };
        Ok(Some(Self {
            mcap,
            raw_log: raw_log.map(raw_log::RawLog::create).transpose()?,
        }))
    }

    /// One raw line from `source` as received at `t_ns`.
    pub fn raw_line(&mut self, source: &str, line: &[u8], t_ns: u64) -> Result<()> {
        if let Some(log) = &mut self.raw_log {
            log.line(line)?;
        }
        match &mut self.mcap {
            Some(McapSink::Json(mcap)) => mcap.raw_line(source, line, t_ns),
            Some(McapSink::Ros2(_)) | None => Ok(()),
        }
    }

    /// A derived message (sample or status) as sent on `/ws`.
    pub fn message(&mut self, message: &Message, json: &str) -> Result<()> {
        match &mut self.mcap {
            Some(McapSink::Json(mcap)) => mcap.message(message, json),
            Some(McapSink::Ros2(mcap)) => mcap.message(message),
            None => Ok(()),
        }
    }

    /// Completes the files (MCAP summary and footer).
    pub fn finish(&mut self) -> Result<()> {
        if let Some(log) = &mut self.raw_log {
            log.flush()?;
        }
        match &mut self.mcap {
            Some(McapSink::Json(mcap)) => mcap.finish(),
            Some(McapSink::Ros2(mcap)) => mcap.finish(),
            None => Ok(()),
        }
    }
}
