//! The Foxglove WebSocket protocol as a client sees it, written from the published spec
//! (`foxglove.websocket.v1`): subprotocol negotiation on the bridge's own port, `serverInfo`,
//! `advertise` with JSON Schemas, subscribe / unsubscribe, binary message-data frames whose payloads
//! validate against the advertised schemas, errors as `status`; and an MCAP written by `--record` holds
//! the same channels with the same schemas.
#![cfg(test)]

mod common;

use std::collections::{BTreeMap, BTreeSet, HashMap};
use std::process::Command;
use std::time::{Duration, Instant};

use common::{start_bridge, temp_dir};
use futures_util::{SinkExt, StreamExt};
use serde_json::{Value, json};
use tokio_tungstenite::tungstenite::Message;
use tokio_tungstenite::tungstenite::client::IntoClientRequest;

const SUBPROTOCOL: &str = "foxglove.websocket.v1";

type Socket = tokio_tungstenite::WebSocketStream<tokio_tungstenite::MaybeTlsStream<tokio::net::TcpStream>>;

async fn connect(url: &str) -> Socket {
    let mut request = url.into_client_request().unwrap();
    request
        .headers_mut()
        .insert("Sec-WebSocket-Protocol", SUBPROTOCOL.parse().unwrap());
    let (socket, response) = tokio_tungstenite::connect_async(request).await.unwrap();
    assert_eq!(
        response
            .headers()
            .get("Sec-WebSocket-Protocol")
            .map(|v| v.to_str().unwrap()),
        Some(SUBPROTOCOL),
        "the server selects the subprotocol"
    );
    socket
}

/// The next frame: text as JSON, or binary as (subscription id, timestamp, payload).
enum Frame {
    Json(Value),
    Data(u32, u64, Value),
}

async fn next_frame(socket: &mut Socket) -> Frame {
    loop {
        match tokio::time::timeout(Duration::from_secs(10), socket.next()).await {
            Ok(Some(Ok(Message::Text(text)))) => return Frame::Json(serde_json::from_str(&text).unwrap()),
            Ok(Some(Ok(Message::Binary(bytes)))) => {
                assert!(bytes.len() >= 13, "a message-data frame has a 13-byte header");
                assert_eq!(bytes[0], 0x01, "opcode: message data");
                let id = u32::from_le_bytes(bytes[1..5].try_into().unwrap());
                let t_ns = u64::from_le_bytes(bytes[5..13].try_into().unwrap());
                let payload = serde_json::from_slice(&bytes[13..]).expect("a JSON payload");
                return Frame::Data(id, t_ns, payload);
            }
            Ok(Some(Ok(_))) => continue,
            other => panic!("no frame: {other:?}"),
        }
    }
}

async fn next_json(socket: &mut Socket) -> Value {
    loop {
        if let Frame::Json(value) = next_frame(socket).await {
            return value;
        }
    }
}

async fn send(socket: &mut Socket, value: Value) {
    socket
        .send(Message::Text(value.to_string().into()))
        .await
        .unwrap();
}

/// topic -> (schema name, schema text) as advertised.
fn advertised(advertise: &Value) -> BTreeMap<String, (u64, String, String)> {
    assert_eq!(advertise["op"], "advertise");
    advertise["channels"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| {
            assert_eq!(c["encoding"], "json");
            assert_eq!(c["schemaEncoding"], "jsonschema");
            (
                c["topic"].as_str().unwrap().to_owned(),
                (
                    c["id"].as_u64().unwrap(),
                    c["schemaName"].as_str().unwrap().to_owned(),
                    c["schema"].as_str().unwrap().to_owned(),
                ),
            )
        })
        .collect()
}

#[tokio::test]
async fn a_foxglove_client_subscribes_and_gets_schema_valid_frames_and_the_recording_matches() {
    let dir = temp_dir("foxglove");
    let recording = dir.join("run.mcap");
    let bridge = start_bridge(
        &dir,
        [
            "--simulate",
            "--seed",
            "4",
            "--record",
            recording.to_str().unwrap(),
        ],
    );
    // Foxglove connects to the port's root; `/ws` with the subprotocol is the same server.
    let mut socket = connect(&format!("ws://{}/", bridge.address)).await;
    let info = next_json(&mut socket).await;
    assert_eq!(info["op"], "serverInfo", "{info}");
    assert!(info["name"].as_str().unwrap().starts_with("cobotsense bridge"));
    assert!(info["capabilities"].is_array());
    assert_eq!(info["metadata"]["source"], "simulator");
    assert!(!info["sessionId"].as_str().unwrap().is_empty());
    let channels = advertised(&next_json(&mut socket).await);
    let topics: BTreeSet<&str> = channels.keys().map(String::as_str).collect();
    assert_eq!(
        topics,
        BTreeSet::from(["/hcsr04", "/sonar/position", "/status", "/tof", "/tof/transform"])
    );
    assert_eq!(channels["/tof/transform"].1, "foxglove.FrameTransform");
    let validators: HashMap<u32, (String, jsonschema::Validator)> = channels
        .iter()
        .enumerate()
        .map(|(n, (topic, (_, _, schema)))| {
            let schema: Value = serde_json::from_str(schema).unwrap();
            (
                100 + n as u32,
                (topic.clone(), jsonschema::validator_for(&schema).unwrap()),
            )
        })
        .collect();
    let subscriptions: Vec<Value> = validators
        .iter()
        .map(|(id, (topic, _))| json!({ "id": id, "channelId": channels[topic].0 }))
        .collect();
    send(
        &mut socket,
        json!({ "op": "subscribe", "subscriptions": subscriptions }),
    )
    .await;

    // Frames on every sample channel, each payload valid against its channel's schema.
    let mut seen: BTreeMap<String, usize> = BTreeMap::new();
    let mut tof_at: HashMap<u64, Value> = HashMap::new();
    let mut transforms: Vec<(u64, Value)> = Vec::new();
    let deadline = Instant::now() + Duration::from_secs(20);
    while ["/hcsr04", "/sonar/position", "/tof", "/tof/transform"]
        .iter()
        .any(|t| seen.get(*t).copied().unwrap_or(0) < 5)
    {
        assert!(Instant::now() < deadline, "frames seen: {seen:?}");
        let Frame::Data(id, t_ns, payload) = next_frame(&mut socket).await else {
            continue;
        };
        let (topic, validator) = validators.get(&id).expect("a frame for a subscription we made");
        if let Err(error) = validator.validate(&payload) {
            panic!("{topic} payload does not match its schema: {error}\n{payload}");
        }
        *seen.entry(topic.clone()).or_default() += 1;
        match topic.as_str() {
            "/hcsr04" | "/tof" | "/status" => assert_eq!(payload["t_ns"].as_u64(), Some(t_ns), "{topic}"),
            _ => {
                let stamp = &payload["timestamp"];
                let ns = stamp["sec"].as_u64().unwrap() * 1_000_000_000 + stamp["nsec"].as_u64().unwrap();
                assert_eq!(ns, t_ns, "{topic}");
            }
        }
        if topic == "/tof" {
            tof_at.insert(t_ns, payload);
        } else if topic == "/tof/transform" {
            transforms.push((t_ns, payload));
        }
    }
    // The transform is the pose in metres, with a unit quaternion.
    let (t_ns, transform) = transforms
        .iter()
        .find(|(t, _)| tof_at.contains_key(t))
        .expect("a transform and its sample");
    let xyz = &tof_at[t_ns]["xyz_mm"];
    for (axis, n) in [("x", 0), ("y", 1), ("z", 2)] {
        let metres = transform["translation"][axis].as_f64().unwrap();
        assert!(
            (metres * 1e3 - xyz[n].as_f64().unwrap()).abs() < 1e-9,
            "{transform}"
        );
    }
    let q = &transform["rotation"];
    let norm: f64 = ["x", "y", "z", "w"]
        .iter()
        .map(|k| q[*k].as_f64().unwrap().powi(2))
        .sum();
    assert!((norm - 1.0).abs() < 1e-9);

    // Unsubscribed channels stop; the rest go on.
    let hcsr04_id = *validators.iter().find(|(_, (t, _))| t == "/hcsr04").unwrap().0;
    send(
        &mut socket,
        json!({ "op": "unsubscribe", "subscriptionIds": [hcsr04_id] }),
    )
    .await;
    let settle = Instant::now() + Duration::from_millis(300);
    let (mut after, mut others) = (0, 0);
    let until = Instant::now() + Duration::from_millis(1500);
    while Instant::now() < until {
        if let Frame::Data(id, ..) = next_frame(&mut socket).await
            && Instant::now() > settle
        {
            if id == hcsr04_id { after += 1 } else { others += 1 }
        }
    }
    assert_eq!(after, 0, "frames after unsubscribe");
    assert!(others > 10, "{others}");

    // What the spec forbids, and what the server does not offer, is answered with an error status.
    send(
        &mut socket,
        json!({ "op": "subscribe", "subscriptions": [{ "id": 1, "channelId": 999 }] }),
    )
    .await;
    send(
        &mut socket,
        json!({ "op": "getParameters", "parameterNames": [] }),
    )
    .await;
    let mut errors = Vec::new();
    while errors.len() < 2 {
        let message = next_json(&mut socket).await;
        if message["op"] == "status" && message["level"] == 2 {
            errors.push(message["message"].as_str().unwrap().to_owned());
        }
    }
    assert!(errors[0].contains("no channel 999"), "{errors:?}");
    assert!(errors[1].contains("not supported"), "{errors:?}");

    // Our own app's protocol is still on /ws without the subprotocol.
    let (mut page, _) = tokio_tungstenite::connect_async(format!("ws://{}/ws", bridge.address))
        .await
        .unwrap();
    assert!(matches!(
        common::next_message(&mut page).await,
        cobotsense_core::protocol::Message::Hello(_)
    ));

    Command::new("kill")
        .args(["-TERM", &bridge.child.id().to_string()])
        .status()
        .unwrap();
    let mut bridge = bridge;
    assert!(bridge.child.wait().unwrap().success());
    // The recording: the same channels, schema names and schemas, plus the raw serial lines.
    let bytes = std::fs::read(&recording).unwrap();
    let summary = mcap::Summary::read(&bytes).unwrap().expect("a summary section");
    let mut recorded = BTreeMap::new();
    for channel in summary.channels.values() {
        let schema = channel.schema.as_ref().expect("every channel has a schema");
        assert_eq!(schema.encoding, "jsonschema");
        assert_eq!(channel.message_encoding, "json");
        recorded.insert(
            channel.topic.clone(),
            (
                schema.name.clone(),
                String::from_utf8(schema.data.to_vec()).unwrap(),
            ),
        );
    }
    assert_eq!(
        recorded.remove("/serial/simulator").map(|s| s.0),
        Some("cobotsense.SerialLine".into())
    );
    let live: BTreeMap<String, (String, String)> = channels
        .into_iter()
        .map(|(topic, (_, name, schema))| (topic, (name, schema)))
        .collect();
    assert_eq!(recorded, live);
    let counts = summary.stats.expect("statistics").channel_message_counts;
    let transform_id = summary
        .channels
        .values()
        .find(|c| c.topic == "/tof/transform")
        .unwrap()
        .id;
    assert!(counts.get(&transform_id).copied().unwrap_or(0) > 5, "{counts:?}");
}

#[tokio::test]
async fn a_slow_foxglove_client_loses_old_messages_and_is_told() {
    let dir = temp_dir("foxglove-slow");
    let bridge = start_bridge(&dir, ["--simulate"]);
    // A tiny receive buffer, and it reads nothing for a while after subscribing.
    let socket = tokio::net::TcpSocket::new_v4().unwrap();
    socket.set_recv_buffer_size(2048).unwrap();
    let stream = socket.connect(bridge.address.parse().unwrap()).await.unwrap();
    let mut request = format!("ws://{}/", bridge.address).into_client_request().unwrap();
    request
        .headers_mut()
        .insert("Sec-WebSocket-Protocol", SUBPROTOCOL.parse().unwrap());
    let stream = tokio_tungstenite::MaybeTlsStream::Plain(stream);
    let (mut slow, _) = tokio_tungstenite::client_async(request, stream).await.unwrap();
    let channels = advertised(&loop {
        let message = next_json(&mut slow).await;
        if message["op"] == "advertise" {
            break message;
        }
    });
    let subscriptions: Vec<Value> = channels
        .values()
        .enumerate()
        .map(|(n, (channel_id, _, _))| json!({ "id": n, "channelId": channel_id }))
        .collect();
    send(
        &mut slow,
        json!({ "op": "subscribe", "subscriptions": subscriptions }),
    )
    .await;
    tokio::time::sleep(Duration::from_secs(8)).await;
    let deadline = Instant::now() + Duration::from_secs(20);
    loop {
        assert!(
            Instant::now() < deadline,
            "the slow client was never told about dropped messages"
        );
        if let Frame::Json(message) = next_frame(&mut slow).await
            && message["op"] == "status"
            && message["level"] == 1
        {
            let said = message["message"].as_str().unwrap();
            assert!(
                said.contains("reads too slowly") && said.contains("dropped"),
                "{said}"
            );
            break;
        }
    }
}
