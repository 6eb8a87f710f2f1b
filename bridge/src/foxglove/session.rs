//! One Foxglove connection: `serverInfo`, `advertise`, a greeting `status`, then binary frames for the
//! subscribed channels, through the session loop every client runs (`serve/session.rs`: the same
//! bounded queue as `/ws`, so a client that reads too slowly loses its oldest samples and gets a
//! `status` warning saying how many).

use std::sync::Arc;

use axum::extract::ws::{Message as WsMessage, WebSocket};

use super::protocol::{self, StatusLevel};
use super::subscriptions::Subscriptions;
use crate::channels::channel_messages;
use crate::fanout::Published;
use crate::serve::{ServerState, session};

pub async fn serve(mut socket: WebSocket, state: Arc<ServerState>) {
    let feed = state.client_feed();
    let name = format!("cobotsense bridge {}", state.hello.bridge_version);
    let source = state.hello.source.name();
    let opening = [
        protocol::server_info(&name, &state.hello.session_id, source),
        protocol::advertise(),
        protocol::status(StatusLevel::Info, &state.greeting),
    ];
    if !session::send_all(&mut socket, opening.map(text).into()).await {
        return;
    }
    session::run(socket, feed, FoxgloveClient::default()).await;
}

fn text(message: String) -> WsMessage {
    WsMessage::Text(message.into())
}

/// A Foxglove client's side of the session: binary message frames for its subscriptions.
#[derive(Default)]
struct FoxgloveClient {
    subscriptions: Subscriptions,
}

impl session::Encoder for FoxgloveClient {
    fn published(&mut self, published: &Published) -> Vec<WsMessage> {
        if self.subscriptions.is_empty() {
            return Vec::new();
        }
        channel_messages(&published.message, &published.json)
            .into_iter()
            .filter_map(|on_channel| {
                let id = self.subscriptions.id_for(on_channel.topic)?;
                let frame = protocol::message_data(id, on_channel.t_ns, on_channel.payload.as_bytes());
                Some(WsMessage::Binary(frame.into()))
            })
            .collect()
    }

    fn lagged(&mut self, lost: u64, dropped: u64) -> Vec<WsMessage> {
        let warning = format!("this client reads too slowly: {lost} samples dropped ({dropped} in all)");
        vec![text(protocol::status(StatusLevel::Warning, &warning))]
    }

    async fn text(&mut self, message: &str) -> Vec<WsMessage> {
        let problems = match protocol::parse_client(message) {
            Ok(op) => self.subscriptions.apply(op),
            Err(problem) => vec![problem],
        };
        problems
            .iter()
            .map(|problem| text(protocol::status(StatusLevel::Error, problem)))
            .collect()
    }

    fn binary(&mut self, _bytes: &[u8]) -> Vec<WsMessage> {
        let refusal =
            "client binary messages need the clientPublish capability, which this server does not offer";
        vec![text(protocol::status(StatusLevel::Error, refusal))]
    }

    fn ready(&self) -> bool {
        // A replay plays from its first sample once the client has a channel to see it on.
        !self.subscriptions.is_empty()
    }
}
