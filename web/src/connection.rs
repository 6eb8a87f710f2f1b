//! The state of the page's link to the bridge, and the reconnect schedule.

use cobotsense_core::protocol::{DecodeError, Hello, Message, Source};

/// What the connection badge shows.
#[derive(Debug, Clone, PartialEq)]
pub enum Connection {
    /// A socket is being opened (attempt number, from 1).
    Connecting { attempt: u32 },
    /// The bridge said hello with our protocol version.
    Open(Hello),
    /// The socket closed or never opened; the next try is scheduled.
    Retrying {
        attempt: u32,
        delay_ms: u32,
        reason: String,
    },
    /// The bridge speaks another protocol version: retrying will not help.
    Incompatible(String),
}

impl Connection {
    /// Short label for the badge and the test hook.
    pub fn label(&self) -> &'static str {
        match self {
            Connection::Connecting { .. } => "connecting",
            Connection::Open(_) => "connected",
            Connection::Retrying { .. } => "disconnected",
            Connection::Incompatible(_) => "incompatible",
        }
    }

    /// One line for a person: what is happening and what to do.
    pub fn describe(&self) -> String {
        match self {
            Connection::Connecting { attempt } => format!("connecting to the bridge (try {attempt})"),
            Connection::Open(hello) => format!(
                "{} · bridge {} · protocol v{} · session {}",
                source_label(hello.source),
                hello.bridge_version,
                hello.version,
                hello.session_id
            ),
            Connection::Retrying { delay_ms, reason, .. } => {
                format!("{reason}; retrying in {:.1} s", f64::from(*delay_ms) / 1000.0)
            }
            Connection::Incompatible(reason) => reason.clone(),
        }
    }

    /// The state after a decoded frame; frames other than `hello` (or a version error) leave it as is.
    pub fn after(&self, decoded: &Result<Message, DecodeError>) -> Connection {
        match decoded {
            Ok(Message::Hello(hello)) => Connection::Open(hello.clone()),
            Err(error @ DecodeError::Version { .. }) => Connection::Incompatible(error.to_string()),
            Ok(_) | Err(DecodeError::Json(_)) => self.clone(),
        }
    }
}

/// How the page names where samples come from.
pub fn source_label(source: Source) -> &'static str {
    match source {
        Source::Serial => "live sensors",
        Source::Simulator => "SIMULATED sensors",
        Source::Replay => "REPLAYED recording",
    }
}

/// Delay before reconnect attempt `attempt` (1-based): exponential from 0.5 s, capped at 10 s.
pub fn backoff_ms(attempt: u32) -> u32 {
    const FIRST_MS: u32 = 500;
    const MAX_MS: u32 = 10_000;
    FIRST_MS
        .saturating_mul(1 << attempt.saturating_sub(1).min(16))
        .min(MAX_MS)
}

#[cfg(test)]
mod tests {
    use super::*;
    use cobotsense_core::protocol::PROTOCOL_VERSION;

    #[test]
    fn backoff_doubles_then_caps() {
        let delays: Vec<u32> = (1..=7).map(backoff_ms).collect();
        assert_eq!(delays, [500, 1000, 2000, 4000, 8000, 10_000, 10_000]);
        assert_eq!(backoff_ms(u32::MAX), 10_000);
    }

    #[test]
    fn hello_opens_and_wrong_version_is_incompatible() {
        let connecting = Connection::Connecting { attempt: 1 };
        let on = |text: &str| connecting.after(&Message::from_json(text));
        let hello = format!(
            r#"{{"type":"hello","version":{PROTOCOL_VERSION},"session_id":"ab","bridge_version":"0.1.0","source":"simulator","sensors":[]}}"#
        );
        assert_eq!(on(&hello).label(), "connected");
        let newer = hello.replace(&format!("\"version\":{PROTOCOL_VERSION}"), "\"version\":7");
        let state = on(&newer);
        assert_eq!(state.label(), "incompatible");
        assert!(state.describe().contains("version 7"), "{}", state.describe());
        assert_eq!(on("garbage"), connecting);
    }
}
