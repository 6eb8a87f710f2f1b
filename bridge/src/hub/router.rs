//! `cobotsense router`: a Zenoh session in router mode — the same routing runtime `zenohd` runs, without
//! its plugins — for cells and hubs on networks where they cannot be each other's peers.

use anyhow::{Context, Result};

use super::RouterArgs;

pub fn run(args: RouterArgs) -> Result<()> {
    let runtime = tokio::runtime::Runtime::new().context("starting the async runtime")?;
    runtime.block_on(async move {
        let config = crate::bus::session_config("router", &args.connect, &args.listen, false)?;
        let session = crate::bus::open_with(config, &args.connect).await?;
        println!("cobotsense: Zenoh router on {}", args.listen.join(", "));
        tokio::signal::ctrl_c().await.context("waiting for Ctrl-C")?;
        drop(session);
        Ok(())
    })
}
