//! Serial line written -> WebSocket message received, on loopback (issue target: p99 <= 1 ms), and
//! fan-out to 100 pages with zero loss. A socat pty pair stands in for the board.
//! `cargo bench -p cobotsense-bridge --bench latency` (needs socat and the debug or release binary).

use std::io::Write;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use futures_util::StreamExt;

#[path = "common/process.rs"]
mod process;

use process::{cpu_seconds, percentile, start_server};
use tokio_tungstenite::tungstenite::Message;

const LINES: u32 = 600;
/// The TOF board's rate: one line every 1/60 s.
const PERIOD: Duration = Duration::from_micros(16_667);

async fn run(clients: usize, dir: &std::path::Path, address: &str, bridge_pid: u32) {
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
    let (cpu_before, started) = (cpu_seconds(bridge_pid), Instant::now());
    let (mut latencies, counts) = tokio::join!(measure, counting);
    let cpu_share = match (cpu_before, cpu_seconds(bridge_pid)) {
        (Some(before), Some(after)) => (after - before) / started.elapsed().as_secs_f64(),
        _ => f64::NAN,
    };
    let samples_per_s = f64::from(LINES) / started.elapsed().as_secs_f64();
    latencies.sort_by(f64::total_cmp);
    let lost: u32 = counts.iter().map(|got| LINES - got).sum();
    println!(
        "{clients:>3} pages: line -> sample p50 {:>6.0} µs, p99 {:>6.0} µs, max {:>6.0} µs; lost by the other {} pages: {lost}; \
         bridge CPU {:.1} % of a core at {samples_per_s:.0} samples/s ({:.1} % per 1000 samples/s)",
        percentile(&latencies, 0.5),
        percentile(&latencies, 0.99),
        latencies.last().copied().unwrap_or_default(),
        clients - 1,
        cpu_share * 100.0,
        cpu_share * 100.0 * 1000.0 / samples_per_s,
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
    let board = dir.join("board").to_string_lossy().into_owned();
    let static_dir = dir.join("static").to_string_lossy().into_owned();
    let (bridge, address) = start_server(&[
        "bridge",
        "--listen",
        "127.0.0.1:0",
        "--hcsr04",
        &board,
        "--static",
        &static_dir,
    ]);
    let runtime = tokio::runtime::Runtime::new().expect("runtime");
    for clients in [1, 10, 100] {
        runtime.block_on(run(clients, &dir, &address, bridge.0.id()));
    }
    drop(bridge);
    let _ = socat.kill();
    let _ = socat.wait();
}
