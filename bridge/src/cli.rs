//! The command line: one subcommand per job, each with complete `--help`.

use std::net::SocketAddr;
use std::path::PathBuf;

use clap::{Args, Parser, Subcommand};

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
    Bridge(BridgeArgs),
}

#[derive(Debug, Args)]
pub struct BridgeArgs {
    /// Address to serve the app and `/ws` on.
    #[arg(long, default_value = "127.0.0.1:8080")]
    pub listen: SocketAddr,
    /// Allow listening on a non-loopback address (anyone on the network can then read the sensors).
    #[arg(long)]
    pub allow_remote: bool,
    /// Extra page origin allowed to open `/ws` (e.g. http://192.168.1.20:8080); repeatable.
    #[arg(long = "allow-origin", value_name = "ORIGIN")]
    pub allow_origins: Vec<String>,
    /// Folder with the built web app (index.html, pkg/, models/); `make web` builds it into dist/.
    #[arg(long = "static", value_name = "DIR", default_value = "dist")]
    pub static_dir: PathBuf,
}
