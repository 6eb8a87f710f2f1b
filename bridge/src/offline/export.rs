//! `cobotsense export RECORDING.mcap --raw-log OUT`: the raw serial lines of a recording, in time order,
//! one per line, as `bridge --raw-log` would have written them. `--ros2 OUT.mcap`: its samples and
//! statuses in MCAP's ROS 2 profile, as `bridge --record-profile ros2` would have written them (the
//! `Range` cone and rated range of the sonar geometry, which no flag changes).

use std::io::Write;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use clap::Args;
use cobotsense_core::ultrasonic::sonar::SonarGeometry;

use crate::record::ros2::{RangeSpec, Ros2Recording};

#[derive(Debug, Args)]
#[command(group(clap::ArgGroup::new("output").required(true).multiple(true).args(["raw_log", "ros2"])))]
pub struct ExportArgs {
    /// The MCAP recording (`bridge --record`).
    pub recording: PathBuf,
    /// Output serial log.
    #[arg(long, value_name = "FILE")]
    pub raw_log: Option<PathBuf>,
    /// Output ROS 2 recording (MCAP, ROS 2 profile) of the samples and statuses.
    #[arg(long, value_name = "FILE")]
    pub ros2: Option<PathBuf>,
}

pub fn run(args: &ExportArgs) -> Result<()> {
    if let Some(out) = &args.raw_log {
        export_raw_log(&args.recording, out)?;
    }
    if let Some(out) = &args.ros2 {
        export_ros2(&args.recording, out)?;
    }
    Ok(())
}

fn export_raw_log(recording: &Path, out_path: &Path) -> Result<()> {
    let lines = crate::record::read_raw_lines(recording)?;
    let file =
        std::fs::File::create(out_path).with_context(|| format!("cannot create {}", out_path.display()))?;
    let mut out = std::io::BufWriter::new(file);
    for line in &lines {
        writeln!(out, "{}", line.line).with_context(|| format!("writing {}", out_path.display()))?;
    }
    out.flush()
        .with_context(|| format!("writing {}", out_path.display()))?;
    eprintln!("{} lines -> {}", lines.len(), out_path.display());
    Ok(())
}

fn export_ros2(recording: &Path, out_path: &Path) -> Result<()> {
    let messages = crate::record::read_recorded_messages(recording)?;
    let mut ros2 = Ros2Recording::create(out_path, RangeSpec::of(&SonarGeometry::default()))?;
    for message in &messages {
        ros2.message(message)
            .with_context(|| format!("writing {}", out_path.display()))?;
    }
    ros2.finish()?;
    let counts: Vec<String> = ros2
        .counts()
        .iter()
        .map(|(topic, count)| format!("{count} {topic}"))
        .collect();
    eprintln!(
        "{} samples and statuses -> {} ({} ROS 2 messages: {})",
        messages.len(),
        out_path.display(),
        ros2.counts().values().sum::<u64>(),
        counts.join(", ")
    );
    Ok(())
}
