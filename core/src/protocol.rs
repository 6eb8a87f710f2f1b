//! The WebSocket wire protocol between the bridge and the browser app (`/ws`), defined once for both.
//!
//! Every message is one JSON text frame, an object tagged by `"type"`. The bridge sends [`Hello`] first
//! on every connection; a page checks [`Hello::version`] against [`PROTOCOL_VERSION`] before trusting
//! anything else.

use serde::{Deserialize, Serialize};

pub use crate::truth::{SonarTruth, TofTruth};

/// Version of the `/ws` protocol; bumped on any incompatible change to a message.
pub const PROTOCOL_VERSION: u32 = 1;

/// A sensor stream the bridge offers.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(rename_all = "snake_case")]
pub enum Stream {
    /// The HC-SR04 sonar pair.
    Hcsr04,
    /// The 3-emitter / 3-receiver ultrasonic time-of-flight board.
    Tof,
}

crate::named_enum! {
    /// Where the bridge's samples come from.
    #[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
    #[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
    pub enum Source("source") {
        /// Real boards on serial ports.
        Serial = "serial",
        /// The built-in physical simulator (no hardware attached).
        Simulator = "simulator",
        /// A recording played back.
        Replay = "replay",
        /// `cobotsense hub`: many cells' bridges over Zenoh; each sample names its cell.
        Hub = "hub",
    }
}

/// First message on every connection: who is talking and what it will send.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct Hello {
    /// [`PROTOCOL_VERSION`] of the sender.
    pub version: u32,
    /// Random per bridge run, so a page can tell a restarted bridge from a reconnect.
    pub session_id: String,
    /// Version of the bridge binary (`CARGO_PKG_VERSION`).
    pub bridge_version: String,
    pub source: Source,
    /// The streams this bridge will send samples for.
    pub sensors: Vec<Stream>,
    /// The HC-SR04 pair's geometry this bridge solves with (`--baseline-m`, `--hcsr04-mode`,
    /// `--target`, the axes' tilt and beams), so the page draws the pair as it is. Absent from a hub,
    /// whose cells may differ; a page then draws the default pair.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sonar: Option<crate::ultrasonic::sonar::SonarGeometry>,
}

/// One HC-SR04 pair sample with its derived values. Values that cannot be computed are `null`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct Hcsr04Sample {
    /// The board's counter; `null` for plain-cm lines, which carry none.
    pub seq: Option<u32>,
    /// Host receive time, ns since the Unix epoch.
    pub t_ns: u64,
    pub t1_us: Option<f64>,
    pub t2_us: Option<f64>,
    pub temp_c: Option<f64>,
    /// No temperature on the line: 20 °C was used.
    pub temp_assumed: bool,
    pub d1_m: Option<f64>,
    pub d2_m: Option<f64>,
    pub x_m: Option<f64>,
    pub y_m: Option<f64>,
    #[serde(rename = "D_m")]
    pub distance_m: Option<f64>,
    #[serde(rename = "dD_m")]
    pub distance_err_m: Option<f64>,
    pub valid: bool,
    pub in_beam: bool,
    /// Why the sample is not valid, for people.
    pub problem: Option<String>,
    /// The same problem's stable code, for tools (`no_echo`, `out_of_range`, ...: docs/protocol.md).
    pub problem_code: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub truth: Option<SonarTruth>,
    /// The cell this came from, added by `cobotsense hub` (absent from a bridge's own `/ws`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cell: Option<String>,
}

/// One TOF board sample with its pose. Values that cannot be computed are `null`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct TofSample {
    pub seq: u32,
    pub t_ns: u64,
    /// The nine raw times of flight as received, µs, line order t11..t33.
    pub tof_us: [f64; 9],
    pub temp_c: Option<f64>,
    pub temp_assumed: bool,
    /// 4x4 row-major, mm.
    pub emitter_from_receiver: Option<[f64; 16]>,
    pub xyz_mm: Option<[f64; 3]>,
    /// R = Rz(yaw)·Ry(pitch)·Rx(roll), degrees.
    pub rpy_deg: Option<[f64; 3]>,
    pub rms_mm: Option<f64>,
    /// One-sigma position uncertainty from the fit's covariance.
    pub sigma_xyz_mm: Option<[f64; 3]>,
    /// Carrier periods the jump correction took off each channel.
    pub corrected_periods: [i32; 9],
    pub valid: bool,
    /// Why the sample is not valid, for people.
    pub problem: Option<String>,
    /// The same problem's stable code, for tools (`inconsistent`, `ambiguous_jump`, ...: docs/protocol.md).
    pub problem_code: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub truth: Option<TofTruth>,
    /// The cell this came from, added by `cobotsense hub` (absent from a bridge's own `/ws`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cell: Option<String>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(rename_all = "snake_case")]
pub enum Level {
    Info,
    Warning,
    Error,
}

/// Port connected/disconnected, parse errors, drops: anything a user should know about the link.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct Status {
    pub t_ns: u64,
    pub source: Source,
    pub level: Level,
    pub message: String,
    pub stream: Option<Stream>,
    /// Serial port name, when the status is about one.
    pub port: Option<String>,
    /// Lines parsed into samples / rejected, since the bridge started.
    pub lines_ok: u64,
    pub lines_bad: u64,
    /// Messages this connection lost because it read too slowly.
    pub dropped: u64,
    /// A stable code for what the status reports, for tools (a bad line's `line_too_long`,
    /// `field_count`, ...: docs/protocol.md); absent where the message is the whole story.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub code: Option<String>,
    /// The cell this came from, added by `cobotsense hub` (absent from a bridge's own `/ws`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cell: Option<String>,
}

/// Page -> hub: send this connection only `cell`'s samples (and messages about no cell). A plain bridge,
/// whose messages name no cell, accepts it and sends as before.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct Watch {
    pub cell: String,
}

/// `cobotsense hub` -> page: the cells it knows, sent when a page connects and whenever one comes or goes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct Cells {
    pub cells: Vec<Cell>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct Cell {
    pub name: String,
    /// Its bridge's Zenoh liveliness token is present.
    pub online: bool,
    /// Where its samples come from, once a status from it was seen.
    pub source: Option<Source>,
    /// Host time of its last sample, ns since the Unix epoch.
    pub last_t_ns: Option<u64>,
}

/// Page -> bridge: change the simulator's scenario (answered with a `status` error outside `--simulate`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct Control {
    pub scenario: crate::sim::Scenario,
}

/// Every message on `/ws`, tagged by `"type"`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(tag = "type", rename_all = "snake_case")]
pub enum Message {
    Hello(Hello),
    Hcsr04(Hcsr04Sample),
    /// Boxed: a TOF sample is several times the size of the other messages.
    Tof(Box<TofSample>),
    Status(Status),
    Control(Control),
    Cells(Cells),
    Watch(Watch),
}

/// Why a text frame is not a message of this protocol.
#[derive(Debug, thiserror::Error)]
pub enum DecodeError {
    #[error("not a cobotsense protocol message: {0}")]
    Json(#[from] serde_json::Error),
    #[error(
        "bridge speaks protocol version {found}, this app speaks {expected}: reload the page or update the bridge"
    )]
    Version { found: u32, expected: u32 },
}

impl Message {
    /// The JSON text frame for this message.
    pub fn to_json(&self) -> String {
        // Serialising these plain structs cannot fail: no maps with non-string keys, no foreign types.
        serde_json::to_string(self).unwrap_or_default()
    }

    /// The same message named as from `cell` (what the hub forwards); hello, control and cell lists
    /// are about no cell and come back as they are.
    pub fn with_cell(mut self, cell: &str) -> Message {
        let slot = match &mut self {
            Message::Hcsr04(sample) => &mut sample.cell,
            Message::Tof(sample) => &mut sample.cell,
            Message::Status(status) => &mut status.cell,
            Message::Hello(_) | Message::Control(_) | Message::Cells(_) | Message::Watch(_) => return self,
        };
        *slot = Some(cell.to_owned());
        self
    }

    /// The cell a hub forwarded this from.
    pub fn cell(&self) -> Option<&str> {
        match self {
            Message::Hcsr04(sample) => sample.cell.as_deref(),
            Message::Tof(sample) => sample.cell.as_deref(),
            Message::Status(status) => status.cell.as_deref(),
            Message::Hello(_) | Message::Control(_) | Message::Cells(_) | Message::Watch(_) => None,
        }
    }

    /// Parses one text frame; a `hello` from another protocol version is an error, not a message.
    pub fn from_json(text: &str) -> Result<Self, DecodeError> {
        let message: Message = serde_json::from_str(text)?;
        match &message {
            Message::Hello(hello) if hello.version != PROTOCOL_VERSION => Err(DecodeError::Version {
                found: hello.version,
                expected: PROTOCOL_VERSION,
            }),
            _ => Ok(message),
        }
    }
}

#[cfg(all(test, not(target_arch = "wasm32")))]
mod tests {
    use super::*;

    #[test]
    fn source_names_are_the_wire_words() {
        for source in [Source::Serial, Source::Simulator, Source::Replay, Source::Hub] {
            assert_eq!(
                serde_json::to_string(&source).unwrap(),
                format!("\"{}\"", source.name())
            );
        }
    }

    fn hello() -> Message {
        Message::Hello(Hello {
            version: PROTOCOL_VERSION,
            session_id: "3f2a9c1e".into(),
            bridge_version: "0.1.0".into(),
            source: Source::Simulator,
            sensors: vec![Stream::Hcsr04, Stream::Tof],
            sonar: Some(Default::default()),
        })
    }

    #[test]
    fn a_hubs_cell_list_and_cell_field_are_pinned() {
        let cells = Message::Cells(Cells {
            cells: vec![
                Cell {
                    name: "a".into(),
                    online: true,
                    source: Some(Source::Simulator),
                    last_t_ns: Some(5),
                },
                Cell {
                    name: "b".into(),
                    online: false,
                    source: None,
                    last_t_ns: None,
                },
            ],
        });
        assert_eq!(
            cells.to_json(),
            r#"{"type":"cells","cells":[{"name":"a","online":true,"source":"simulator","last_t_ns":5},{"name":"b","online":false,"source":null,"last_t_ns":null}]}"#
        );
        assert_eq!(Message::from_json(&cells.to_json()).unwrap(), cells);
        // A bridge's status has no cell; the hub's copy names it and reads back.
        let status = r#"{"type":"status","cell":"b","t_ns":1,"source":"serial","level":"info","message":"m","stream":null,"port":null,"lines_ok":0,"lines_bad":0,"dropped":0}"#;
        let message = Message::from_json(status).unwrap();
        assert_eq!(message.cell(), Some("b"));
        assert!(message.to_json().ends_with(r#""dropped":0,"cell":"b"}"#));
        let watch = Message::Watch(Watch { cell: "a".into() });
        assert_eq!(watch.to_json(), r#"{"type":"watch","cell":"a"}"#);
    }

    #[test]
    fn hello_wire_format_is_pinned() {
        insta::assert_snapshot!(hello().to_json());
    }

    #[test]
    fn hello_round_trips() {
        let message = hello();
        assert_eq!(Message::from_json(&message.to_json()).unwrap(), message);
    }

    #[test]
    fn other_protocol_version_is_a_clear_error() {
        let text = hello().to_json().replace("\"version\":1", "\"version\":99");
        let error = Message::from_json(&text).unwrap_err();
        assert!(
            matches!(
                error,
                DecodeError::Version {
                    found: 99,
                    expected: 1
                }
            ),
            "{error}"
        );
    }

    #[test]
    fn unknown_type_is_an_error_not_a_panic() {
        assert!(Message::from_json(r#"{"type":"bogus"}"#).is_err());
        assert!(Message::from_json("not json").is_err());
    }
}
