//! `cobotsense`: the sensor bridge, the many-cell hub and the offline tools, one binary.

mod assets;
mod bridge_command;
mod build_features;
mod bus;
mod channels;
mod cli;
mod config;
mod fanout;
mod foxglove;
mod hub;
mod ingest;
mod offline;
mod record;
mod serial;
mod serve;
mod simulate;

use anyhow::Result;
use clap::Parser;

fn main() -> Result<()> {
    let cli = cli::Cli::parse();
    tracing_subscriber::fmt()
        .with_env_filter(
            tracing_subscriber::EnvFilter::try_from_default_env()
                .unwrap_or_else(|_| tracing_subscriber::EnvFilter::new("info")),
        )
        .with_writer(std::io::stderr)
        .init();
    match cli.command {
        cli::Command::Bridge(args) => bridge_command::run(*args),
        cli::Command::Sonar(args) => offline::sonar::run(&args),
        cli::Command::Pose(args) => offline::pose::run(&args),
        cli::Command::Experiment(args) => offline::experiment::run(&args),
        cli::Command::Export(args) => offline::export::run(&args),
        cli::Command::Track(args) => offline::track::run(&args),
        #[cfg(feature = "models")]
        cli::Command::Classify(args) => offline::classify::run(&args),
        #[cfg(feature = "models")]
        cli::Command::Detect(args) => offline::detect::run(&args),
        #[cfg(not(feature = "models"))]
        cli::Command::Classify(_) => {
            build_features::require(build_features::Feature::Models, "cobotsense classify")
        }
        #[cfg(not(feature = "models"))]
        cli::Command::Detect(_) => {
            build_features::require(build_features::Feature::Models, "cobotsense detect")
        }
        cli::Command::Cloud(args) => offline::cloud::run(&args),
        #[cfg(feature = "zenoh")]
        cli::Command::Hub(args) => hub::run(args),
        #[cfg(feature = "zenoh")]
        cli::Command::Router(args) => hub::run_router(args),
        #[cfg(not(feature = "zenoh"))]
        cli::Command::Hub(_) => build_features::require(build_features::Feature::Zenoh, "cobotsense hub"),
        #[cfg(not(feature = "zenoh"))]
        cli::Command::Router(_) => {
            build_features::require(build_features::Feature::Zenoh, "cobotsense router")
        }
    }
}
