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
use tokio::sync::broadcast::error::RecvError;

use super::{Connection, MAX_INBOUND_BYTES, PING_EVERY, ServerState, close_too_big};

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

async fn send(socket: &mut WebSocket, message: &Message) -> bool {
    socket
        .send(WsMessage::Text(message.to_json().into()))
        .await
        .is_ok()
}

async fn serve(mut socket: WebSocket, state: Arc<ServerState>) {
    let mut feed = state.client_feed();
    feed.start();
    let greeting = feed
        .fanout
        .status(Level::Info, state.greeting.clone(), None, None, 0);
    if !send(&mut socket, &Message::Hello(state.hello.clone())).await || !send(&mut socket, &greeting).await {
        return;
    }
    // Subscribed first, then the snapshot: a port change in between is told twice, never missed.
    for port_state in feed.fanout.standing() {
        if socket
            .send(WsMessage::Text(port_state.as_ref().into()))
            .await
            .is_err()
        {
            return;
        }
    }
    let mut dropped = 0u64;
    // A hub page's `watch`: only that cell's messages (and those about no cell) are sent.
    let mut watching: Option<String> = None;
    let mut ping = tokio::time::interval(PING_EVERY);
    ping.tick().await;
    loop {
        tokio::select! {
            sample = feed.samples.recv() => match sample {
                Ok(published) => {
                    if let (Some(watched), Some(cell)) = (&watching, published.message.cell())
                        && watched != cell
                    {
                        continue;
                    }
                    if socket.send(WsMessage::Text(published.json.as_ref().into())).await.is_err() {
                        break;
                    }
                }
                Err(RecvError::Lagged(lost)) => {
                    dropped += lost;
                    let warning = feed.fanout.status(
                        Level::Warning,
                        format!("this page reads too slowly: {lost} samples dropped ({dropped} in all)"),
                        None, None, dropped,
                    );
                    if !send(&mut socket, &warning).await {
                        break;
                    }
                }
                Err(RecvError::Closed) => break,
            },
            frame = socket.recv() => match frame {
                Some(Ok(WsMessage::Text(text))) => {
                    let parsed = match Message::from_json(&text) {
                        Ok(Message::Watch(watch)) => {
                            watching = Some(watch.cell);
                            continue;
                        }
                        parsed => parsed,
                    };
                    if let Some(reply) = control(&state, parsed).await && !send(&mut socket, &reply).await {
                        break;
                    }
                }
                Some(Err(error)) => {
                    close_too_big(&mut socket, &error).await;
                    break;
                }
                Some(Ok(WsMessage::Close(_))) | None => break,
                Some(Ok(_)) => {}
            },
            _ = ping.tick() => {
                if socket.send(WsMessage::Ping(Vec::new().into())).await.is_err() {
                    break;
                }
            }
        }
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
