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
    parse_raw_lines(&read_recording(path)?, path)
}

/// A recording's bytes.
pub fn read_recording(path: &Path) -> Result<Vec<u8>> {
    std::fs::read(path).with_context(|| format!("cannot read the recording {}", path.display()))
}

/// Visits every message of MCAP bytes in file order (`path` names them in errors), after checking that
/// every length in them fits its record (before the `mcap` crate parses them).
pub fn visit_messages(
    bytes: &[u8],
    path: &Path,
    mut visit: impl FnMut(&mcap::Message<'_>) -> Result<()>,
) -> Result<()> {
    let not_mcap = || format!("{} is not an MCAP file (or is damaged)", path.display());
    mcap_check::check(bytes).map_err(|problem| anyhow::anyhow!("{}: {problem}", not_mcap()))?;
    for message in mcap::MessageStream::new(bytes).with_context(not_mcap)? {
        visit(&message.with_context(not_mcap)?)?;
    }
    Ok(())
}

/// The raw `/serial/...` lines of MCAP bytes (`path` names them in errors), in time order.
pub fn parse_raw_lines(bytes: &[u8], path: &Path) -> Result<Vec<RecordedLine>> {
    let mut lines = Vec::new();
    visit_messages(bytes, path, |message| {
        if !message.channel.topic.starts_with("/serial/") {
            return Ok(());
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
        Ok(())
    })?;
    if lines.is_empty() {
        bail!(
            "{} holds no /serial/... channel: nothing to replay",
            path.display()
        );
    }
    lines.sort_by_key(|line| line.t_ns);
    Ok(lines)
}
