//! The per-frame loop on the page's thread (requestVideoFrameCallback, requestAnimationFrame where
//! that is missing): capture the video frame to RGBA, step CAMShift, hand the worker the latest frame
//! when it is idle (person detection when the track wants one, else the classifier and the object
//! detector in turn), draw the overlay and update the numbers. Everything heavy runs in the worker.

use crate::canvas::{context_2d, new_canvas};
use crate::clock::now_ms;
use std::cell::RefCell;
use std::rc::Rc;

use cobotsense_core::vision::{PackedFrame, PixelFormat, Rect};
use cobotsense_core::worker_protocol::Role;
use js_sys::{Function, Reflect};
use leptos::prelude::*;
use wasm_bindgen::JsCast;
use wasm_bindgen::prelude::*;
use web_sys::{CanvasRenderingContext2d, HtmlCanvasElement, HtmlVideoElement};

use super::overlay::{self, Scene};
use super::signals::Vision;
use super::worker_link::{Inbox, WorkerLink};
use crate::cloud_view::feed::CloudFeed;
use crate::tracking::{Start, Supervisor, TrackSettings};

/// What the loop keeps between frames.
struct LoopState {
    video: HtmlVideoElement,
    overlay: HtmlCanvasElement,
    overlay_ctx: CanvasRenderingContext2d,
    capture: HtmlCanvasElement,
    capture_ctx: CanvasRenderingContext2d,
    supervisor: Supervisor,
    settings: TrackSettings,
    worker: Option<WorkerLink>,
    inbox: Rc<RefCell<Inbox>>,
    /// Which of the background models runs next when the worker is free.
    next_background: Role,
    vision: Vision,
    last_media_time: Option<f64>,
    /// The frame's RGBA bytes, reused from frame to frame.
    rgba: Vec<u8>,
    /// Where the 3D view picks up the frame's pseudo-depth cloud.
    cloud: Rc<RefCell<CloudFeed>>,
}

/// A box the user is dragging, in frame pixels; `done` once the mouse is released.
#[derive(Debug, Clone, Copy, Default)]
pub struct Drag {
    pub from: Option<(f64, f64)>,
    pub to: (f64, f64),
    pub done: bool,
}

impl Drag {
    pub fn rect(&self) -> Option<[f64; 4]> {
        let (x0, y0) = self.from?;
        let (x1, y1) = self.to;
        Some([x0.min(x1), y0.min(y1), (x1 - x0).abs(), (y1 - y0).abs()])
    }
}

/// Starts the loop on `video`, drawing on `overlay`. `drag` is shared with the overlay's mouse handlers.
pub fn start(
    video: HtmlVideoElement,
    overlay: HtmlCanvasElement,
    vision: Vision,
    drag: Rc<RefCell<Drag>>,
    cloud: Rc<RefCell<CloudFeed>>,
) -> Result<(), JsValue> {
    let capture = new_canvas(1, 1)?;
    let inbox = Rc::new(RefCell::new(Inbox::default()));
    let worker = match WorkerLink::start(vision, inbox.clone()) {
        Ok(worker) => Some(worker),
        Err(error) => {
            vision
                .problem
                .set(Some(format!("the inference worker did not start: {error:?}")));
            None
        }
    };
    let state = Rc::new(RefCell::new(LoopState {
        overlay_ctx: context_2d(&overlay, false)?,
        capture_ctx: context_2d(&capture, true)?,
        video,
        overlay,
        capture,
        supervisor: Supervisor::default(),
        settings: vision.settings.get_untracked(),
        worker,
        inbox,
        next_background: Role::Classify,
        vision,
        last_media_time: None,
        rgba: Vec::new(),
        cloud,
    }));
    schedule(state, drag);
    Ok(())
}

/// Registers `callback` for the next video frame (or animation frame).
fn request_frame(video: &HtmlVideoElement, callback: &Function) {
    let rvfc = Reflect::get(video, &"requestVideoFrameCallback".into()).ok();
    match rvfc.and_then(|f| f.dyn_into::<Function>().ok()) {
        Some(rvfc) => {
            let _ = rvfc.call1(video, callback);
        }
        None => {
            if let Some(window) = web_sys::window() {
                let _ = window.request_animation_frame(callback);
            }
        }
    }
}

/// requestVideoFrameCallback's callback: (now, metadata).
type FrameCallback = Closure<dyn FnMut(f64, JsValue)>;

fn schedule(state: Rc<RefCell<LoopState>>, drag: Rc<RefCell<Drag>>) {
    let slot: Rc<RefCell<Option<FrameCallback>>> = Rc::new(RefCell::new(None));
    let again = slot.clone();
    let video = state.borrow().video.clone();
    let video_for_first = video.clone();
    *slot.borrow_mut() = Some(Closure::new(move |_now: f64, metadata: JsValue| {
        let field = |name: &str| {
            Reflect::get(&metadata, &name.into())
                .ok()
                .and_then(|v| v.as_f64())
        };
        let (media_time, presented) = (field("mediaTime"), field("presentationTime"));
        {
            let mut state = state.borrow_mut();
            if let Err(error) = state.process(media_time, presented, &drag) {
                state
                    .vision
                    .problem
                    .set(Some(format!("frame processing: {error:?}")));
            }
        }
        if let Some(callback) = again.borrow().as_ref() {
            request_frame(&video, callback.as_ref().unchecked_ref());
        }
    }));
    if let Some(callback) = slot.borrow().as_ref() {
        request_frame(&video_for_first, callback.as_ref().unchecked_ref());
    }
    // The closure holds itself through `slot` and lives as long as the page.
    std::mem::forget(slot);
}

impl LoopState {
    fn process(
        &mut self,
        media_time: Option<f64>,
        presented_ms: Option<f64>,
        drag: &Rc<RefCell<Drag>>,
    ) -> Result<(), JsValue> {
        let vision = self.vision;
        let (width, height) = (self.video.video_width(), self.video.video_height());
        let media_time = media_time.or_else(|| Some(self.video.current_time()));
        if width == 0 || height == 0 || !vision.running.get_untracked() {
            return Ok(());
        }
        // requestAnimationFrame fallback: skip repaints without a new video frame.
        if presented_ms.is_none() && media_time == self.last_media_time {
            return Ok(());
        }
        self.last_media_time = media_time;
        let started = now_ms();
        if (self.capture.width(), self.capture.height()) != (width, height) {
            self.capture.set_width(width);
            self.capture.set_height(height);
            self.overlay.set_width(width);
            self.overlay.set_height(height);
            self.supervisor.stop();
            vision.size.set((width, height));
        }
        self.capture_ctx
            .draw_image_with_html_video_element(&self.video, 0.0, 0.0)?;
        // The pixels stay in JS until copied once into the reused wasm buffer; the JS array then goes to
        // the worker as it is (transferred), so a frame is copied once on this thread.
        let image = self
            .capture_ctx
            .get_image_data(0.0, 0.0, f64::from(width), f64::from(height))?;
        let pixels: js_sys::Uint8ClampedArray = Reflect::get(&image, &"data".into())?.dyn_into()?;
        self.rgba.resize(pixels.length() as usize, 0);
        pixels.copy_to(&mut self.rgba);
        let rgba = std::mem::take(&mut self.rgba);
        let captured = now_ms();
        let frame = PackedFrame::new(width as usize, height as usize, PixelFormat::Rgba, &rgba)
            .map_err(|e| JsValue::from_str(&e.to_string()))?;
        let t_s = captured / 1e3;

        let settings = vision.settings.get_untracked();
        if settings != self.settings {
            self.settings = settings;
            self.supervisor
                .retune(&frame, &settings)
                .map_err(|e| e.to_string())?;
        }
        let hand = {
            let mut drag = drag.borrow_mut();
            let rect = drag.done.then(|| drag.rect()).flatten();
            if drag.done {
                *drag = Drag::default();
            }
            rect
        };
        if let Some([x, y, w, h]) = hand.filter(|r| r[2] >= 8.0 && r[3] >= 8.0) {
            let window = Rect::new(x as i32, y as i32, w as i32, h as i32);
            self.supervisor
                .start(&frame, window, Start::Hand, &settings)
                .map_err(|e| e.to_string())?;
        }
        if let Some(people) = self.inbox.borrow_mut().people.take() {
            self.supervisor
                .on_people(&frame, &people, &settings, t_s)
                .map_err(|e| e.to_string())?;
        }
        let stepped = self.supervisor.step(&frame, now_ms).map_err(|e| e.to_string())?;
        let tracked = now_ms();

        if let Some(worker) = self.worker.as_ref().filter(|w| !w.busy()) {
            let roles = if self.supervisor.wants_detection(t_s) && vision.model_ready(Role::Person) {
                vec![Role::Person]
            } else {
                let first = self.next_background;
                self.next_background = if first == Role::Classify {
                    Role::Objects
                } else {
                    Role::Classify
                };
                [first, self.next_background]
                    .into_iter()
                    .filter(|r| vision.model_ready(*r))
                    .take(1)
                    .collect()
            };
            worker.send(&pixels, (width, height), roles, settings.threshold);
        }

        {
            // The 3D view's cloud, when it has drawn the last one (never more than it can show).
            let mut feed = self.cloud.borrow_mut();
            if feed.keep_frame {
                feed.frame_rgba.clear();
                feed.frame_rgba.extend_from_slice(&rgba);
                feed.frame_size = (width as usize, height as usize);
            }
            if feed.wanted && !feed.fresh {
                let built = now_ms();
                let CloudFeed { cloud, stride, .. } = &mut *feed;
                if cobotsense_core::cloud::pseudo_depth(&frame, *stride, cloud).is_ok() {
                    feed.build_ms = now_ms() - built;
                    feed.captured_ms = started;
                    feed.fresh = true;
                }
            }
        }
        let track = stepped.map(|(view, _)| view);
        let (people, objects, labels) = (
            vision.people.get_untracked(),
            vision.objects.get_untracked(),
            vision.labels.get_untracked(),
        );
        let show_prob = vision.show_backprojection.get_untracked();
        let scene = Scene {
            track: track.as_ref(),
            people: &people,
            objects: &objects,
            labels: &labels,
            dragging: drag.borrow().rect(),
            backprojection: self.supervisor.probability().filter(|_| show_prob),
        };
        overlay::draw(&self.overlay_ctx, (width, height), &scene)?;
        let finished = now_ms();

        vision.stats.update(|stats| {
            stats.frame(t_s);
            stats.record("capture", captured - started);
            if let Some((_, times)) = stepped {
                stats.record("backproject", times.backproject_ms);
                stats.record("camshift", times.camshift_ms);
            }
            stats.record("overlay", finished - tracked);
            stats.record("main_thread", finished - started);
            if let Some(presented) = presented_ms {
                stats.record_latency(finished - presented);
            }
        });
        self.rgba = rgba;
        vision.track.set(track);
        vision.media_time.set(media_time);
        vision.frame.update(|n| *n += 1);
        Ok(())
    }
}
