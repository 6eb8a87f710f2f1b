//! Reading a serial log (one line as received per line, what `bridge --raw-log` writes): the lines of
//! one kind are parsed, the rest are skipped and counted on stderr.

use std::io::BufRead;
use std::path::Path;

use anyhow::{Context, Result};
use cobotsense_core::serial::{Line, parse_line};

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
    for (number, bytes) in std::io::BufReader::new(file).split(b'\n').enumerate() {
        let bytes = bytes.with_context(|| format!("reading {}", path.display()))?;
        let bytes = bytes.strip_suffix(b"\r").unwrap_or(&bytes);
        if !bytes.starts_with(prefix.as_bytes()) {
            skipped += 1;
            continue;
        }
        match parse_line(bytes) {
            Ok(line) => {
                used += 1;
                on_line(line)?;
            }
            Err(problem) => {
                malformed += 1;
                if malformed <= 5 {
                    eprintln!("{}:{}: skipped: {problem}", path.display(), number + 1);
                }
            }
        }
    }
    if skipped + malformed > 0 {
        eprintln!(
            "{}: {used} {prefix} lines used, {skipped} other lines skipped, {malformed} malformed",
            path.display()
        );
    }
    Ok((used, skipped + malformed))
}
