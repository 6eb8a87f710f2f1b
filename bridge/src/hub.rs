//! Fan-out of `/ws` messages to every connected page. A bounded ring (tokio broadcast): a page that
//! reads too slowly loses its oldest messages and is told so; it never stalls the others or grows memory.

use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::{SystemTime, UNIX_EPOCH};

use cobotsense_core::protocol::{Level, Message, Source, Status, Stream};
use tokio::sync::broadcast;

/// Messages buffered per client: ~3 s of both boards at full rate.
pub const CLIENT_QUEUE: usize = 256;

pub struct Hub {
    sender: broadcast::Sender<Arc<str>>,
    pub source: Source,
    lines_ok: AtomicU64,
    lines_bad: AtomicU64,
}

/// Host time now, ns since the Unix epoch.
pub fn now_ns() -> u64 {
    SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .map_or(0, |d| u64::try_from(d.as_nanos()).unwrap_or(u64::MAX))
}

impl Hub {
    pub fn new(source: Source) -> Self {
        let (sender, _) = broadcast::channel(CLIENT_QUEUE);
        Self {
            sender,
            source,
            lines_ok: AtomicU64::new(0),
            lines_bad: AtomicU64::new(0),
        }
    }

    pub fn subscribe(&self) -> broadcast::Receiver<Arc<str>> {
        self.sender.subscribe()
    }

    /// Sends to every page (no page connected is fine).
    pub fn publish(&self, message: &Message) {
        let _ = self.sender.send(Arc::from(message.to_json()));
    }

    pub fn count_line(&self, ok: bool) {
        let counter = if ok { &self.lines_ok } else { &self.lines_bad };
        counter.fetch_add(1, Ordering::Relaxed);
    }

    /// A status message with the current counters.
    pub fn status(
        &self,
        level: Level,
        message: String,
        stream: Option<Stream>,
        port: Option<String>,
        dropped: u64,
    ) -> Message {
        Message::Status(Status {
            t_ns: now_ns(),
            source: self.source,
            level,
            message,
            stream,
            port,
            lines_ok: self.lines_ok.load(Ordering::Relaxed),
            lines_bad: self.lines_bad.load(Ordering::Relaxed),
            dropped,
        })
    }
}
