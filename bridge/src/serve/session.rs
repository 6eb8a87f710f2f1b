//! The loop every WebSocket client runs, whatever it speaks: samples from its feed out, the client's
//! frames in, a keep-alive ping every [`PING_EVERY`], and the bounded queue's rule (a client that
//! reads too slowly loses its oldest samples and is told how many). What goes on the wire is the
//! [`Encoder`]'s: `/ws` pages send the messages' JSON (`serve/ws.rs`), Foxglove clients binary
//! frames per subscribed channel (`foxglove/session.rs`).

use axum::extract::ws::{Message as WsMessage, WebSocket};
use tokio::sync::broadcast::error::RecvError;

use super::{ClientFeed, PING_EVERY, close_too_big};
use crate::fanout::Published;

/// One protocol's side of a session: what each event puts on the wire.
pub trait Encoder {
    /// The frames for one published message (none when the client does not want it).
    fn published(&mut self, published: &Published) -> Vec<WsMessage>;

    /// The frames telling the client it lost `lost` messages (`dropped` in all) by reading slowly.
    fn lagged(&mut self, lost: u64, dropped: u64) -> Vec<WsMessage>;

    /// The answer to a text frame from the client.
    fn text(&mut self, text: &str) -> impl Future<Output = Vec<WsMessage>> + Send;

    /// The answer to a binary frame from the client.
    fn binary(&mut self, bytes: &[u8]) -> Vec<WsMessage>;

    /// The client is ready for its feed (a replay then starts playing for it).
    fn ready(&self) -> bool;
}

/// Sends `frames` in order; `false` once the client is gone.
pub async fn send_all(socket: &mut WebSocket, frames: Vec<WsMessage>) -> bool {
    for frame in frames {
        if socket.send(frame).await.is_err() {
            return false;
        }
    }
    true
}

/// Runs the session until the client or the feed goes.
pub async fn run(mut socket: WebSocket, mut feed: ClientFeed, mut encoder: impl Encoder + Send) {
    if encoder.ready() {
        feed.start();
    }
    let mut dropped = 0u64;
    let mut ping = tokio::time::interval(PING_EVERY);
    ping.tick().await;
    loop {
        let frames = tokio::select! {
            published = feed.samples.recv() => match published {
                Ok(published) => encoder.published(&published),
                Err(RecvError::Lagged(lost)) => {
                    dropped += lost;
                    encoder.lagged(lost, dropped)
                }
                Err(RecvError::Closed) => return,
            },
            frame = socket.recv() => match frame {
                Some(Ok(WsMessage::Text(text))) => {
                    let answer = encoder.text(&text).await;
                    if encoder.ready() {
                        feed.start();
                    }
                    answer
                }
                Some(Ok(WsMessage::Binary(bytes))) => encoder.binary(&bytes),
                Some(Err(error)) => {
                    close_too_big(&mut socket, &error).await;
                    return;
                }
                Some(Ok(WsMessage::Close(_))) | None => return,
                Some(Ok(_)) => Vec::new(),
            },
            _ = ping.tick() => vec![WsMessage::Ping(Vec::new().into())],
        };
        if !send_all(&mut socket, frames).await {
            return;
        }
    }
}
