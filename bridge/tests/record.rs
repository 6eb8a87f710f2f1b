//! `--record` writes an MCAP file with raw lines and samples; `--replay` plays it through the same
//! pipeline and reproduces the recorded samples exactly.
#![cfg(test)]

mod common;

use std::path::Path;
use std::process::Command;
use std::time::{Duration, Instant};

use common::{start_bridge, temp_dir};
use futures_util::{SinkExt, StreamExt};
use tokio_tungstenite::tungstenite::Message;

/// Sample messages (hcsr04, tof) as JSON values without the simulator's `truth`, which the raw lines
/// do not carry.
fn sample(text: &str) -> Option<serde_json::Value> {
    let mut value: serde_json::Value = serde_json::from_str(text).ok()?;
    let kind = value.get("type")?.as_str()?.to_owned();
    if kind != "hcsr04" && kind != "tof" {
        return None;
    }
    value.as_object_mut()?.remove("truth");
    Some(value)
}

fn recorded_samples(path: &Path) -> (Vec<serde_json::Value>, usize) {
    let bytes = std::fs::read(path).unwrap();
    let (mut samples, mut raw) = (Vec::new(), 0);
    for message in mcap::MessageStream::new(&bytes).unwrap() {
        let message = message.unwrap();
        let topic = message.channel.topic.as_str();
        assert!(
            message
                .channel
                .schema
                .as_ref()
                .is_some_and(|s| s.encoding == "jsonschema"),
            "{topic} has a schema"
        );
        if topic.starts_with("/serial/") {
            raw += 1;
        } else if let Some(value) = sample(std::str::from_utf8(&message.data).unwrap()) {
            samples.push(value);
        }
    }
    (samples, raw)
}

#[tokio::test]
async fn a_replayed_recording_reproduces_the_recorded_samples() {
    let dir = temp_dir("record-replay");
    let recording = dir.join("run.mcap");
    let raw_log = dir.join("run.log");
    let mut recorder = start_bridge(
        &dir,
        [
            "--simulate",
            "--seed",
            "3",
            "--record",
            recording.to_str().unwrap(),
            "--raw-log",
            raw_log.to_str().unwrap(),
        ],
    );
    tokio::time::sleep(Duration::from_millis(1500)).await;
    // SIGTERM: the bridge finishes the file (summary and footer) before it exits.
    Command::new("kill")
        .args(["-TERM", &recorder.child.id().to_string()])
        .status()
        .unwrap();
    assert!(recorder.child.wait().unwrap().success());
    let (expected, raw_lines) = recorded_samples(&recording);
    // The plain log holds the same lines as the MCAP's raw channel, and `export` gives it back.
    let exported = dir.join("exported.log");
    let status = Command::new(env!("CARGO_BIN_EXE_cobotsense"))
        .args([
            "export",
            "--raw-log",
            exported.to_str().unwrap(),
            recording.to_str().unwrap(),
        ])
        .status()
        .unwrap();
    assert!(status.success());
    let logged = std::fs::read_to_string(&raw_log).unwrap();
    assert_eq!(logged.lines().count(), raw_lines);
    assert_eq!(std::fs::read_to_string(&exported).unwrap(), logged);
    assert!(
        logged
            .lines()
            .all(|line| line.starts_with("HC,") || line.starts_with("TOF,"))
    );
    assert!(
        expected.len() > 60 && raw_lines >= expected.len(),
        "{} samples, {raw_lines} raw lines",
        expected.len()
    );

    let replayer = start_bridge(&dir, ["--replay", recording.to_str().unwrap(), "--speed", "20"]);
    let address = &replayer.address;
    // Each client gets its own playback from the first sample: a page, a second page that joins while
    // the first one's plays, and a Foxglove client alone.
    let mut first = Page::connect(address).await;
    for _ in 0..10 {
        first.read_one().await;
    }
    let second = Page::connect(address).await;
    let (first, second) = tokio::join!(first.read_to_end(), second.read_to_end());
    let foxglove = foxglove_replay(address).await;
    for (client, replayed) in [
        ("first page", first),
        ("second page", second),
        ("Foxglove client", foxglove),
    ] {
        assert_eq!(replayed.len(), expected.len(), "{client}");
        for (n, (got, want)) in replayed.iter().zip(&expected).enumerate() {
            assert_eq!(got, want, "{client}: sample {n} differs");
        }
    }
}

/// A page reading a replay.
struct Page {
    socket: tokio_tungstenite::WebSocketStream<tokio_tungstenite::MaybeTlsStream<tokio::net::TcpStream>>,
    samples: Vec<serde_json::Value>,
    finished: bool,
}

impl Page {
    async fn connect(address: &str) -> Self {
        let (socket, _) = tokio_tungstenite::connect_async(format!("ws://{address}/ws"))
            .await
            .unwrap();
        Self {
            socket,
            samples: Vec::new(),
            finished: false,
        }
    }

    /// Reads one message (samples kept; the hello checked; "replay finished" noted).
    async fn read_one(&mut self) {
        let Ok(Some(Ok(Message::Text(text)))) =
            tokio::time::timeout(Duration::from_secs(10), self.socket.next()).await
        else {
            return;
        };
        if text.contains("replay finished") {
            self.finished = true;
        }
        if text.contains(r#""type":"hello""#) {
            assert!(text.contains(r#""source":"replay""#), "{text}");
        }
        self.samples.extend(sample(&text));
    }

    /// Every sample until this page's own "replay finished".
    async fn read_to_end(mut self) -> Vec<serde_json::Value> {
        let deadline = Instant::now() + Duration::from_secs(30);
        while !self.finished {
            assert!(Instant::now() < deadline, "replay did not finish");
            self.read_one().await;
        }
        self.samples
    }
}

/// A Foxglove client alone (no page): subscribes to the sample channels and the status channel, and reads
/// its own playback to its "replay finished".
async fn foxglove_replay(address: &str) -> Vec<serde_json::Value> {
    use tokio_tungstenite::tungstenite::client::IntoClientRequest;
    let mut request = format!("ws://{address}/").into_client_request().unwrap();
    request
        .headers_mut()
        .insert("Sec-WebSocket-Protocol", "foxglove.websocket.v1".parse().unwrap());
    let (mut socket, _) = tokio_tungstenite::connect_async(request).await.unwrap();
    let mut subscribed: std::collections::HashMap<u64, String> = std::collections::HashMap::new();
    let mut samples = Vec::new();
    let deadline = Instant::now() + Duration::from_secs(30);
    loop {
        assert!(
            Instant::now() < deadline,
            "the Foxglove client's replay did not finish"
        );
        let Ok(Some(Ok(message))) = tokio::time::timeout(Duration::from_secs(10), socket.next()).await else {
            continue;
        };
        match message {
            Message::Text(text) => {
                let value: serde_json::Value = serde_json::from_str(&text).unwrap();
                if value["op"] != "advertise" {
                    continue;
                }
                let mut subscriptions = Vec::new();
                for channel in value["channels"].as_array().unwrap() {
                    let topic = channel["topic"].as_str().unwrap();
                    if ["/hcsr04", "/tof", "/status"].contains(&topic) {
                        let id = subscriptions.len() as u64 + 1;
                        subscribed.insert(id, topic.to_owned());
                        subscriptions.push(serde_json::json!({"id": id, "channelId": channel["id"]}));
                    }
                }
                let subscribe = serde_json::json!({"op": "subscribe", "subscriptions": subscriptions});
                socket
                    .send(Message::Text(subscribe.to_string().into()))
                    .await
                    .unwrap();
            }
            Message::Binary(bytes) => {
                let id = u64::from(u32::from_le_bytes(bytes[1..5].try_into().unwrap()));
                let payload = std::str::from_utf8(&bytes[13..]).unwrap();
                if subscribed.get(&id).is_some_and(|topic| topic == "/status") {
                    if payload.contains("replay finished") {
                        return samples;
                    }
                    continue;
                }
                samples.extend(sample(payload));
            }
            _ => {}
        }
    }
}

#[test]
fn a_file_that_is_not_a_recording_is_a_clear_error() {
    let dir = temp_dir("record-bogus");
    let bogus = dir.join("bogus.mcap");
    std::fs::write(&bogus, "not an mcap file").unwrap();
    let output = Command::new(env!("CARGO_BIN_EXE_cobotsense"))
        .args([
            "bridge",
            "--listen",
            "127.0.0.1:0",
            "--replay",
            bogus.to_str().unwrap(),
            "--static",
        ])
        .arg(dir.join("static"))
        .output()
        .unwrap();
    assert!(!output.status.success());
    assert!(
        String::from_utf8_lossy(&output.stderr).contains("is not an MCAP file"),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
}
