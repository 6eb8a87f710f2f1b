//! `window.cobotsense.state()`: the app's live state as a plain JS object, for end-to-end tests.

use leptos::prelude::*;
use wasm_bindgen::JsCast;
use wasm_bindgen::prelude::*;

use crate::connection::Connection;

/// The state as JSON; the shape is fixed by INTERFACES.md and grows with each feature.
pub fn snapshot(connection: &Connection) -> serde_json::Value {
    serde_json::json!({
        "bridge": {
            "state": connection.label(),
            "detail": connection.describe(),
            "session_id": match connection {
                Connection::Open(hello) => Some(hello.session_id.clone()),
                _ => None,
            },
        },
    })
}

/// Installs `window.cobotsense = { state() }`.
pub fn install(connection: RwSignal<Connection>) -> Result<(), JsValue> {
    let window = web_sys::window().ok_or("no window")?;
    let state = Closure::<dyn Fn() -> JsValue>::new(move || {
        let json = snapshot(&connection.get_untracked()).to_string();
        js_sys::JSON::parse(&json).unwrap_or(JsValue::NULL)
    });
    let hook = js_sys::Object::new();
    js_sys::Reflect::set(&hook, &"state".into(), state.as_ref().unchecked_ref())?;
    // The hook lives as long as the page.
    state.forget();
    js_sys::Reflect::set(&window, &"cobotsense".into(), &hook)?;
    Ok(())
}
