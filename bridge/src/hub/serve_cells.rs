//! `cobotsense hub`'s server: every cell's samples and liveliness from Zenoh into one fan-out, each
//! message named with its cell, served to pages with the `cells` list.

use std::sync::Arc;

use anyhow::{Context, Result, anyhow};
use cobotsense_core::protocol::{Hello, Level, Message, PROTOCOL_VERSION, Source, Stream};
use tokio::sync::Mutex;
use zenoh::sample::SampleKind;

use super::HubArgs;
use super::cells::CellTable;
use crate::bus;
use crate::fanout::Fanout;
use crate::serve::{self, ServerState};

pub fn run(args: HubArgs) -> Result<()> {
    let app = serve::check_serve_args(&args.serve)?;
    let session_id = serve::session_id()?;
    let runtime = tokio::runtime::Runtime::new().context("starting the async runtime")?;
    runtime.block_on(async move {
        let listener = serve::bind(&args.serve).await?;
        let session = args.zenoh.open().await?;
        let fanout = Arc::new(Fanout::new(Source::Hub, None));
        let table = Arc::new(Mutex::new(CellTable::default()));
        fanout.publish(table.lock().await.message());
        let samples = session
            .declare_subscriber(format!("{}/**", bus::ROOT))
            .await
            .map_err(|error| anyhow!("subscribing to {}/**: {error}", bus::ROOT))?;
        let alive = session
            .liveliness()
            .declare_subscriber(format!("{}/*/alive", bus::ROOT))
            .history(true)
            .await
            .map_err(|error| anyhow!("subscribing to the cells' liveliness: {error}"))?;
        let (forward_fanout, forward_table) = (fanout.clone(), table.clone());
        tokio::spawn(async move {
            while let Ok(sample) = samples.recv_async().await {
                forward(
                    &forward_fanout,
                    &forward_table,
                    sample.key_expr().as_str(),
                    &sample.payload().to_bytes(),
                )
                .await;
            }
        });
        let (alive_fanout, alive_table) = (fanout.clone(), table.clone());
        tokio::spawn(async move {
            while let Ok(sample) = alive.recv_async().await {
                let Some(cell) = bus::cell_of_key(sample.key_expr().as_str()) else {
                    continue;
                };
                let online = sample.kind() == SampleKind::Put;
                let mut table = alive_table.lock().await;
                if table.set_online(&cell, online) {
                    tracing::info!(%cell, online, "cell liveliness");
                    alive_fanout.publish(table.message());
                    let (level, said) = if online {
                        (Level::Info, format!("cell {cell} is online"))
                    } else {
                        (
                            Level::Warning,
                            format!("cell {cell} went offline (its bridge stopped or the link is down)"),
                        )
                    };
                    alive_fanout.publish(
                        alive_fanout
                            .status(level, said, None, None, 0)
                            .with_cell(cell.as_str()),
                    );
                }
            }
        });
        let state = Arc::new(ServerState {
            origins: serve::OriginPolicy::new(listener.local_addr()?, &args.serve.allow_origins)?,
            hello: Hello {
                version: PROTOCOL_VERSION,
                session_id,
                bridge_version: env!("CARGO_PKG_VERSION").to_owned(),
                source: Source::Hub,
                sensors: vec![Stream::Hcsr04, Stream::Tof],
                sonar: None,
            },
            fanout,
            simulator_control: None,
            replay: None,
            greeting: format!(
                "zenoh hub: every cell on {}/** (connect {:?}, listen {:?})",
                bus::ROOT,
                args.zenoh.connect,
                args.zenoh.listen
            ),
            app,
            foxglove: false,
        });
        let served = serve::serve(listener, state, &args.serve).await;
        drop(session);
        served
    })
}

/// One sample from Zenoh: parsed (a payload that is not ours is logged and dropped), named as from its
/// cell, and sent to every page.
async fn forward(fanout: &Fanout, table: &Mutex<CellTable>, key: &str, payload: &[u8]) {
    let Some(cell) = bus::cell_of_key(key) else {
        tracing::debug!(key, "not a cell's key");
        return;
    };
    let message = match std::str::from_utf8(payload)
        .map_err(|error| error.to_string())
        .and_then(|text| Message::from_json(text).map_err(|error| error.to_string()))
    {
        Ok(message) => message.with_cell(cell.as_str()),
        Err(problem) => {
            tracing::warn!(
                key,
                "dropped a payload that is not a cobotsense message: {problem}"
            );
            return;
        }
    };
    {
        let mut table = table.lock().await;
        if table.heard(&cell, &message) {
            fanout.publish(table.message());
        }
    }
    fanout.publish(message);
}
