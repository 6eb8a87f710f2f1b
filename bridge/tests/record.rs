//! `--record` writes an MCAP file with raw lines and samples; `--replay` plays it through the same
//! pipeline and reproduces the recorded samples exactly.

mod common;

use std::path::Path;
use std::process::Command;
use std::time::{Duration, Instant};

use common::{start_bridge, temp_dir};
use futures_util::StreamExt;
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
    let (mut socket, _) = tokio_tungstenite::connect_async(format!("ws://{address}/ws"))
        .await
        .unwrap();
    let mut replayed = Vec::new();
    let deadline = Instant::now() + Duration::from_secs(20);
    loop {
        assert!(Instant::now() < deadline, "replay did not finish");
        let Ok(Some(Ok(Message::Text(text)))) =
            tokio::time::timeout(Duration::from_secs(10), socket.next()).await
        else {
            continue;
        };
        if text.contains("replay finished") {
            break;
        }
        if text.contains(r#""type":"hello""#) {
            assert!(text.contains(r#""source":"replay""#), "{text}");
        }
        replayed.extend(sample(&text));
    }
    assert_eq!(replayed.len(), expected.len());
    for (n, (got, want)) in replayed.iter().zip(&expected).enumerate() {
        assert_eq!(got, want, "sample {n} differs");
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
