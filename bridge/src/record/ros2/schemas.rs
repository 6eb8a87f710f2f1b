//! The `ros2msg` schemas of the ROS 2 profile: each message type's `.msg` definition (as in ROS 2
//! Jazzy's `common_interfaces` and `rcl_interfaces`, comments shortened), and the complete definition
//! a schema record holds, written as rosbag2 writes it (its `docs/message_definition_encoding.md`): the
//! type's own definition first, then each type it uses, directly or not, once, in order of first use,
//! each after a line of 80 `=` and a line `MSG: pkg/msg/Name`.

/// One `.msg` file: its type name, its text, the types its fields use.
#[derive(Debug)]
pub struct MsgDef {
    /// `pkg/msg/Name`, the schema name and what `MSG:` lines say.
    pub name: &'static str,
    text: &'static str,
    uses: &'static [&'static MsgDef],
}

pub const TIME: MsgDef = MsgDef {
    name: "builtin_interfaces/msg/Time",
    text: "\
# This message communicates ROS Time defined here:
# https://design.ros2.org/articles/clock_and_time.html

# The seconds component, valid over all int32 values.
int32 sec

# The nanoseconds component, valid in the range [0, 1e9), to be added to the seconds component.
uint32 nanosec
",
    uses: &[],
};

pub const HEADER: MsgDef = MsgDef {
    name: "std_msgs/msg/Header",
    text: "\
# Standard metadata for higher-level stamped data types.
# This is generally used to communicate timestamped data
# in a particular coordinate frame.

# Two-integer timestamp that is expressed as seconds and nanoseconds.
builtin_interfaces/Time stamp

# Transform frame with which this data is associated.
string frame_id
",
    uses: &[&TIME],
};

pub const RANGE: MsgDef = MsgDef {
    name: "sensor_msgs/msg/Range",
    text: "\
# Single range reading from an active ranger that emits energy and reports
# one range reading that is valid along an arc at the distance measured.
# These sensors follow REP 117: -Inf for a detection too close to quantify,
# +Inf for no detection within range.

std_msgs/Header header  # timestamp in the header is the time the ranger
                        # returned the distance reading

# Radiation type enums
uint8 ULTRASOUND=0
uint8 INFRARED=1

uint8 radiation_type    # the type of radiation used by the sensor
                        # (sound, IR, etc) [enum]

float32 field_of_view   # the size of the arc that the distance reading is
                        # valid for [rad]
                        # 0 angle corresponds to the x-axis of the sensor.

float32 min_range       # minimum range value [m]
float32 max_range       # maximum range value [m]

float32 range           # range data [m]
                        # (Note: values < range_min or > range_max should be discarded)

float32 variance        # variance of the range sensor
                        # 0 is interpreted as variance unknown
",
    uses: &[&HEADER],
};

pub const POINT: MsgDef = MsgDef {
    name: "geometry_msgs/msg/Point",
    text: "\
# This contains the position of a point in free space
float64 x
float64 y
float64 z
",
    uses: &[],
};

pub const POINT_STAMPED: MsgDef = MsgDef {
    name: "geometry_msgs/msg/PointStamped",
    text: "\
# This represents a Point with reference coordinate frame and timestamp

std_msgs/Header header
Point point
",
    uses: &[&HEADER, &POINT],
};

pub const VECTOR3: MsgDef = MsgDef {
    name: "geometry_msgs/msg/Vector3",
    text: "\
# This represents a vector in free space.

float64 x
float64 y
float64 z
",
    uses: &[],
};

pub const QUATERNION: MsgDef = MsgDef {
    name: "geometry_msgs/msg/Quaternion",
    text: "\
# This represents an orientation in free space in quaternion form.

float64 x 0
float64 y 0
float64 z 0
float64 w 1
",
    uses: &[],
};

pub const TRANSFORM: MsgDef = MsgDef {
    name: "geometry_msgs/msg/Transform",
    text: "\
# This represents the transform between two coordinate frames in free space.

Vector3 translation
Quaternion rotation
",
    uses: &[&VECTOR3, &QUATERNION],
};

pub const TRANSFORM_STAMPED: MsgDef = MsgDef {
    name: "geometry_msgs/msg/TransformStamped",
    text: "\
# This expresses a transform from coordinate frame header.frame_id
# to the coordinate frame child_frame_id at the time of header.stamp

# The frame id in the header is used as the reference frame of this transform.
std_msgs/Header header

# The frame id of the child frame to which this transform points.
string child_frame_id

# Translation and rotation in 3-dimensions of child_frame_id from header.frame_id.
Transform transform
",
    uses: &[&HEADER, &TRANSFORM],
};

pub const TF_MESSAGE: MsgDef = MsgDef {
    name: "tf2_msgs/msg/TFMessage",
    text: "geometry_msgs/TransformStamped[] transforms\n",
    uses: &[&TRANSFORM_STAMPED],
};

pub const KEY_VALUE: MsgDef = MsgDef {
    name: "diagnostic_msgs/msg/KeyValue",
    text: "\
# What to label this value when viewing.
string key
# A value to track over time.
string value
",
    uses: &[],
};

pub const DIAGNOSTIC_STATUS: MsgDef = MsgDef {
    name: "diagnostic_msgs/msg/DiagnosticStatus",
    text: "\
# This message holds the status of an individual component of the robot.

# Possible levels of operations.
byte OK=0
byte WARN=1
byte ERROR=2
byte STALE=3

# Level of operation enumerated above.
byte level
# A description of the test/component reporting.
string name
# A description of the status.
string message
# A hardware unique string.
string hardware_id
# An array of values associated with the status.
KeyValue[] values
",
    uses: &[&KEY_VALUE],
};

pub const DIAGNOSTIC_ARRAY: MsgDef = MsgDef {
    name: "diagnostic_msgs/msg/DiagnosticArray",
    text: "\
# This message is used to send diagnostic information about the state of the robot.
std_msgs/Header header # for timestamp
DiagnosticStatus[] status # an array of components being reported on
",
    uses: &[&HEADER, &DIAGNOSTIC_STATUS],
};

const DELIMITER: &str = "================================================================================\n";

impl MsgDef {
    /// The schema data: this definition, then every type it uses (depth first, each once).
    pub fn complete_definition(&self) -> String {
        let mut seen = vec![self.name];
        let mut out = self.text.to_owned();
        self.append_uses(&mut seen, &mut out);
        out
    }

    fn append_uses(&self, seen: &mut Vec<&'static str>, out: &mut String) {
        for used in self.uses {
            if seen.contains(&used.name) {
                continue;
            }
            seen.push(used.name);
            out.push_str(DELIMITER);
            out.push_str("MSG: ");
            out.push_str(used.name);
            out.push('\n');
            out.push_str(used.text);
            used.append_uses(seen, out);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_complete_definition_lists_each_used_type_once_after_a_delimiter() {
        let text = TF_MESSAGE.complete_definition();
        let headers: Vec<&str> = text.lines().filter(|l| l.starts_with("MSG: ")).collect();
        assert_eq!(
            headers,
            [
                "MSG: geometry_msgs/msg/TransformStamped",
                "MSG: std_msgs/msg/Header",
                "MSG: builtin_interfaces/msg/Time",
                "MSG: geometry_msgs/msg/Transform",
                "MSG: geometry_msgs/msg/Vector3",
                "MSG: geometry_msgs/msg/Quaternion",
            ]
        );
        assert_eq!(text.matches(DELIMITER).count(), headers.len());
        assert!(text.starts_with("geometry_msgs/TransformStamped[] transforms\n="));
        // Header is used by both PointStamped and (through nothing else) once only.
        assert_eq!(
            POINT_STAMPED
                .complete_definition()
                .matches("MSG: std_msgs/msg/Header")
                .count(),
            1
        );
    }

    #[test]
    fn complete_definitions() {
        for def in [RANGE, POINT_STAMPED, TF_MESSAGE, DIAGNOSTIC_ARRAY] {
            insta::assert_snapshot!(def.name.replace('/', "_"), def.complete_definition());
        }
    }
}
