//! Zenoh, the distributed engine many cells share: key names, the session options on the command line,
//! and a bridge's publishing side. Keys (docs/zenoh.md): `cobotsense/<cell>/<stream>` with stream
//! `hcsr04` | `tof` | `status`, payload = the `/ws` JSON; a cell is online while its liveliness token
//! `cobotsense/<cell>/alive` is.
//!
//! Names and arguments are in every build; sessions and publishing need the `zenoh` feature
//! (`crate::build_features`).
#![cfg_attr(
    not(feature = "zenoh"),
    expect(
        dead_code,
        reason = "the key names serve the Zenoh sessions, which this build leaves out"
    )
)]

#[cfg(feature = "zenoh")]
mod publish;
#[cfg(feature = "zenoh")]
mod session;

#[cfg(feature = "zenoh")]
pub use publish::publish;
#[cfg(feature = "zenoh")]
pub use session::{open_with, session_config};

use std::fmt;
use std::str::FromStr;

use clap::{Args, ValueEnum};
use cobotsense_core::protocol::Message;

/// Every cobotsense key starts here.
pub const ROOT: &str = "cobotsense";

/// A cell's name: one Zenoh key chunk of letters, digits, `-`, `_` and `.` (no `/`, no wildcards).
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct CellName(String);

impl FromStr for CellName {
    type Err = String;

    fn from_str(text: &str) -> Result<Self, Self::Err> {
        let allowed = |c: char| c.is_ascii_alphanumeric() || matches!(c, '-' | '_' | '.');
        if text.is_empty() || text.len() > 64 || !text.chars().all(allowed) {
            return Err(format!(
                "{text:?} is not a cell name: use 1-64 letters, digits, '-', '_' or '.'"
            ));
        }
        Ok(CellName(text.to_owned()))
    }
}

impl fmt::Display for CellName {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl CellName {
    pub fn as_str(&self) -> &str {
        &self.0
    }

    /// `cobotsense/<cell>/alive`.
    pub fn alive_key(&self) -> String {
        format!("{ROOT}/{}/alive", self.0)
    }
}

/// The key a message is published on (`None`: not published).
pub fn key_for(cell: &CellName, message: &Message) -> Option<String> {
    let stream = match message {
        Message::Hcsr04(_) => "hcsr04",
        Message::Tof(_) => "tof",
        Message::Status(_) => "status",
        Message::Hello(_) | Message::Control(_) | Message::Cells(_) | Message::Watch(_) => return None,
    };
    Some(format!("{ROOT}/{cell}/{stream}"))
}

/// The cell of a sample's key `cobotsense/<cell>/<stream>` (or `cobotsense/<cell>/alive`).
pub fn cell_of_key(key: &str) -> Option<CellName> {
    let mut parts = key.split('/');
    match (parts.next(), parts.next(), parts.next(), parts.next()) {
        (Some(ROOT), Some(cell), Some(_), None) => cell.parse().ok(),
        _ => None,
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ZenohMode {
    /// Talk directly to other peers (and to routers).
    Peer,
    /// Go through a router only (`--zenoh-connect` to it).
    Client,
}

/// How to reach the other cells: Zenoh endpoints such as `tcp/192.168.1.10:7447`.
#[derive(Debug, Clone, Args)]
pub struct ZenohArgs {
    /// Zenoh endpoint to connect to (a router, or a peer such as the hub); repeatable.
    #[arg(id = "zenoh_connect", long = "zenoh-connect", value_name = "ENDPOINT")]
    pub connect: Vec<String>,
    /// Zenoh endpoint to listen on for peers (e.g. tcp/0.0.0.0:7447); repeatable.
    #[arg(id = "zenoh_listen", long = "zenoh-listen", value_name = "ENDPOINT")]
    pub listen: Vec<String>,
    /// Zenoh session mode.
    #[arg(id = "zenoh_mode", long = "zenoh-mode", value_enum, default_value = "peer")]
    pub mode: ZenohMode,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cell_names_are_single_safe_key_chunks() {
        for good in ["a", "cell-7", "line_2.station"] {
            assert_eq!(good.parse::<CellName>().unwrap().as_str(), good);
        }
        for bad in ["", "a/b", "*", "a**", "$x", "x y", &"c".repeat(65)] {
            assert!(bad.parse::<CellName>().is_err(), "{bad:?}");
        }
    }

    #[test]
    fn keys_name_the_cell_and_stream() {
        let cell: CellName = "b".parse().unwrap();
        assert_eq!(cell.alive_key(), "cobotsense/b/alive");
        assert_eq!(cell_of_key("cobotsense/b/tof"), Some(cell.clone()));
        assert_eq!(cell_of_key("cobotsense/b/alive"), Some(cell));
        assert_eq!(cell_of_key("other/b/tof"), None);
        assert_eq!(cell_of_key("cobotsense/b/tof/x"), None);
    }
}
