//! The `bridge` command's arguments: ports, simulator, recording and replay, Zenoh, and the serving
//! and sensor flags it shares with other commands.

use std::path::PathBuf;

use clap::Args;
use cobotsense_core::sim::Scenario;

use crate::config::SensorArgs;
use crate::record::RecordProfile;
use crate::serve::args::ServeArgs;

#[derive(Debug, Args)]
pub struct BridgeArgs {
    #[command(flatten)]
    pub serve: ServeArgs,
    /// Serial port of the HC-SR04 pair's board (e.g. /dev/ttyUSB0 or /dev/serial/by-id/...).
    #[arg(long, value_name = "PORT")]
    pub hcsr04: Option<String>,
    /// Serial port of the TOF board.
    #[arg(long, value_name = "PORT")]
    pub tof: Option<String>,
    /// Baud rate of the serial ports.
    #[arg(long, default_value_t = 115_200)]
    pub baud: u32,
    /// Report a port that sends nothing for this many seconds.
    #[arg(long, default_value_t = 5.0)]
    pub silent_after_s: f64,
    /// List the serial ports (with USB vendor:product ids) and exit.
    #[arg(long)]
    pub list_ports: bool,
    /// Run the built-in sensor simulator (the default when no port or recording is given).
    #[arg(long, conflicts_with_all = ["hcsr04", "tof", "replay"])]
    pub simulate: bool,
    /// Record every raw line and every sample to this MCAP file (opens in Foxglove).
    #[arg(long, value_name = "FILE")]
    pub record: Option<PathBuf>,
    /// What `--record` writes.
    #[arg(
        long,
        value_enum,
        value_name = "PROFILE",
        default_value_t = RecordProfile::Json,
        requires = "record"
    )]
    pub record_profile: RecordProfile,
    /// Also write every serial line as received, one per line (the input of `sonar` and `pose`).
    #[arg(long, value_name = "FILE")]
    pub raw_log: Option<PathBuf>,
    /// Play a recording back through the live pipeline instead of reading sensors.
    #[arg(long, value_name = "FILE", conflicts_with_all = ["hcsr04", "tof"])]
    pub replay: Option<PathBuf>,
    /// Replay speed (1 = as recorded).
    #[arg(long, default_value_t = 1.0, requires = "replay")]
    pub speed: f64,
    /// Simulator scenario for both boards [default: static 0.5 m sonar, triangle TOF motion].
    #[arg(long, value_parser = parse_scenario)]
    pub scenario: Option<Scenario>,
    /// Simulator random seed (same seed, same samples).
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Samples per distance in the `sweep` scenario.
    #[arg(long, default_value_t = 10)]
    pub dwell: u32,
    /// Speed of the TOF `triangle` scenario, mm/s.
    #[arg(long, default_value_t = 150.0)]
    pub speed_mm_s: f64,
    /// Simulated thermometers read the air this much high, °C (a calibration error).
    #[arg(long, default_value_t = 0.0, value_parser = parse_finite, allow_negative_numbers = true)]
    pub thermometer_bias_c: f64,
    /// Simulated thermometers lag the air with this first-order time constant, s (0: none).
    #[arg(long, default_value_t = 0.0, value_parser = parse_non_negative)]
    pub thermometer_lag_s: f64,
    /// The simulated pair pings sensor 2 this long after sensor 1, ms (the firmware: 30).
    #[arg(long, default_value_t = 30.0, value_parser = parse_non_negative)]
    pub sonar_stagger_ms: f64,
    /// The `step` scenario's move takes this long, s (0: a jump).
    #[arg(long, default_value_t = 0.5, value_parser = parse_non_negative)]
    pub step_ramp_s: f64,
    #[command(flatten)]
    pub sensors: SensorArgs,
    /// Publish every sample on Zenoh as `cobotsense/<cell>/<stream>` (for `cobotsense hub`).
    #[arg(long, requires = "cell")]
    pub zenoh: bool,
    /// This cell's name on Zenoh (letters, digits, `-`, `_`, `.`).
    #[arg(long, value_name = "NAME", requires = "zenoh")]
    pub cell: Option<crate::bus::CellName>,
    #[command(flatten)]
    pub zenoh_link: crate::bus::ZenohArgs,
}

fn parse_scenario(text: &str) -> Result<Scenario, String> {
    text.parse()
        .map_err(|error: cobotsense_core::names::UnknownName| error.to_string())
}

fn parse_finite(text: &str) -> Result<f64, String> {
    text.parse::<f64>()
        .ok()
        .filter(|v| v.is_finite())
        .ok_or_else(|| format!("{text:?} is not a finite number"))
}

fn parse_non_negative(text: &str) -> Result<f64, String> {
    let value = parse_finite(text)?;
    if value < 0.0 {
        return Err(format!("{text:?} must not be negative"));
    }
    Ok(value)
}
