//! The page's WebSocket to the bridge's `/ws`: connect, route each message to the live state,
//! reconnect with backoff, and send control messages.

use std::cell::RefCell;
use std::rc::Rc;

use cobotsense_core::protocol::{Control, Message};
use cobotsense_core::sim::Scenario;
use leptos::prelude::*;
use wasm_bindgen::JsCast;
use wasm_bindgen::prelude::*;
use web_sys::{CloseEvent, MessageEvent, WebSocket};

use crate::connection::{Connection, backoff_ms};
use crate::live::{SonarView, TofView};

/// Everything the bridge tells the page, as signals the UI reads.
#[derive(Debug, Clone, Copy)]
pub struct Live {
    pub connection: RwSignal<Connection>,
    pub sonar: RwSignal<SonarView>,
    pub tof: RwSignal<TofView>,
    pub status: RwSignal<Option<cobotsense_core::protocol::Status>>,
}

impl Live {
    pub fn new() -> Self {
        Self {
            connection: RwSignal::new(Connection::Connecting { attempt: 1 }),
            sonar: RwSignal::new(SonarView::default()),
            tof: RwSignal::new(TofView::default()),
            status: RwSignal::new(None),
        }
    }

    fn on_text(&self, text: &str) {
        let decoded = Message::from_json(text);
        self.connection
            .update(|connection| *connection = connection.after(&decoded));
        match decoded {
            Ok(Message::Hcsr04(sample)) => self.sonar.update(|view| view.push(sample)),
            Ok(Message::Tof(sample)) => self.tof.update(|view| view.push(*sample)),
            Ok(Message::Status(status)) => self.status.set(Some(status)),
            Ok(Message::Hello(_) | Message::Control(_)) | Err(_) => {}
        }
    }
}

/// A live socket and the JS callbacks it holds; dropping it frees the callbacks.
struct LiveSocket {
    socket: WebSocket,
    _on_message: Closure<dyn FnMut(MessageEvent)>,
    _on_close: Closure<dyn FnMut(CloseEvent)>,
}

/// The link to the bridge: cheap to clone, lives as long as the page.
#[derive(Clone)]
pub struct BridgeLink {
    pub live: Live,
    slot: Rc<RefCell<Option<LiveSocket>>>,
}

impl BridgeLink {
    /// Starts connecting and keeps reconnecting for the life of the page.
    pub fn connect(live: Live) -> Self {
        let link = Self {
            live,
            slot: Rc::default(),
        };
        link.open(1);
        link
    }

    /// Asks the bridge's simulator to switch scenario; false when not connected.
    pub fn send_scenario(&self, scenario: Scenario) -> bool {
        let text = Message::Control(Control { scenario }).to_json();
        self.slot
            .borrow()
            .as_ref()
            .is_some_and(|live| live.socket.send_with_str(&text).is_ok())
    }

    fn open(&self, attempt: u32) {
        let live = self.live;
        live.connection.set(Connection::Connecting { attempt });
        let socket = match bridge_url().and_then(|url| WebSocket::new(&url)) {
            Ok(socket) => socket,
            Err(error) => {
                let reason = error
                    .as_string()
                    .unwrap_or_else(|| "cannot open a WebSocket".into());
                return self.retry(attempt, reason);
            }
        };
        let on_message = Closure::<dyn FnMut(MessageEvent)>::new(move |event: MessageEvent| {
            if let Some(text) = event.data().as_string() {
                live.on_text(&text);
            }
        });
        let link = self.clone();
        let on_close = Closure::<dyn FnMut(CloseEvent)>::new(move |event: CloseEvent| {
            let connection = live.connection.get_untracked();
            if matches!(connection, Connection::Incompatible(_)) {
                return;
            }
            let next_attempt = if matches!(connection, Connection::Open(_)) {
                1
            } else {
                attempt + 1
            };
            let reason = match event.reason() {
                reason if reason.is_empty() => {
                    format!("bridge closed the connection (code {})", event.code())
                }
                reason => reason,
            };
            link.retry(next_attempt, reason);
        });
        socket.set_onmessage(Some(on_message.as_ref().unchecked_ref()));
        socket.set_onclose(Some(on_close.as_ref().unchecked_ref()));
        *self.slot.borrow_mut() = Some(LiveSocket {
            socket,
            _on_message: on_message,
            _on_close: on_close,
        });
    }

    fn retry(&self, attempt: u32, reason: String) {
        let delay_ms = backoff_ms(attempt);
        self.live.connection.set(Connection::Retrying {
            attempt,
            delay_ms,
            reason,
        });
        let link = self.clone();
        let reopen = Closure::once_into_js(move || link.open(attempt));
        if let Some(window) = web_sys::window() {
            let delay = i32::try_from(delay_ms).unwrap_or(i32::MAX);
            let _ =
                window.set_timeout_with_callback_and_timeout_and_arguments_0(reopen.unchecked_ref(), delay);
        }
    }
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
