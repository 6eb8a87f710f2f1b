//! The plant-wide view over Zenoh: `cobotsense hub` subscribes to every cell's samples
//! (`cobotsense/**`) and their liveliness tokens, names each message's cell and serves the web app and
//! `/ws` for all of them (with a `cells` list for the app's cell picker); `cobotsense router` runs a
//! Zenoh router for cells and hubs that are not peers of each other.
//!
//! The arguments are in every build; running either needs the `zenoh` feature (`crate::build_features`).

#[cfg(feature = "zenoh")]
mod cells;
#[cfg(feature = "zenoh")]
mod router;
#[cfg(feature = "zenoh")]
mod serve_cells;

#[cfg(feature = "zenoh")]
pub use router::run as run_router;
#[cfg(feature = "zenoh")]
pub use serve_cells::run;

use clap::Args;

use crate::bus::ZenohArgs;
use crate::serve::args::ServeArgs;

/// `cobotsense hub`.
#[derive(Debug, Args)]
pub struct HubArgs {
    #[command(flatten)]
    pub serve: ServeArgs,
    #[command(flatten)]
    pub zenoh: ZenohArgs,
}

/// `cobotsense router`.
#[derive(Debug, Args)]
pub struct RouterArgs {
    /// Endpoint to listen on for cells and hubs.
    #[arg(
        long = "zenoh-listen",
        value_name = "ENDPOINT",
        default_value = "tcp/127.0.0.1:7447"
    )]
    pub listen: Vec<String>,
    /// Another router to connect to (routers form a mesh); repeatable.
    #[arg(long = "zenoh-connect", value_name = "ENDPOINT")]
    pub connect: Vec<String>,
}
