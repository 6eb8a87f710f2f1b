//! The bridge reading a real serial port: a socat pty pair stands in for the board. Lines written to the
//! pty arrive at a WebSocket client with their derived values; garbage and over-long lines are counted
//! and do not disturb the next good line; killing and restarting the device side reconnects.
#![cfg(test)]
#![allow(
    clippy::let_underscore_must_use,
    reason = "the cleanup of test processes and files: its errors are not under test"
)]

mod common;

use std::io::Write;
use std::path::Path;
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use cobotsense_core::protocol::{Level, Message as Protocol, Source, Stream};
use common::{next_message, start_bridge, temp_dir};

type Socket = tokio_tungstenite::WebSocketStream<tokio_tungstenite::MaybeTlsStream<tokio::net::TcpStream>>;

/// The device side of a pty pair (socat), killed on drop: dropping it is unplugging the board.
struct Device(Child);

impl Drop for Device {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

/// A pty pair: the bridge opens `board`, the test writes to `host`.
fn pty_pair(dir: &Path) -> Device {
    let (board, host) = (dir.join("board"), dir.join("host"));
    let _ = std::fs::remove_file(&board);
    let _ = std::fs::remove_file(&host);
    let child = Command::new("socat")
        .arg(format!("pty,raw,echo=0,link={}", board.display()))
        .arg(format!("pty,raw,echo=0,link={}", host.display()))
        .stderr(Stdio::null())
        .spawn()
        .expect("socat runs (scripts/setup.sh installs it)");
    let deadline = Instant::now() + Duration::from_secs(5);
    while !(board.exists() && host.exists()) {
        assert!(Instant::now() < deadline, "socat made no ptys");
        std::thread::sleep(Duration::from_millis(20));
    }
    Device(child)
}

fn write_host(dir: &Path, bytes: &[u8]) {
    let mut host = std::fs::OpenOptions::new()
        .write(true)
        .open(dir.join("host"))
        .unwrap();
    host.write_all(bytes).unwrap();
    host.flush().unwrap();
}

/// Waits for the first message `pick` accepts.
async fn wait_for<T>(socket: &mut Socket, mut pick: impl FnMut(Protocol) -> Option<T>) -> T {
    loop {
        if let Some(found) = pick(next_message(socket).await) {
            return found;
        }
    }
}

#[tokio::test]
async fn pty_lines_reach_the_websocket_and_unplug_reconnects() {
    let dir = temp_dir("serial");
    let mut device = pty_pair(&dir);
    let board = dir.join("board");
    let bridge = start_bridge(
        &dir,
        [
            "--silent-after-s".as_ref(),
            "1".as_ref(),
            "--hcsr04".as_ref(),
            board.as_os_str(),
        ],
    );
    // Connect after the bridge has opened the port: a late page must still learn the port's state.
    tokio::time::sleep(Duration::from_millis(500)).await;
    let (mut socket, _) = tokio_tungstenite::connect_async(format!("ws://{}/ws", bridge.address))
        .await
        .unwrap();
    let Protocol::Hello(hello) = next_message(&mut socket).await else {
        panic!("hello first")
    };
    assert_eq!(
        (hello.source, hello.sensors),
        (Source::Serial, vec![Stream::Hcsr04])
    );
    wait_for(&mut socket, |m| {
        matches!(m, Protocol::Status(s) if s.message.contains("connected")).then_some(())
    })
    .await;

    // (0, 0.5) at 20 °C: t = 2·0.509902 m / 343.2146 m/s = 2971.3 µs.
    write_host(&dir, b"HC,1,2971.3,2971.3\r\n");
    let sample = wait_for(&mut socket, |m| match m {
        Protocol::Hcsr04(s) => Some(s),
        _ => None,
    })
    .await;
    assert_eq!(sample.seq, Some(1));
    assert!(
        (sample.distance_m.unwrap() - 0.5).abs() < 1e-4,
        "{:?}",
        sample.distance_m
    );
    assert!(sample.temp_assumed && sample.valid);

    let mut junk = b"garbage\n".to_vec();
    junk.extend(std::iter::repeat_n(b'x', 1000));
    junk.extend(b"\nHC,2,NaN,3\nHC,3,2971.3,2971.3\n");
    write_host(&dir, &junk);
    let mut bad_reported = false;
    let good = wait_for(&mut socket, |m| match m {
        Protocol::Status(s) if s.level == Level::Warning && s.message.contains("bad line") => {
            // The code names the kind of the batch's last bad line, whichever read it came in.
            let code = s.code.as_deref().unwrap_or_default();
            assert!(
                ["unknown_format", "line_too_long", "bad_field"].contains(&code),
                "{s:?}"
            );
            bad_reported = true;
            None
        }
        Protocol::Hcsr04(s) => Some(s),
        _ => None,
    })
    .await;
    assert_eq!(good.seq, Some(3), "the good line after the junk is read normally");
    assert!(good.valid);
    assert!(bad_reported, "bad lines are reported");

    // Unplug: the device side goes away, then comes back under the same path.
    drop(device);
    let disconnected = wait_for(&mut socket, |m| match m {
        Protocol::Status(s) if s.message.contains("disconnected") => Some(s),
        _ => None,
    })
    .await;
    // garbage, the over-long line and the NaN line were counted, the three good ones too.
    assert_eq!((disconnected.lines_bad, disconnected.lines_ok), (3, 2));
    device = pty_pair(&dir);
    wait_for(&mut socket, |m| {
        matches!(m, Protocol::Status(s) if s.message.starts_with("connected")).then_some(())
    })
    .await;
    write_host(&dir, b"HC,4,2971.3,2971.3\n");
    let after = wait_for(&mut socket, |m| match m {
        Protocol::Hcsr04(s) => Some(s),
        _ => None,
    })
    .await;
    assert_eq!(after.seq, Some(4));

    // A port that goes quiet is reported.
    wait_for(&mut socket, |m| {
        matches!(m, Protocol::Status(s) if s.message.contains("silent")).then_some(())
    })
    .await;
    drop(device);
}
