//! A `requestAnimationFrame` loop: calls a frame function once per animation frame, re-arming itself
//! after each, until it is dropped. It owns the JS callback (no `mem::forget`): dropping the loop cancels
//! the frame it asked for and frees the callback and what the frame function holds.

use std::cell::Cell;
use std::rc::{Rc, Weak};

use wasm_bindgen::JsCast;
use wasm_bindgen::prelude::*;

/// A running loop; it stops when dropped.
pub struct AnimationLoop {
    armed: Rc<Armed>,
}

/// The callback the browser calls, and the id of the frame it is registered for.
struct Armed {
    callback: Closure<dyn FnMut(f64)>,
    /// `requestAnimationFrame`'s id for the next frame, while one is asked for.
    requested: Cell<Option<i32>>,
}

impl Armed {
    /// Asks the browser for the next animation frame.
    fn request_next(&self) {
        let id = web_sys::window().and_then(|window| {
            window
                .request_animation_frame(self.callback.as_ref().unchecked_ref())
                .ok()
        });
        self.requested.set(id);
    }
}

impl AnimationLoop {
    /// Calls `frame` on every animation frame from the next one on, until the loop is dropped.
    pub fn start(mut frame: impl FnMut() + 'static) -> Self {
        let armed = Rc::new_cyclic(|this: &Weak<Armed>| {
            // The callback reaches its own `Armed` weakly: the loop alone keeps it alive.
            let this = this.clone();
            Armed {
                callback: Closure::new(move |_timestamp_ms: f64| {
                    frame();
                    if let Some(armed) = this.upgrade() {
                        armed.request_next();
                    }
                }),
                requested: Cell::new(None),
            }
        });
        armed.request_next();
        Self { armed }
    }
}

impl Drop for AnimationLoop {
    fn drop(&mut self) {
        if let (Some(window), Some(id)) = (web_sys::window(), self.armed.requested.take()) {
            window.cancel_animation_frame(id).ok();
        }
    }
}
