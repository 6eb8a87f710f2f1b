//! Serial line written -> WebSocket message received, on loopback (issue target: p99 <= 1 ms), and
//! fan-out to 100 pages with zero loss. A socat pty pair stands in for the board.
//! `cargo bench -p cobotsense-bridge --bench latency` (needs socat and the debug or release binary).

use std::io::{BufRead, BufReader, Write};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use futures_util::StreamExt;
use tokio_tungstenite::tungstenite::Message;

const LINES: u32 = 600;
/// The TOF board's rate: one line every 1/60 s.
const PERIOD: Duration = Duration::from_micros(16_667);

fn percentile(sorted: &[f64], p: f64) -> f64 {
    sorted[((sorted.len() - 1) as f64 * p).round() as usize]
}

async fn run(clients: usize, dir: &std::path::Path, address: &str) {
    let mut sockets = Vec::new();
    for _ in 0..clients {
        let (socket, _) = tokio_tungstenite::connect_async(format!("ws://{address}/ws"))
            .await
            .expect("connect");
        sockets.push(socket);
    }
    tokio::time::sleep(Duration::from_millis(300)).await;
    let (first, rest) = sockets.split_first_mut().expect("a client");
    let counters: Vec<_> = rest
        .iter_mut()
        .map(|socket| async move {
            let mut samples = 0u32;
            while samples < LINES {
                match tokio::time::timeout(Duration::from_secs(5), socket.next()).await {
                    Ok(Some(Ok(Message::Text(text)))) if text.contains(r#""type":"hcsr04""#) => samples += 1,
                    Ok(Some(Ok(_))) => {}
                    _ => break,
                }
            }
            samples
        })
        .collect();
    let counting = futures_util::future::join_all(counters);
    let mut host = std::fs::OpenOptions::new()
        .write(true)
        .open(dir.join("host"))
        .expect("pty");
    let measure = async {
        let mut latencies = Vec::new();
        for seq in 0..LINES {
            let written = Instant::now();
            host.write_all(format!("HC,{seq},2971,2971\n").as_bytes())
                .expect("write");
            loop {
                match tokio::time::timeout(Duration::from_secs(5), first.next()).await {
                    Ok(Some(Ok(Message::Text(text)))) if text.contains(r#""type":"hcsr04""#) => break,
                    Ok(Some(Ok(_))) => {}
                    other => panic!("no sample: {other:?}"),
                }
            }
            latencies.push(written.elapsed().as_secs_f64() * 1e6);
            tokio::time::sleep(PERIOD.saturating_sub(written.elapsed())).await;
        }
        latencies
    };
    let (mut latencies, counts) = tokio::join!(measure, counting);
    latencies.sort_by(f64::total_cmp);
    let lost: u32 = counts.iter().map(|got| LINES - got).sum();
    println!(
        "{clients:>3} pages: line -> sample p50 {:>6.0} µs, p99 {:>6.0} µs, max {:>6.0} µs; lost by the other {} pages: {lost}",
        percentile(&latencies, 0.5),
        percentile(&latencies, 0.99),
        latencies.last().copied().unwrap_or_default(),
        clients - 1
    );
}

fn main() {
    let dir = std::env::temp_dir().join(format!("cobotsense-latency-{}", std::process::id()));
    std::fs::create_dir_all(dir.join("static")).expect("temp dir");
    std::fs::write(dir.join("static/index.html"), "<!doctype html>").expect("index");
    let mut socat = Command::new("socat")
        .arg(format!("pty,raw,echo=0,link={}", dir.join("board").display()))
        .arg(format!("pty,raw,echo=0,link={}", dir.join("host").display()))
        .stderr(Stdio::null())
        .spawn()
        .expect("socat (scripts/setup.sh installs it)");
    while !dir.join("host").exists() {
        std::thread::sleep(Duration::from_millis(20));
    }
    let binary = std::env::var("COBOTSENSE_BIN").unwrap_or_else(|_| {
        let target = std::env::var("CARGO_TARGET_DIR").unwrap_or_else(|_| "target".into());
        format!("{target}/release/cobotsense")
    });
    let mut bridge = Command::new(&binary)
        .args(["bridge", "--listen", "127.0.0.1:0", "--hcsr04"])
        .arg(dir.join("board"))
        .arg("--static")
        .arg(dir.join("static"))
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .unwrap_or_else(|error| panic!("{binary}: {error} (cargo build --release -p cobotsense-bridge)"));
    let mut line = String::new();
    BufReader::new(bridge.stdout.take().expect("stdout"))
        .read_line(&mut line)
        .expect("url");
    let address = line
        .trim()
        .trim_start_matches("cobotsense: open http://")
        .trim_end_matches('/')
        .to_owned();
    let runtime = tokio::runtime::Runtime::new().expect("runtime");
    for clients in [1, 10, 100] {
        runtime.block_on(run(clients, &dir, &address));
    }
    for child in [&mut bridge, &mut socat] {
        let _ = child.kill();
        let _ = child.wait();
    }
}
