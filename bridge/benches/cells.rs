//! Many cells over Zenoh on this machine: N simulated bridges (`bridge --simulate --zenoh --cell cK`)
//! publish to one `cobotsense hub`; a WebSocket client on the hub's `/ws` measures sample time ->
//! received latency (p50/p99; the sample's `t_ns` is stamped by its bridge when the line is read, on the
//! same host clock), the hub's throughput and CPU, and the hub's and a bridge's memory.
//! `cargo bench -p cobotsense-bridge --bench cells` (uses the release binary, or `COBOTSENSE_BIN`;
//! `CELLS=1,10,50` picks the counts).
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::let_underscore_must_use,
    reason = "tests, benches and the fuzzer: a panic is a failed run with its message; results they drop are not under test"
)]

use std::path::Path;
use std::time::{Duration, Instant, SystemTime, UNIX_EPOCH};

use futures_util::StreamExt;
use tokio_tungstenite::tungstenite::Message;

#[path = "common/process.rs"]
mod process;

use process::{Process, cpu_seconds, percentile, rss_mib, start_server};

const WINDOW: Duration = Duration::from_secs(10);

/// Starts `cobotsense ARGS --listen 127.0.0.1:0 --static DIR`.
fn start(args: &[&str], static_dir: &Path) -> (Process, String) {
    let dir = static_dir.to_string_lossy();
    let mut all = args.to_vec();
    all.extend(["--listen", "127.0.0.1:0", "--static", &dir]);
    start_server(&all)
}

fn now_ns() -> u64 {
    SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .map_or(0, |d| d.as_nanos() as u64)
}

fn free_port() -> u16 {
    std::net::TcpListener::bind("127.0.0.1:0")
        .and_then(|l| l.local_addr())
        .map(|a| a.port())
        .expect("a free port")
}

async fn measure(cells: usize, static_dir: &Path) {
    let endpoint = format!("tcp/127.0.0.1:{}", free_port());
    let (hub, hub_address) = start(&["hub", "--zenoh-listen", &endpoint], static_dir);
    tokio::time::sleep(Duration::from_millis(500)).await;
    let hub_idle_mib = rss_mib(hub.0.id()).unwrap_or(f64::NAN);
    let mut bridges = Vec::new();
    for n in 0..cells {
        let cell = format!("c{n}");
        let seed = (n + 1).to_string();
        let args = [
            "bridge",
            "--simulate",
            "--seed",
            &seed,
            "--zenoh",
            "--cell",
            &cell,
            "--zenoh-connect",
            &endpoint,
        ];
        bridges.push(start(&args, static_dir).0);
    }
    let (mut socket, _) = tokio_tungstenite::connect_async(format!("ws://{hub_address}/ws"))
        .await
        .expect("the hub's /ws");
    // Let every cell come up and the queues settle.
    tokio::time::sleep(Duration::from_secs(3)).await;
    while let Ok(Some(_)) = tokio::time::timeout(Duration::from_millis(1), socket.next()).await {}
    let (cpu_before, started) = (cpu_seconds(hub.0.id()).unwrap_or(f64::NAN), Instant::now());
    let mut latencies_ms = Vec::new();
    let mut seen_cells = std::collections::HashSet::new();
    let mut messages = 0usize;
    while started.elapsed() < WINDOW {
        let Ok(Some(Ok(Message::Text(text)))) =
            tokio::time::timeout(Duration::from_secs(1), socket.next()).await
        else {
            continue;
        };
        messages += 1;
        let Ok(value) = serde_json::from_str::<serde_json::Value>(&text) else {
            continue;
        };
        if let (Some("hcsr04" | "tof"), Some(t_ns), Some(cell)) = (
            value["type"].as_str(),
            value["t_ns"].as_u64(),
            value["cell"].as_str(),
        ) {
            latencies_ms.push(now_ns().saturating_sub(t_ns) as f64 / 1e6);
            seen_cells.insert(cell.to_owned());
        }
    }
    let elapsed = started.elapsed().as_secs_f64();
    let hub_cpu = (cpu_seconds(hub.0.id()).unwrap_or(f64::NAN) - cpu_before) / elapsed;
    let hub_mib = rss_mib(hub.0.id()).unwrap_or(f64::NAN);
    let bridge_mib = bridges
        .first()
        .and_then(|b| rss_mib(b.0.id()))
        .unwrap_or(f64::NAN);
    latencies_ms.sort_by(f64::total_cmp);
    println!(
        "{cells:>3} cells: {} heard, {:>6.0} msg/s at the page, latency p50 {:>6.2} ms p99 {:>7.2} ms; hub CPU {:>5.1} % of a core, \
         hub RSS {:>6.1} MiB ({:+.2} MiB per cell over idle {:.1}), one bridge {:.1} MiB",
        seen_cells.len(),
        messages as f64 / elapsed,
        percentile(&latencies_ms, 0.5),
        percentile(&latencies_ms, 0.99),
        hub_cpu * 100.0,
        hub_mib,
        (hub_mib - hub_idle_mib) / cells as f64,
        hub_idle_mib,
        bridge_mib,
    );
    drop(bridges);
    drop(hub);
}

fn main() {
    let dir = std::env::temp_dir().join(format!("cobotsense-cells-{}", std::process::id()));
    std::fs::create_dir_all(dir.join("static")).expect("temp dir");
    std::fs::write(dir.join("static/index.html"), "<!doctype html>").expect("index");
    let counts: Vec<usize> = std::env::var("CELLS")
        .unwrap_or_else(|_| "1,10,50".into())
        .split(',')
        .filter_map(|n| n.trim().parse().ok())
        .collect();
    println!(
        "binary: {}; window {} s per count",
        process::binary(),
        WINDOW.as_secs()
    );
    let runtime = tokio::runtime::Runtime::new().expect("runtime");
    for cells in counts {
        runtime.block_on(measure(cells, &dir.join("static")));
    }
}
