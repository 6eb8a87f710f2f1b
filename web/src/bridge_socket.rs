//! The page's WebSocket to the bridge's `/ws`: connect, track the state, reconnect with backoff.

use std::cell::RefCell;
use std::rc::Rc;

use leptos::prelude::*;
use wasm_bindgen::JsCast;
use wasm_bindgen::prelude::*;
use web_sys::{CloseEvent, MessageEvent, WebSocket};

use crate::connection::{Connection, backoff_ms};

/// A live socket and the JS callbacks it holds; dropping it frees the callbacks.
struct LiveSocket {
    _socket: WebSocket,
    _on_message: Closure<dyn FnMut(MessageEvent)>,
    _on_close: Closure<dyn FnMut(CloseEvent)>,
}

/// The `/ws` URL of the page's own origin.
fn bridge_url() -> Result<String, JsValue> {
    let location = web_sys::window().ok_or("no window")?.location();
    let scheme = if location.protocol()? == "https:" {
        "wss"
    } else {
        "ws"
    };
    Ok(format!("{scheme}://{}/ws", location.host()?))
}

/// Starts connecting and keeps reconnecting for the life of the page.
pub fn connect(state: RwSignal<Connection>) {
    let slot: Rc<RefCell<Option<LiveSocket>>> = Rc::default();
    open(state, slot, 1);
}

fn open(state: RwSignal<Connection>, slot: Rc<RefCell<Option<LiveSocket>>>, attempt: u32) {
    state.set(Connection::Connecting { attempt });
    let socket = match bridge_url().and_then(|url| WebSocket::new(&url)) {
        Ok(socket) => socket,
        Err(error) => {
            let reason = error
                .as_string()
                .unwrap_or_else(|| "cannot open a WebSocket".into());
            return retry(state, slot, attempt, reason);
        }
    };
    let on_message = Closure::<dyn FnMut(MessageEvent)>::new(move |event: MessageEvent| {
        if let Some(text) = event.data().as_string() {
            state.update(|connection| *connection = connection.on_frame(&text));
        }
    });
    let retry_slot = slot.clone();
    let on_close = Closure::<dyn FnMut(CloseEvent)>::new(move |event: CloseEvent| {
        if matches!(state.get_untracked(), Connection::Incompatible(_)) {
            return;
        }
        let was_open = matches!(state.get_untracked(), Connection::Open(_));
        let next_attempt = if was_open { 1 } else { attempt + 1 };
        let reason = match event.reason() {
            reason if reason.is_empty() => format!("bridge closed the connection (code {})", event.code()),
            reason => reason,
        };
        retry(state, retry_slot.clone(), next_attempt, reason);
    });
    socket.set_onmessage(Some(on_message.as_ref().unchecked_ref()));
    socket.set_onclose(Some(on_close.as_ref().unchecked_ref()));
    *slot.borrow_mut() = Some(LiveSocket {
        _socket: socket,
        _on_message: on_message,
        _on_close: on_close,
    });
}

fn retry(state: RwSignal<Connection>, slot: Rc<RefCell<Option<LiveSocket>>>, attempt: u32, reason: String) {
    let delay_ms = backoff_ms(attempt);
    state.set(Connection::Retrying {
        attempt,
        delay_ms,
        reason,
    });
    let reopen = Closure::once_into_js(move || open(state, slot, attempt));
    if let Some(window) = web_sys::window() {
        let delay = i32::try_from(delay_ms).unwrap_or(i32::MAX);
        let _ = window.set_timeout_with_callback_and_timeout_and_arguments_0(reopen.unchecked_ref(), delay);
    }
}
