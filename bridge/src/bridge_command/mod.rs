//! `cobotsense bridge`: the sources (serial ports, simulator or replay) into the fan-out, the sinks
//! that read it (recording, Zenoh), and the server for pages and Foxglove clients.

pub mod args;
mod sources;

use std::sync::Arc;

use anyhow::{Context, Result};
use cobotsense_core::protocol::{Hello, PROTOCOL_VERSION};

use crate::build_features::{Feature, require};
use crate::config::SensorConfig;
use crate::serve::{OriginPolicy, ServerState, bind, check_serve_args, serve, session_id};
use args::BridgeArgs;
use sources::start_sources;

pub fn run(args: BridgeArgs) -> Result<()> {
    if args.list_ports {
        return crate::serial::list_ports();
    }
    if args.zenoh {
        require(Feature::Zenoh, "cobotsense bridge --zenoh")?;
    }
    let left_out: Vec<String> = Feature::left_out().map(|f| f.to_string()).collect();
    if !left_out.is_empty() {
        tracing::info!(
            "this binary was built without the cargo features {}: scripts/build-bridge.sh builds them in",
            left_out.join(", ")
        );
    }
    let app = check_serve_args(&args.serve)?;
    let sensors = SensorConfig::from_args(&args.sensors)?;
    let session_id = session_id()?;
    let runtime = tokio::runtime::Runtime::new().context("starting the async runtime")?;
    runtime.block_on(async move {
        let listener = bind(&args.serve).await?;
        let sources = start_sources(&args, &sensors)?;
        let fanout = sources.fanout.clone();
        #[cfg(feature = "zenoh")]
        if let Some(cell) = args.cell.as_ref().filter(|_| args.zenoh) {
            let session = args.zenoh_link.open().await?;
            tokio::spawn(crate::bus::publish(fanout.clone(), session, cell.clone()));
        }
        let state = Arc::new(ServerState {
            origins: OriginPolicy::new(listener.local_addr()?, &args.serve.allow_origins)?,
            hello: Hello {
                version: PROTOCOL_VERSION,
                session_id,
                bridge_version: env!("CARGO_PKG_VERSION").to_owned(),
                source: sources.fanout.source,
                sensors: sources.streams,
                sonar: Some(sensors.sonar),
            },
            fanout: fanout.clone(),
            simulator_control: sources.simulator_control,
            replay: sources.replay,
            greeting: sources.greeting,
            app,
            foxglove: true,
        });
        let served = serve(listener, state, &args.serve).await;
        fanout.finish_recording();
        served
    })
}
