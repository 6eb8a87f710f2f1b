//! One `/ws` connection: origin check, `hello`, a status line, then the sample stream; control
//! messages from the page; keep-alive pings; a slow page loses its oldest samples and is told. An
//! upgrade offering `foxglove.websocket.v1` (on `/ws` or `/`) goes to [`crate::foxglove`] instead.

use std::sync::Arc;

use axum::extract::ws::rejection::WebSocketUpgradeRejection;
use axum::extract::ws::{Message as WsMessage, WebSocket, WebSocketUpgrade};
use axum::extract::{ConnectInfo, State};
use axum::http::{HeaderMap, Method, StatusCode, header};
use axum::response::{IntoResponse, Response};
use cobotsense_core::protocol::{DecodeError, Level, Message};

use super::{Connection, MAX_INBOUND_BYTES, ServerState, session};
use crate::fanout::{Fanout, Published};

pub async fn upgrade(
    State(state): State<Arc<ServerState>>,
    ConnectInfo(connection): ConnectInfo<Connection>,
    headers: HeaderMap,
    ws: WebSocketUpgrade,
) -> Response {
    if !state.origins.allows_request(&headers) {
        let origin = headers.get_all(header::ORIGIN).iter().collect::<Vec<_>>();
        tracing::warn!(?origin, "refused a WebSocket connection from a foreign page");
        return (
            StatusCode::FORBIDDEN,
            "origin not allowed; start the bridge with --allow-origin",
        )
            .into_response();
    }
    connection.use_websocket_send_buffer();
    // Pages and Foxglove clients send small control messages: a bounded message keeps each
    // connection's memory bounded (beyond it the connection is closed with 1009).
    let ws = ws
        .max_message_size(MAX_INBOUND_BYTES)
        .max_frame_size(MAX_INBOUND_BYTES)
        .protocols([crate::foxglove::SUBPROTOCOL]);
    if ws.selected_protocol().is_some() && !state.foxglove {
        return (
            StatusCode::BAD_REQUEST,
            "the hub does not speak the Foxglove protocol: connect Foxglove to a cell's bridge",
        )
            .into_response();
    }
    if ws.selected_protocol().is_some() {
        return ws.on_upgrade(move |socket| crate::foxglove::serve(socket, state));
    }
    ws.on_upgrade(move |socket| serve(socket, state))
}

/// `/`: a Foxglove client's WebSocket upgrade (Foxglove and Lichtblick connect to `ws://HOST:PORT`),
/// otherwise the app's page.
pub async fn root(
    State(state): State<Arc<ServerState>>,
    connection: ConnectInfo<Connection>,
    method: Method,
    headers: HeaderMap,
    ws: Result<WebSocketUpgrade, WebSocketUpgradeRejection>,
) -> Response {
    if let Ok(ws) = ws {
        return upgrade(State(state), connection, headers, ws).await;
    }
    super::web_app::index(&state.app, method, &headers).await
}

fn text_frame(message: &Message) -> WsMessage {
    WsMessage::Text(message.to_json().into())
}

async fn serve(mut socket: WebSocket, state: Arc<ServerState>) {
    let feed = state.client_feed();
    let greeting = feed
        .fanout
        .status(Level::Info, state.greeting.clone(), None, None, 0);
    let mut opening = vec![
        text_frame(&Message::Hello(state.hello.clone())),
        text_frame(&greeting),
    ];
    // Subscribed first (the feed), then the snapshot: a port change in between is told twice, never
    // missed.
    opening.extend(
        feed.fanout
            .standing()
            .into_iter()
            .map(|port_state| WsMessage::Text(port_state.as_ref().into())),
    );
    if !session::send_all(&mut socket, opening).await {
        return;
    }
    let page = Page {
        state: state.clone(),
        fanout: feed.fanout.clone(),
        watching: None,
    };
    session::run(socket, feed, page).await;
}

/// A `/ws` page's side of the session: every message's JSON, control messages answered.
struct Page {
    state: Arc<ServerState>,
    /// The fan-out this page's feed reads (its own while replaying): its counters go in the warnings.
    fanout: Arc<Fanout>,
    /// A hub page's `watch`: only that cell's messages (and those about no cell) are sent.
    watching: Option<String>,
}

impl session::Encoder for Page {
    fn published(&mut self, published: &Published) -> Vec<WsMessage> {
        if let (Some(watched), Some(cell)) = (&self.watching, published.message.cell())
            && watched != cell
        {
            return Vec::new();
        }
        vec![WsMessage::Text(published.json.as_ref().into())]
    }

    fn lagged(&mut self, lost: u64, dropped: u64) -> Vec<WsMessage> {
        let warning = self.fanout.status(
            Level::Warning,
            format!("this page reads too slowly: {lost} samples dropped ({dropped} in all)"),
            None,
            None,
            dropped,
        );
        vec![text_frame(&warning)]
    }

    async fn text(&mut self, text: &str) -> Vec<WsMessage> {
        let parsed = match Message::from_json(text) {
            Ok(Message::Watch(watch)) => {
                self.watching = Some(watch.cell);
                return Vec::new();
            }
            parsed => parsed,
        };
        control(&self.state, parsed)
            .await
            .map(|reply| text_frame(&reply))
            .into_iter()
            .collect()
    }

    fn binary(&mut self, _bytes: &[u8]) -> Vec<WsMessage> {
        Vec::new()
    }

    fn ready(&self) -> bool {
        // A page reads from its first message on: a replay plays for it at once.
        true
    }
}

/// Handles a page -> bridge text frame (parsed); the reply for the page, if any.
async fn control(state: &ServerState, parsed: Result<Message, DecodeError>) -> Option<Message> {
    let error = |message: String| Some(state.fanout.status(Level::Error, message, None, None, 0));
    match parsed {
        Ok(Message::Control(control)) => match &state.simulator_control {
            Some(sender) => {
                if sender.send(control.scenario).await.is_err() {
                    return error("the simulator has stopped".into());
                }
                Some(state.fanout.status(
                    Level::Info,
                    format!("simulator scenario: {}", control.scenario.name()),
                    None,
                    None,
                    0,
                ))
            }
            None => error("scenario control needs the bridge in --simulate mode".into()),
        },
        Ok(_) => error("the bridge only accepts control messages from pages".into()),
        Err(problem) => error(format!("not a control message: {problem}")),
    }
}
