//! What the bridge's messages become in the ROS 2 profile: the topics, their types, and the mapping
//! of each sample and status (docs/recordings.md, "ROS 2 profile").
//!
//! - An HC-SR04 sample: one `sensor_msgs/msg/Range` on `/cobotsense/hcsr04/d1` and one on `.../d2`
//!   (frames `hcsr04_1`, `hcsr04_2`; ULTRASOUND, the full beam cone, the rated range; REP 117 for
//!   readings that are no distance: [`reported_range`]), and a `geometry_msgs/msg/PointStamped` on
//!   `/cobotsense/sonar/point` (frame `sonar_pair`) when the sample has a position.
//! - A TOF sample with a pose and `valid`: one `tf2_msgs/msg/TFMessage` on `/tf` holding
//!   `tof_emitter` -> `tof_receiver` (m, unit quaternion). A sample that is not valid has no pose to
//!   give and gets no message (tf would take it for a real transform).
//! - A status: a `diagnostic_msgs/msg/DiagnosticArray` on `/diagnostics` with one status.
//!
//! Every header stamp is the sample's `t_ns`.

use cobotsense_core::protocol::{Hcsr04Sample, Level, Message, Status, Stream, TofSample};
use cobotsense_core::ultrasonic::sonar::SonarGeometry;

use super::messages::{
    DiagnosticArray, DiagnosticStatus, EncodeError, Header, KeyValue, PointStamped, Quaternion, Range,
    Ros2Message, TfMessage, Time, TransformStamped, Xyz,
};
use super::schemas::MsgDef;
use crate::channels::transform_parts;

/// A topic of the ROS 2 profile.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Ros2Topic {
    RangeD1,
    RangeD2,
    SonarPoint,
    Tf,
    Diagnostics,
}

impl Ros2Topic {
    pub const ALL: [Ros2Topic; 5] = [
        Ros2Topic::RangeD1,
        Ros2Topic::RangeD2,
        Ros2Topic::SonarPoint,
        Ros2Topic::Tf,
        Ros2Topic::Diagnostics,
    ];

    pub fn name(self) -> &'static str {
        match self {
            Ros2Topic::RangeD1 => "/cobotsense/hcsr04/d1",
            Ros2Topic::RangeD2 => "/cobotsense/hcsr04/d2",
            Ros2Topic::SonarPoint => "/cobotsense/sonar/point",
            Ros2Topic::Tf => "/tf",
            Ros2Topic::Diagnostics => "/diagnostics",
        }
    }

    /// Its message type (the schema name is its `name`, the schema data its complete definition).
    pub fn message_type(self) -> &'static MsgDef {
        match self {
            Ros2Topic::RangeD1 | Ros2Topic::RangeD2 => Range::DEF,
            Ros2Topic::SonarPoint => PointStamped::DEF,
            Ros2Topic::Tf => TfMessage::DEF,
            Ros2Topic::Diagnostics => DiagnosticArray::DEF,
        }
    }
}

/// One encoded message on one topic.
#[derive(Debug, Clone, PartialEq)]
pub struct Ros2Out {
    pub topic: Ros2Topic,
    /// Its header stamp and log time, ns since the Unix epoch.
    pub t_ns: u64,
    /// CDR, encapsulation header included.
    pub data: Vec<u8>,
}

/// The fixed fields of every `Range`: the sensor's cone and rated range (from the sonar geometry,
/// default the HC-SR04's: 2 × 15° = 0.5236 rad, 0.02 to 4 m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RangeSpec {
    pub field_of_view_rad: f64,
    pub min_range_m: f64,
    pub max_range_m: f64,
}

impl RangeSpec {
    pub fn of(geometry: &SonarGeometry) -> Self {
        Self {
            field_of_view_rad: 2.0 * geometry.beam_half_angle_deg.to_radians(),
            min_range_m: geometry.min_range_m,
            max_range_m: geometry.max_range_m,
        }
    }
}

/// A sensor's distance as `Range.range`, REP 117: the distance when it is within the rated range;
/// +Inf for no echo (`null`, a dropout or nothing in range) and for one beyond `max_range`; -Inf for
/// one below `min_range` (too close to quantify); NaN for a value that is not a number.
pub fn reported_range(distance_m: Option<f64>, spec: &RangeSpec) -> f32 {
    match distance_m {
        None => f32::INFINITY,
        Some(d) if d.is_nan() => f32::NAN,
        Some(d) if d < spec.min_range_m => f32::NEG_INFINITY,
        Some(d) if d > spec.max_range_m => f32::INFINITY,
        Some(d) => d as f32,
    }
}

fn header(t_ns: u64, frame_id: &str) -> Result<Header, EncodeError> {
    Ok(Header {
        stamp: Time::from_ns(t_ns)?,
        frame_id: frame_id.to_owned(),
    })
}

fn out(topic: Ros2Topic, t_ns: u64, message: &impl Ros2Message) -> Result<Ros2Out, EncodeError> {
    Ok(Ros2Out {
        topic,
        t_ns,
        data: message.encode()?,
    })
}

/// What a `/ws` message becomes in the ROS 2 profile (hello, control and the hub's messages: nothing).
pub fn ros2_messages(message: &Message, spec: &RangeSpec) -> Result<Vec<Ros2Out>, EncodeError> {
    match message {
        Message::Hcsr04(sample) => hcsr04(sample, spec),
        Message::Tof(sample) => Ok(tof(sample)?.into_iter().collect()),
        Message::Status(status) => Ok(vec![diagnostics(status)?]),
        Message::Hello(_) | Message::Control(_) | Message::Cells(_) | Message::Watch(_) => Ok(Vec::new()),
    }
}

fn hcsr04(sample: &Hcsr04Sample, spec: &RangeSpec) -> Result<Vec<Ros2Out>, EncodeError> {
    let t_ns = sample.t_ns;
    let range = |frame_id: &str, distance_m: Option<f64>| -> Result<Range, EncodeError> {
        Ok(Range {
            header: header(t_ns, frame_id)?,
            radiation_type: Range::ULTRASOUND,
            field_of_view: spec.field_of_view_rad as f32,
            min_range: spec.min_range_m as f32,
            max_range: spec.max_range_m as f32,
            range: reported_range(distance_m, spec),
            variance: 0.0,
        })
    };
    let mut messages = vec![
        out(Ros2Topic::RangeD1, t_ns, &range("hcsr04_1", sample.d1_m)?)?,
        out(Ros2Topic::RangeD2, t_ns, &range("hcsr04_2", sample.d2_m)?)?,
    ];
    if let (Some(x), Some(y)) = (sample.x_m, sample.y_m) {
        let point = PointStamped {
            header: header(t_ns, "sonar_pair")?,
            point: Xyz { x, y, z: 0.0 },
        };
        messages.push(out(Ros2Topic::SonarPoint, t_ns, &point)?);
    }
    Ok(messages)
}

fn tof(sample: &TofSample) -> Result<Option<Ros2Out>, EncodeError> {
    let Some(pose) = sample.emitter_from_receiver.as_ref().filter(|_| sample.valid) else {
        return Ok(None);
    };
    let ([x, y, z], [qx, qy, qz, qw]) = transform_parts(pose);
    let message = TfMessage {
        transforms: vec![TransformStamped {
            header: header(sample.t_ns, "tof_emitter")?,
            child_frame_id: "tof_receiver".to_owned(),
            translation: Xyz { x, y, z },
            rotation: Quaternion {
                x: qx,
                y: qy,
                z: qz,
                w: qw,
            },
        }],
    };
    out(Ros2Topic::Tf, sample.t_ns, &message).map(Some)
}

fn diagnostics(status: &Status) -> Result<Ros2Out, EncodeError> {
    let level = match status.level {
        Level::Info => DiagnosticStatus::OK,
        Level::Warning => DiagnosticStatus::WARN,
        Level::Error => DiagnosticStatus::ERROR,
    };
    let stream = status.stream.map(|stream| match stream {
        Stream::Hcsr04 => "hcsr04",
        Stream::Tof => "tof",
    });
    let pair = |key: &str, value: String| KeyValue {
        key: key.to_owned(),
        value,
    };
    let mut values = vec![pair("source", status.source.name().to_owned())];
    values.extend(stream.map(|stream| pair("stream", stream.to_owned())));
    values.extend(status.port.clone().map(|port| pair("port", port)));
    values.push(pair("lines_ok", status.lines_ok.to_string()));
    values.push(pair("lines_bad", status.lines_bad.to_string()));
    values.push(pair("dropped", status.dropped.to_string()));
    values.extend(status.code.clone().map(|code| pair("code", code)));
    let message = DiagnosticArray {
        header: header(status.t_ns, "")?,
        status: vec![DiagnosticStatus {
            level,
            name: format!("cobotsense/{}", stream.unwrap_or("bridge")),
            message: status.message.clone(),
            hardware_id: status.port.clone().unwrap_or_default(),
            values,
        }],
    };
    out(Ros2Topic::Diagnostics, status.t_ns, &message)
}

#[cfg(test)]
mod tests {
    use nalgebra::{Rotation3, UnitQuaternion, Vector3};

    use super::*;

    const HC: &str = r#"{"type":"hcsr04","seq":42,"t_ns":1765000000123456789,"t1_us":2972.0,"t2_us":2972.0,"temp_c":21.5,"temp_assumed":false,"d1_m":0.51132,"d2_m":0.51132,"x_m":0.0,"y_m":0.501446,"D_m":0.501446,"dD_m":0.002342,"valid":true,"in_beam":true,"problem":null,"problem_code":null}"#;
    const HC_NO_ECHO: &str = r#"{"type":"hcsr04","seq":43,"t_ns":1765000000000000000,"t1_us":0.0,"t2_us":2972.0,"temp_c":null,"temp_assumed":true,"d1_m":null,"d2_m":0.5100169293062959,"x_m":null,"y_m":null,"D_m":null,"dD_m":null,"valid":false,"in_beam":false,"problem":"sensor 1 heard no echo","problem_code":"no_echo"}"#;
    const TOF: &str = r#"{"type":"tof","corrected_periods":[0,0,0,0,0,0,0,0,0],"emitter_from_receiver":[1.0,0.0,0.0,20.006104,0.0,-1.0,0.0,0.000151,0.0,0.0,-1.0,400.000424,0.0,0.0,0.0,1.0],"problem":null,"problem_code":null,"rms_mm":0.000184,"rpy_deg":[-180.0,0.0,0.0],"seq":7,"sigma_xyz_mm":[3.627869,3.62789,0.253378],"t_ns":1765000000000000001,"temp_assumed":false,"temp_c":20.0,"tof_us":[1178.03,1166.21,1173.18,1173.18,1169.7,1184.93,1166.21,1171.09,1169.7],"valid":true,"xyz_mm":[20.006104,0.000151,400.000424]}"#;
    const STATUS: &str = r#"{"type":"status","t_ns":1765000000000000002,"source":"serial","level":"warning","message":"bad line","stream":"hcsr04","port":"/dev/ttyUSB0","lines_ok":10,"lines_bad":1,"dropped":0,"code":"field_count"}"#;

    fn spec() -> RangeSpec {
        RangeSpec::of(&SonarGeometry::default())
    }

    fn encoded(json: &str) -> Vec<Ros2Out> {
        ros2_messages(&Message::from_json(json).unwrap(), &spec()).unwrap()
    }

    /// Hex, 16 bytes a line, for the golden files.
    fn hex(bytes: &[u8]) -> String {
        bytes
            .chunks(16)
            .map(|line| {
                line.iter()
                    .map(|b| format!("{b:02x}"))
                    .collect::<Vec<_>>()
                    .join(" ")
            })
            .collect::<Vec<_>>()
            .join("\n")
    }

    #[test]
    fn the_cdr_bytes_of_one_message_of_each_type_are_pinned() {
        let hc = encoded(HC);
        let topics: Vec<&str> = hc.iter().map(|out| out.topic.name()).collect();
        assert_eq!(
            topics,
            [
                "/cobotsense/hcsr04/d1",
                "/cobotsense/hcsr04/d2",
                "/cobotsense/sonar/point"
            ]
        );
        let (tof, status) = (encoded(TOF), encoded(STATUS));
        let [tf] = &tof[..] else { panic!("one /tf message") };
        let [diagnostics] = &status[..] else {
            panic!("one /diagnostics message")
        };
        for (name, out) in [
            ("range", &hc[0]),
            ("point_stamped", &hc[2]),
            ("tf_message", tf),
            ("diagnostic_array", diagnostics),
        ] {
            assert_eq!(out.data[..4], super::super::cdr::CDR_LE_HEADER, "{name}");
            insta::assert_snapshot!(name, hex(&out.data));
        }
        assert_eq!(tf.t_ns, 1_765_000_000_000_000_001);
        // Range: stamp, frame id, ULTRASOUND, then the five float32 at their offsets.
        let range = &hc[0].data[4..];
        assert_eq!(range[..8], [0x40, 0xc3, 0x33, 0x69, 0x15, 0xcd, 0x5b, 0x07][..]);
        let float_at = |offset: usize| f32::from_le_bytes(range[offset..offset + 4].try_into().unwrap());
        // 8 stamp + 4 length + "hcsr04_1\0" (9) = 21, uint8 at 21, floats from 24.
        assert_eq!(range[21], Range::ULTRASOUND);
        // The full cone, 2 × 15° = π/6 = 0.5236 rad.
        assert_eq!(float_at(24), std::f32::consts::FRAC_PI_6);
        assert_eq!([float_at(28), float_at(32)], [0.02, 4.0]);
        assert_eq!(float_at(36), 0.51132_f64 as f32);
        assert_eq!(float_at(40), 0.0);
        assert_eq!(range.len(), 44);
    }

    #[test]
    fn a_dropout_is_plus_inf_and_a_sample_without_position_has_no_point() {
        let out = encoded(HC_NO_ECHO);
        let topics: Vec<Ros2Topic> = out.iter().map(|out| out.topic).collect();
        assert_eq!(topics, [Ros2Topic::RangeD1, Ros2Topic::RangeD2]);
        let range_of = |out: &Ros2Out| f32::from_le_bytes(out.data[40..44].try_into().unwrap());
        assert_eq!(range_of(&out[0]), f32::INFINITY);
        assert_eq!(range_of(&out[1]), 0.5100169293062959_f64 as f32);
    }

    #[test]
    fn ranges_follow_rep_117() {
        let spec = spec();
        assert_eq!(reported_range(Some(1.25), &spec), 1.25);
        assert_eq!(reported_range(Some(0.02), &spec), 0.02);
        assert_eq!(reported_range(Some(4.0), &spec), 4.0);
        assert_eq!(reported_range(None, &spec), f32::INFINITY);
        assert_eq!(reported_range(Some(4.5), &spec), f32::INFINITY);
        assert_eq!(reported_range(Some(0.01), &spec), f32::NEG_INFINITY);
        assert!(reported_range(Some(f64::NAN), &spec).is_nan());
    }

    #[test]
    fn a_tof_sample_that_is_not_valid_gets_no_transform() {
        let invalid = TOF.replace(r#""valid":true"#, r#""valid":false"#);
        assert_eq!(encoded(&invalid), []);
        let no_pose = TOF.replace(
            r#""emitter_from_receiver":[1.0,0.0,0.0,20.006104,0.0,-1.0,0.0,0.000151,0.0,0.0,-1.0,400.000424,0.0,0.0,0.0,1.0]"#,
            r#""emitter_from_receiver":null"#,
        );
        assert_eq!(encoded(&no_pose), []);
    }

    #[test]
    fn the_transform_is_the_pose_in_metres_with_its_rotation_as_a_unit_quaternion() {
        // R = Rz(yaw)·Ry(pitch)·Rx(roll) as TofSample's rpy_deg, a general one.
        let (roll, pitch, yaw) = (0.3_f64, -0.7_f64, 2.1_f64);
        let rotation = Rotation3::from_euler_angles(roll, pitch, yaw);
        let r = rotation.matrix();
        let pose = [
            r[(0, 0)],
            r[(0, 1)],
            r[(0, 2)],
            120.0, //
            r[(1, 0)],
            r[(1, 1)],
            r[(1, 2)],
            -35.5, //
            r[(2, 0)],
            r[(2, 1)],
            r[(2, 2)],
            410.0, //
            0.0,
            0.0,
            0.0,
            1.0,
        ];
        let ([x, y, z], [qx, qy, qz, qw]) = transform_parts(&pose);
        assert_eq!([x, y, z], [0.12, -0.0355, 0.41]);
        let norm = (qx * qx + qy * qy + qz * qz + qw * qw).sqrt();
        assert!((norm - 1.0).abs() < 1e-12, "{norm}");
        let q = UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(qw, qx, qy, qz));
        for v in [
            Vector3::x(),
            Vector3::y(),
            Vector3::z(),
            Vector3::new(0.3, -1.0, 2.0),
        ] {
            assert!((q * v - rotation * v).norm() < 1e-12);
        }
        let (r2, p2, y2) = q.euler_angles();
        assert!((r2 - roll).abs() < 1e-12 && (p2 - pitch).abs() < 1e-12 && (y2 - yaw).abs() < 1e-12);
    }

    #[test]
    fn a_status_becomes_one_diagnostic_status() {
        let status = encoded(STATUS);
        let [out] = &status[..] else { panic!("one message") };
        let text = String::from_utf8_lossy(&out.data);
        for part in [
            "cobotsense/hcsr04",
            "bad line",
            "/dev/ttyUSB0",
            "lines_bad",
            "field_count",
        ] {
            assert!(text.contains(part), "{part} in {text:?}");
        }
        // Header (stamp 8, empty frame id 4 + 1), then the status count and level WARN.
        assert_eq!(out.data[4 + 13..4 + 16], [0, 0, 0]);
        assert_eq!(out.data[4 + 16..4 + 20], 1u32.to_le_bytes());
        assert_eq!(out.data[4 + 20], DiagnosticStatus::WARN);
    }

    #[test]
    fn every_topic_has_its_ros2_type() {
        let types: Vec<&str> = Ros2Topic::ALL.iter().map(|t| t.message_type().name).collect();
        assert_eq!(
            types,
            [
                "sensor_msgs/msg/Range",
                "sensor_msgs/msg/Range",
                "geometry_msgs/msg/PointStamped",
                "tf2_msgs/msg/TFMessage",
                "diagnostic_msgs/msg/DiagnosticArray"
            ]
        );
    }
}
