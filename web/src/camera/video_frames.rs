//! A per-video-frame loop: `requestVideoFrameCallback` on the video (`requestAnimationFrame` where the
//! browser lacks it) calls a frame function with the frame's metadata; the function re-arms the loop
//! (`Rearm::next`) when it is done with the frame, at once or after an asynchronous copy. The loop owns
//! the JS callback (no `mem::forget`): dropping it cancels the frame it asked for and frees the callback
//! and what the frame function holds.

use std::cell::Cell;
use std::rc::{Rc, Weak};

use js_sys::{Function, Reflect};
use wasm_bindgen::JsCast;
use wasm_bindgen::prelude::*;
use web_sys::HtmlVideoElement;

/// requestVideoFrameCallback's callback: (now, metadata); requestAnimationFrame passes only the first.
type FrameCallback = Closure<dyn FnMut(f64, JsValue)>;

/// Which API a pending request went to, and its id (each has its own cancel).
#[derive(Debug, Clone, Copy)]
enum Request {
    VideoFrame(f64),
    AnimationFrame(i32),
}

/// A running loop; it stops when dropped.
pub struct VideoFrameLoop {
    armed: Rc<Armed>,
}

/// The video, the callback the browser calls, and the request pending for it.
struct Armed {
    video: HtmlVideoElement,
    callback: FrameCallback,
    requested: Cell<Option<Request>>,
}

/// Asks for the next frame; the frame function calls [`Rearm::next`] once per frame, when it is done.
#[derive(Clone)]
pub struct Rearm(Weak<Armed>);

impl Rearm {
    pub fn next(&self) {
        if let Some(armed) = self.0.upgrade() {
            armed.request_next();
        }
    }
}

/// `video.requestVideoFrameCallback`, where the browser has it.
fn video_frame_api(video: &HtmlVideoElement, name: &str) -> Option<Function> {
    Reflect::get(video, &name.into())
        .ok()
        .and_then(|f| f.dyn_into::<Function>().ok())
}

impl Armed {
    fn request_next(&self) {
        let callback: &Function = self.callback.as_ref().unchecked_ref();
        let request = match video_frame_api(&self.video, "requestVideoFrameCallback") {
            Some(request) => request
                .call1(&self.video, callback)
                .ok()
                .and_then(|id| id.as_f64())
                .map(Request::VideoFrame),
            None => web_sys::window()
                .and_then(|window| window.request_animation_frame(callback).ok())
                .map(Request::AnimationFrame),
        };
        self.requested.set(request);
    }
}

impl VideoFrameLoop {
    /// Calls `frame(metadata, rearm)` for the next frame of `video`, and for each next one the frame
    /// function asks for, until the loop is dropped.
    pub fn start(video: HtmlVideoElement, mut frame: impl FnMut(JsValue, Rearm) + 'static) -> Self {
        let armed = Rc::new_cyclic(|this: &Weak<Armed>| {
            // The callback reaches its own `Armed` weakly: the loop alone keeps it alive.
            let rearm = Rearm(this.clone());
            Armed {
                video,
                callback: Closure::new(move |_now: f64, metadata: JsValue| {
                    if let Some(armed) = rearm.0.upgrade() {
                        armed.requested.set(None);
                    }
                    frame(metadata, rearm.clone());
                }),
                requested: Cell::new(None),
            }
        });
        armed.request_next();
        Self { armed }
    }
}

impl Drop for VideoFrameLoop {
    fn drop(&mut self) {
        match self.armed.requested.take() {
            Some(Request::VideoFrame(id)) => {
                if let Some(cancel) = video_frame_api(&self.armed.video, "cancelVideoFrameCallback") {
                    cancel.call1(&self.armed.video, &id.into()).ok();
                }
            }
            Some(Request::AnimationFrame(id)) => {
                if let Some(window) = web_sys::window() {
                    window.cancel_animation_frame(id).ok();
                }
            }
            None => {}
        }
    }
}
