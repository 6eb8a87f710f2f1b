//! The bridge's server: the built web app as static files and the `/ws` WebSocket, on one port, fed by
//! the sample sources (for now the simulator).

mod origin;
mod ws;

use std::sync::Arc;

use anyhow::{Context, Result, bail};
use axum::Router;
use axum::routing::get;
use cobotsense_core::protocol::{Hello, PROTOCOL_VERSION, Source, Stream};
use cobotsense_core::sim::{Scenario, SimConfig, Simulator};
use tokio::sync::mpsc;
use tower_http::services::{ServeDir, ServeFile};

use crate::cli::BridgeArgs;
use crate::config::SensorConfig;
use crate::hub::Hub;
use crate::ingest::Ingest;
use origin::OriginPolicy;

/// What every connection handler shares.
pub struct ServerState {
    pub origins: OriginPolicy,
    pub hello: Hello,
    pub hub: Arc<Hub>,
    /// Scenario switches for the simulator; `None` when not simulating.
    pub simulator_control: Option<mpsc::Sender<Scenario>>,
    /// Said to each page right after hello.
    pub greeting: String,
}

pub fn run(args: BridgeArgs) -> Result<()> {
    if !args.listen.ip().is_loopback() && !args.allow_remote {
        bail!(
            "refusing to listen on {} (not loopback): anyone on that network could read the sensors; \
             pass --allow-remote to do it anyway",
            args.listen
        );
    }
    let index = args.static_dir.join("index.html");
    if !index.is_file() {
        bail!(
            "no web app at {}: build it with `make web` (or pass --static DIR)",
            index.display()
        );
    }
    let sensors = SensorConfig::from_args(&args.sensors)?;
    let sim_config = SimConfig {
        seed: args.seed,
        dwell: args.dwell,
        speed_mm_s: args.speed_mm_s,
        sonar_scenario: args.scenario.unwrap_or(Scenario::Static),
        tof_scenario: args.scenario.unwrap_or(Scenario::Triangle),
        ..SimConfig::default()
    };
    let session_id = session_id()?;
    let runtime = tokio::runtime::Runtime::new().context("starting the async runtime")?;
    runtime.block_on(async move {
        let listener = tokio::net::TcpListener::bind(args.listen)
            .await
            .with_context(|| format!("cannot listen on {}", args.listen))?;
        // The bound address, not the requested one: with port 0 the OS picks the port.
        let address = listener.local_addr()?;
        if !address.ip().is_loopback() {
            tracing::warn!(%address, "listening beyond loopback: anyone who can reach this address can read the sensors");
        }
        let hub = Arc::new(Hub::new(Source::Simulator));
        let (control_sender, control) = mpsc::channel(8);
        let greeting = format!(
            "simulated sensors: HC-SR04 pair {} ({}), TOF board {} (seed {})",
            sim_config.sonar_scenario.name(),
            match sensors.sonar.mode {
                cobotsense_core::ultrasonic::sonar::Mode::Monostatic => "monostatic",
                cobotsense_core::ultrasonic::sonar::Mode::Bistatic => "bistatic",
            },
            sim_config.tof_scenario.name(),
            sim_config.seed
        );
        let simulator = Simulator::new(sim_config, sensors.sonar, sensors.tof.clone());
        let ingest = Ingest::new("simulator".into(), sensors.pipeline(), hub.clone());
        tokio::spawn(crate::simulate::run(hub.clone(), simulator, ingest, control));

        let state = Arc::new(ServerState {
            origins: OriginPolicy::new(address, &args.allow_origins)?,
            hello: Hello {
                version: PROTOCOL_VERSION,
                session_id,
                bridge_version: env!("CARGO_PKG_VERSION").to_owned(),
                source: Source::Simulator,
                sensors: vec![Stream::Hcsr04, Stream::Tof],
            },
            hub,
            simulator_control: Some(control_sender),
            greeting,
        });
        let app = Router::new()
            .route("/ws", get(ws::upgrade))
            .fallback_service(ServeDir::new(&args.static_dir).fallback(ServeFile::new(index)))
            .with_state(state);
        tracing::info!(static_dir = %args.static_dir.display(), "serving the web app");
        // The one line a user looks for: stdout, so scripts can read the URL.
        println!("cobotsense: open http://{address}/");
        axum::serve(listener, app)
            .with_graceful_shutdown(async {
                let _ = tokio::signal::ctrl_c().await;
            })
            .await
            .context("server stopped")
    })
}

/// A random hex id per bridge run.
fn session_id() -> Result<String> {
    let mut bytes = [0u8; 8];
    getrandom::fill(&mut bytes)
        .map_err(|error| anyhow::anyhow!("no randomness for the session id: {error}"))?;
    Ok(bytes.iter().map(|byte| format!("{byte:02x}")).collect())
}
