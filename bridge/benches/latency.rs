//! Serial line written -> WebSocket message received, on loopback (issue target: p99 <= 1 ms), and
//! fan-out to 100 pages with zero loss. The board is a pseudo-terminal, two ways: a plain pty (the bench
//! writes the master side, the bridge reads the slave as its serial port: the kernel's tty layer delivers
//! the line, as a USB serial driver would), and a socat pty pair as the integration tests use (socat
//! relays each line between two ptys in user space; its own hop is measured alone for comparison).
//! Last, the simulator's real mix (TOF 60 Hz + sonar ~16.7 Hz) to 100 pages, counting sequence gaps.
//! `cargo bench -p cobotsense-bridge --bench latency` (needs socat and the debug or release binary).
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::let_underscore_must_use,
    reason = "tests, benches and the fuzzer: a panic is a failed run with its message; results they drop are not under test"
)]

use std::fs::File;
use std::io::{Read, Write};
use std::os::fd::FromRawFd;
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

/// `pages` WebSocket clients of the bridge at `address`.
async fn connect(
    pages: usize,
    address: &str,
) -> Vec<tokio_tungstenite::WebSocketStream<tokio_tungstenite::MaybeTlsStream<tokio::net::TcpStream>>> {
    let mut sockets = Vec::with_capacity(pages);
    for _ in 0..pages {
        let (socket, _) = tokio_tungstenite::connect_async(format!("ws://{address}/ws"))
            .await
            .expect("connect");
        sockets.push(socket);
    }
    sockets
}

async fn run(clients: usize, host: &mut File, address: &str, bridge_pid: u32) {
    let mut sockets = connect(clients, address).await;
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
    let measure = async {
        let (mut latencies, mut after_read) = (Vec::new(), Vec::new());
        for seq in 0..LINES {
            let written = Instant::now();
            host.write_all(format!("HC,{seq},2971,2971\n").as_bytes())
                .expect("write");
            let text = loop {
                match tokio::time::timeout(Duration::from_secs(5), first.next()).await {
                    Ok(Some(Ok(Message::Text(text)))) if text.contains(r#""type":"hcsr04""#) => break text,
                    Ok(Some(Ok(_))) => {}
                    other => panic!("no sample: {other:?}"),
                }
            };
            latencies.push(written.elapsed().as_secs_f64() * 1e6);
            // The sample's t_ns is when the bridge read the line (same machine, same clock).
            if let Some(t_ns) = t_ns_of(&text) {
                after_read.push(now_ns().saturating_sub(t_ns) as f64 / 1e3);
            }
            tokio::time::sleep(PERIOD.saturating_sub(written.elapsed())).await;
        }
        (latencies, after_read)
    };
    let (cpu_before, started) = (cpu_seconds(bridge_pid), Instant::now());
    let ((mut latencies, mut after_read), counts) = tokio::join!(measure, counting);
    let cpu_share = match (cpu_before, cpu_seconds(bridge_pid)) {
        (Some(before), Some(after)) => (after - before) / started.elapsed().as_secs_f64(),
        _ => f64::NAN,
    };
    let samples_per_s = f64::from(LINES) / started.elapsed().as_secs_f64();
    latencies.sort_by(f64::total_cmp);
    after_read.sort_by(f64::total_cmp);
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
    println!(
        "      of which the bridge's read -> the page: p50 {:>6.0} µs, p99 {:>6.0} µs",
        percentile(&after_read, 0.5),
        percentile(&after_read, 0.99)
    );
}

fn now_ns() -> u64 {
    std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_nanos() as u64)
}

fn t_ns_of(text: &str) -> Option<u64> {
    let value: serde_json::Value = serde_json::from_str(text).ok()?;
    value.get("t_ns")?.as_u64()
}

/// A pty pair: (master, the slave's path). The slave stays open here too, so the pair lives while the
/// bridge reopens it.
fn open_pty() -> (File, File, String) {
    let (mut master, mut slave) = (-1, -1);
    // SAFETY: openpty writes two new descriptors into the two integers; the null name, termios and
    // window size pointers are allowed (defaults).
    let status = unsafe {
        libc::openpty(
            &mut master,
            &mut slave,
            std::ptr::null_mut(),
            std::ptr::null(),
            std::ptr::null(),
        )
    };
    assert_eq!(status, 0, "openpty: {}", std::io::Error::last_os_error());
    let path = std::fs::read_link(format!("/proc/self/fd/{slave}"))
        .expect("the slave's path")
        .to_string_lossy()
        .into_owned();
    // SAFETY: both descriptors were just opened by openpty and are owned by nothing else.
    unsafe { (File::from_raw_fd(master), File::from_raw_fd(slave), path) }
}

/// The socat pty pair: (socat, the host end to write, the board end for the bridge).
fn socat_pair(dir: &std::path::Path) -> (std::process::Child, String, String) {
    let socat = Command::new("socat")
        .arg(format!("pty,raw,echo=0,link={}", dir.join("board").display()))
        .arg(format!("pty,raw,echo=0,link={}", dir.join("host").display()))
        .stderr(Stdio::null())
        .spawn()
        .expect("socat (scripts/setup.sh installs it)");
    while !dir.join("host").exists() {
        std::thread::sleep(Duration::from_millis(20));
    }
    std::thread::sleep(Duration::from_millis(100));
    let path = |name: &str| dir.join(name).to_string_lossy().into_owned();
    (socat, path("host"), path("board"))
}

/// socat's own hop: a line written to one end read back at the other (no bridge), p50 and p99 µs.
fn socat_hop(host: &str, board: &str) -> (f64, f64) {
    let mut writer = std::fs::OpenOptions::new()
        .write(true)
        .open(host)
        .expect("host end");
    let mut reader = std::fs::OpenOptions::new()
        .read(true)
        .open(board)
        .expect("board end");
    let mut latencies = Vec::new();
    let mut buffer = [0u8; 256];
    for seq in 0..LINES / 2 {
        let line = format!("HC,{seq},2971,2971\n");
        let written = Instant::now();
        writer.write_all(line.as_bytes()).expect("write");
        let mut got = 0;
        while got < line.len() {
            got += reader.read(&mut buffer).expect("read");
        }
        latencies.push(written.elapsed().as_secs_f64() * 1e6);
        std::thread::sleep(PERIOD.saturating_sub(written.elapsed()));
    }
    latencies.sort_by(f64::total_cmp);
    (percentile(&latencies, 0.5), percentile(&latencies, 0.99))
}

fn bridge_on(board: &str, static_dir: &str) -> (process::Process, String) {
    start_server(&[
        "bridge",
        "--listen",
        "127.0.0.1:0",
        "--hcsr04",
        board,
        "--static",
        static_dir,
    ])
}

/// Seconds of simulator traffic for the fan-out count.
const FAN_OUT_S: u64 = 10;

/// The simulator's own rates (TOF 60 Hz, sonar ~16.7 Hz) to `pages` pages for `FAN_OUT_S`: per page, the
/// samples it got and the gaps in each stream's sequence numbers (a gap is a sample lost on the way).
async fn fan_out(pages: usize, address: &str, bridge_pid: u32) {
    let mut sockets = connect(pages, address).await;
    let (cpu_before, started) = (cpu_seconds(bridge_pid), Instant::now());
    let until = tokio::time::Instant::now() + Duration::from_secs(FAN_OUT_S);
    let counted = futures_util::future::join_all(sockets.iter_mut().map(|socket| async move {
        // Per stream: (first seq, last seq, samples).
        let mut streams: std::collections::BTreeMap<String, (u64, u64, u64)> = Default::default();
        while let Ok(Some(Ok(message))) = tokio::time::timeout_at(until, socket.next()).await {
            let Message::Text(text) = message else { continue };
            let Ok(value) = serde_json::from_str::<serde_json::Value>(&text) else {
                continue;
            };
            let (Some(kind), Some(seq)) = (value["type"].as_str(), value["seq"].as_u64()) else {
                continue;
            };
            if kind != "hcsr04" && kind != "tof" {
                continue;
            }
            let entry = streams.entry(kind.to_owned()).or_insert((seq, seq, 0));
            entry.1 = seq;
            entry.2 += 1;
        }
        streams
    }))
    .await;
    let cpu_share = match (cpu_before, cpu_seconds(bridge_pid)) {
        (Some(before), Some(after)) => (after - before) / started.elapsed().as_secs_f64(),
        _ => f64::NAN,
    };
    let (mut got, mut lost) = (std::collections::BTreeMap::<String, u64>::new(), 0u64);
    for streams in &counted {
        for (kind, (first, last, samples)) in streams {
            *got.entry(kind.clone()).or_default() += samples;
            lost += (last - first + 1).saturating_sub(*samples);
        }
    }
    let per_page = |kind: &str| got.get(kind).copied().unwrap_or(0) as f64 / pages as f64 / FAN_OUT_S as f64;
    println!(
        "simulator to {pages} pages for {FAN_OUT_S} s: per page {:.1} TOF + {:.1} sonar samples/s, lost (sequence gaps) {lost}; bridge CPU {:.1} % of a core",
        per_page("tof"),
        per_page("hcsr04"),
        cpu_share * 100.0
    );
}

fn main() {
    let dir = std::env::temp_dir().join(format!("cobotsense-latency-{}", std::process::id()));
    std::fs::create_dir_all(dir.join("static")).expect("temp dir");
    std::fs::write(dir.join("static/index.html"), "<!doctype html>").expect("index");
    let static_dir = dir.join("static").to_string_lossy().into_owned();
    // One thread: the socket wakes the task that waits on it, with no hand-over between threads.
    let runtime = tokio::runtime::Builder::new_current_thread()
        .enable_all()
        .build()
        .expect("runtime");

    println!("plain pty (the kernel delivers the line, as a serial driver does):");
    let (mut master, _slave, board) = open_pty();
    let (bridge, address) = bridge_on(&board, &static_dir);
    for clients in [1, 10, 100] {
        runtime.block_on(run(clients, &mut master, &address, bridge.0.id()));
    }
    drop(bridge);

    println!("socat pty pair (as the integration tests):");
    let (mut socat, host, board) = socat_pair(&dir);
    let (bridge, address) = bridge_on(&board, &static_dir);
    let mut host_end = std::fs::OpenOptions::new().write(true).open(&host).expect("pty");
    for clients in [1, 10, 100] {
        runtime.block_on(run(clients, &mut host_end, &address, bridge.0.id()));
    }
    drop(bridge);
    let (p50, p99) = socat_hop(&host, &board);
    println!("  socat's own hop, no bridge: p50 {p50:>6.0} µs, p99 {p99:>6.0} µs");
    let _ = socat.kill();
    let _ = socat.wait();

    println!("fan-out of the simulated boards (TOF 60 Hz + HC-SR04 pair ~16.7 Hz):");
    let (bridge, address) = start_server(&[
        "bridge",
        "--simulate",
        "--listen",
        "127.0.0.1:0",
        "--static",
        &static_dir,
    ]);
    runtime.block_on(fan_out(100, &address, bridge.0.id()));
    drop(bridge);
    let _ = std::fs::remove_dir_all(&dir);
}
