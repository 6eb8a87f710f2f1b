//! The Foxglove WebSocket protocol (`foxglove.websocket.v1`, written from the published spec) on the
//! bridge's port: a WebSocket upgrade that offers the subprotocol gets `serverInfo`, one `advertise` of
//! the [`crate::channels`], then binary message-data frames for what it subscribes to. Foxglove and
//! Lichtblick connect to `ws://HOST:PORT` (or `/ws`); our own app keeps its protocol on `/ws`.

mod protocol;
mod session;
mod subscriptions;

pub use protocol::SUBPROTOCOL;
pub use session::serve;
