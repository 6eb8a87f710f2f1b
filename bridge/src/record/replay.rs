//! `--replay FILE [--speed X]`: the raw lines of a recording fed through the live pipeline at their
//! recorded pace (scaled by the speed), keeping their recorded receive times.

use std::collections::HashMap;
use std::path::Path;
use std::sync::Arc;
use std::time::Duration;

use anyhow::{Context, Result, bail};
use cobotsense_core::pipeline::Pipeline;
use cobotsense_core::protocol::Level;
use serde::Deserialize;
use tokio::time::Instant;

use crate::hub::Hub;
use crate::ingest::Ingest;

/// One raw line of a recording.
#[derive(Debug, Clone, PartialEq)]
pub struct RecordedLine {
    pub topic: String,
    pub t_ns: u64,
    pub line: String,
}

#[derive(Deserialize)]
struct RawRecord {
    line: String,
    t_ns: u64,
}

/// The raw `/serial/...` lines of an MCAP file, in time order.
pub fn read_raw_lines(path: &Path) -> Result<Vec<RecordedLine>> {
    let bytes =
        std::fs::read(path).with_context(|| format!("cannot read the recording {}", path.display()))?;
    let not_mcap = || format!("{} is not an MCAP file (or is damaged)", path.display());
    let stream = mcap::MessageStream::new(&bytes).with_context(not_mcap)?;
    let mut lines = Vec::new();
    for message in stream {
        let message = message.with_context(not_mcap)?;
        if !message.channel.topic.starts_with("/serial/") {
            continue;
        }
        let record: RawRecord = serde_json::from_slice(&message.data).with_context(|| {
            format!(
                "{}: a {} message is not a serial line record",
                path.display(),
                message.channel.topic
            )
        })?;
        lines.push(RecordedLine {
            topic: message.channel.topic.clone(),
            t_ns: record.t_ns,
            line: record.line,
        });
    }
    if lines.is_empty() {
        bail!(
            "{} holds no /serial/... channel: nothing to replay",
            path.display()
        );
    }
    lines.sort_by_key(|line| line.t_ns);
    Ok(lines)
}

/// Plays `lines` once, from when the first page connects, then says so.
pub async fn run(hub: Arc<Hub>, lines: Vec<RecordedLine>, pipeline: Pipeline, speed: f64) {
    hub.first_client().await;
    let mut ingests: HashMap<String, Ingest> = HashMap::new();
    let first_ns = lines.first().map_or(0, |line| line.t_ns);
    let start = Instant::now();
    for recorded in lines {
        let offset_s = (recorded.t_ns - first_ns) as f64 * 1e-9 / speed;
        tokio::time::sleep_until(start + Duration::from_secs_f64(offset_s)).await;
        let ingest = ingests
            .entry(recorded.topic.clone())
            .or_insert_with(|| Ingest::new(recorded.topic.clone(), pipeline.clone(), hub.clone()));
        let mut bytes = recorded.line.into_bytes();
        bytes.push(b'\n');
        ingest.feed(&bytes, recorded.t_ns, |message| hub.publish(message));
    }
    let done = hub.status(Level::Info, "replay finished".to_owned(), None, None, 0);
    hub.publish(done);
}
