//! The command line: one subcommand per job, each with complete `--help`. Only the aggregate lives
//! here: each command's arguments live beside its `run` (`bridge_command::args`, `offline::*`, `hub`), the
//! sensor flags they share in `config`; nothing imports this module but `main`.

use clap::{Parser, Subcommand};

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
    Bridge(Box<crate::bridge_command::args::BridgeArgs>),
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
    Classify(crate::offline::model_args::ClassifyArgs),
    /// People (SSDLite-MobileNetV2 by default) or objects (OIDv4 SSD) in images, boxes in pixels.
    Detect(crate::offline::model_args::DetectArgs),
    /// Depth image (or a photo as seed 004's pseudo-depth) -> binary PLY point cloud.
    Cloud(crate::offline::cloud::CloudArgs),
    /// Serve the web app and `/ws` for many cells: every bridge started with `--zenoh --cell NAME`.
    Hub(crate::hub::HubArgs),
    /// A Zenoh router (the same runtime as `zenohd`) for cells and hubs that do not see each other.
    Router(crate::hub::RouterArgs),
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_subcommands_arguments_are_consistent() {
        use clap::CommandFactory;
        Cli::command().debug_assert();
    }

    fn bridge(extra: &[&str]) -> Result<crate::bridge_command::args::BridgeArgs, clap::Error> {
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
