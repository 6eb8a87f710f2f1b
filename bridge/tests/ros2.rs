//! `bridge --record-profile ros2` and `cobotsense export --ros2` write MCAP's ROS 2 profile, and two ROS 2
//! readers nobody here wrote (PyPI's `mcap-ros2-support` and `rosbags`, run by `tests/ros2/decode.py` in
//! the venv `scripts/setup.sh test` makes) decode every message of it into the JSON recording's samples,
//! sample for sample: each HC-SR04 sample a `Range` on d1 and d2 (+Inf for no distance) and a
//! `PointStamped` when it has a position, each valid TOF sample one `/tf`, each status one
//! `/diagnostics`, every stamp the sample's `t_ns`.
#![cfg(test)]

mod common;

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Duration;

use common::{start_bridge, temp_dir};
use serde_json::{Value, json};

const INSTALL: &str =
    "scripts/setup.sh test (installs tests/ros2/requirements.txt into ~/.cache/cobotsense/ros2-venv)";

/// The venv's Python with both readers; a missing one fails the test with the command that installs it.
fn ros2_python() -> PathBuf {
    let python = std::env::var_os("COBOTSENSE_ROS2_PYTHON").map_or_else(
        || PathBuf::from(std::env::var("HOME").unwrap()).join(".cache/cobotsense/ros2-venv/bin/python"),
        PathBuf::from,
    );
    let check = Command::new(&python)
        .args(["-c", "import mcap_ros2.decoder, rosbags.highlevel"])
        .output();
    match check {
        Ok(output) if output.status.success() => python,
        Ok(output) => panic!(
            "{} lacks mcap-ros2-support or rosbags ({}): run {INSTALL}",
            python.display(),
            String::from_utf8_lossy(&output.stderr).trim()
        ),
        Err(error) => panic!(
            "no ROS 2 readers at {} ({error}): run {INSTALL}",
            python.display()
        ),
    }
}

fn decode(python: &Path, recording: &Path) -> Value {
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("../tests/ros2/decode.py");
    let output = Command::new(python).arg(script).arg(recording).output().unwrap();
    assert!(
        output.status.success(),
        "decode.py {}: {}",
        recording.display(),
        String::from_utf8_lossy(&output.stderr)
    );
    serde_json::from_slice(&output.stdout).unwrap()
}

fn stop(mut bridge: common::Bridge) {
    // SIGTERM: the bridge finishes the file (summary and footer) before it exits.
    Command::new("kill")
        .args(["-TERM", &bridge.child.id().to_string()])
        .status()
        .unwrap();
    assert!(bridge.child.wait().unwrap().success());
}

/// The `/hcsr04`, `/tof` and `/status` messages of a JSON recording, in file order.
fn json_messages(path: &Path) -> Vec<Value> {
    let bytes = std::fs::read(path).unwrap();
    let mut out = Vec::new();
    for message in mcap::MessageStream::new(&bytes).unwrap() {
        let message = message.unwrap();
        if ["/hcsr04", "/tof", "/status"].contains(&message.channel.topic.as_str()) {
            out.push(serde_json::from_slice(&message.data).unwrap());
        }
    }
    out
}

fn stamp(t_ns: u64) -> Value {
    json!({"sec": t_ns / 1_000_000_000, "nanosec": t_ns % 1_000_000_000})
}

fn header(t_ns: u64, frame_id: &str) -> Value {
    json!({"stamp": stamp(t_ns), "frame_id": frame_id})
}

/// A float32 as the readers print it (non-finite ones as strings).
fn float32(value: f32) -> Value {
    if value.is_nan() {
        json!("nan")
    } else if value.is_infinite() {
        json!(if value > 0.0 { "inf" } else { "-inf" })
    } else {
        json!(f64::from(value))
    }
}

/// REP 117, from the HC-SR04's rated 0.02 to 4 m: no distance +Inf, beyond +Inf, too close -Inf.
fn range(distance: &Value) -> Value {
    match distance.as_f64() {
        None => float32(f32::INFINITY),
        Some(d) if d > 4.0 => float32(f32::INFINITY),
        Some(d) if d < 0.02 => float32(f32::NEG_INFINITY),
        Some(d) => float32(d as f32),
    }
}

/// What the readers must give for the JSON recording's messages: (topic, log time, message).
fn expected(messages: &[Value]) -> Vec<Value> {
    let mut out = Vec::new();
    let mut push = |topic: &str, t_ns: u64, message: Value| {
        out.push(json!({"topic": topic, "log_time": t_ns, "message": message}));
    };
    for m in messages {
        let t_ns = m["t_ns"].as_u64().unwrap();
        match m["type"].as_str().unwrap() {
            "hcsr04" => {
                for (topic, frame, d) in [
                    ("/cobotsense/hcsr04/d1", "hcsr04_1", &m["d1_m"]),
                    ("/cobotsense/hcsr04/d2", "hcsr04_2", &m["d2_m"]),
                ] {
                    push(
                        topic,
                        t_ns,
                        json!({
                            "header": header(t_ns, frame),
                            "radiation_type": 0,
                            "field_of_view": float32((2.0 * 15f64.to_radians()) as f32),
                            "min_range": float32(0.02),
                            "max_range": float32(4.0),
                            "range": range(d),
                            "variance": 0.0,
                        }),
                    );
                }
                if let (Some(x), Some(y)) = (m["x_m"].as_f64(), m["y_m"].as_f64()) {
                    push(
                        "/cobotsense/sonar/point",
                        t_ns,
                        json!({"header": header(t_ns, "sonar_pair"), "point": {"x": x, "y": y, "z": 0.0}}),
                    );
                }
            }
            "tof" => {
                let Some(pose) = m["emitter_from_receiver"].as_array() else {
                    continue;
                };
                if m["valid"] != json!(true) {
                    continue;
                }
                let p: Vec<f64> = pose.iter().map(|v| v.as_f64().unwrap()).collect();
                // The rotation is checked against the matrix in `same` (a quaternion's sign is free).
                push(
                    "/tf",
                    t_ns,
                    json!({"transforms": [{
                        "header": header(t_ns, "tof_emitter"),
                        "child_frame_id": "tof_receiver",
                        "transform": {
                            "translation": {"x": p[3] / 1e3, "y": p[7] / 1e3, "z": p[11] / 1e3},
                            "rotation": {"matrix": [p[0], p[1], p[2], p[4], p[5], p[6], p[8], p[9], p[10]]},
                        },
                    }]}),
                );
            }
            "status" => {
                let level = match m["level"].as_str().unwrap() {
                    "info" => 0,
                    "warning" => 1,
                    _ => 2,
                };
                let mut values = vec![json!({"key": "source", "value": m["source"]})];
                for key in ["stream", "port"] {
                    if let Some(value) = m[key].as_str() {
                        values.push(json!({"key": key, "value": value}));
                    }
                }
                for key in ["lines_ok", "lines_bad", "dropped"] {
                    values.push(json!({"key": key, "value": m[key].to_string()}));
                }
                if let Some(code) = m.get("code").and_then(Value::as_str) {
                    values.push(json!({"key": "code", "value": code}));
                }
                push(
                    "/diagnostics",
                    t_ns,
                    json!({"header": header(t_ns, ""), "status": [{
                        "level": level,
                        "name": format!("cobotsense/{}", m["stream"].as_str().unwrap_or("bridge")),
                        "message": m["message"],
                        "hardware_id": m["port"].as_str().unwrap_or(""),
                        "values": values,
                    }]}),
                );
            }
            other => panic!("a {other} message on a sample channel"),
        }
    }
    out
}

/// Sorted by topic, then log time (the readers order messages of equal time across topics freely).
fn by_topic(messages: &[Value]) -> Vec<Value> {
    let mut sorted = messages.to_vec();
    sorted.sort_by_key(|m| {
        (
            m["topic"].as_str().unwrap().to_owned(),
            m["log_time"].as_u64().unwrap(),
        )
    });
    sorted
}

/// `want` and `got` agree: numbers within float rounding; a `{"matrix": [...]}` rotation against the
/// unit quaternion `got` holds.
fn same(want: &Value, got: &Value) -> Result<(), String> {
    match (want, got) {
        (Value::Object(w), Value::Object(g)) if w.contains_key("matrix") => {
            let q: Vec<f64> = ["x", "y", "z", "w"]
                .iter()
                .map(|k| g[*k].as_f64().unwrap())
                .collect();
            let (x, y, z, s) = (q[0], q[1], q[2], q[3]);
            let norm = (x * x + y * y + z * z + s * s).sqrt();
            if (norm - 1.0).abs() > 1e-9 {
                return Err(format!("quaternion {q:?} has norm {norm}"));
            }
            let from_q = [
                1.0 - 2.0 * (y * y + z * z),
                2.0 * (x * y - z * s),
                2.0 * (x * z + y * s),
                2.0 * (x * y + z * s),
                1.0 - 2.0 * (x * x + z * z),
                2.0 * (y * z - x * s),
                2.0 * (x * z - y * s),
                2.0 * (y * z + x * s),
                1.0 - 2.0 * (x * x + y * y),
            ];
            let matrix = w["matrix"].as_array().unwrap();
            for (a, b) in matrix.iter().zip(from_q) {
                if (a.as_f64().unwrap() - b).abs() > 1e-6 {
                    return Err(format!("quaternion {q:?} is not the rotation {matrix:?}"));
                }
            }
            Ok(())
        }
        (Value::Object(w), Value::Object(g)) => {
            let (wk, gk): (Vec<_>, Vec<_>) = (w.keys().collect(), g.keys().collect());
            if wk != gk {
                return Err(format!("fields {gk:?}, want {wk:?}"));
            }
            w.iter()
                .try_for_each(|(k, v)| same(v, &g[k]).map_err(|e| format!("{k}.{e}")))
        }
        (Value::Array(w), Value::Array(g)) if w.len() == g.len() => w
            .iter()
            .zip(g)
            .enumerate()
            .try_for_each(|(n, (a, b))| same(a, b).map_err(|e| format!("[{n}] {e}"))),
        (Value::Number(a), Value::Number(b)) if a.is_u64() && b.is_u64() => {
            if a == b {
                Ok(())
            } else {
                Err(format!(": {b}, want {a}"))
            }
        }
        (Value::Number(a), Value::Number(b)) => {
            let (a, b) = (a.as_f64().unwrap(), b.as_f64().unwrap());
            if (a - b).abs() <= 1e-12 * a.abs().max(1.0) {
                Ok(())
            } else {
                Err(format!(": {b}, want {a}"))
            }
        }
        _ if want == got => Ok(()),
        _ => Err(format!(": {got}, want {want}")),
    }
}

/// Both readers read every message of `file` (a ROS 2 profile file) and agree with each other; returns
/// their messages, sorted by topic and time.
fn read_with_both(python: &Path, file: &Path) -> Vec<Value> {
    let decoded = decode(python, file);
    assert_eq!(decoded["profile"], "ros2", "{}", file.display());
    let channels: Vec<(String, String, String, String)> = decoded["channels"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| {
            let s = |k: &str| c[k].as_str().unwrap().to_owned();
            (
                s("topic"),
                s("schema_name"),
                s("schema_encoding"),
                s("message_encoding"),
            )
        })
        .collect();
    let want: Vec<(String, String, String, String)> = [
        ("/cobotsense/hcsr04/d1", "sensor_msgs/msg/Range"),
        ("/cobotsense/hcsr04/d2", "sensor_msgs/msg/Range"),
        ("/cobotsense/sonar/point", "geometry_msgs/msg/PointStamped"),
        ("/tf", "tf2_msgs/msg/TFMessage"),
        ("/diagnostics", "diagnostic_msgs/msg/DiagnosticArray"),
    ]
    .iter()
    .map(|(t, s)| ((*t).into(), (*s).into(), "ros2msg".into(), "cdr".into()))
    .collect();
    assert_eq!(
        channels, want,
        "every channel a ros2msg schema and cdr messages, no other"
    );
    assert_eq!(decoded["cdr_headers"], json!(["00010000"]), "little-endian CDR");
    assert_eq!(
        decoded["schema_problems"],
        json!([]),
        "the schemas are ROS 2 Jazzy's types"
    );
    // Every type the schemas define (rosbags' empty type store starts with builtin_interfaces' two).
    let types = &decoded["types"];
    for name in [
        "builtin_interfaces/msg/Time",
        "std_msgs/msg/Header",
        "sensor_msgs/msg/Range",
        "geometry_msgs/msg/Point",
        "geometry_msgs/msg/PointStamped",
        "geometry_msgs/msg/Vector3",
        "geometry_msgs/msg/Quaternion",
        "geometry_msgs/msg/Transform",
        "geometry_msgs/msg/TransformStamped",
        "tf2_msgs/msg/TFMessage",
        "diagnostic_msgs/msg/KeyValue",
        "diagnostic_msgs/msg/DiagnosticStatus",
        "diagnostic_msgs/msg/DiagnosticArray",
    ] {
        assert!(
            types.as_array().unwrap().contains(&json!(name)),
            "{name} in {types}"
        );
    }
    let by_mcap_ros2 = by_topic(decoded["mcap_ros2"].as_array().unwrap());
    let by_rosbags = by_topic(decoded["rosbags"].as_array().unwrap());
    assert_eq!(by_mcap_ros2.len(), by_rosbags.len());
    for (n, (a, b)) in by_mcap_ros2.iter().zip(&by_rosbags).enumerate() {
        same(a, b).unwrap_or_else(|e| panic!("message {n}: mcap-ros2-support and rosbags differ at {e}"));
    }
    by_mcap_ros2
}

fn assert_matches(what: &str, want: &[Value], got: &[Value]) {
    assert_eq!(got.len(), want.len(), "{what}: messages decoded");
    for (n, (w, g)) in want.iter().zip(got).enumerate() {
        same(w, g).unwrap_or_else(|e| {
            panic!(
                "{what}: message {n} ({} at {}) differs at {e}",
                w["topic"], w["log_time"]
            )
        });
    }
}

fn s(path: &Path) -> &str {
    path.to_str().unwrap()
}

fn count(messages: &[Value], topic: &str) -> usize {
    messages.iter().filter(|m| m["topic"] == topic).count()
}

#[test]
fn ros2_recordings_decode_with_two_ros2_readers_into_the_json_recordings_samples() {
    let python = ros2_python();
    let dir = temp_dir("ros2");
    let file = |name: &str| dir.join(name);
    let (simulated, recording) = (file("simulated.mcap"), file("replayed.mcap"));
    let (exported, rerecorded) = (file("exported.mcap"), file("replayed-ros2.mcap"));
    let bridge = start_bridge(&dir, ["--simulate", "--seed", "3", "--record", s(&simulated)]);
    std::thread::sleep(Duration::from_millis(3000));
    stop(bridge);
    // Replayed (recorded receive times kept) into both profiles: the JSON one, which then holds a status
    // too (`replay finished`; the simulator publishes none), and `--record-profile ros2`.
    for (out, profile) in [(&recording, "json"), (&rerecorded, "ros2")] {
        let replay = start_bridge(
            &dir,
            [
                "--replay",
                s(&simulated),
                "--speed",
                "20",
                "--record",
                s(out),
                "--record-profile",
                profile,
            ],
        );
        std::thread::sleep(Duration::from_millis(1500));
        stop(replay);
    }
    // `export --ros2` converts the JSON recording.
    let status = Command::new(env!("CARGO_BIN_EXE_cobotsense"))
        .args(["export", s(&recording), "--ros2", s(&exported)])
        .status()
        .unwrap();
    assert!(status.success());

    let messages = json_messages(&recording);
    let of = |kind: &str| messages.iter().filter(|m| m["type"] == kind).count();
    let (hc, tof, statuses) = (of("hcsr04"), of("tof"), of("status"));
    assert!(
        hc > 30 && tof > 100 && statuses >= 1,
        "{hc} HC, {tof} TOF, {statuses} statuses"
    );
    let want = by_topic(&expected(&messages));
    assert_eq!(count(&want, "/cobotsense/hcsr04/d1"), hc);
    assert_eq!(count(&want, "/cobotsense/hcsr04/d2"), hc);
    let infinite = want.iter().filter(|m| m["message"]["range"] == "inf").count();

    let exported_messages = read_with_both(&python, &exported);
    assert_matches("export --ros2", &want, &exported_messages);

    // The other replay's file: the same samples; its statuses are that replay's own.
    let samples_only = |list: &[Value]| -> Vec<Value> {
        list.iter()
            .filter(|m| m["topic"] != "/diagnostics")
            .cloned()
            .collect()
    };
    let rerecorded_messages = read_with_both(&python, &rerecorded);
    assert_matches(
        "--record-profile ros2",
        &samples_only(&want),
        &samples_only(&rerecorded_messages),
    );
    let finished: Vec<&Value> = rerecorded_messages
        .iter()
        .filter(|m| m["topic"] == "/diagnostics")
        .map(|m| &m["message"]["status"][0])
        .filter(|s| s["message"] == "replay finished")
        .collect();
    assert_eq!(finished.len(), 1, "one `replay finished` on /diagnostics");
    assert_eq!(finished[0]["level"], 0);
    assert_eq!(
        finished[0]["values"][0],
        json!({"key": "source", "value": "replay"})
    );

    eprintln!(
        "JSON recording: {hc} HC-SR04 samples, {tof} TOF samples, {statuses} statuses; \
         export --ros2: {} messages ({} d1, {} d2, {} point, {} /tf, {} /diagnostics; {infinite} ranges +Inf), \
         each decoded by mcap-ros2-support and rosbags and matched; --record-profile ros2 from the replay: {} \
         messages, {} of them samples matched",
        exported_messages.len(),
        count(&want, "/cobotsense/hcsr04/d1"),
        count(&want, "/cobotsense/hcsr04/d2"),
        count(&want, "/cobotsense/sonar/point"),
        count(&want, "/tf"),
        count(&want, "/diagnostics"),
        rerecorded_messages.len(),
        samples_only(&rerecorded_messages).len(),
    );
}

#[test]
fn export_ros2_refuses_a_file_without_json_samples() {
    let dir = temp_dir("ros2-refuse");
    let not_mcap = dir.join("not.mcap");
    std::fs::write(&not_mcap, "no").unwrap();
    let output = Command::new(env!("CARGO_BIN_EXE_cobotsense"))
        .args(["export", not_mcap.to_str().unwrap(), "--ros2"])
        .arg(dir.join("out.mcap"))
        .output()
        .unwrap();
    assert!(!output.status.success());
    assert!(String::from_utf8_lossy(&output.stderr).contains("not an MCAP file"));
}
