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
        Source::Hub => "ZENOH HUB (many cells)",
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

/// A bridge address as a user types it (`ws://host:port/ws`, `http://host:port`, `host:port`) as the
/// WebSocket URL to open; `secure` picks wss for bare addresses (a page served over https).
pub fn bridge_url_from_input(input: &str, secure: bool) -> Result<String, String> {
    let input = input.trim();
    if input.is_empty() {
        return Err("enter the bridge's address, e.g. ws://192.168.1.20:8080/ws".into());
    }
    if input.chars().any(char::is_whitespace) {
        return Err(format!("{input:?} is not an address (it has spaces)"));
    }
    let (scheme, rest) = match input.split_once("://") {
        Some(("ws" | "http", rest)) => ("ws", rest),
        Some(("wss" | "https", rest)) => ("wss", rest),
        Some((other, _)) => {
            return Err(format!(
                "{other}:// is not a bridge address (use ws:// or wss://)"
            ));
        }
        None => (if secure { "wss" } else { "ws" }, input),
    };
    let (host, path) = match rest.split_once('/') {
        Some((host, path)) => (host, path),
        None => (rest, ""),
    };
    if host.is_empty() || host.starts_with(':') {
        return Err(format!("{input:?} names no host"));
    }
    let path = if path.is_empty() { "ws" } else { path };
    Ok(format!("{scheme}://{host}/{path}"))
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

    #[test]
    fn typed_bridge_addresses_become_websocket_urls() {
        let url = |input, secure| bridge_url_from_input(input, secure);
        assert_eq!(
            url("192.168.1.20:8080", false).unwrap(),
            "ws://192.168.1.20:8080/ws"
        );
        assert_eq!(url(" http://cell-3:8080 ", false).unwrap(), "ws://cell-3:8080/ws");
        assert_eq!(url("https://cell-3/", false).unwrap(), "wss://cell-3/ws");
        assert_eq!(url("ws://cell-3:8080/ws", true).unwrap(), "ws://cell-3:8080/ws");
        assert_eq!(url("cell-3:8080", true).unwrap(), "wss://cell-3:8080/ws");
        assert!(url("", false).unwrap_err().contains("enter"));
        assert!(url("ftp://x", false).unwrap_err().contains("ftp"));
        assert!(url("ws://:8080", false).unwrap_err().contains("no host"));
        assert!(url("a b", false).unwrap_err().contains("spaces"));
    }
}
