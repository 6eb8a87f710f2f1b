//! One serial port, read on its own thread: bytes -> the shared ingest (lines, samples), status on
//! connect, disconnect (EOF, error, unplug), silence; retry with backoff and find the board again by
//! path or by USB identity.

use std::io::Read;
use std::sync::Arc;
use std::time::{Duration, Instant};

use cobotsense_core::protocol::{Level, Stream};

use super::ports::{UsbId, find_usb, usb_id_of};
use crate::hub::{Hub, now_ns};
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
    pub hub: Arc<Hub>,
    pub ingest: Ingest,
}

const FIRST_RETRY: Duration = Duration::from_millis(250);
const MAX_RETRY: Duration = Duration::from_secs(5);
/// How long one read waits, so silence is noticed while the port is quiet.
const READ_TIMEOUT: Duration = Duration::from_millis(100);

impl PortReader {
    /// Starts the reader thread; it runs for the life of the process.
    pub fn spawn(self) -> std::io::Result<std::thread::JoinHandle<()>> {
        std::thread::Builder::new()
            .name(format!("serial {}", self.path))
            .spawn(move || self.run())
    }

    fn status(&self, level: Level, message: String, port: &str) {
        match level {
            Level::Error | Level::Warning => tracing::warn!(port, "{message}"),
            Level::Info => tracing::info!(port, "{message}"),
        }
        let status = self
            .hub
            .status(level, message, Some(self.stream), Some(port.to_owned()), 0);
        self.hub.publish(status);
    }

    fn run(mut self) {
        let usb = usb_id_of(&self.path);
        let mut retry = FIRST_RETRY;
        let mut reported_missing = false;
        loop {
            let path = self.current_path(usb.as_ref());
            match serialport::new(&path, self.settings.baud)
                .timeout(READ_TIMEOUT)
                .open()
            {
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
                    let reason = self.read_until_disconnect(port, &path);
                    self.ingest.reset();
                    self.status(Level::Error, format!("disconnected: {reason}; retrying"), &path);
                }
                Err(error) => {
                    if !reported_missing {
                        self.status(Level::Error, format!("cannot open: {error}; retrying"), &path);
                        reported_missing = true;
                    }
                }
            }
            std::thread::sleep(retry);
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
    fn read_until_disconnect(&mut self, mut port: Box<dyn serialport::SerialPort>, path: &str) -> String {
        let mut buffer = [0u8; 1024];
        let mut last_data = Instant::now();
        let mut reported_silent = false;
        loop {
            match port.read(&mut buffer) {
                // On Linux a read after unplug returns Ok(0) forever: that is the disconnect.
                Ok(0) => return "end of file (unplugged?)".to_owned(),
                Ok(n) => {
                    last_data = Instant::now();
                    if reported_silent {
                        self.status(Level::Info, "data again".to_owned(), path);
                        reported_silent = false;
                    }
                    let hub = self.hub.clone();
                    self.ingest
                        .feed(&buffer[..n], now_ns(), |message| hub.publish(message));
                }
                Err(error) if error.kind() == std::io::ErrorKind::TimedOut => {
                    if !reported_silent && last_data.elapsed() >= self.settings.silent_after {
                        let silent_s = self.settings.silent_after.as_secs_f64();
                        self.status(
                            Level::Warning,
                            format!("silent: no data for {silent_s:.0} s"),
                            path,
                        );
                        reported_silent = true;
                    }
                }
                Err(error) => return error.to_string(),
            }
        }
    }
}
