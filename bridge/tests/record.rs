//! `--record` writes an MCAP file with raw lines and samples; `--replay` plays it through the same
//! pipeline and reproduces the recorded samples exactly.

use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use futures_util::StreamExt;
use tokio_tungstenite::tungstenite::Message;

fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("cobotsense-record-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(dir.join("static")).unwrap();
    std::fs::write(dir.join("static/index.html"), "<!doctype html>").unwrap();
    dir
}

fn bridge(dir: &Path, args: &[&str]) -> (Child, String) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_cobotsense"))
        .args(["bridge", "--listen", "127.0.0.1:0", "--static"])
        .arg(dir.join("static"))
        .args(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let mut line = String::new();
    BufReader::new(child.stdout.take().unwrap())
        .read_line(&mut line)
        .unwrap();
    let address = line
        .trim()
        .trim_start_matches("cobotsense: open http://")
        .trim_end_matches('/')
        .to_owned();
    assert!(!address.is_empty(), "bridge did not start");
    (child, address)
}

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
    let dir = temp_dir("replay");
    let recording = dir.join("run.mcap");
    let (mut recorder, _) = bridge(
        &dir,
        &[
            "--simulate",
            "--seed",
            "3",
            "--record",
            recording.to_str().unwrap(),
        ],
    );
    tokio::time::sleep(Duration::from_millis(1500)).await;
    // SIGTERM: the bridge finishes the file (summary and footer) before it exits.
    Command::new("kill")
        .args(["-TERM", &recorder.id().to_string()])
        .status()
        .unwrap();
    assert!(recorder.wait().unwrap().success());
    let (expected, raw_lines) = recorded_samples(&recording);
    assert!(
        expected.len() > 60 && raw_lines >= expected.len(),
        "{} samples, {raw_lines} raw lines",
        expected.len()
    );

    let (mut replayer, address) = bridge(&dir, &["--replay", recording.to_str().unwrap(), "--speed", "20"]);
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
    let _ = replayer.kill();
    assert_eq!(replayed.len(), expected.len());
    for (n, (got, want)) in replayed.iter().zip(&expected).enumerate() {
        assert_eq!(got, want, "sample {n} differs");
    }
}

#[test]
fn a_file_that_is_not_a_recording_is_a_clear_error() {
    let dir = temp_dir("bogus");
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
