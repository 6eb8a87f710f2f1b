//! The protocol's messages: the server's JSON (`serverInfo`, `advertise`, `status`) and binary
//! message-data frames, and the client's `subscribe` / `unsubscribe`, parsed into types.

use serde::Deserialize;
use serde_json::json;

use crate::channels::Topic;

pub const SUBPROTOCOL: &str = "foxglove.websocket.v1";

/// Binary opcode of a message-data frame.
const MESSAGE_DATA: u8 = 0x01;

/// `status` levels.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StatusLevel {
    Info = 0,
    Warning = 1,
    Error = 2,
}

pub fn server_info(name: &str, session_id: &str, source: &str) -> String {
    json!({
        "op": "serverInfo",
        "name": name,
        "capabilities": [],
        "metadata": { "source": source },
        "sessionId": session_id,
    })
    .to_string()
}

/// Every channel, JSON-encoded with its JSON Schema.
pub fn advertise() -> String {
    let channels: Vec<_> = Topic::ALL
        .into_iter()
        .map(|topic| {
            json!({
                "id": topic.id(),
                "topic": topic.name(),
                "encoding": "json",
                "schemaName": topic.schema_name(),
                "schema": topic.schema(),
                "schemaEncoding": "jsonschema",
            })
        })
        .collect();
    json!({ "op": "advertise", "channels": channels }).to_string()
}

pub fn status(level: StatusLevel, message: &str) -> String {
    json!({ "op": "status", "level": level as u8, "message": message }).to_string()
}

/// opcode 0x01, subscription id (u32 LE), receive timestamp ns (u64 LE), payload.
pub fn message_data(subscription_id: u32, t_ns: u64, payload: &[u8]) -> Vec<u8> {
    let mut frame = Vec::with_capacity(13 + payload.len());
    frame.push(MESSAGE_DATA);
    frame.extend_from_slice(&subscription_id.to_le_bytes());
    frame.extend_from_slice(&t_ns.to_le_bytes());
    frame.extend_from_slice(payload);
    frame
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
pub struct Subscription {
    pub id: u32,
    #[serde(rename = "channelId")]
    pub channel_id: u64,
}

/// What a client may send (the bridge declares no optional capability).
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum ClientOp {
    Subscribe(Vec<Subscription>),
    Unsubscribe(Vec<u32>),
}

#[derive(Deserialize)]
#[serde(tag = "op")]
enum Wire {
    #[serde(rename = "subscribe")]
    Subscribe { subscriptions: Vec<Subscription> },
    #[serde(rename = "unsubscribe")]
    Unsubscribe {
        #[serde(rename = "subscriptionIds")]
        subscription_ids: Vec<u32>,
    },
}

/// A client text frame; the error says what was wrong, for a `status` reply.
pub fn parse_client(text: &str) -> Result<ClientOp, String> {
    let value: serde_json::Value = serde_json::from_str(text).map_err(|e| format!("not JSON: {e}"))?;
    let op = value
        .get("op")
        .and_then(|op| op.as_str())
        .ok_or("a client message needs an \"op\"")?
        .to_owned();
    match serde_json::from_value::<Wire>(value) {
        Ok(Wire::Subscribe { subscriptions }) => Ok(ClientOp::Subscribe(subscriptions)),
        Ok(Wire::Unsubscribe { subscription_ids }) => Ok(ClientOp::Unsubscribe(subscription_ids)),
        Err(_) if op != "subscribe" && op != "unsubscribe" => Err(format!(
            "operation {op:?} is not supported by this server (capabilities: none)"
        )),
        Err(error) => Err(format!("malformed {op}: {error}")),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn message_data_frames_are_opcode_id_timestamp_payload_little_endian() {
        let frame = message_data(0x0102_0304, 0x1122_3344_5566_7788, b"{}");
        assert_eq!(
            frame,
            [
                0x01, 0x04, 0x03, 0x02, 0x01, 0x88, 0x77, 0x66, 0x55, 0x44, 0x33, 0x22, 0x11, b'{', b'}'
            ]
        );
    }

    #[test]
    fn client_messages_parse_or_say_what_is_wrong() {
        assert_eq!(
            parse_client(r#"{"op":"subscribe","subscriptions":[{"id":0,"channelId":3}]}"#),
            Ok(ClientOp::Subscribe(vec![Subscription { id: 0, channel_id: 3 }]))
        );
        assert_eq!(
            parse_client(r#"{"op":"unsubscribe","subscriptionIds":[0,7]}"#),
            Ok(ClientOp::Unsubscribe(vec![0, 7]))
        );
        let cases = [
            ("nope", "not JSON"),
            (r#"{"subscriptions":[]}"#, "needs an \"op\""),
            (r#"{"op":"getParameters","parameterNames":[]}"#, "not supported"),
            (
                r#"{"op":"subscribe","subscriptions":[{"id":-1,"channelId":3}]}"#,
                "malformed subscribe",
            ),
        ];
        for (text, expected) in cases {
            let error = parse_client(text).unwrap_err();
            assert!(error.contains(expected), "{text}: {error}");
        }
    }

    #[test]
    fn advertise_lists_every_channel_with_its_schema() {
        let value: serde_json::Value = serde_json::from_str(&advertise()).unwrap();
        let channels = value["channels"].as_array().unwrap();
        assert_eq!(channels.len(), Topic::ALL.len());
        let transform = channels.iter().find(|c| c["topic"] == "/tof/transform").unwrap();
        assert_eq!(transform["schemaName"], "foxglove.FrameTransform");
        assert_eq!(transform["encoding"], "json");
    }
}
