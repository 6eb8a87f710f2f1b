//! The page's WebSocket to the bridge's `/ws`: connect (to the page's own bridge or one the user
//! entered), hand each message to the live state (`Live::on_text`), reconnect with backoff, and send
//! control messages.

use std::cell::{Cell, RefCell};
use std::rc::Rc;

use cobotsense_core::protocol::{Control, Message, Watch};
use cobotsense_core::sim::Scenario;
use leptos::prelude::*;
use wasm_bindgen::JsCast;
use wasm_bindgen::prelude::*;
use web_sys::{CloseEvent, MessageEvent, WebSocket};

use crate::connection::{Connection, backoff_ms};
use crate::live::Live;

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
    /// A URL the user entered (or `?bridge=` gave); `None` = this page's own `/ws`.
    url: Rc<RefCell<Option<String>>>,
    /// Bumped when the user switches bridges: callbacks of an older socket or retry then do nothing.
    generation: Rc<Cell<u64>>,
}

impl BridgeLink {
    /// Starts connecting and keeps reconnecting for the life of the page.
    pub fn connect(live: Live) -> Self {
        let link = Self {
            live,
            slot: Rc::default(),
            url: Rc::new(RefCell::new(query_bridge_url())),
            generation: Rc::default(),
        };
        link.open(1);
        link
    }

    /// The URL the link opens (entered, or the page's own).
    pub fn url(&self) -> String {
        self.url
            .borrow()
            .clone()
            .or_else(|| own_bridge_url().ok())
            .unwrap_or_default()
    }

    /// Connects to another bridge from now on (`None`: back to the page's own).
    pub fn switch_to(&self, url: Option<String>) {
        self.generation.set(self.generation.get() + 1);
        *self.url.borrow_mut() = url;
        if let Some(old) = self.slot.borrow_mut().take() {
            old.socket.set_onclose(None);
            old.socket.set_onmessage(None);
            old.socket.close().ok();
        }
        self.open(1);
    }

    /// Shows another of a hub's cells, and asks the hub for only its samples.
    pub fn watch_cell(&self, cell: &str) {
        self.live.pick_cell(cell);
        let text = Message::Watch(Watch {
            cell: cell.to_owned(),
        })
        .to_json();
        if let Some(live) = self.slot.borrow().as_ref() {
            live.socket.send_with_str(&text).ok();
        }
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
        let generation = self.generation.get();
        let url = self.url.borrow().clone().map_or_else(own_bridge_url, Ok);
        let socket = match url.and_then(|url| WebSocket::new(&url)) {
            Ok(socket) => socket,
            Err(error) => {
                let reason = error
                    .as_string()
                    .unwrap_or_else(|| "cannot open a WebSocket".into());
                return self.retry(attempt, reason);
            }
        };
        let replies = socket.clone();
        let on_message = Closure::<dyn FnMut(MessageEvent)>::new(move |event: MessageEvent| {
            if let Some(text) = event.data().as_string()
                && let Some(reply) = live.on_text(&text)
            {
                replies.send_with_str(&reply).ok();
            }
        });
        let link = self.clone();
        let on_close = Closure::<dyn FnMut(CloseEvent)>::new(move |event: CloseEvent| {
            if link.generation.get() != generation {
                return;
            }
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
        let (link, generation) = (self.clone(), self.generation.get());
        let reopen = Closure::once_into_js(move || {
            if link.generation.get() == generation {
                link.open(attempt);
            }
        });
        if let Some(window) = web_sys::window() {
            let delay = i32::try_from(delay_ms).unwrap_or(i32::MAX);
            window
                .set_timeout_with_callback_and_timeout_and_arguments_0(reopen.unchecked_ref(), delay)
                .ok();
        }
    }
}

/// `?bridge=ADDRESS` in the page's URL, as a WebSocket URL.
fn query_bridge_url() -> Option<String> {
    let secure = web_sys::window()?.location().protocol().ok()? == "https:";
    crate::connection::bridge_url_from_input(&crate::query::param("bridge")?, secure).ok()
}

/// The `/ws` URL of the page's own origin.
pub fn own_bridge_url() -> Result<String, JsValue> {
    let location = web_sys::window().ok_or("no window")?.location();
    let scheme = if location.protocol()? == "https:" {
        "wss"
    } else {
        "ws"
    };
    Ok(format!("{scheme}://{}/ws", location.host()?))
}
