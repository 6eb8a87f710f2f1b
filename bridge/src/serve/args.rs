//! The `bridge` command's arguments, and the serving flags it shares with `cobotsense hub`.

use std::net::SocketAddr;
use std::path::PathBuf;

use clap::Args;
use cobotsense_core::sim::Scenario;

use crate::config::SensorArgs;

/// Where and to whom the web app and `/ws` are served (the bridge and the hub).
#[derive(Debug, Args)]
pub struct ServeArgs {
    /// Address to serve the app and `/ws` on.
    #[arg(long, default_value = "127.0.0.1:8080")]
    pub listen: SocketAddr,
    /// Allow listening on a non-loopback address (anyone on the network can then read the sensors).
    #[arg(long)]
    pub allow_remote: bool,
    /// Extra page origin allowed to open `/ws` (e.g. http://192.168.1.20:8080); repeatable.
    #[arg(long = "allow-origin", value_name = "ORIGIN")]
    pub allow_origins: Vec<String>,
    /// Extra host name the bridge answers to (e.g. cell4.lan, when opened by that name); repeatable.
    /// Loopback names and addresses and the listen address are always answered (a DNS-rebinding guard).
    #[arg(long = "allow-host", value_name = "NAME")]
    pub allow_hosts: Vec<String>,
    /// Serve the web app from this folder (index.html, pkg/; `make web` builds it into dist/) instead
    /// of the app built into this binary [default: the built-in app; without one, ./dist if it holds
    /// an app].
    #[arg(long = "static", value_name = "DIR")]
    pub static_dir: Option<PathBuf>,
    /// Folder of the models served at /models/* [default: the first folder found of $COBOTSENSE_MODELS,
    /// <--static DIR>/models, ./public/models, ./dist/models, <folder of the binary>/models].
    #[arg(long, value_name = "DIR")]
    pub models: Option<PathBuf>,
    /// Folder of the demo video served at /media/* [default: the first folder found of
    /// $COBOTSENSE_MEDIA, <--static DIR>/media, ./public/media, ./dist/media, <folder of the
    /// binary>/media].
    #[arg(long, value_name = "DIR")]
    pub media: Option<PathBuf>,
}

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
