//! The real `cobotsense bridge` binary: serves the app, says hello on `/ws`, checks origins.
#![cfg(test)]
#![allow(
    clippy::let_underscore_must_use,
    reason = "the cleanup of test processes and files: its errors are not under test"
)]

mod common;

use std::io::{Read, Write};
use std::net::TcpStream;
use std::path::Path;
use std::process::Command;

use cobotsense_core::protocol::Message as Protocol;
use common::{Bridge, next_message, temp_dir};
use futures_util::SinkExt;
use tokio_tungstenite::tungstenite::client::IntoClientRequest;
use tokio_tungstenite::tungstenite::{Error as WsError, Message};

fn start_bridge(name: &str) -> Bridge {
    common::start_bridge(&temp_dir(name), std::iter::empty::<&str>())
}

/// A raw HTTP/1.1 GET naming `host` in `Host`, with extra header lines; (head, body) of the response.
fn get(address: &str, path: &str, host: &str, headers: &[&str]) -> (String, Vec<u8>) {
    let mut stream = TcpStream::connect(address).unwrap();
    let extra: String = headers.iter().map(|h| format!("{h}\r\n")).collect();
    write!(
        stream,
        "GET {path} HTTP/1.1\r\nHost: {host}\r\nConnection: close\r\n{extra}\r\n"
    )
    .unwrap();
    let mut response = Vec::new();
    stream.read_to_end(&mut response).unwrap();
    let end = response
        .windows(4)
        .position(|w| w == b"\r\n\r\n")
        .map_or(response.len(), |at| at + 4);
    let head = String::from_utf8_lossy(&response[..end]).into_owned();
    (head, response[end..].to_vec())
}

/// The whole response, as text.
fn http_get(address: &str, path: &str) -> String {
    let (head, body) = get(address, path, address, &[]);
    head + &String::from_utf8_lossy(&body)
}

/// A GET with extra header lines.
fn http_get_with(address: &str, path: &str, headers: &[&str]) -> (String, Vec<u8>) {
    get(address, path, address, headers)
}

#[test]
fn serves_the_app_and_404s_missing_files() {
    let bridge = start_bridge("static");
    let index = http_get(&bridge.address, "/");
    assert!(index.starts_with("HTTP/1.1 200"), "{index}");
    assert!(index.contains("cobotsense test page"));
    let css = http_get(&bridge.address, "/style.css");
    assert!(css.contains("text/css"), "{css}");
    // No client-side routes: a missing file (a model not made yet) is a 404, never index.html.
    let missing = http_get(&bridge.address, "/models/person_ssdlite_mbv2.onnx");
    assert!(missing.starts_with("HTTP/1.1 404"), "{missing}");
}

/// A header's value in a response head (names compared without case).
fn header<'a>(head: &'a str, name: &str) -> Option<&'a str> {
    head.lines().find_map(|line| {
        let (key, value) = line.split_once(':')?;
        key.eq_ignore_ascii_case(name).then(|| value.trim())
    })
}

#[test]
fn the_app_built_into_the_binary_is_served_from_any_folder() {
    // An empty working folder: no dist/, no public/; the models from --models.
    let dir = temp_dir("embedded");
    let cwd = dir.join("empty");
    std::fs::create_dir_all(dir.join("models")).unwrap();
    std::fs::create_dir_all(&cwd).unwrap();
    std::fs::write(dir.join("models/card.json"), "{}").unwrap();
    let models = dir.join("models");
    let bridge = common::start_bridge_in(&cwd, [std::ffi::OsStr::new("--models"), models.as_os_str()]);
    let (head, page) = http_get_with(&bridge.address, "/", &[]);
    assert!(head.starts_with("HTTP/1.1 200"), "{head}");
    let page = String::from_utf8_lossy(&page);
    match option_env!("COBOTSENSE_WEB_DIST") {
        // Built as `make test`, `make demo` and scripts/build-bridge.sh build it: the real app.
        Some(dist) => {
            let index = std::fs::read_to_string(Path::new(dist).join("index.html")).unwrap();
            assert_eq!(page, index);
            let wasm = "/pkg/cobotsense_worker_bg.wasm";
            let (plain, body) = http_get_with(&bridge.address, wasm, &[]);
            assert_eq!(header(&plain, "content-type"), Some("application/wasm"));
            assert_eq!(header(&plain, "content-encoding"), None);
            assert_eq!(
                body,
                std::fs::read(Path::new(dist).join("pkg/cobotsense_worker_bg.wasm")).unwrap()
            );
            let (br, compressed) = http_get_with(&bridge.address, wasm, &["Accept-Encoding: gzip, br"]);
            assert_eq!(header(&br, "content-encoding"), Some("br"));
            assert!(
                compressed.len() * 3 < body.len(),
                "{} of {} bytes",
                compressed.len(),
                body.len()
            );
            assert_eq!(header(&br, "vary"), Some("accept-encoding"));
            let (gzip, _) = http_get_with(&bridge.address, wasm, &["Accept-Encoding: gzip"]);
            assert_eq!(header(&gzip, "content-encoding"), Some("gzip"));
            // A reload: the ETag comes back and nothing is sent again.
            let etag = header(&br, "etag").expect("an ETag").to_owned();
            assert_ne!(Some(etag.as_str()), header(&plain, "etag"));
            let if_none_match = format!("If-None-Match: {etag}");
            let (again, body) =
                http_get_with(&bridge.address, wasm, &["Accept-Encoding: br", &if_none_match]);
            assert!(again.starts_with("HTTP/1.1 304"), "{again}");
            assert!(body.is_empty());
            assert_eq!(header(&again, "cache-control"), Some("no-cache"));
        }
        None => {
            assert!(page.contains("built without the web app"), "{page}");
            assert!(page.contains("scripts/build-bridge.sh"), "{page}");
        }
    }
    // The models come from --models, revalidated by Last-Modified; a missing file is a 404.
    let (card, body) = http_get_with(&bridge.address, "/models/card.json", &[]);
    assert!(card.starts_with("HTTP/1.1 200"), "{card}");
    assert_eq!(body, b"{}");
    let last_modified = header(&card, "last-modified").expect("Last-Modified").to_owned();
    let (again, _) = http_get_with(
        &bridge.address,
        "/models/card.json",
        &[&format!("If-Modified-Since: {last_modified}")],
    );
    assert!(again.starts_with("HTTP/1.1 304"), "{again}");
    let (missing, _) = http_get_with(&bridge.address, "/models/none.onnx", &[]);
    assert!(missing.starts_with("HTTP/1.1 404"), "{missing}");
    // No media folder anywhere: /media says what makes it.
    let (media, body) = http_get_with(&bridge.address, "/media/demo.webm", &[]);
    assert!(media.starts_with("HTTP/1.1 404"), "{media}");
    assert!(String::from_utf8_lossy(&body).contains("scripts/media.sh"));
}

#[test]
fn a_named_models_folder_that_does_not_exist_is_an_error() {
    let output = Command::new(env!("CARGO_BIN_EXE_cobotsense"))
        .args([
            "bridge",
            "--listen",
            "127.0.0.1:0",
            "--models",
            "/nonexistent/models",
        ])
        .output()
        .unwrap();
    assert!(!output.status.success());
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(
        stderr.contains("--models /nonexistent/models: no such folder"),
        "{stderr}"
    );
}

#[tokio::test]
async fn ws_says_hello_then_streams_simulated_samples_with_truth() {
    let bridge = start_bridge("hello");
    let (mut socket, _) = tokio_tungstenite::connect_async(format!("ws://{}/ws", bridge.address))
        .await
        .unwrap();
    let Protocol::Hello(hello) = next_message(&mut socket).await else {
        panic!("hello must come first")
    };
    assert_eq!(hello.version, cobotsense_core::protocol::PROTOCOL_VERSION);
    assert_eq!(hello.session_id.len(), 16);
    assert_eq!(hello.source, cobotsense_core::protocol::Source::Simulator);
    let (mut sonar, mut tof) = (0, 0);
    while sonar < 5 || tof < 5 {
        match next_message(&mut socket).await {
            Protocol::Hcsr04(sample) => {
                let truth = sample.truth.expect("simulated samples carry the truth");
                if let (true, Some(distance)) = (sample.valid, sample.distance_m) {
                    assert!(
                        (distance - truth.distance_m).abs() < 0.02,
                        "{distance} vs {}",
                        truth.distance_m
                    );
                }
                sonar += 1;
            }
            Protocol::Tof(sample) => {
                let truth = sample.truth.expect("simulated samples carry the truth");
                let z = sample.xyz_mm.expect("a pose")[2];
                assert!((z - truth.xyz_mm[2]).abs() < 5.0, "{z} vs {:?}", truth.xyz_mm);
                tof += 1;
            }
            Protocol::Status(_) => {}
            other => panic!("unexpected {other:?}"),
        }
    }
}

#[tokio::test]
async fn pages_switch_the_simulator_scenario() {
    let bridge = start_bridge("control");
    let (mut socket, _) = tokio_tungstenite::connect_async(format!("ws://{}/ws", bridge.address))
        .await
        .unwrap();
    socket
        .send(Message::Text(r#"{"type":"control","scenario":"sweep"}"#.into()))
        .await
        .unwrap();
    // The sweep starts at 0.10 m; the default static scenario sits at 0.5 m.
    let deadline = std::time::Instant::now() + std::time::Duration::from_secs(10);
    loop {
        assert!(std::time::Instant::now() < deadline, "scenario did not switch");
        if let Protocol::Hcsr04(sample) = next_message(&mut socket).await
            && (sample.truth.unwrap().distance_m - 0.1).abs() < 1e-9
        {
            break;
        }
    }
    socket.send(Message::Text("nonsense".into())).await.unwrap();
    loop {
        if let Protocol::Status(status) = next_message(&mut socket).await
            && status.level == cobotsense_core::protocol::Level::Error
        {
            assert!(
                status.message.contains("not a control message"),
                "{}",
                status.message
            );
            break;
        }
    }
}

#[tokio::test]
async fn ws_refuses_foreign_origins_with_403() {
    let bridge = start_bridge("origin");
    let url = format!("ws://{}/ws", bridge.address);
    let mut request = url.clone().into_client_request().unwrap();
    request
        .headers_mut()
        .insert("Origin", "http://evil.example".parse().unwrap());
    match tokio_tungstenite::connect_async(request).await {
        Err(WsError::Http(response)) => assert_eq!(response.status(), 403),
        other => panic!("foreign origin was not refused: {other:?}"),
    }
    let port = bridge.address.rsplit(':').next().unwrap();
    let mut request = url.into_client_request().unwrap();
    request
        .headers_mut()
        .insert("Origin", format!("http://localhost:{port}").parse().unwrap());
    assert!(tokio_tungstenite::connect_async(request).await.is_ok());
}

/// A raw WebSocket upgrade of `/ws` with these header lines; the response's status line.
fn upgrade_status(address: &str, headers: &[&[u8]]) -> String {
    let mut stream = TcpStream::connect(address).unwrap();
    let mut request = b"GET /ws HTTP/1.1\r\nConnection: Upgrade\r\nUpgrade: websocket\r\n\
        Sec-WebSocket-Version: 13\r\nSec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\n"
        .to_vec();
    for header in headers {
        request.extend_from_slice(header);
        request.extend_from_slice(b"\r\n");
    }
    request.extend_from_slice(b"\r\n");
    stream.write_all(&request).unwrap();
    let mut line = String::new();
    std::io::BufRead::read_line(&mut std::io::BufReader::new(stream), &mut line).unwrap();
    line.trim().to_owned()
}

#[test]
fn origins_fail_closed_a_non_ascii_origin_and_a_second_origin_are_refused() {
    let bridge = start_bridge("origin-closed");
    let host = format!("Host: {}", bridge.address);
    let own = format!("Origin: http://{}", bridge.address);
    let ok = upgrade_status(&bridge.address, &[host.as_bytes(), own.as_bytes()]);
    assert!(ok.starts_with("HTTP/1.1 101"), "{ok}");
    let non_ascii = upgrade_status(
        &bridge.address,
        &[host.as_bytes(), b"Origin: http://\xe9vil.example"],
    );
    assert!(non_ascii.starts_with("HTTP/1.1 403"), "{non_ascii}");
    let two = upgrade_status(
        &bridge.address,
        &[host.as_bytes(), own.as_bytes(), b"Origin: http://evil.example"],
    );
    assert!(two.starts_with("HTTP/1.1 403"), "{two}");
}

#[test]
fn foreign_host_names_are_refused_everywhere_a_dns_rebinding_guard() {
    let dir = temp_dir("hosts");
    let bridge = common::start_bridge(&dir, ["--allow-host", "cell4.lan"]);
    let port = bridge.address.rsplit(':').next().unwrap();
    for (host, allowed) in [
        (format!("evil.example:{port}"), false),
        (format!("localhost.evil.example:{port}"), false),
        (format!("localhost:{port}"), true),
        (bridge.address.clone(), true),
        (format!("cell4.lan:{port}"), true),
    ] {
        for path in ["/", "/style.css"] {
            let (head, _) = get(&bridge.address, path, &host, &[]);
            let expected = if allowed { "HTTP/1.1 200" } else { "HTTP/1.1 403" };
            assert!(head.starts_with(expected), "{host} {path}: {head}");
        }
        let line = format!("Host: {host}");
        let upgrade = upgrade_status(&bridge.address, &[line.as_bytes()]);
        let expected = if allowed { "HTTP/1.1 101" } else { "HTTP/1.1 403" };
        assert!(upgrade.starts_with(expected), "{host} /ws: {upgrade}");
        let foxglove = upgrade_status(
            &bridge.address,
            &[line.as_bytes(), b"Sec-WebSocket-Protocol: foxglove.websocket.v1"],
        );
        assert!(foxglove.starts_with(expected), "{host} Foxglove: {foxglove}");
    }
}

#[tokio::test]
async fn an_oversized_message_closes_the_connection_with_1009() {
    use tokio_tungstenite::tungstenite::protocol::frame::coding::CloseCode;
    let bridge = start_bridge("too-big");
    let (mut socket, _) = tokio_tungstenite::connect_async(format!("ws://{}/ws", bridge.address))
        .await
        .unwrap();
    // 1 MiB of text, far over the 64 KiB a page may send (a 64 MiB one in fragments is refused at the
    // first 64 KiB the same way: the frame limit).
    let big = "x".repeat(1 << 20);
    let _ = socket.send(Message::Text(big.into())).await;
    let deadline = std::time::Instant::now() + std::time::Duration::from_secs(10);
    loop {
        assert!(
            std::time::Instant::now() < deadline,
            "the bridge did not close the connection"
        );
        match tokio::time::timeout(
            std::time::Duration::from_secs(10),
            futures_util::StreamExt::next(&mut socket),
        )
        .await
        {
            Ok(Some(Ok(Message::Close(Some(frame))))) => {
                assert_eq!(frame.code, CloseCode::Size, "{frame:?}");
                break;
            }
            Ok(Some(Ok(_))) => continue,
            other => panic!("no close frame with 1009: {other:?}"),
        }
    }
    // The bridge goes on serving other pages.
    let (mut again, _) = tokio_tungstenite::connect_async(format!("ws://{}/ws", bridge.address))
        .await
        .unwrap();
    assert!(matches!(next_message(&mut again).await, Protocol::Hello(_)));
}

#[tokio::test]
async fn a_message_sent_in_fragments_is_capped_too() {
    use tokio_tungstenite::tungstenite::protocol::frame::coding::{CloseCode, Data, OpCode};
    use tokio_tungstenite::tungstenite::protocol::frame::{Frame, FrameHeader};
    let bridge = start_bridge("fragments");
    let (mut socket, _) = tokio_tungstenite::connect_async(format!("ws://{}/ws", bridge.address))
        .await
        .unwrap();
    // Continuation frames of 16 KiB each, never finished: the bridge must stop buffering at 64 KiB.
    let piece = vec![b'x'; 16 * 1024];
    let mut closed = None;
    for index in 0..4096 {
        let header = FrameHeader {
            is_final: false,
            opcode: if index == 0 {
                OpCode::Data(Data::Text)
            } else {
                OpCode::Data(Data::Continue)
            },
            ..FrameHeader::default()
        };
        if socket
            .send(Message::Frame(Frame::from_payload(header, piece.clone().into())))
            .await
            .is_err()
        {
            break;
        }
        if let Ok(Some(Ok(Message::Close(frame)))) = tokio::time::timeout(
            std::time::Duration::from_millis(1),
            futures_util::StreamExt::next(&mut socket),
        )
        .await
        {
            closed = frame;
            break;
        }
    }
    if closed.is_none() {
        while let Ok(Some(message)) = tokio::time::timeout(
            std::time::Duration::from_secs(10),
            futures_util::StreamExt::next(&mut socket),
        )
        .await
        {
            if let Ok(Message::Close(frame)) = message {
                closed = frame;
                break;
            }
        }
    }
    let frame = closed.expect("the bridge closed the fragmented message with a close frame");
    assert_eq!(frame.code, CloseCode::Size, "{frame:?}");
}

#[test]
fn refuses_non_loopback_without_allow_remote_and_missing_app() {
    let output = Command::new(env!("CARGO_BIN_EXE_cobotsense"))
        .args(["bridge", "--listen", "0.0.0.0:0"])
        .output()
        .unwrap();
    assert!(!output.status.success());
    assert!(String::from_utf8_lossy(&output.stderr).contains("--allow-remote"));

    let output = Command::new(env!("CARGO_BIN_EXE_cobotsense"))
        .args([
            "bridge",
            "--listen",
            "127.0.0.1:0",
            "--static",
            "/nonexistent/cobotsense",
        ])
        .output()
        .unwrap();
    assert!(!output.status.success());
    assert!(String::from_utf8_lossy(&output.stderr).contains("make web"));
}

#[tokio::test]
async fn a_slow_page_loses_old_samples_and_is_told_while_a_fast_page_keeps_up() {
    let bridge = start_bridge("slow");
    let url = format!("ws://{}/ws", bridge.address);
    // The slow page: a tiny receive buffer, and it reads nothing for a while.
    let socket = tokio::net::TcpSocket::new_v4().unwrap();
    socket.set_recv_buffer_size(2048).unwrap();
    let stream = socket.connect(bridge.address.parse().unwrap()).await.unwrap();
    let (mut slow, _) = tokio_tungstenite::client_async(url.as_str(), stream)
        .await
        .unwrap();
    let (mut fast, _) = tokio_tungstenite::connect_async(url.as_str()).await.unwrap();

    // The fast page misses nothing while the slow one stalls: its TOF sequence numbers have no gap.
    let started = std::time::Instant::now();
    let (mut fast_samples, mut last_seq) = (0, None);
    while started.elapsed() < std::time::Duration::from_secs(8) {
        match next_message(&mut fast).await {
            Protocol::Tof(sample) => {
                if let Some(last) = last_seq {
                    assert_eq!(sample.seq, last + 1, "the fast page lost TOF samples");
                }
                last_seq = Some(sample.seq);
                fast_samples += 1;
            }
            Protocol::Status(status) => assert_eq!(status.dropped, 0, "the fast page was told it dropped"),
            _ => {}
        }
    }
    // 60 Hz for 8 s, with room for a loaded machine.
    assert!(
        fast_samples > 300,
        "fast page got {fast_samples} TOF samples in 8 s"
    );

    let deadline = std::time::Instant::now() + std::time::Duration::from_secs(20);
    loop {
        assert!(
            std::time::Instant::now() < deadline,
            "the slow page was never told about dropped samples"
        );
        if let Protocol::Status(status) = next_message(&mut slow).await
            && status.dropped > 0
        {
            assert!(status.message.contains("reads too slowly"), "{}", status.message);
            break;
        }
    }
}
