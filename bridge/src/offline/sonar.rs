//! `cobotsense sonar`: HC-SR04 pair samples from a serial log -> CSV of positions and ΔD.

use std::path::PathBuf;

use anyhow::Result;
use clap::Args;
use cobotsense_core::experiments::csv_field;
use cobotsense_core::serial::Line;
use cobotsense_core::ultrasonic::sonar;

use super::csv::CsvWriter;
use crate::config::{SensorArgs, SensorConfig};

#[derive(Debug, Args)]
pub struct SonarArgs {
    /// Serial log: one line per line as received (`HC,seq,t1_us,t2_us[,temp_c]`; other lines skipped).
    #[arg(long)]
    pub input: PathBuf,
    /// Output CSV: seq,d1_m,d2_m,x_m,y_m,D_m,dD_m,valid.
    #[arg(long)]
    pub csv: PathBuf,
    #[command(flatten)]
    pub sensors: SensorArgs,
}

pub const HEADER: &str = "seq,d1_m,d2_m,x_m,y_m,D_m,dD_m,valid";

pub fn run(args: &SonarArgs) -> Result<()> {
    let config = SensorConfig::from_args(&args.sensors)?;
    let log = super::log::SerialLog::open(&args.input)?;
    let mut out = CsvWriter::create(&args.csv, HEADER)?;
    log.for_each_line("HC,", |line| {
        let Line::Hcsr04 {
            seq,
            t1_us,
            t2_us,
            temp_c,
        } = line
        else {
            return Ok(());
        };
        let fix = sonar::solve_times(&config.sonar, &config.budget, t1_us, t2_us, temp_c);
        out.row(&[
            seq.to_string(),
            csv_field(fix.d1_m),
            csv_field(fix.d2_m),
            csv_field(fix.x_m),
            csv_field(fix.y_m),
            csv_field(fix.distance_m),
            csv_field(fix.distance_error.map(|e| e.total_m)),
            fix.valid().to_string(),
        ])
    })?;
    out.finish()
}
