//! One `/ws` connection: origin check, then `hello`, then the sample stream.

use std::sync::Arc;

use axum::extract::State;
use axum::extract::ws::{Message as WsMessage, WebSocket, WebSocketUpgrade};
use axum::http::{HeaderMap, StatusCode, header};
use axum::response::{IntoResponse, Response};
use cobotsense_core::protocol::{Hello, Message, PROTOCOL_VERSION};

use super::ServerState;

pub async fn upgrade(
    State(state): State<Arc<ServerState>>,
    headers: HeaderMap,
    ws: WebSocketUpgrade,
) -> Response {
    let origin = headers.get(header::ORIGIN).and_then(|value| value.to_str().ok());
    if !state.origins.allows(origin) {
        tracing::warn!(?origin, "refused a /ws connection from a foreign page");
        return (
            StatusCode::FORBIDDEN,
            "origin not allowed; start the bridge with --allow-origin",
        )
            .into_response();
    }
    ws.on_upgrade(move |socket| serve(socket, state))
}

async fn serve(mut socket: WebSocket, state: Arc<ServerState>) {
    let hello = Message::Hello(Hello {
        version: PROTOCOL_VERSION,
        session_id: state.session_id.clone(),
        bridge_version: env!("CARGO_PKG_VERSION").to_owned(),
        sensors: Vec::new(),
    });
    if socket
        .send(WsMessage::Text(hello.to_json().into()))
        .await
        .is_err()
    {
        return;
    }
    // Until sensors stream, the connection only has to notice when the page goes away.
    while let Some(Ok(frame)) = socket.recv().await {
        if matches!(frame, WsMessage::Close(_)) {
            break;
        }
    }
}
