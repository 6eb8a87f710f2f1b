//! What the bridge's integration tests share: a bridge process on a free port, a scratch folder with a
//! stand-in web app, and reading `/ws` messages.
#![allow(dead_code)] // each test file uses a different part
#![allow(
    clippy::let_underscore_must_use,
    reason = "the cleanup of test processes and files: its errors are not under test"
)]

use std::ffi::OsStr;
use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::Duration;

use cobotsense_core::protocol::Message as Protocol;
use futures_util::StreamExt;
use tokio_tungstenite::tungstenite::Message;

/// A running `cobotsense bridge`, killed on drop.
pub struct Bridge {
    pub child: Child,
    /// host:port it listens on.
    pub address: String,
}

impl Drop for Bridge {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// A fresh folder `cobotsense-<name>-<pid>` under the temp dir, with `static/index.html` and `style.css`.
pub fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("cobotsense-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(dir.join("static")).unwrap();
    std::fs::write(
        dir.join("static/index.html"),
        "<!doctype html><title>cobotsense test page</title>",
    )
    .unwrap();
    std::fs::write(dir.join("static/style.css"), "body{}").unwrap();
    dir
}

/// Starts `cobotsense bridge --listen 127.0.0.1:0 --static DIR/static ARGS...` and returns once it has
/// printed the URL it serves.
pub fn start_bridge<I, S>(dir: &Path, args: I) -> Bridge
where
    I: IntoIterator<Item = S>,
    S: AsRef<OsStr>,
{
    start_server(dir, "bridge", args)
}

/// Starts `cobotsense SUBCOMMAND --listen 127.0.0.1:0 --static DIR/static ARGS...` (`bridge` or `hub`)
/// and returns once it has printed the URL it serves.
pub fn start_server<I, S>(dir: &Path, subcommand: &str, args: I) -> Bridge
where
    I: IntoIterator<Item = S>,
    S: AsRef<OsStr>,
{
    let mut command = Command::new(env!("CARGO_BIN_EXE_cobotsense"));
    command
        .args([subcommand, "--listen", "127.0.0.1:0", "--static"])
        .arg(dir.join("static"))
        .args(args);
    spawn_server(command)
}

/// Starts `cobotsense bridge --listen 127.0.0.1:0 ARGS...` in the folder `cwd`, serving the app built
/// into the binary (no `--static`).
pub fn start_bridge_in<I, S>(cwd: &Path, args: I) -> Bridge
where
    I: IntoIterator<Item = S>,
    S: AsRef<OsStr>,
{
    let mut command = Command::new(env!("CARGO_BIN_EXE_cobotsense"));
    command
        .args(["bridge", "--listen", "127.0.0.1:0"])
        .args(args)
        .current_dir(cwd)
        .env_remove("COBOTSENSE_MODELS")
        .env_remove("COBOTSENSE_MEDIA");
    spawn_server(command)
}

/// Spawns the server and waits for the URL it prints.
fn spawn_server(mut command: Command) -> Bridge {
    let mut child = command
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
        .strip_prefix("cobotsense: open http://")
        .and_then(|rest| rest.strip_suffix('/'))
        .unwrap_or_else(|| panic!("the bridge did not start; first line: {line:?}"))
        .to_owned();
    Bridge { child, address }
}

/// The next `/ws` text message, decoded (10 s timeout).
pub async fn next_message<S>(socket: &mut tokio_tungstenite::WebSocketStream<S>) -> Protocol
where
    S: tokio::io::AsyncRead + tokio::io::AsyncWrite + Unpin,
{
    loop {
        match tokio::time::timeout(Duration::from_secs(10), socket.next()).await {
            Ok(Some(Ok(Message::Text(text)))) => return Protocol::from_json(&text).unwrap(),
            Ok(Some(Ok(_))) => continue,
            other => panic!("no message: {other:?}"),
        }
    }
}
