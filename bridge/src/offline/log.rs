//! Reading a serial log (one line as received per line, what `bridge --raw-log` writes) with the live
//! bridge's line rules (`cobotsense_core::serial`: framing, length limit, grammar): the lines of one kind
//! are parsed, the rest are skipped and counted on stderr.

use std::io::BufRead;
use std::path::Path;

use anyhow::{Context, Result};
use cobotsense_core::serial::{FrameError, Line, LineFramer, parse_line};

/// A serial log, opened (so a missing file fails before any output is created).
pub struct SerialLog<'a> {
    path: &'a Path,
    file: std::fs::File,
}

impl<'a> SerialLog<'a> {
    pub fn open(path: &'a Path) -> Result<Self> {
        let file = std::fs::File::open(path).with_context(|| format!("cannot open {}", path.display()))?;
        Ok(SerialLog { path, file })
    }

    /// Calls `on_line` for each line starting with `prefix` that parses; returns (used, skipped).
    pub fn for_each_line(self, prefix: &str, on_line: impl FnMut(Line) -> Result<()>) -> Result<(u64, u64)> {
        for_each_line(self.path, self.file, prefix, on_line)
    }
}

fn for_each_line(
    path: &Path,
    file: std::fs::File,
    prefix: &str,
    mut on_line: impl FnMut(Line) -> Result<()>,
) -> Result<(u64, u64)> {
    let (mut used, mut skipped, mut malformed) = (0u64, 0u64, 0u64);
    let mut number = 0u64;
    // The live bridge's framing (line length limit, `\r\n`), so a log gives what the port gave.
    let mut framer = LineFramer::new();
    let mut result = Ok(());
    let mut take = |framed: Result<&[u8], FrameError>| {
        number += 1;
        if result.is_err() {
            return;
        }
        let parsed = match framed {
            Ok(bytes) if !bytes.starts_with(prefix.as_bytes()) => {
                skipped += 1;
                return;
            }
            Ok(bytes) => parse_line(bytes).map_err(|problem| problem.to_string()),
            Err(problem) => Err(problem.to_string()),
        };
        match parsed {
            Ok(line) => {
                used += 1;
                result = on_line(line);
            }
            Err(problem) => {
                malformed += 1;
                if malformed <= 5 {
                    eprintln!("{}:{number}: skipped: {problem}", path.display());
                }
            }
        }
    };
    let mut reader = std::io::BufReader::new(file);
    loop {
        let chunk = reader
            .fill_buf()
            .with_context(|| format!("reading {}", path.display()))?;
        if chunk.is_empty() {
            break;
        }
        let length = chunk.len();
        framer.push(chunk, &mut take);
        reader.consume(length);
    }
    // A last line without its newline still counts (a log cut at the end).
    if framer.pending() > 0 {
        framer.push(b"\n", &mut take);
    }
    result?;
    if skipped + malformed > 0 {
        let kind = prefix.trim_end_matches(',');
        eprintln!(
            "{}: {used} {kind} lines used, {skipped} other lines skipped, {malformed} malformed",
            path.display()
        );
    }
    Ok((used, skipped + malformed))
}
