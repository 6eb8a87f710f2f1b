//! The app's components mounted in headless Chromium (`wasm-pack test --headless --chrome web`).
#![cfg(target_arch = "wasm32")]

use cobotsense_web::ConnectionBadge;
use cobotsense_web::connection::Connection;
use leptos::prelude::*;
use wasm_bindgen_test::*;

wasm_bindgen_test_configure!(run_in_browser);

fn badge_attribute_and_text() -> (String, String) {
    let document = web_sys::window().unwrap().document().unwrap();
    let badge = document
        .query_selector(".connection")
        .unwrap()
        .expect("badge is mounted");
    (
        badge.get_attribute("data-state").unwrap_or_default(),
        badge.text_content().unwrap_or_default(),
    )
}

#[wasm_bindgen_test]
async fn connection_badge_follows_the_connection_state() {
    let connection = RwSignal::new(Connection::Connecting { attempt: 2 });
    leptos::mount::mount_to_body(move || view! { <ConnectionBadge connection=connection /> });
    let (state, text) = badge_attribute_and_text();
    assert_eq!(state, "connecting");
    assert!(text.contains("try 2"), "{text}");

    connection.set(Connection::Retrying {
        attempt: 3,
        delay_ms: 2000,
        reason: "bridge went away".into(),
    });
    leptos::task::tick().await;
    let (state, text) = badge_attribute_and_text();
    assert_eq!(state, "disconnected");
    assert!(text.contains("bridge went away; retrying in 2.0 s"), "{text}");
}
