//! Reading the raw serial lines back out of an MCAP recording (the input of `--replay` and `export`).
//! Self-contained (no `crate::` paths), so the fuzz harness (`bridge/examples/fuzz/`) reads recordings
//! with this very code.

use std::path::Path;

use anyhow::{Context, Result, bail};
use serde::Deserialize;

#[path = "mcap_check.rs"]
mod mcap_check;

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
    parse_raw_lines(&bytes, path)
}

/// `Err` unless every length in the MCAP bytes fits its record (before the `mcap` crate parses them).
pub fn check_mcap(bytes: &[u8], path: &Path) -> Result<()> {
    mcap_check::check(bytes).map_err(|problem| {
        anyhow::anyhow!(
            "{} is not an MCAP file (or is damaged): {problem}",
            path.display()
        )
    })
}

/// The raw `/serial/...` lines of MCAP bytes (`path` names them in errors), in time order.
pub fn parse_raw_lines(bytes: &[u8], path: &Path) -> Result<Vec<RecordedLine>> {
    let not_mcap = || format!("{} is not an MCAP file (or is damaged)", path.display());
    check_mcap(bytes, path)?;
    let stream = mcap::MessageStream::new(bytes).with_context(not_mcap)?;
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
