//! Fan-out of `/ws` messages to every connected page. A bounded ring (tokio broadcast): a page that
//! reads too slowly loses its oldest messages and is told so; it never stalls the others or grows memory.

use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{SystemTime, UNIX_EPOCH};

use cobotsense_core::protocol::{Level, Message, Source, Status, Stream};
use tokio::sync::broadcast;

use crate::record::Recorder;

/// Messages buffered per client: ~3 s of both boards at full rate.
pub const CLIENT_QUEUE: usize = 256;

/// One published message, as every connection needs it: the message (Foxglove derives its channels
/// from it) and its `/ws` JSON, made once.
#[derive(Debug)]
pub struct Published {
    pub message: Message,
    pub json: Arc<str>,
}

pub struct Fanout {
    sender: broadcast::Sender<Arc<Published>>,
    pub source: Source,
    lines_ok: AtomicU64,
    lines_bad: AtomicU64,
    /// `--record`: every raw line and every published message also go to the MCAP file.
    recorder: Mutex<Option<Recorder>>,
    /// The latest of each standing fact — a serial port's status (per cell), the hub's cell list —
    /// told to every page that connects later.
    standing: Mutex<std::collections::BTreeMap<String, Arc<str>>>,
}

/// Host time now, ns since the Unix epoch.
pub fn now_ns() -> u64 {
    SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .map_or(0, |d| u64::try_from(d.as_nanos()).unwrap_or(u64::MAX))
}

impl Fanout {
    pub fn new(source: Source, recorder: Option<Recorder>) -> Self {
        Self::with_queue(source, recorder, CLIENT_QUEUE)
    }

    /// A fan-out buffering `queue` messages per client (at least one).
    pub fn with_queue(source: Source, recorder: Option<Recorder>, queue: usize) -> Self {
        let (sender, _) = broadcast::channel(queue.max(1));
        Self {
            sender,
            source,
            lines_ok: AtomicU64::new(0),
            lines_bad: AtomicU64::new(0),
            recorder: Mutex::new(recorder),
            standing: Mutex::default(),
        }
    }

    /// Runs `write` on the recorder, if recording; a failing recording is stopped (and said so once).
    fn record(&self, write: impl FnOnce(&mut Recorder) -> anyhow::Result<()>) {
        let Ok(mut slot) = self.recorder.lock() else {
            return;
        };
        if let Some(recorder) = slot.as_mut()
            && let Err(error) = write(recorder)
        {
            tracing::error!("recording stopped: {error:#}");
            *slot = None;
        }
    }

    /// Keeps a raw line from `source` in the recording.
    pub fn record_raw(&self, source: &str, line: &[u8], t_ns: u64) {
        self.record(|recorder| recorder.raw_line(source, line, t_ns));
    }

    /// Completes the recording file (at shutdown).
    pub fn finish_recording(&self) {
        self.record(Recorder::finish);
    }

    pub fn subscribe(&self) -> broadcast::Receiver<Arc<Published>> {
        self.sender.subscribe()
    }

    /// Sends to every page (no page connected is fine) and to the recording.
    pub fn publish(&self, message: Message) {
        let json: Arc<str> = Arc::from(message.to_json());
        self.record(|recorder| recorder.message(&message, &json));
        if let Some(key) = standing_key(&message)
            && let Ok(mut standing) = self.standing.lock()
        {
            standing.insert(key, json.clone());
        }
        // With no client connected nobody is there to read it: not an error.
        self.sender.send(Arc::new(Published { message, json })).ok();
    }

    /// The standing facts (each port's last status, the cell list), for a page that just connected.
    pub fn standing(&self) -> Vec<Arc<str>> {
        self.standing
            .lock()
            .map(|standing| standing.values().cloned().collect())
            .unwrap_or_default()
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
        self.coded_status(level, message, stream, port, dropped, None)
    }

    /// [`Self::status`] with the stable `code` of what it reports.
    pub fn coded_status(
        &self,
        level: Level,
        message: String,
        stream: Option<Stream>,
        port: Option<String>,
        dropped: u64,
        code: Option<&str>,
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
            code: code.map(str::to_owned),
            cell: None,
        })
    }
}

/// Which standing fact a message updates, if any.
fn standing_key(message: &Message) -> Option<String> {
    match message {
        Message::Status(status) => status
            .port
            .as_ref()
            .map(|port| format!("port {} {port}", status.cell.as_deref().unwrap_or(""))),
        Message::Cells(_) => Some("cells".into()),
        _ => None,
    }
}
