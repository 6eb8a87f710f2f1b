//! `cobotsense pose`: TOF board samples from a serial log -> CSV of poses.

use std::path::PathBuf;

use anyhow::{Result, bail};
use clap::{Args, ValueEnum};
use cobotsense_core::experiments::csv_field;
use cobotsense_core::serial::Line;
use cobotsense_core::ultrasonic::tof::{TofSolver, pose};

use super::csv::CsvWriter;
use crate::config::{SensorArgs, SensorConfig};

#[derive(Debug, Args)]
pub struct PoseArgs {
    /// Serial log: one line per line as received (`TOF,seq,t11..t33[,temp_c]`; other lines skipped).
    #[arg(long)]
    pub input: PathBuf,
    /// Output CSV: seq,x_mm,y_mm,z_mm,roll_deg,pitch_deg,yaw_deg,rms_mm,valid.
    #[arg(long)]
    pub csv: PathBuf,
    /// Turn off the one-period (wavelength) jump correction.
    #[arg(long)]
    pub no_unwrap: bool,
    /// Which pose the columns hold.
    #[arg(long, value_enum, default_value = "board")]
    pub frame: PoseFrame,
    /// Sample rate of the board, Hz: the log has no timestamps, so sample n is at n / rate.
    #[arg(long, default_value_t = 60.0)]
    pub rate_hz: f64,
    #[command(flatten)]
    pub sensors: SensorArgs,
}

/// The frames a pose row is given in.
#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum PoseFrame {
    /// The receiver board in the emitter board's frame (`emitter_from_receiver`).
    Board,
    /// Part R in part E, T^ER = T^EB · emitter_from_receiver · T^CR (seed 003 eq. 1), with the geometry
    /// file's `part_e_from_emitter` and `receiver_from_part_r` (identity when not given).
    Parts,
}

pub const HEADER: &str = "seq,x_mm,y_mm,z_mm,roll_deg,pitch_deg,yaw_deg,rms_mm,valid";

pub fn run(args: &PoseArgs) -> Result<()> {
    if !(args.rate_hz.is_finite() && args.rate_hz > 0.0) {
        bail!("--rate-hz must be positive");
    }
    let config = SensorConfig::from_args(&args.sensors)?;
    let mut solver = TofSolver::new(config.tof, !args.no_unwrap);
    let log = super::log::SerialLog::open(&args.input)?;
    let mut out = CsvWriter::create(&args.csv, HEADER)?;
    let mut sample = 0u64;
    log.for_each_line("TOF,", |line| {
        let Line::Tof {
            seq,
            times_us,
            temp_c,
        } = line
        else {
            return Ok(());
        };
        let fix = solver.solve(&times_us, temp_c, sample as f64 / args.rate_hz);
        sample += 1;
        let reported = match args.frame {
            PoseFrame::Board => fix.emitter_from_receiver,
            PoseFrame::Parts => fix.part_e_from_part_r,
        };
        let xyz = reported.map(|p| p.translation.vector);
        let rpy = reported.map(|p| pose::roll_pitch_yaw_deg(&p.rotation.to_rotation_matrix()));
        out.row(&[
            seq.to_string(),
            csv_field(xyz.map(|v| v.x)),
            csv_field(xyz.map(|v| v.y)),
            csv_field(xyz.map(|v| v.z)),
            csv_field(rpy.map(|r| r[0])),
            csv_field(rpy.map(|r| r[1])),
            csv_field(rpy.map(|r| r[2])),
            csv_field(fix.rms_mm),
            fix.valid().to_string(),
        ])
    })?;
    out.finish()
}
