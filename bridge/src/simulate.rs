//! The simulator as a byte source: core's simulated boards write their serial lines, in real time,
//! into the same line framer, parser and pipeline a real port feeds.

use std::sync::Arc;
use std::time::Duration;

use cobotsense_core::protocol::Message;
use cobotsense_core::sim::{Scenario, Simulator, Truth};
use tokio::sync::mpsc;
use tokio::time::Instant;

use crate::fanout::{Fanout, now_ns};
use crate::ingest::Ingest;

/// Runs until the process ends; `control` switches the scenario (page control messages).
pub async fn run(
    fanout: Arc<Fanout>,
    mut simulator: Simulator,
    mut ingest: Ingest,
    mut control: mpsc::Receiver<Scenario>,
) {
    let start = Instant::now();
    let mut offset_ns = 0;
    loop {
        while let Ok(scenario) = control.try_recv() {
            tracing::info!(scenario = scenario.name(), "simulator scenario changed");
            simulator.set_scenario(scenario);
        }
        let line = simulator.next_line();
        // A scenario switch must not rewind time: lines keep their real-time spacing.
        offset_ns = offset_ns.max(line.at_ns);
        tokio::time::sleep_until(start + Duration::from_nanos(offset_ns)).await;
        let mut bytes = line.text.into_bytes();
        bytes.push(b'\n');
        let truth = line.truth;
        ingest.feed(&bytes, now_ns(), |mut message| {
            match (&mut message, truth) {
                (Message::Hcsr04(sample), Truth::Sonar(t)) => sample.truth = Some(t),
                (Message::Tof(sample), Truth::Tof(t)) => sample.truth = Some(t),
                _ => {}
            }
            fanout.publish(message);
        });
    }
}
