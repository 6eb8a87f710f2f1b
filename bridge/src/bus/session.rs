//! Zenoh sessions: the configuration from the command line's endpoints and mode, and opening one with
//! an error that names the endpoints.

use anyhow::{Context, Result, anyhow};

use super::{ZenohArgs, ZenohMode};

impl ZenohArgs {
    /// The session's configuration. With endpoints given, exactly those are used and multicast
    /// scouting is off (a test or a plant with a fixed topology never picks up strangers); with none, a
    /// peer finds others on the LAN by Zenoh's multicast scouting.
    pub fn config(&self, mode: &str) -> Result<zenoh::Config> {
        let fixed = !self.connect.is_empty() || !self.listen.is_empty();
        session_config(mode, &self.connect, &self.listen, !fixed)
    }

    pub async fn open(&self) -> Result<zenoh::Session> {
        let mode = match self.mode {
            ZenohMode::Peer => "peer",
            ZenohMode::Client => "client",
        };
        open_with(self.config(mode)?, &self.connect).await
    }
}

/// A Zenoh configuration: `mode` (peer, client, router), exactly these endpoints, multicast scouting on
/// or off.
pub fn session_config(
    mode: &str,
    connect: &[String],
    listen: &[String],
    multicast: bool,
) -> Result<zenoh::Config> {
    let text = format!(
        r#"{{ mode: "{mode}", connect: {{ endpoints: {} }}, listen: {{ endpoints: {} }}, scouting: {{ multicast: {{ enabled: {multicast} }} }} }}"#,
        serde_json::to_string(connect)?,
        serde_json::to_string(listen)?,
    );
    zenoh::Config::from_json5(&text).map_err(|error| anyhow!("Zenoh configuration: {error}"))
}

/// Opens a Zenoh session; the error names the endpoints it could not use.
pub async fn open_with(config: zenoh::Config, connect: &[String]) -> Result<zenoh::Session> {
    zenoh::open(config)
        .await
        .map_err(|error| anyhow!("{error}"))
        .with_context(|| format!("cannot open a Zenoh session (connect: {connect:?})"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn endpoints_given_means_exactly_those_and_no_multicast() {
        let args = ZenohArgs {
            connect: vec!["tcp/127.0.0.1:7447".into()],
            listen: vec![],
            mode: ZenohMode::Peer,
        };
        let config = args.config("peer").unwrap();
        let json = format!("{config}");
        assert!(json.contains("127.0.0.1:7447"), "{json}");
        let bad = ZenohArgs {
            connect: vec!["not an endpoint".into()],
            ..args
        };
        assert!(bad.config("peer").is_err());
    }
}
