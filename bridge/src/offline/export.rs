//! `cobotsense export --raw-log OUT RECORDING.mcap`: the raw serial lines of a recording, in time order,
//! one per line, as `bridge --raw-log` would have written them.

use std::io::Write;
use std::path::PathBuf;

use anyhow::{Context, Result};
use clap::Args;

#[derive(Debug, Args)]
pub struct ExportArgs {
    /// The MCAP recording (`bridge --record`).
    pub recording: PathBuf,
    /// Output serial log.
    #[arg(long, value_name = "FILE")]
    pub raw_log: PathBuf,
}

pub fn run(args: &ExportArgs) -> Result<()> {
    let lines = crate::record::read_raw_lines(&args.recording)?;
    let file = std::fs::File::create(&args.raw_log)
        .with_context(|| format!("cannot create {}", args.raw_log.display()))?;
    let mut out = std::io::BufWriter::new(file);
    for line in &lines {
        writeln!(out, "{}", line.line).with_context(|| format!("writing {}", args.raw_log.display()))?;
    }
    out.flush()
        .with_context(|| format!("writing {}", args.raw_log.display()))?;
    eprintln!("{} lines -> {}", lines.len(), args.raw_log.display());
    Ok(())
}
