//! `--raw-log FILE`: every serial line exactly as received, one per line (what `cobotsense sonar|pose
//! --input` read). Flushed per line, so a killed bridge loses nothing.

use std::fs::File;
use std::io::{LineWriter, Write};
use std::path::Path;

use anyhow::{Context, Result};

pub struct RawLog {
    out: LineWriter<File>,
}

impl RawLog {
    pub fn create(path: &Path) -> Result<Self> {
        let file =
            File::create(path).with_context(|| format!("cannot create the raw log {}", path.display()))?;
        Ok(Self {
            out: LineWriter::new(file),
        })
    }

    pub fn line(&mut self, line: &[u8]) -> Result<()> {
        self.out.write_all(line)?;
        self.out.write_all(b"\n").context("writing the raw log")
    }

    pub fn flush(&mut self) -> Result<()> {
        self.out.flush().context("writing the raw log")
    }
}
