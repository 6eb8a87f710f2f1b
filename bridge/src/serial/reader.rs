//! One serial port, read as a task on the async runtime: bytes -> the shared ingest (lines, samples),
//! status on connect, disconnect (EOF, error, unplug), silence; retry with backoff and find the board
//! again by path or by USB identity. The port's descriptor is non-blocking and watched by the runtime's
//! poller, so a line wakes the very worker that then hands the sample to the pages' tasks (no hand-over
//! from a reader thread: one thread wake less between the wire and the WebSocket).

use std::fs::File;
use std::io::Read;
use std::os::fd::{AsRawFd, FromRawFd, IntoRawFd};
use std::sync::Arc;
use std::time::{Duration, Instant};

use anyhow::Context;
use tokio::io::unix::AsyncFd;

use cobotsense_core::protocol::{Level, Stream};

use super::ports::{UsbId, find_usb, usb_id_of};
use crate::fanout::{Fanout, now_ns};
use crate::ingest::Ingest;

#[derive(Debug, Clone)]
pub struct ReaderSettings {
    pub baud: u32,
    /// Report a port that sends nothing for this long.
    pub silent_after: Duration,
}

pub struct PortReader {
    pub path: String,
    pub stream: Stream,
    pub settings: ReaderSettings,
    pub fanout: Arc<Fanout>,
    pub ingest: Ingest,
}

const FIRST_RETRY: Duration = Duration::from_millis(250);
const MAX_RETRY: Duration = Duration::from_secs(5);
/// How long one read waits, so silence is noticed while the port is quiet.
const READ_TIMEOUT: Duration = Duration::from_millis(100);

impl PortReader {
    /// Starts the reader on the current runtime; it runs for the life of the process.
    pub fn spawn(self) -> tokio::task::JoinHandle<()> {
        tokio::spawn(self.run())
    }

    fn status(&self, level: Level, message: String, port: &str) {
        match level {
            Level::Error | Level::Warning => tracing::warn!(port, "{message}"),
            Level::Info => tracing::info!(port, "{message}"),
        }
        let status = self
            .fanout
            .status(level, message, Some(self.stream), Some(port.to_owned()), 0);
        self.fanout.publish(status);
    }

    async fn run(mut self) {
        let usb = usb_id_of(&self.path);
        let mut retry = FIRST_RETRY;
        let mut reported_missing = false;
        loop {
            let path = self.current_path(usb.as_ref());
            match open_async(&path, self.settings.baud) {
                Ok(port) => {
                    let via = if path == self.path {
                        String::new()
                    } else {
                        format!(" (found again as {path})")
                    };
                    self.status(
                        Level::Info,
                        format!("connected at {} baud{via}", self.settings.baud),
                        &path,
                    );
                    retry = FIRST_RETRY;
                    reported_missing = false;
                    let reason = self.read_until_disconnect(port, &path).await;
                    self.ingest.reset();
                    self.status(Level::Error, format!("disconnected: {reason}; retrying"), &path);
                }
                Err(error) => {
                    let error = format!("{error:#}");
                    if !reported_missing {
                        self.status(Level::Error, format!("cannot open: {error}; retrying"), &path);
                        reported_missing = true;
                    }
                }
            }
            tokio::time::sleep(retry).await;
            retry = (retry * 2).min(MAX_RETRY);
        }
    }

    /// The configured path if it exists, else wherever the same USB adapter is now.
    fn current_path(&self, usb: Option<&UsbId>) -> String {
        if std::path::Path::new(&self.path).exists() {
            return self.path.clone();
        }
        usb.and_then(find_usb).unwrap_or_else(|| self.path.clone())
    }

    /// Reads and ingests until the port goes away; returns why.
    async fn read_until_disconnect(&mut self, port: AsyncFd<File>, path: &str) -> String {
        let mut buffer = [0u8; 1024];
        let mut last_data = Instant::now();
        let mut reported_silent = false;
        loop {
            let mut ready = match tokio::time::timeout(READ_TIMEOUT, port.readable()).await {
                Ok(Ok(ready)) => ready,
                Ok(Err(error)) => return error.to_string(),
                Err(_quiet) => {
                    if !reported_silent && last_data.elapsed() >= self.settings.silent_after {
                        let silent_s = self.settings.silent_after.as_secs_f64();
                        self.status(
                            Level::Warning,
                            format!("silent: no data for {silent_s:.0} s"),
                            path,
                        );
                        reported_silent = true;
                    }
                    continue;
                }
            };
            match ready.try_io(|file| file.get_ref().read(&mut buffer)) {
                // Woken without data after all: wait again.
                Err(_would_block) => {}
                // On Linux a read after unplug returns Ok(0) forever: that is the disconnect.
                Ok(Ok(0)) => return "end of file (unplugged?)".to_owned(),
                Ok(Ok(n)) => {
                    last_data = Instant::now();
                    if reported_silent {
                        self.status(Level::Info, "data again".to_owned(), path);
                        reported_silent = false;
                    }
                    let fanout = self.fanout.clone();
                    self.ingest
                        .feed(&buffer[..n], now_ns(), |message| fanout.publish(message));
                }
                Ok(Err(error)) => return error.to_string(),
            }
        }
    }
}

/// Opens `path` at `baud` (raw, 8N1, as `serialport` sets it up) and hands its descriptor, made
/// non-blocking, to the runtime's poller.
fn open_async(path: &str, baud: u32) -> anyhow::Result<AsyncFd<File>> {
    let port = serialport::new(path, baud).open_native()?;
    set_nonblocking(port.as_raw_fd()).context("cannot make the port non-blocking")?;
    // SAFETY: `into_raw_fd` gives up the port's ownership of the descriptor, which the file then owns
    // alone (closed when the file is dropped).
    let file = unsafe { File::from_raw_fd(port.into_raw_fd()) };
    // SAFETY: a `File` owns its descriptor, keeps it open and returns the same one until dropped
    // (with the `AsyncFd`).
    let watched = unsafe { AsyncFd::register_with_interest(file, tokio::io::Interest::READABLE) };
    watched.map_err(|error| anyhow::anyhow!("cannot watch the port: {error}"))
}

fn set_nonblocking(fd: std::os::fd::RawFd) -> std::io::Result<()> {
    // SAFETY: F_GETFL on a descriptor we own; no memory is passed.
    let flags = unsafe { libc::fcntl(fd, libc::F_GETFL) };
    if flags < 0 {
        return Err(std::io::Error::last_os_error());
    }
    // SAFETY: F_SETFL on the same descriptor; only an integer of flags is passed.
    if unsafe { libc::fcntl(fd, libc::F_SETFL, flags | libc::O_NONBLOCK) } < 0 {
        return Err(std::io::Error::last_os_error());
    }
    Ok(())
}
