//! The ROS 2 messages of the profile, typed as their `.msg` files declare them (`schemas.rs`), each
//! written field by field in declaration order with the CDR writer (`cdr.rs`).

use super::cdr::{CdrWriter, TooLong};
use super::schemas::{self, MsgDef};

/// Why a message cannot be encoded.
#[derive(Debug, thiserror::Error, PartialEq, Eq)]
pub enum EncodeError {
    #[error(transparent)]
    TooLong(#[from] TooLong),
    /// `builtin_interfaces/Time` holds seconds in an `int32`.
    #[error("the time {0} ns is past what ROS 2's int32 seconds hold (2038-01-19)")]
    TimeOutOfRange(u64),
}

/// A top-level message: its type and its CDR encoding.
pub trait Ros2Message {
    const DEF: &'static MsgDef;

    fn write(&self, w: &mut CdrWriter) -> Result<(), TooLong>;

    /// The whole message, encapsulation header included.
    fn encode(&self) -> Result<Vec<u8>, TooLong> {
        let mut w = CdrWriter::new();
        self.write(&mut w)?;
        Ok(w.into_bytes())
    }
}

/// `builtin_interfaces/msg/Time`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Time {
    pub sec: i32,
    pub nanosec: u32,
}

impl Time {
    /// ns since the Unix epoch as ROS 2 time.
    pub fn from_ns(t_ns: u64) -> Result<Self, EncodeError> {
        let sec = i32::try_from(t_ns / 1_000_000_000).map_err(|_| EncodeError::TimeOutOfRange(t_ns))?;
        // The remainder is below 10^9, so it fits.
        let nanosec = (t_ns % 1_000_000_000) as u32;
        Ok(Self { sec, nanosec })
    }

    fn write(&self, w: &mut CdrWriter) {
        w.i32(self.sec);
        w.u32(self.nanosec);
    }
}

/// `std_msgs/msg/Header`.
#[derive(Debug, Clone, PartialEq)]
pub struct Header {
    pub stamp: Time,
    pub frame_id: String,
}

impl Header {
    fn write(&self, w: &mut CdrWriter) -> Result<(), TooLong> {
        self.stamp.write(w);
        w.string(&self.frame_id)
    }
}

/// `sensor_msgs/msg/Range` (ROS 2 Jazzy's, with `variance`).
#[derive(Debug, Clone, PartialEq)]
pub struct Range {
    pub header: Header,
    pub radiation_type: u8,
    pub field_of_view: f32,
    pub min_range: f32,
    pub max_range: f32,
    pub range: f32,
    pub variance: f32,
}

impl Range {
    pub const ULTRASOUND: u8 = 0;
}

impl Ros2Message for Range {
    const DEF: &'static MsgDef = &schemas::RANGE;

    fn write(&self, w: &mut CdrWriter) -> Result<(), TooLong> {
        self.header.write(w)?;
        w.u8(self.radiation_type);
        w.f32(self.field_of_view);
        w.f32(self.min_range);
        w.f32(self.max_range);
        w.f32(self.range);
        w.f32(self.variance);
        Ok(())
    }
}

/// `geometry_msgs/msg/Point` and `Vector3` (the same three `float64`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Xyz {
    pub x: f64,
    pub y: f64,
    pub z: f64,
}

impl Xyz {
    fn write(&self, w: &mut CdrWriter) {
        w.f64(self.x);
        w.f64(self.y);
        w.f64(self.z);
    }
}

/// `geometry_msgs/msg/PointStamped`.
#[derive(Debug, Clone, PartialEq)]
pub struct PointStamped {
    pub header: Header,
    pub point: Xyz,
}

impl Ros2Message for PointStamped {
    const DEF: &'static MsgDef = &schemas::POINT_STAMPED;

    fn write(&self, w: &mut CdrWriter) -> Result<(), TooLong> {
        self.header.write(w)?;
        self.point.write(w);
        Ok(())
    }
}

/// `geometry_msgs/msg/Quaternion`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Quaternion {
    pub x: f64,
    pub y: f64,
    pub z: f64,
    pub w: f64,
}

/// `geometry_msgs/msg/TransformStamped`: `child_frame_id` in `header.frame_id`.
#[derive(Debug, Clone, PartialEq)]
pub struct TransformStamped {
    pub header: Header,
    pub child_frame_id: String,
    pub translation: Xyz,
    pub rotation: Quaternion,
}

impl TransformStamped {
    fn write(&self, w: &mut CdrWriter) -> Result<(), TooLong> {
        self.header.write(w)?;
        w.string(&self.child_frame_id)?;
        // geometry_msgs/Transform: translation, rotation.
        self.translation.write(w);
        let q = self.rotation;
        for value in [q.x, q.y, q.z, q.w] {
            w.f64(value);
        }
        Ok(())
    }
}

/// `tf2_msgs/msg/TFMessage`.
#[derive(Debug, Clone, PartialEq)]
pub struct TfMessage {
    pub transforms: Vec<TransformStamped>,
}

impl Ros2Message for TfMessage {
    const DEF: &'static MsgDef = &schemas::TF_MESSAGE;

    fn write(&self, w: &mut CdrWriter) -> Result<(), TooLong> {
        w.sequence_length(self.transforms.len())?;
        self.transforms
            .iter()
            .try_for_each(|transform| transform.write(w))
    }
}

/// `diagnostic_msgs/msg/KeyValue`.
#[derive(Debug, Clone, PartialEq)]
pub struct KeyValue {
    pub key: String,
    pub value: String,
}

/// `diagnostic_msgs/msg/DiagnosticStatus`.
#[derive(Debug, Clone, PartialEq)]
pub struct DiagnosticStatus {
    pub level: u8,
    pub name: String,
    pub message: String,
    pub hardware_id: String,
    pub values: Vec<KeyValue>,
}

impl DiagnosticStatus {
    pub const OK: u8 = 0;
    pub const WARN: u8 = 1;
    pub const ERROR: u8 = 2;

    fn write(&self, w: &mut CdrWriter) -> Result<(), TooLong> {
        w.u8(self.level);
        w.string(&self.name)?;
        w.string(&self.message)?;
        w.string(&self.hardware_id)?;
        w.sequence_length(self.values.len())?;
        for pair in &self.values {
            w.string(&pair.key)?;
            w.string(&pair.value)?;
        }
        Ok(())
    }
}

/// `diagnostic_msgs/msg/DiagnosticArray`.
#[derive(Debug, Clone, PartialEq)]
pub struct DiagnosticArray {
    pub header: Header,
    pub status: Vec<DiagnosticStatus>,
}

impl Ros2Message for DiagnosticArray {
    const DEF: &'static MsgDef = &schemas::DIAGNOSTIC_ARRAY;

    fn write(&self, w: &mut CdrWriter) -> Result<(), TooLong> {
        self.header.write(w)?;
        w.sequence_length(self.status.len())?;
        self.status.iter().try_for_each(|status| status.write(w))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn time_splits_ns_and_refuses_what_int32_seconds_cannot_hold() {
        assert_eq!(
            Time::from_ns(1_700_000_000_123_456_789),
            Ok(Time {
                sec: 1_700_000_000,
                nanosec: 123_456_789
            })
        );
        let past_2038 = (1u64 << 31) * 1_000_000_000;
        assert_eq!(
            Time::from_ns(past_2038),
            Err(EncodeError::TimeOutOfRange(past_2038))
        );
    }
}
