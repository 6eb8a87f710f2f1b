//! The serving flags the `bridge` and `hub` commands share: where and to whom the app and `/ws` go.

use std::net::SocketAddr;
use std::path::PathBuf;

use clap::Args;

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
