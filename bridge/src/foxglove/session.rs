//! One Foxglove connection: `serverInfo`, `advertise`, a greeting `status`, then binary frames for the
//! subscribed channels. Same bounded queue as `/ws`: a client that reads too slowly loses its oldest
//! samples and gets a `status` warning saying how many.

use std::sync::Arc;

use axum::extract::ws::{Message as WsMessage, WebSocket};
use tokio::sync::broadcast::error::RecvError;

use super::protocol::{self, StatusLevel};
use super::subscriptions::Subscriptions;
use crate::channels::channel_messages;
use crate::serve::{PING_EVERY, ServerState, close_too_big};

async fn text(socket: &mut WebSocket, text: String) -> bool {
    socket.send(WsMessage::Text(text.into())).await.is_ok()
}

pub async fn serve(mut socket: WebSocket, state: Arc<ServerState>) {
    let mut feed = state.client_feed();
    let name = format!("cobotsense bridge {}", state.hello.bridge_version);
    let source = state.hello.source.name();
    let opening = [
        protocol::server_info(&name, &state.hello.session_id, source),
        protocol::advertise(),
        protocol::status(StatusLevel::Info, &state.greeting),
    ];
    for message in opening {
        if !text(&mut socket, message).await {
            return;
        }
    }
    let mut subscriptions = Subscriptions::default();
    let mut dropped = 0u64;
    let mut ping = tokio::time::interval(PING_EVERY);
    ping.tick().await;
    loop {
        tokio::select! {
            published = feed.samples.recv() => match published {
                Ok(published) => {
                    if subscriptions.is_empty() {
                        continue;
                    }
                    for on_channel in channel_messages(&published.message, &published.json) {
                        let Some(id) = subscriptions.id_for(on_channel.topic) else {
                            continue;
                        };
                        let frame = protocol::message_data(id, on_channel.t_ns, on_channel.payload.as_bytes());
                        if socket.send(WsMessage::Binary(frame.into())).await.is_err() {
                            return;
                        }
                    }
                }
                Err(RecvError::Lagged(lost)) => {
                    dropped += lost;
                    let warning = format!(
                        "this client reads too slowly: {lost} samples dropped ({dropped} in all)"
                    );
                    if !text(&mut socket, protocol::status(StatusLevel::Warning, &warning)).await {
                        return;
                    }
                }
                Err(RecvError::Closed) => return,
            },
            frame = socket.recv() => match frame {
                Some(Ok(WsMessage::Text(message))) => {
                    let problems = match protocol::parse_client(&message) {
                        Ok(op) => subscriptions.apply(op),
                        Err(problem) => vec![problem],
                    };
                    // A replay plays from its first sample once the client has a channel to see it on.
                    if !subscriptions.is_empty() {
                        feed.start();
                    }
                    for problem in problems {
                        if !text(&mut socket, protocol::status(StatusLevel::Error, &problem)).await {
                            return;
                        }
                    }
                }
                Some(Ok(WsMessage::Binary(_))) => {
                    let refusal = "client binary messages need the clientPublish capability, which this server does not offer";
                    if !text(&mut socket, protocol::status(StatusLevel::Error, refusal)).await {
                        return;
                    }
                }
                Some(Err(error)) => {
                    close_too_big(&mut socket, &error).await;
                    return;
                }
                Some(Ok(WsMessage::Close(_))) | None => return,
                Some(Ok(_)) => {}
            },
            _ = ping.tick() => {
                if socket.send(WsMessage::Ping(Vec::new().into())).await.is_err() {
                    return;
                }
            }
        }
    }
}
