//! The bridge's server: the built web app as static files and the `/ws` WebSocket, on one port.

mod origin;
mod ws;

use std::sync::Arc;

use anyhow::{Context, Result, bail};
use axum::Router;
use axum::routing::get;
use tower_http::services::{ServeDir, ServeFile};

use crate::cli::BridgeArgs;
use origin::OriginPolicy;

/// What every connection handler shares.
pub struct ServerState {
    pub origins: OriginPolicy,
    pub session_id: String,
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
    let session_id = session_id()?;
    let runtime = tokio::runtime::Runtime::new().context("starting the async runtime")?;
    runtime.block_on(async move {
        let listener = tokio::net::TcpListener::bind(args.listen)
            .await
            .with_context(|| format!("cannot listen on {}", args.listen))?;
        // The bound address, not the requested one: with port 0 the OS picks the port.
        let address = listener.local_addr()?;
        let state = Arc::new(ServerState {
            origins: OriginPolicy::new(address, &args.allow_origins)?,
            session_id,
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
