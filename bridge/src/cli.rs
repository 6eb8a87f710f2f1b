//! The command line: one subcommand per job, each with complete `--help`.

use std::net::SocketAddr;
use std::path::PathBuf;

use clap::{Args, Parser, Subcommand, ValueEnum};
use cobotsense_core::sim::Scenario;

#[derive(Debug, Parser)]
#[command(
    name = "cobotsense",
    version,
    about = "Watch a cobot's workspace: camera, HC-SR04 sonar pair, ultrasonic TOF board"
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Serve the web app and stream sensor samples to browsers over WebSocket (`/ws`).
    Bridge(Box<BridgeArgs>),
    /// HC-SR04 pair samples from a serial log -> CSV (positions, D, ΔD).
    Sonar(crate::offline::sonar::SonarArgs),
    /// TOF board samples from a serial log -> CSV (poses).
    Pose(crate::offline::pose::PoseArgs),
    /// Write the serial lines of an MCAP recording as a plain serial log.
    Export(crate::offline::export::ExportArgs),
    /// Run one of the seeds' experiments on the simulator -> CSV + SVG plot.
    Experiment(crate::offline::experiment::ExperimentArgs),
    /// CAMShift person tracking on a Y4M clip -> CSV of boxes (the columns of the cv2 reference track).
    Track(crate::offline::track::TrackArgs),
    /// Top ImageNet classes of images (EfficientNet-Lite0 by default; any ImageNet ONNX model with a card).
    Classify(crate::offline::classify::ClassifyArgs),
    /// People (SSDLite-MobileNetV2 by default) or objects (OIDv4 SSD) in images, boxes in pixels.
    Detect(crate::offline::detect::DetectArgs),
    /// Depth image (or a photo as seed 004's pseudo-depth) -> binary PLY point cloud.
    Cloud(crate::offline::cloud::CloudArgs),
    /// Serve the web app and `/ws` for many cells: every bridge started with `--zenoh --cell NAME`.
    Hub(crate::plant::HubArgs),
    /// A Zenoh router (the same runtime as `zenohd`) for cells and hubs that do not see each other.
    Router(crate::plant::RouterArgs),
}

/// How the HC-SR04 pair is wired.
#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum HcMode {
    /// Each sensor pings and hears its own echo.
    Monostatic,
    /// Sensor 2's TRIG is blocked: it only hears sensor 1's burst.
    Bistatic,
}

/// Sensor geometry shared by the bridge and the offline tools.
#[derive(Debug, Args)]
pub struct SensorArgs {
    /// Wiring of the HC-SR04 pair.
    // `--mode` is how the ultrasonic issue spells it for `sonar`, `--hcsr04-mode` how the bridge's flags do
    // (docs/cli.md): one flag, both names, on every subcommand.
    #[arg(
        long = "hcsr04-mode",
        visible_alias = "mode",
        value_name = "MODE",
        value_enum,
        default_value = "monostatic"
    )]
    pub hcsr04_mode: HcMode,
    /// Distance between the two HC-SR04 sensors, m.
    #[arg(long, default_value_t = 0.2)]
    pub baseline_m: f64,
    /// What the HC-SR04 echoes come from: `point` (poles, arms, people, edges: both ranges end at
    /// one point) or `plane` (a plate, wall or box side wider than the beams: each sensor hears its
    /// perpendicular). A flat plate read as a point is 17 mm short at 0.3 m (docs/ultrasonic.md).
    #[arg(long, value_name = "point|plane", default_value = "point")]
    pub target: cobotsense_core::ultrasonic::sonar::Target,
    /// HC-SR04 pair's ΔD error budget (JSON, e.g. {"timing_us": 2}; fields not given keep their
    /// defaults; see docs/ultrasonic.md).
    #[arg(long, value_name = "FILE")]
    pub error_budget: Option<PathBuf>,
    /// TOF board geometry, dead times and mounting transforms (JSON; see docs/ultrasonic.md).
    #[arg(long, value_name = "FILE")]
    pub geometry: Option<PathBuf>,
}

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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_subcommands_arguments_are_consistent() {
        use clap::CommandFactory;
        Cli::command().debug_assert();
    }

    fn bridge(extra: &[&str]) -> Result<BridgeArgs, clap::Error> {
        let args = ["cobotsense", "bridge", "--simulate"].iter().chain(extra);
        match Cli::try_parse_from(args)?.command {
            Command::Bridge(bridge) => Ok(*bridge),
            other => panic!("not the bridge: {other:?}"),
        }
    }

    #[test]
    fn simulator_physics_flags_default_to_the_simulators_defaults_and_refuse_bad_values() {
        let defaults = cobotsense_core::sim::SimConfig::default();
        let args = bridge(&[]).expect("parses");
        assert_eq!(
            [
                args.thermometer_bias_c,
                args.thermometer_lag_s,
                args.sonar_stagger_ms,
                args.step_ramp_s
            ],
            [
                defaults.thermometer_bias_c,
                defaults.thermometer_lag_s,
                defaults.sonar_stagger_ms,
                defaults.step_ramp_s
            ]
        );
        let args = bridge(&["--thermometer-bias-c", "-5", "--thermometer-lag-s", "60"]).expect("parses");
        assert_eq!((args.thermometer_bias_c, args.thermometer_lag_s), (-5.0, 60.0));
        for bad in [
            ["--thermometer-lag-s", "-1"],
            ["--step-ramp-s", "NaN"],
            ["--sonar-stagger-ms", "inf"],
            ["--thermometer-bias-c", "warm"],
        ] {
            assert!(bridge(&bad).is_err(), "{bad:?}");
        }
    }
}
