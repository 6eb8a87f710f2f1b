//! The WebSocket wire protocol between the bridge and the browser app (`/ws`), defined once for both.
//!
//! Every message is one JSON text frame, an object tagged by `"type"`. The bridge sends [`Hello`] first
//! on every connection; a page checks [`Hello::version`] against [`PROTOCOL_VERSION`] before trusting
//! anything else.

use serde::{Deserialize, Serialize};

/// Version of the `/ws` protocol; bumped on any incompatible change to a message.
pub const PROTOCOL_VERSION: u32 = 1;

/// A sensor stream the bridge offers.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Stream {
    /// The HC-SR04 sonar pair.
    Hcsr04,
    /// The 3-emitter / 3-receiver ultrasonic time-of-flight board.
    Tof,
}

/// First message on every connection: who is talking and what it will send.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Hello {
    /// [`PROTOCOL_VERSION`] of the sender.
    pub version: u32,
    /// Random per bridge run, so a page can tell a restarted bridge from a reconnect.
    pub session_id: String,
    /// Version of the bridge binary (`CARGO_PKG_VERSION`).
    pub bridge_version: String,
    /// The streams this bridge will send samples for (empty when no sensor is attached).
    pub sensors: Vec<Stream>,
}

/// Every message on `/ws`, tagged by `"type"`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case")]
pub enum Message {
    Hello(Hello),
}

/// Why a text frame is not a message of this protocol.
#[derive(Debug, thiserror::Error)]
pub enum DecodeError {
    #[error("not a cobotsense protocol message: {0}")]
    Json(#[from] serde_json::Error),
    #[error(
        "bridge speaks protocol version {found}, this app speaks {expected}: reload the page or update the bridge"
    )]
    Version { found: u32, expected: u32 },
}

impl Message {
    /// The JSON text frame for this message.
    pub fn to_json(&self) -> String {
        // Serialising these plain structs cannot fail: no maps with non-string keys, no foreign types.
        serde_json::to_string(self).unwrap_or_default()
    }

    /// Parses one text frame; a `hello` from another protocol version is an error, not a message.
    pub fn from_json(text: &str) -> Result<Self, DecodeError> {
        let message: Message = serde_json::from_str(text)?;
        match &message {
            Message::Hello(hello) if hello.version != PROTOCOL_VERSION => Err(DecodeError::Version {
                found: hello.version,
                expected: PROTOCOL_VERSION,
            }),
            _ => Ok(message),
        }
    }
}

#[cfg(all(test, not(target_arch = "wasm32")))]
mod tests {
    use super::*;

    fn hello() -> Message {
        Message::Hello(Hello {
            version: PROTOCOL_VERSION,
            session_id: "3f2a9c1e".into(),
            bridge_version: "0.1.0".into(),
            sensors: vec![Stream::Hcsr04, Stream::Tof],
        })
    }

    #[test]
    fn hello_wire_format_is_pinned() {
        insta::assert_snapshot!(hello().to_json());
    }

    #[test]
    fn hello_round_trips() {
        let message = hello();
        assert_eq!(Message::from_json(&message.to_json()).unwrap(), message);
    }

    #[test]
    fn other_protocol_version_is_a_clear_error() {
        let text = hello().to_json().replace("\"version\":1", "\"version\":99");
        let error = Message::from_json(&text).unwrap_err();
        assert!(
            matches!(
                error,
                DecodeError::Version {
                    found: 99,
                    expected: 1
                }
            ),
            "{error}"
        );
    }

    #[test]
    fn unknown_type_is_an_error_not_a_panic() {
        assert!(Message::from_json(r#"{"type":"bogus"}"#).is_err());
        assert!(Message::from_json("not json").is_err());
    }
}
