//! core compiled to wasm32 and run in headless Chromium (`wasm-pack test --headless --chrome core`).
//! Proves the browser build computes what the native build does.
#![cfg(target_arch = "wasm32")]
#![cfg(test)]

use cobotsense_core::protocol::{Hello, Message, PROTOCOL_VERSION, Source, Stream};
use wasm_bindgen_test::*;

wasm_bindgen_test_configure!(run_in_browser);

#[wasm_bindgen_test]
fn protocol_round_trips_in_the_browser() {
    let message = Message::Hello(Hello {
        version: PROTOCOL_VERSION,
        session_id: "abc".into(),
        bridge_version: "0.1.0".into(),
        source: Source::Replay,
        sensors: vec![Stream::Tof],
        sonar: Some(Default::default()),
    });
    let text = message.to_json();
    assert!(text.starts_with(r#"{"type":"hello","version":1,"#), "{text}");
    assert_eq!(Message::from_json(&text).unwrap(), message);
}
