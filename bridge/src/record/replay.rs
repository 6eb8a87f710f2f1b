//! `--replay FILE [--speed X]`: the raw lines of a recording fed through the live pipeline at their
//! recorded pace (scaled by the speed), keeping their recorded receive times.

use std::collections::HashMap;
use std::sync::Arc;
use std::time::Duration;

use cobotsense_core::pipeline::Pipeline;
use cobotsense_core::protocol::Level;
use tokio::time::Instant;

use super::raw_lines::RecordedLine;

use crate::fanout::Fanout;
use crate::ingest::Ingest;

/// A recording to replay: every client gets its own playback from the first sample (a page or a
/// Foxglove client alone, or one that joins later, sees every recorded sample once).
pub struct Replay {
    pub lines: Arc<Vec<RecordedLine>>,
    pub pipeline: Pipeline,
    pub speed: f64,
}

impl Replay {
    /// Plays the recording once into `fanout` at its recorded pace (scaled by the speed), then says so.
    pub async fn play(&self, fanout: Arc<Fanout>) {
        play(fanout, self.lines.clone(), self.pipeline.clone(), self.speed).await;
    }
}

async fn play(fanout: Arc<Fanout>, lines: Arc<Vec<RecordedLine>>, pipeline: Pipeline, speed: f64) {
    let mut ingests: HashMap<String, Ingest> = HashMap::new();
    let first_ns = lines.first().map_or(0, |line| line.t_ns);
    let start = Instant::now();
    for recorded in lines.iter() {
        let offset_s = (recorded.t_ns - first_ns) as f64 * 1e-9 / speed;
        tokio::time::sleep_until(start + Duration::from_secs_f64(offset_s)).await;
        let ingest = ingests
            .entry(recorded.topic.clone())
            .or_insert_with(|| Ingest::new(recorded.topic.clone(), pipeline.clone(), fanout.clone()));
        let mut bytes = recorded.line.clone().into_bytes();
        bytes.push(b'\n');
        ingest.feed(&bytes, recorded.t_ns, |message| fanout.publish(message));
    }
    let done = fanout.status(Level::Info, "replay finished".to_owned(), None, None, 0);
    fanout.publish(done);
}
