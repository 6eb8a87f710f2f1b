//! Many cells over Zenoh on loopback: two simulated bridges (cells `a` and `b`) and a hub, peer to peer
//! and through a router. The hub's `/ws` carries both cells' samples under the right names (each sample
//! is one its own bridge sent), a stopped bridge shows as offline, and a restarted one comes back
//! without restarting the hub.
#![cfg(test)]
#![allow(
    clippy::let_underscore_must_use,
    reason = "the cleanup of test processes and files: its errors are not under test"
)]

mod common;

use std::collections::{HashMap, HashSet};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use cobotsense_core::protocol::{Message, Source};
use common::{Bridge, start_bridge, start_server, temp_dir};
use futures_util::{SinkExt, StreamExt};
use tokio_tungstenite::tungstenite::Message as WsMessage;

type Socket = tokio_tungstenite::WebSocketStream<tokio_tungstenite::MaybeTlsStream<tokio::net::TcpStream>>;

fn free_port() -> u16 {
    std::net::TcpListener::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .port()
}

async fn ws(address: &str) -> Socket {
    tokio_tungstenite::connect_async(format!("ws://{address}/ws"))
        .await
        .unwrap()
        .0
}

/// The next message within `wait`, if any.
async fn next(socket: &mut Socket, wait: Duration) -> Option<Message> {
    loop {
        match tokio::time::timeout(wait, socket.next()).await {
            Ok(Some(Ok(WsMessage::Text(text)))) => return Some(Message::from_json(&text).unwrap()),
            Ok(Some(Ok(_))) => continue,
            Ok(other) => panic!("socket ended: {other:?}"),
            Err(_) => return None,
        }
    }
}

/// A sample's identity: (stream, seq, t_ns).
fn identity(message: &Message) -> Option<(&'static str, u32, u64)> {
    match message {
        Message::Hcsr04(s) => Some(("hcsr04", s.seq?, s.t_ns)),
        Message::Tof(s) => Some(("tof", s.seq, s.t_ns)),
        _ => None,
    }
}

fn cell_bridge(dir: &std::path::Path, cell: &str, seed: &str, zenoh: &[&str]) -> Bridge {
    let mut args = vec!["--simulate", "--seed", seed, "--zenoh", "--cell", cell];
    args.extend_from_slice(zenoh);
    start_bridge(dir, args)
}

fn stop(mut process: Bridge) {
    Command::new("kill")
        .args(["-TERM", &process.child.id().to_string()])
        .status()
        .unwrap();
    let _ = process.child.wait();
}

/// Reads the hub until `done` says so (30 s at most); returns the cell lists seen.
async fn watch_hub(hub: &mut Socket, mut done: impl FnMut(&Message) -> bool, what: &str) {
    let deadline = Instant::now() + Duration::from_secs(30);
    loop {
        assert!(Instant::now() < deadline, "the hub never showed {what}");
        if let Some(message) = next(hub, Duration::from_secs(5)).await
            && done(&message)
        {
            return;
        }
    }
}

fn online(message: &Message, cell: &str) -> Option<bool> {
    match message {
        Message::Cells(list) => list.cells.iter().find(|c| c.name == cell).map(|c| c.online),
        _ => None,
    }
}

#[tokio::test]
async fn a_hub_serves_two_cells_shows_one_offline_and_gets_it_back() {
    let dir = temp_dir("zenoh-p2p");
    let port = free_port();
    let listen = format!("tcp/127.0.0.1:{port}");
    let hub = start_server(&dir, "hub", ["--zenoh-listen", listen.as_str()]);
    let connect = ["--zenoh-connect", listen.as_str()];
    let a = cell_bridge(&dir, "a", "1", &connect);
    let b = cell_bridge(&dir, "b", "2", &connect);
    let (mut from_a, mut from_b) = (ws(&a.address).await, ws(&b.address).await);
    let mut page = ws(&hub.address).await;
    match next(&mut page, Duration::from_secs(10)).await {
        Some(Message::Hello(hello)) => assert_eq!(hello.source, Source::Hub),
        other => panic!("the hub's first message: {other:?}"),
    }

    // What each bridge sent on its own /ws, and what the hub forwarded under each name.
    let mut sent: HashMap<&str, HashSet<(&'static str, u32, u64)>> = HashMap::new();
    let mut forwarded: Vec<(String, (&'static str, u32, u64))> = Vec::new();
    let deadline = Instant::now() + Duration::from_secs(30);
    while forwarded.iter().filter(|(c, _)| c == "a").count() < 20
        || forwarded.iter().filter(|(c, _)| c == "b").count() < 20
    {
        assert!(Instant::now() < deadline, "forwarded so far: {}", forwarded.len());
        for (cell, socket) in [("a", &mut from_a), ("b", &mut from_b)] {
            while let Some(message) = next(socket, Duration::from_millis(1)).await {
                sent.entry(cell).or_default().extend(identity(&message));
            }
        }
        if let Some(message) = next(&mut page, Duration::from_secs(5)).await
            && let Some(id) = identity(&message)
        {
            let cell = message
                .cell()
                .expect("the hub names every sample's cell")
                .to_owned();
            forwarded.push((cell, id));
        }
    }
    // Read what the bridges sent meanwhile (they never stop: for half a second), then every forwarded
    // sample is one its named cell sent.
    let until = Instant::now() + Duration::from_millis(500);
    while Instant::now() < until {
        for (cell, socket) in [("a", &mut from_a), ("b", &mut from_b)] {
            if let Some(message) = next(socket, Duration::from_millis(20)).await {
                sent.entry(cell).or_default().extend(identity(&message));
            }
        }
    }
    let connected_at = forwarded.len();
    let mut matched = 0;
    for (cell, id) in &forwarded {
        let other = if cell == "a" { "b" } else { "a" };
        assert!(!sent[other].contains(id), "{id:?} named {cell} came from {other}");
        matched += usize::from(sent[cell.as_str()].contains(id));
    }
    // Samples before our own /ws connections opened cannot be matched; the rest must be.
    assert!(
        matched * 10 >= connected_at * 8,
        "{matched} of {connected_at} matched"
    );

    // A page that watches one cell gets only that cell's samples.
    let mut watcher = ws(&hub.address).await;
    watcher
        .send(WsMessage::Text(r#"{"type":"watch","cell":"b"}"#.into()))
        .await
        .unwrap();
    tokio::time::sleep(Duration::from_millis(200)).await;
    while next(&mut watcher, Duration::from_millis(1)).await.is_some() {}
    let mut watched = 0;
    while watched < 30 {
        let message = next(&mut watcher, Duration::from_secs(5))
            .await
            .expect("b's samples");
        if identity(&message).is_some() {
            assert_eq!(
                message.cell(),
                Some("b"),
                "a watcher of b got another cell's sample"
            );
            watched += 1;
        }
    }
    drop(watcher);

    // Stop b: the hub says it is offline; a goes on.
    stop(b);
    watch_hub(&mut page, |m| online(m, "b") == Some(false), "b offline").await;
    let mut a_after = 0;
    watch_hub(
        &mut page,
        |m| {
            assert_ne!(
                m.cell(),
                Some("b").filter(|_| identity(m).is_some()),
                "a sample from a stopped cell"
            );
            a_after += usize::from(m.cell() == Some("a") && identity(m).is_some());
            a_after >= 10
        },
        "cell a after b stopped",
    )
    .await;

    // Restart b: back online and its samples flow, on the same hub and the same page connection.
    let b = cell_bridge(&dir, "b", "3", &connect);
    watch_hub(&mut page, |m| online(m, "b") == Some(true), "b online again").await;
    watch_hub(
        &mut page,
        |m| m.cell() == Some("b") && identity(m).is_some(),
        "b's samples again",
    )
    .await;
    drop((a, b, hub));
}

#[tokio::test]
async fn cells_and_hub_reach_each_other_through_a_router() {
    let dir = temp_dir("zenoh-router");
    let port = free_port();
    let endpoint = format!("tcp/127.0.0.1:{port}");
    let mut router = Command::new(env!("CARGO_BIN_EXE_cobotsense"))
        .args(["router", "--zenoh-listen", endpoint.as_str()])
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let mut line = String::new();
    std::io::BufRead::read_line(
        &mut std::io::BufReader::new(router.stdout.take().unwrap()),
        &mut line,
    )
    .unwrap();
    assert!(line.contains("Zenoh router on"), "{line:?}");
    let client = ["--zenoh-connect", endpoint.as_str(), "--zenoh-mode", "client"];
    let hub = start_server(&dir, "hub", client);
    let a = cell_bridge(&dir, "a", "1", &client);
    let b = cell_bridge(&dir, "b", "2", &client);
    let mut page = ws(&hub.address).await;
    let mut seen = HashSet::new();
    watch_hub(
        &mut page,
        |m| {
            if identity(m).is_some() {
                seen.extend(m.cell().map(str::to_owned));
            }
            seen.len() == 2
        },
        "samples from both cells",
    )
    .await;
    drop((a, b, hub));
    let _ = router.kill();
    let _ = router.wait();
}
