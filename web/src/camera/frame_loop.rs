//! The per-frame loop on the page's thread (requestVideoFrameCallback, requestAnimationFrame where
//! that is missing): capture the video frame (`capture`: I420 from a video frame, else RGBA from a
//! canvas), step CAMShift, hand each idle inference worker the latest frame (the person detector when
//! the track wants a detection, else the classifier and the object detector in turn; `workers`), draw
//! the overlay and update the numbers. Everything heavy runs in the workers.

use crate::canvas::context_2d;
use crate::clock::now_ms;
use std::cell::RefCell;
use std::rc::Rc;

use cobotsense_core::experiments::tracking_table::on_reference;
use cobotsense_core::models::Detection;
use cobotsense_core::vision::{ColorFrame, PixelFormat, Rect};
use cobotsense_core::worker_protocol::{FrameLayout, Role};
use js_sys::Reflect;
use leptos::prelude::*;
use wasm_bindgen::prelude::*;
use wasm_bindgen_futures::JsFuture;
use web_sys::{CanvasRenderingContext2d, HtmlCanvasElement, HtmlVideoElement};

use super::capture::{self, Capture, Captured, Grab};
use super::overlay::{self, Scene};
use super::signals::Vision;
use super::video_frames::{Rearm, VideoFrameLoop};
use super::worker_link::Inbox;
use super::workers::Workers;
use crate::cloud_view::feed::CloudFeed;
use crate::tracking::{Start, Supervisor, TrackSettings, TrackView};

/// What the loop keeps between frames.
struct LoopState {
    video: HtmlVideoElement,
    overlay: HtmlCanvasElement,
    overlay_ctx: CanvasRenderingContext2d,
    capture: Capture,
    supervisor: Supervisor,
    settings: TrackSettings,
    workers: Option<Rc<Workers>>,
    inbox: Rc<RefCell<Inbox>>,
    /// The frame in the person detector, if one is.
    person_query: Option<PersonQuery>,
    /// Which of the background models runs next when their worker is free.
    next_background: Role,
    vision: Vision,
    last_media_time: Option<f64>,
    /// The frame's bytes (RGBA or I420), reused from frame to frame.
    bytes: Vec<u8>,
    /// Where the 3D view picks up the frame's pseudo-depth cloud.
    cloud: Rc<RefCell<CloudFeed>>,
}

/// A frame sent to the person detector: the track on it, to check the answer against (the answer comes
/// back frames later, when the track has moved on).
#[derive(Debug, Clone, Copy)]
struct PersonQuery {
    /// The track's window on the frame and whether it was lost; `None`: no track.
    track: Option<(Rect, bool)>,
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

/// Starts the loop on `video`, drawing on `overlay`; it runs until the returned loop is dropped. `drag` is
/// shared with the overlay's mouse handlers.
pub fn start(
    video: HtmlVideoElement,
    overlay: HtmlCanvasElement,
    vision: Vision,
    drag: Rc<RefCell<Drag>>,
    cloud: Rc<RefCell<CloudFeed>>,
) -> Result<VideoFrameLoop, JsValue> {
    let inbox = Rc::new(RefCell::new(Inbox::default()));
    let workers = match Workers::start(vision, inbox.clone()) {
        Ok(workers) => {
            let workers = Rc::new(workers);
            let given = workers.clone();
            wasm_bindgen_futures::spawn_local(async move { given.give_module().await });
            Some(workers)
        }
        Err(error) => {
            vision
                .problem
                .set(Some(format!("the inference worker did not start: {error:?}")));
            None
        }
    };
    let state = Rc::new(RefCell::new(LoopState {
        overlay_ctx: context_2d(&overlay, false)?,
        capture: Capture::new()?,
        video,
        overlay,
        supervisor: Supervisor::default(),
        settings: vision.settings.get_untracked(),
        workers,
        inbox,
        person_query: None,
        next_background: Role::Classify,
        vision,
        last_media_time: None,
        bytes: Vec::new(),
        cloud,
    }));
    Ok(schedule(state, drag))
}

fn schedule(state: Rc<RefCell<LoopState>>, drag: Rc<RefCell<Drag>>) -> VideoFrameLoop {
    let video = state.borrow().video.clone();
    VideoFrameLoop::start(video, move |metadata: JsValue, rearm: Rearm| {
        let field = |name: &str| {
            Reflect::get(&metadata, &name.into())
                .ok()
                .and_then(|v| v.as_f64())
        };
        let (media_time, presented) = (field("mediaTime"), field("presentationTime"));
        let problem = |state: &LoopState, error: JsValue| {
            state
                .vision
                .problem
                .set(Some(format!("frame processing: {error:?}")));
        };
        let begun = state.borrow_mut().begin(media_time, presented);
        match begun {
            Ok(None) => rearm.next(),
            Ok(Some((Grab::Now(captured), begun))) => {
                let mut state = state.borrow_mut();
                let resumed = begun.started + begun.capture_ms;
                if let Err(error) = state.finish(captured, begun, resumed, &drag) {
                    problem(&state, error);
                }
                drop(state);
                rearm.next();
            }
            Ok(Some((Grab::Later { copy, pixels, frame }, begun))) => {
                let (state, drag) = (state.clone(), drag.clone());
                wasm_bindgen_futures::spawn_local(async move {
                    let copied = JsFuture::from(copy).await;
                    capture::close(&frame);
                    let resumed = now_ms();
                    let mut state = state.borrow_mut();
                    match copied {
                        Ok(_) => {
                            let captured = Captured {
                                layout: FrameLayout::I420,
                                pixels,
                            };
                            if let Err(error) = state.finish(captured, begun, resumed, &drag) {
                                problem(&state, error);
                            }
                        }
                        // The next frame comes through the canvas.
                        Err(_) => state.capture.video_frame_failed(),
                    }
                    drop(state);
                    rearm.next();
                });
            }
            Err(error) => {
                problem(&state.borrow(), error);
                rearm.next();
            }
        }
    })
}

/// A frame whose capture has started: when, and how long this thread has spent on it so far.
struct Begun {
    started: f64,
    media_time: Option<f64>,
    presented_ms: Option<f64>,
    size: (u32, u32),
    /// This thread's time in the capture call (a video frame's copy then finishes off it).
    capture_ms: f64,
}

impl LoopState {
    /// Starts a new frame's capture, or `None` when there is nothing new to process.
    fn begin(
        &mut self,
        media_time: Option<f64>,
        presented_ms: Option<f64>,
    ) -> Result<Option<(Grab, Begun)>, JsValue> {
        let vision = self.vision;
        let (width, height) = (self.video.video_width(), self.video.video_height());
        let media_time = media_time.or_else(|| Some(self.video.current_time()));
        if width == 0 || height == 0 || !vision.running.get_untracked() {
            return Ok(None);
        }
        // requestAnimationFrame fallback: skip repaints without a new video frame.
        if presented_ms.is_none() && media_time == self.last_media_time {
            return Ok(None);
        }
        self.last_media_time = media_time;
        let started = now_ms();
        if (self.overlay.width(), self.overlay.height()) != (width, height) {
            self.overlay.set_width(width);
            self.overlay.set_height(height);
            self.supervisor.stop();
            self.capture.reset();
            vision.size.set((width, height));
        }
        let grab = self.capture.grab(&self.video, (width, height))?;
        let begun = Begun {
            started,
            media_time,
            presented_ms,
            size: (width, height),
            capture_ms: now_ms() - started,
        };
        Ok(Some((grab, begun)))
    }

    /// The rest of the frame once its bytes are here: into the reused wasm buffer (one copy on this
    /// thread; the JS buffer then goes to the worker as it is, transferred), then tracking and drawing.
    /// `resumed` is when this thread came back to the frame (after a video frame's copy).
    fn finish(
        &mut self,
        captured: Captured,
        begun: Begun,
        resumed: f64,
        drag: &Rc<RefCell<Drag>>,
    ) -> Result<(), JsValue> {
        self.bytes.resize(captured.pixels.length() as usize, 0);
        captured.pixels.copy_to(&mut self.bytes);
        let bytes = std::mem::take(&mut self.bytes);
        let copied = now_ms();
        let (width, height) = (begun.size.0 as usize, begun.size.1 as usize);
        let done = captured
            .layout
            .frame(width, height, &bytes)
            .map_err(|e| JsValue::from_str(&e.to_string()))
            .and_then(|frame| self.track_and_draw(&frame, &captured, &begun, (resumed, copied), drag));
        self.bytes = bytes;
        done
    }

    /// The frame to each idle worker with something to run on it: the person detector when the track
    /// wants a detection (or an experiment wants every one), the next ready background model otherwise.
    /// `captured_ms`: when the frame's capture began (page clock).
    fn hand_to_workers(
        &mut self,
        workers: &Workers,
        captured: &Captured,
        (size, captured_ms): ((u32, u32), f64),
        track: Option<&TrackView>,
        t_s: f64,
    ) {
        let vision = self.vision;
        let threshold = self.settings.threshold;
        let mut sends = Vec::with_capacity(2);
        let wanted = (self.supervisor.wants_detection(t_s) || vision.reference_detections.get_untracked())
            && vision.model_ready(Role::Person);
        if wanted {
            self.inbox.borrow_mut().wanted_since_ms.get_or_insert(captured_ms);
        }
        if !workers.person.busy() && wanted {
            self.person_query = Some(PersonQuery {
                track: track.map(|t| (t.window(), t.lost)),
            });
            sends.push((&workers.person, vec![Role::Person]));
        }
        // With one worker for every role, the person detector may have taken it for this frame.
        let taken = workers.shared() && !sends.is_empty();
        if !workers.scene.busy() && !taken {
            let first = self.next_background;
            self.next_background = if first == Role::Classify {
                Role::Objects
            } else {
                Role::Classify
            };
            let roles: Vec<Role> = [first, self.next_background]
                .into_iter()
                .filter(|r| vision.model_ready(*r))
                .take(1)
                .collect();
            if !roles.is_empty() {
                sends.push((&workers.scene, roles));
            }
        }
        // The frame's buffer goes (transferred) to the last worker; any other gets its own copy.
        let last = sends.len().saturating_sub(1);
        for (n, (worker, roles)) in sends.into_iter().enumerate() {
            if n == last {
                worker.send(captured, size, roles, threshold);
            } else {
                worker.send(&captured.copy(), size, roles, threshold);
            }
        }
    }

    fn track_and_draw(
        &mut self,
        frame: &impl ColorFrame,
        captured: &Captured,
        begun: &Begun,
        (resumed, copied): (f64, f64),
        drag: &Rc<RefCell<Drag>>,
    ) -> Result<(), JsValue> {
        let vision = self.vision;
        let (width, height) = begun.size;
        let t_s = copied / 1e3;
        let capture_ms = begun.capture_ms + (copied - resumed);

        let settings = vision.settings.get_untracked();
        if settings != self.settings {
            self.settings = settings;
            self.supervisor
                .retune(frame, &settings)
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
                .start(frame, window, Start::Hand, &settings)
                .map_err(|e| e.to_string())?;
        }
        let mut track_on_person = None;
        if let Some(people) = self.inbox.borrow_mut().people.take() {
            // Checked against the track of the frame the detector saw, before the answer can restart it.
            let boxes: Vec<Rect> = people.iter().map(Detection::rect).collect();
            track_on_person = self
                .person_query
                .take()
                .and_then(|q| q.track)
                .map(|(window, lost)| on_reference(window, lost, &boxes));
            // Every answer is evidence: one that finds nobody on the track restarts it, whoever asked.
            self.supervisor
                .on_people(frame, &people, &settings, t_s)
                .map_err(|e| e.to_string())?;
        }
        // The back-projection is computed around the search only, unless it is shown.
        let show_prob = vision.show_backprojection.get_untracked();
        let stepped = self
            .supervisor
            .step(frame, show_prob, now_ms)
            .map_err(|e| e.to_string())?;
        let tracked = now_ms();
        let track = stepped.map(|(view, _)| view);

        if let Some(workers) = self.workers.clone() {
            self.hand_to_workers(
                &workers,
                captured,
                (begun.size, begun.started),
                track.as_ref(),
                t_s,
            );
        }

        {
            // The 3D view's cloud, when it has drawn the last one (never more than it can show).
            let mut feed = self.cloud.borrow_mut();
            if feed.keep_frame {
                frame.to_packed(PixelFormat::Rgba, &mut feed.frame_rgba);
                feed.frame_size = (width as usize, height as usize);
            }
            if feed.wanted && !feed.fresh {
                let built = now_ms();
                let CloudFeed { cloud, stride, .. } = &mut *feed;
                if cobotsense_core::cloud::pseudo_depth(frame, *stride, cloud).is_ok() {
                    feed.build_ms = now_ms() - built;
                    feed.captured_ms = begun.started;
                    feed.fresh = true;
                }
            }
        }
        let (people, objects, labels) = (
            vision.people.get_untracked(),
            vision.objects.get_untracked(),
            vision.labels.get_untracked(),
        );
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

        let capture_path = self.capture.path();
        vision.stats.update(|stats| {
            stats.frame(t_s);
            stats.capture_path = Some(capture_path);
            stats.record("capture", capture_ms);
            if let Some((_, times)) = stepped {
                stats.record("backproject", times.backproject_ms);
                stats.record("camshift", times.camshift_ms);
            }
            stats.last_track_ms = stepped.map(|(_, t)| t.backproject_ms + t.camshift_ms);
            stats.track_on_person = track_on_person;
            stats.record("overlay", finished - tracked);
            // This thread's time on the frame: the capture call, then from its return here to now.
            stats.record("main_thread", begun.capture_ms + (finished - resumed));
            if let Some(presented) = begun.presented_ms {
                stats.record_latency(finished - presented);
            }
        });
        vision.track.set(track);
        vision.media_time.set(begun.media_time);
        vision.frame.update(|n| *n += 1);
        Ok(())
    }
}
