//! The bridge's named channels, one catalogue for the MCAP recording and the Foxglove WebSocket
//! server, so a recording and a live connection look the same in Foxglove: topic, schema name, JSON
//! Schema, and what each `/ws` message becomes on them.
//!
//! - `/hcsr04`, `/tof`, `/status`: the `/ws` JSON as it is (the raw times with everything derived).
//! - `/sonar/position`: the object's position in the pair's plane as a `foxglove.PoseInFrame` in frame
//!   `sonar_pair` (m, identity orientation), with D, ΔD and the flags beside it; only samples with a
//!   position.
//! - `/tof/transform`: the TOF pose as a `foxglove.FrameTransform`, parent `tof_emitter`, child
//!   `tof_receiver` (m, unit quaternion); only samples with a pose.
//!
//! Raw serial lines (`/serial/<port>`) are recorded but not streamed live (they are already in the
//! samples' raw fields).

mod messages;
mod schemas;

use std::borrow::Cow;
use std::sync::LazyLock;

use cobotsense_core::protocol::{Hcsr04Sample, Message, Status, TofSample};
use messages::{FrameTransform, Pose, PoseInFrame, Quaternion, SerialLine, Timestamp, Vector3};
use nalgebra::{Matrix3, Rotation3, UnitQuaternion};
use schemas::schema_of;

/// A derived channel.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Topic {
    Hcsr04,
    SonarPosition,
    Tof,
    TofTransform,
    Status,
}

impl Topic {
    pub const ALL: [Topic; 5] = [
        Topic::Hcsr04,
        Topic::SonarPosition,
        Topic::Tof,
        Topic::TofTransform,
        Topic::Status,
    ];

    pub fn name(self) -> &'static str {
        match self {
            Topic::Hcsr04 => "/hcsr04",
            Topic::SonarPosition => "/sonar/position",
            Topic::Tof => "/tof",
            Topic::TofTransform => "/tof/transform",
            Topic::Status => "/status",
        }
    }

    pub fn schema_name(self) -> &'static str {
        match self {
            Topic::Hcsr04 => "cobotsense.Hcsr04",
            Topic::SonarPosition => "foxglove.PoseInFrame",
            Topic::Tof => "cobotsense.Tof",
            Topic::TofTransform => "foxglove.FrameTransform",
            Topic::Status => "cobotsense.Status",
        }
    }

    /// Its JSON Schema (schema encoding `jsonschema`, message encoding `json`), generated from the
    /// type its messages are, once per run (every Foxglove client and recording gets the same text).
    pub fn schema(self) -> &'static str {
        static SCHEMAS: LazyLock<[String; Topic::ALL.len()]> =
            LazyLock::new(|| Topic::ALL.map(Topic::generate_schema));
        let index = Topic::ALL
            .iter()
            .position(|topic| *topic == self)
            .unwrap_or_default();
        &SCHEMAS[index]
    }

    fn generate_schema(self) -> String {
        let name = self.schema_name();
        match self {
            Topic::Hcsr04 => schema_of::<Hcsr04Sample>(name, Some("hcsr04")),
            Topic::SonarPosition => schema_of::<PoseInFrame>(name, None),
            Topic::Tof => schema_of::<TofSample>(name, Some("tof")),
            Topic::TofTransform => schema_of::<FrameTransform>(name, None),
            Topic::Status => schema_of::<Status>(name, Some("status")),
        }
    }

    /// A small stable id (Foxglove channel ids, MCAP channel order).
    pub fn id(self) -> u32 {
        match self {
            Topic::Hcsr04 => 1,
            Topic::SonarPosition => 2,
            Topic::Tof => 3,
            Topic::TofTransform => 4,
            Topic::Status => 5,
        }
    }

    pub fn from_id(id: u64) -> Option<Topic> {
        Topic::ALL.into_iter().find(|t| u64::from(t.id()) == id)
    }
}

/// One message on one channel; a sample's own channel borrows its `/ws` JSON.
#[derive(Debug, Clone, PartialEq)]
pub struct ChannelMessage<'a> {
    pub topic: Topic,
    /// The sample's host time, ns since the Unix epoch.
    pub t_ns: u64,
    pub payload: Cow<'a, str>,
}

/// What a `/ws` message (and its JSON) becomes on the channels: its own channel, plus the derived
/// position or transform when the sample has one. Hello and control messages are on none.
pub fn channel_messages<'a>(message: &Message, json: &'a str) -> Vec<ChannelMessage<'a>> {
    let own = |topic, t_ns| ChannelMessage {
        topic,
        t_ns,
        payload: Cow::Borrowed(json),
    };
    match message {
        Message::Hcsr04(sample) => {
            let mut out = vec![own(Topic::Hcsr04, sample.t_ns)];
            out.extend(sonar_position(sample));
            out
        }
        Message::Tof(sample) => {
            let mut out = vec![own(Topic::Tof, sample.t_ns)];
            out.extend(tof_transform(sample));
            out
        }
        Message::Status(status) => vec![own(Topic::Status, status.t_ns)],
        Message::Hello(_) | Message::Control(_) | Message::Cells(_) | Message::Watch(_) => Vec::new(),
    }
}

/// The schema of the recorded raw lines (`/serial/<port>`).
pub fn serial_line_schema() -> String {
    schema_of::<SerialLine>("cobotsense.SerialLine", None)
}

/// A recorded raw line's JSON (`/serial/<port>`).
pub fn serial_line_json(line: &[u8], t_ns: u64) -> String {
    let line = String::from_utf8_lossy(line);
    let message = SerialLine { line: &line, t_ns };
    serde_json::to_string(&message).unwrap_or_default()
}

fn sonar_position(sample: &Hcsr04Sample) -> Option<ChannelMessage<'static>> {
    let (x, y) = (sample.x_m?, sample.y_m?);
    let message = PoseInFrame {
        distance_m: sample.distance_m,
        distance_err_m: sample.distance_err_m,
        frame_id: "sonar_pair".into(),
        in_beam: sample.in_beam,
        pose: Pose {
            orientation: Quaternion {
                w: 1.0,
                x: 0.0,
                y: 0.0,
                z: 0.0,
            },
            position: Vector3 { x, y, z: 0.0 },
        },
        timestamp: Timestamp::from_ns(sample.t_ns),
        valid: sample.valid,
    };
    Some(ChannelMessage {
        topic: Topic::SonarPosition,
        t_ns: sample.t_ns,
        payload: Cow::Owned(serde_json::to_string(&message).ok()?),
    })
}

/// The pose `emitter_from_receiver` (row-major, mm) as translation (m) and unit quaternion.
pub fn transform_parts(emitter_from_receiver: &[f64; 16]) -> ([f64; 3], [f64; 4]) {
    let m = emitter_from_receiver;
    let rotation = Rotation3::from_matrix(&Matrix3::new(
        m[0], m[1], m[2], m[4], m[5], m[6], m[8], m[9], m[10],
    ));
    let q = UnitQuaternion::from_rotation_matrix(&rotation);
    ([m[3] / 1e3, m[7] / 1e3, m[11] / 1e3], [q.i, q.j, q.k, q.w])
}

fn tof_transform(sample: &TofSample) -> Option<ChannelMessage<'static>> {
    let pose = sample.emitter_from_receiver.as_ref().filter(|_| sample.valid)?;
    let ([x, y, z], [qx, qy, qz, qw]) = transform_parts(pose);
    let message = FrameTransform {
        child_frame_id: "tof_receiver".into(),
        parent_frame_id: "tof_emitter".into(),
        rotation: Quaternion {
            w: qw,
            x: qx,
            y: qy,
            z: qz,
        },
        timestamp: Timestamp::from_ns(sample.t_ns),
        translation: Vector3 { x, y, z },
    };
    Some(ChannelMessage {
        topic: Topic::TofTransform,
        t_ns: sample.t_ns,
        payload: Cow::Owned(serde_json::to_string(&message).ok()?),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_pose_becomes_a_translation_in_metres_and_a_unit_quaternion() {
        // 90° about z, then 400 mm forward.
        let pose = [
            0.0, -1.0, 0.0, 10.0, //
            1.0, 0.0, 0.0, -20.0, //
            0.0, 0.0, 1.0, 400.0, //
            0.0, 0.0, 0.0, 1.0,
        ];
        let (t, q) = transform_parts(&pose);
        assert_eq!(t, [0.01, -0.02, 0.4]);
        let half = std::f64::consts::FRAC_1_SQRT_2;
        for (got, want) in q.iter().zip([0.0, 0.0, half, half]) {
            assert!((got - want).abs() < 1e-12, "{q:?}");
        }
    }

    #[test]
    fn topic_ids_round_trip_and_every_schema_parses() {
        for topic in Topic::ALL {
            assert_eq!(Topic::from_id(u64::from(topic.id())), Some(topic));
            let schema: serde_json::Value = serde_json::from_str(topic.schema()).unwrap();
            assert_eq!(schema["title"], topic.schema_name(), "{}", topic.name());
        }
        assert_eq!(Topic::from_id(0), None);
    }
}
