//! The server: the web app (embedded or a folder) with the models and media, the `/ws` WebSocket and
//! the Foxglove WebSocket protocol, on one port, reading a fan-out (what feeds it is the command's:
//! `bridge_command` or `hub`).

pub mod args;
mod connection;
mod host;
mod origin;
pub mod session;
mod web_app;
mod ws;

use std::sync::Arc;

use anyhow::{Context, Result, bail};
use axum::Router;
use axum::routing::get;
use cobotsense_core::protocol::{Hello, Source};
use cobotsense_core::sim::Scenario;
use tokio::sync::mpsc;

use std::time::Duration;

use crate::assets::AssetKind;

use crate::fanout::{CLIENT_QUEUE, Fanout};
use crate::record::Replay;
use args::ServeArgs;
use connection::Connection;
pub use origin::OriginPolicy;
pub use web_app::AppFiles;

/// Keep-alive pings on every WebSocket (pages and Foxglove clients).
pub const PING_EVERY: Duration = Duration::from_secs(15);

/// The largest message (and frame) a page or Foxglove client may send: their control messages are
/// under 1 KiB.
pub const MAX_INBOUND_BYTES: usize = 64 * 1024;

/// How long open connections get to close after Ctrl-C or SIGTERM.
const SHUTDOWN_GRACE: Duration = Duration::from_millis(500);

/// What every connection handler shares.
pub struct ServerState {
    pub origins: OriginPolicy,
    pub hello: Hello,
    pub fanout: Arc<Fanout>,
    /// Scenario switches for the simulator; `None` when not simulating.
    pub simulator_control: Option<mpsc::Sender<Scenario>>,
    /// `--replay`: each client's own playback; `None` otherwise.
    pub replay: Option<Arc<Replay>>,
    /// Said to each page right after hello.
    pub greeting: String,
    /// The app's files; its page is served at `/` (where Foxglove clients also connect).
    pub app: AppFiles,
    /// Foxglove clients are served (a bridge; not the hub, whose cells would mix on one channel).
    pub foxglove: bool,
}

/// What one client (a page or a Foxglove client) reads: the shared fan-out, or, when replaying, a
/// fan-out of its own whose playback starts when the client is ready for it ([`ClientFeed::start`]: a
/// page at once, a Foxglove client at its first subscription), so every recorded sample reaches it
/// once, and stops when the client goes.
pub struct ClientFeed {
    pub fanout: Arc<Fanout>,
    pub samples: tokio::sync::broadcast::Receiver<Arc<crate::fanout::Published>>,
    replay: Option<Arc<Replay>>,
    playback: Option<tokio::task::JoinHandle<()>>,
}

impl ClientFeed {
    /// Starts this client's playback (replaying; once); nothing otherwise.
    pub fn start(&mut self) {
        if let (Some(replay), None) = (&self.replay, &self.playback) {
            let (replay, fanout) = (replay.clone(), self.fanout.clone());
            self.playback = Some(tokio::spawn(async move { replay.play(fanout).await }));
        }
    }
}

impl Drop for ClientFeed {
    fn drop(&mut self) {
        if let Some(playback) = &self.playback {
            playback.abort();
        }
    }
}

impl ServerState {
    /// A new client's feed, subscribed (so nothing published from now on is missed).
    pub fn client_feed(&self) -> ClientFeed {
        let fanout = match &self.replay {
            // The client's own playback: its queue holds the whole recording (already in memory), so a
            // slow reader waits for its samples instead of losing them (each line gives at most a sample
            // and a status, then "replay finished").
            Some(replay) => Arc::new(Fanout::with_queue(
                Source::Replay,
                None,
                CLIENT_QUEUE.max(2 * replay.lines.len() + 16),
            )),
            None => self.fanout.clone(),
        };
        ClientFeed {
            samples: fanout.subscribe(),
            fanout,
            replay: self.replay.clone(),
            playback: None,
        }
    }
}

/// Refuses what must not be served; where the app's files come from.
pub fn check_serve_args(args: &ServeArgs) -> Result<AppFiles> {
    if !args.listen.ip().is_loopback() && !args.allow_remote {
        bail!(
            "refusing to listen on {} (not loopback): anyone on that network could read the sensors; \
             pass --allow-remote to do it anyway",
            args.listen
        );
    }
    if let Some(dir) = &args.static_dir
        && !dir.join("index.html").is_file()
    {
        bail!(
            "--static {}: no index.html there (build the app with `make web`, or leave --static out to \
             serve the app built into this binary)",
            dir.display()
        );
    }
    Ok(AppFiles::choose(args.static_dir.as_deref()))
}

pub async fn bind(args: &ServeArgs) -> Result<tokio::net::TcpListener> {
    let listener = tokio::net::TcpListener::bind(args.listen)
        .await
        .with_context(|| format!("cannot listen on {}", args.listen))?;
    // The bound address, not the requested one: with port 0 the OS picks the port.
    let address = listener.local_addr()?;
    if !address.ip().is_loopback() {
        tracing::warn!(%address, "listening beyond loopback: anyone who can reach this address can read the sensors");
    }
    Ok(listener)
}

/// Serves the app, `/ws` and (where `state.foxglove`) the Foxglove protocol until Ctrl-C or SIGTERM.
pub async fn serve(
    listener: tokio::net::TcpListener,
    state: Arc<ServerState>,
    args: &ServeArgs,
) -> Result<()> {
    let address = listener.local_addr()?;
    let models = crate::assets::find(AssetKind::Models, args.models.as_deref(), state.app.folder())?;
    let media = crate::assets::find(AssetKind::Media, args.media.as_deref(), state.app.folder())?;
    tracing::info!(
        app = %state.app.describe(),
        models = %folder_or_none(models.as_deref()),
        media = %folder_or_none(media.as_deref()),
        "serving"
    );
    let hosts = Arc::new(host::HostPolicy::new(address, &args.allow_hosts)?);
    let app = Router::new()
        .route("/ws", get(ws::upgrade))
        .route("/", get(ws::root))
        .merge(web_app::routes(&state.app, models.as_deref(), media.as_deref()))
        .with_state(state)
        .layer(axum::middleware::from_fn_with_state(hosts, host::check))
        .into_make_service_with_connect_info::<Connection>();
    // The one line a user looks for: stdout, so scripts can read the URL.
    println!("cobotsense: open http://{address}/");
    // (The WebSockets' small send buffer is set at the upgrade: on plain HTTP it would cap file
    // transfers at a few MB/s.)
    let listener = connection::NoDelayListener(listener);
    // Ctrl-C or SIGTERM stops accepting; open WebSockets (pages, Foxglove) would hold a graceful
    // shutdown for ever, so they get `SHUTDOWN_GRACE` to go before the server returns anyway.
    let (stopping, mut stopped) = tokio::sync::watch::channel(false);
    let server = axum::serve(listener, app).with_graceful_shutdown(async move {
        shutdown_signal().await;
        stopping.send(true).ok();
    });
    tokio::select! {
        served = server => served.context("server stopped"),
        _ = async {
            stopped.wait_for(|stop| *stop).await.ok();
            tokio::time::sleep(SHUTDOWN_GRACE).await;
        } => Ok(()),
    }
}

/// After a receive error: a message or frame over [`MAX_INBOUND_BYTES`] gets the close code 1009
/// (message too big) before the connection is dropped; other errors just end it.
pub async fn close_too_big(socket: &mut axum::extract::ws::WebSocket, error: &axum::Error) {
    use axum::extract::ws::{CloseFrame, Message, close_code};
    use std::error::Error as _;
    let too_big = error
        .source()
        .and_then(|source| source.downcast_ref::<tokio_tungstenite::tungstenite::Error>())
        .is_some_and(|error| matches!(error, tokio_tungstenite::tungstenite::Error::Capacity(_)));
    if too_big {
        tracing::warn!("closed a WebSocket that sent a message over {MAX_INBOUND_BYTES} bytes");
        let close = CloseFrame {
            code: close_code::SIZE,
            reason: format!("messages are limited to {MAX_INBOUND_BYTES} bytes").into(),
        };
        socket.send(Message::Close(Some(close))).await.ok();
    }
}

fn folder_or_none(dir: Option<&std::path::Path>) -> String {
    dir.map_or_else(|| "none found".to_owned(), |dir| dir.display().to_string())
}

/// Ctrl-C or SIGTERM: stop serving, then finish the recording.
async fn shutdown_signal() {
    let terminate = async {
        match tokio::signal::unix::signal(tokio::signal::unix::SignalKind::terminate()) {
            Ok(mut signal) => {
                signal.recv().await;
            }
            Err(_) => std::future::pending::<()>().await,
        }
    };
    tokio::select! {
        _ = tokio::signal::ctrl_c() => {}
        () = terminate => {}
    }
}

/// A random hex id per bridge run.
pub fn session_id() -> Result<String> {
    let mut bytes = [0u8; 8];
    getrandom::fill(&mut bytes)
        .map_err(|error| anyhow::anyhow!("no randomness for the session id: {error}"))?;
    Ok(bytes.iter().map(|byte| format!("{byte:02x}")).collect())
}
