//! A bridge on Zenoh: every message its pages get is also put on `cobotsense/<cell>/<stream>`, and its
//! liveliness token says the cell is up for as long as the bridge runs.

use std::collections::HashMap;
use std::sync::Arc;

use tokio::sync::broadcast::error::RecvError;

use super::{CellName, key_for};
use crate::fanout::Fanout;

/// Runs for the life of the bridge; a failure is logged and ends publishing (the bridge keeps serving
/// its own pages).
pub async fn publish(fanout: Arc<Fanout>, session: zenoh::Session, cell: CellName) {
    if let Err(error) = run(&fanout, &session, &cell).await {
        tracing::error!("Zenoh publishing stopped: {error:#}");
    }
}

async fn run(fanout: &Fanout, session: &zenoh::Session, cell: &CellName) -> anyhow::Result<()> {
    let mut messages = fanout.subscribe();
    let _token = session
        .liveliness()
        .declare_token(cell.alive_key())
        .await
        .map_err(|error| anyhow::anyhow!("declaring {}: {error}", cell.alive_key()))?;
    tracing::info!(%cell, "publishing on Zenoh as cobotsense/{cell}/*");
    let mut publishers = HashMap::new();
    loop {
        let published = match messages.recv().await {
            Ok(published) => published,
            Err(RecvError::Lagged(lost)) => {
                tracing::warn!(
                    lost,
                    "Zenoh publishing fell behind: {lost} messages not published"
                );
                continue;
            }
            Err(RecvError::Closed) => return Ok(()),
        };
        let Some(key) = key_for(cell, &published.message) else {
            continue;
        };
        if !publishers.contains_key(&key) {
            let publisher = session
                .declare_publisher(key.clone())
                .await
                .map_err(|error| anyhow::anyhow!("declaring the publisher {key}: {error}"))?;
            publishers.insert(key.clone(), publisher);
        }
        if let Some(publisher) = publishers.get(&key)
            && let Err(error) = publisher.put(published.json.as_bytes()).await
        {
            tracing::warn!("Zenoh put on {key}: {error}");
        }
    }
}
