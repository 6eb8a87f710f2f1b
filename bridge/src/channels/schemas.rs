//! JSON Schemas of the channels (recorded and streamed to Foxglove), generated from the types that are
//! serialised on them: core's `/ws` messages and this module's [`messages`](super::messages). Each
//! schema is self-contained (subschemas inlined, no `$ref`), titled with the channel's schema name,
//! and, for a channel that carries a `/ws` message as it is, says the `type` tag that message starts
//! with. Pinned by snapshots (`bridge/src/channels/snapshots/`).

use schemars::generate::SchemaSettings;
use schemars::{JsonSchema, Schema};
use serde_json::{Value, json};

/// The JSON Schema (draft 2020-12) of `T`, titled `title`; with `tag`, the `"type"` property every
/// `/ws` message carries is added as a required constant.
pub fn schema_of<T: JsonSchema>(title: &str, tag: Option<&str>) -> String {
    let generator = SchemaSettings::draft2020_12()
        .with(|settings| settings.inline_subschemas = true)
        .into_generator();
    let mut schema: Schema = generator.into_root_schema_for::<T>();
    schema.insert("title".into(), Value::from(title));
    if let Some(tag) = tag {
        if let Some(Value::Object(properties)) = schema.get_mut("properties") {
            properties.insert("type".into(), json!({ "const": tag }));
        }
        match schema.get_mut("required") {
            Some(Value::Array(required)) => required.insert(0, Value::from("type")),
            _ => {
                schema.insert("required".into(), json!(["type"]));
            }
        }
    }
    schema.as_value().to_string()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::channels::Topic;

    #[test]
    fn every_channel_schema_is_pinned() {
        for topic in Topic::ALL {
            let schema: Value = serde_json::from_str(topic.schema()).expect("JSON");
            let name = topic.name().trim_start_matches('/').replace('/', "_");
            insta::assert_json_snapshot!(name, schema);
        }
        let serial: Value = serde_json::from_str(&super::super::serial_line_schema()).expect("JSON");
        insta::assert_json_snapshot!("serial_line", serial);
    }

    /// Every `/ws` message kind, as the bridge writes it (samples through the real pipeline).
    fn one_of_each_kind() -> Vec<String> {
        use cobotsense_core::pipeline::Pipeline;
        use cobotsense_core::serial::parse_line;
        use cobotsense_core::ultrasonic::tof::TofGeometry;
        let layout = TofGeometry::default().layout().expect("default layout");
        let mut pipeline = Pipeline::new(Default::default(), Default::default(), layout, true);
        let mut sample = |line: &str| {
            let line = parse_line(line.as_bytes()).expect("a valid line");
            pipeline.sample(&line, 1_700_000_000_000_000_000).to_json()
        };
        vec![
            r#"{"type":"hello","version":1,"session_id":"3f2a9c1e","bridge_version":"0.1.0","source":"simulator","sensors":["hcsr04","tof"]}"#.into(),
            sample("HC,1,2971.3,2971.3,21.5"),
            sample("HC,2,0,2971.3"),
            sample("TOF,7,1172.95,1162.24,1161.16,1166.0,1164.16,1170.33,1161.30,1175.11,1163.71,22.0"),
            r#"{"type":"status","t_ns":1,"source":"serial","level":"warning","message":"m","stream":"tof","port":"/dev/ttyUSB0","lines_ok":3,"lines_bad":1,"dropped":0,"cell":"b"}"#.into(),
            r#"{"type":"control","scenario":"sweep"}"#.into(),
            r#"{"type":"cells","cells":[{"name":"a","online":true,"source":"simulator","last_t_ns":5},{"name":"b","online":false,"source":null,"last_t_ns":null}]}"#.into(),
            r#"{"type":"watch","cell":"a"}"#.into(),
        ]
    }

    #[test]
    fn every_ws_message_kind_round_trips_and_matches_the_generated_schema() {
        use cobotsense_core::protocol::Message;
        let schema: Value =
            serde_json::from_str(&schema_of::<Message>("cobotsense.Message", None)).expect("JSON");
        insta::assert_json_snapshot!("ws_message", schema);
        let validator = jsonschema::validator_for(&schema).expect("a valid schema");
        let messages = one_of_each_kind();
        let mut kinds = std::collections::BTreeSet::new();
        for json in &messages {
            let value: Value = serde_json::from_str(json).expect("JSON");
            let errors: Vec<String> = validator.iter_errors(&value).map(|e| e.to_string()).collect();
            assert!(errors.is_empty(), "{json}: {errors:?}");
            let message = Message::from_json(json).expect("decodes");
            let again: Value = serde_json::from_str(&message.to_json()).expect("JSON");
            assert!(same_json(&value, &again), "round trip:\n{json}\n{again}");
            kinds.insert(value["type"].as_str().unwrap_or_default().to_owned());
        }
        assert_eq!(kinds.len(), 7, "{kinds:?}");
        // ... and each sample or status also matches its own channel's schema.
        for topic in [Topic::Hcsr04, Topic::Tof, Topic::Status] {
            let validator = validator_for_topic(topic);
            let tag = topic.name().trim_start_matches('/');
            for json in messages
                .iter()
                .filter(|j| j.contains(&format!(r#""type":"{tag}""#)))
            {
                let value: Value = serde_json::from_str(json).expect("JSON");
                assert!(validator.is_valid(&value), "{json} against {}", topic.name());
            }
        }
        // A message that breaks its schema is caught: a string where a number goes.
        let broken: Value =
            serde_json::from_str(&messages[1].replace(r#""t1_us":2971.3"#, r#""t1_us":"x""#)).expect("JSON");
        assert!(!validator_for_topic(Topic::Hcsr04).is_valid(&broken));
    }

    /// Equal JSON, numbers within 1e-15 relative (serde_json's default float parsing may be one ulp off).
    fn same_json(a: &Value, b: &Value) -> bool {
        match (a, b) {
            (Value::Number(x), Value::Number(y)) => match (x.as_f64(), y.as_f64()) {
                (Some(x), Some(y)) => x == y || (x - y).abs() <= 1e-15 * x.abs().max(y.abs()),
                _ => x == y,
            },
            (Value::Array(x), Value::Array(y)) => {
                x.len() == y.len() && x.iter().zip(y).all(|(x, y)| same_json(x, y))
            }
            (Value::Object(x), Value::Object(y)) => {
                x.len() == y.len() && x.iter().all(|(k, v)| y.get(k).is_some_and(|w| same_json(v, w)))
            }
            _ => a == b,
        }
    }

    fn validator_for_topic(topic: Topic) -> jsonschema::Validator {
        let schema: Value = serde_json::from_str(topic.schema()).expect("JSON");
        jsonschema::validator_for(&schema).expect("a valid schema")
    }

    #[test]
    fn no_schema_refers_elsewhere() {
        for topic in Topic::ALL {
            assert!(!topic.schema().contains("$ref"), "{}", topic.name());
        }
    }
}
