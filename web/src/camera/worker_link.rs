//! The page's end of one inference worker: starts `worker.js` (a module worker running
//! `cobotsense-worker`), hands it the compiled wasm, asks it to load its roles' models, sends it at most
//! one frame at a time and routes its answers to the signals and the frame loop's inbox.

use crate::clock::now_ms;
use std::cell::{Cell, RefCell};
use std::rc::Rc;

use cobotsense_core::models::Detection;
use cobotsense_core::worker_protocol::{FromWorker, ModelState, Outcome, Role, RoleResult, ToWorker};
use js_sys::{Array, Object, Reflect};
use leptos::prelude::*;
use wasm_bindgen::JsCast;
use wasm_bindgen::prelude::*;
use web_sys::{MessageEvent, Worker, WorkerOptions, WorkerType};

use super::capture::Captured;
use super::signals::Vision;

/// The cards the app loads, per role (served from `public/models/`).
pub fn card_url(role: Role) -> &'static str {
    match role {
        Role::Person => "models/person_ssdlite_mbv2.json",
        Role::Classify => "models/efficientnet_lite0.json",
        Role::Objects => "models/ssd_mbv2_oidv4.json",
    }
}

/// Between the frame loop and the workers' answers.
#[derive(Debug, Default)]
pub struct Inbox {
    /// The person detector's latest people, waiting for the frame loop.
    pub people: Option<Vec<Detection>>,
    /// When (page clock, ms) the frame was captured on which the track (or an experiment) began to want a
    /// detection that has not come back yet.
    pub wanted_since_ms: Option<f64>,
}

pub struct WorkerLink {
    worker: Worker,
    /// The roles this worker runs (it loads their models once it is ready).
    roles: &'static [Role],
    vision: Vision,
    /// A frame is in the worker: send no other (the worker never queues up).
    busy: Rc<Cell<bool>>,
    sent_at_ms: Rc<Cell<f64>>,
    next_id: Cell<u64>,
    _on_message: Closure<dyn FnMut(MessageEvent)>,
    _on_error: Closure<dyn FnMut(web_sys::ErrorEvent)>,
}

fn message(json: &str) -> Object {
    let object = Object::new();
    Reflect::set(&object, &"json".into(), &json.into()).ok();
    object
}

/// Marks each of `roles` failed with `message`.
pub fn fail_roles(vision: Vision, roles: &[Role], message: &str) {
    for &role in roles {
        vision.set_model(
            role,
            ModelState::Failed {
                message: message.to_owned(),
            },
        );
    }
}

impl WorkerLink {
    /// Starts a worker named `name` (as the browser's tools show it) for `roles`; it waits for
    /// [`WorkerLink::give_module`].
    pub fn start(
        name: &str,
        roles: &'static [Role],
        vision: Vision,
        inbox: Rc<RefCell<Inbox>>,
    ) -> Result<Self, JsValue> {
        let options = WorkerOptions::new();
        options.set_type(WorkerType::Module);
        options.set_name(name);
        let worker = Worker::new_with_options("worker.js", &options)?;
        let busy = Rc::new(Cell::new(false));
        let sent_at_ms = Rc::new(Cell::new(0.0));
        let on_message = {
            let (worker, busy, sent_at_ms) = (worker.clone(), busy.clone(), sent_at_ms.clone());
            Closure::<dyn FnMut(MessageEvent)>::new(move |event: MessageEvent| {
                let parsed = Reflect::get(&event.data(), &"json".into())
                    .ok()
                    .and_then(|j| j.as_string())
                    .and_then(|j| serde_json::from_str::<FromWorker>(&j).ok());
                match parsed {
                    Some(FromWorker::Ready) => {
                        for &role in roles {
                            let load = ToWorker::Load {
                                role,
                                card_url: card_url(role).into(),
                            };
                            if let Ok(json) = serde_json::to_string(&load) {
                                worker.post_message(&message(&json)).ok();
                            }
                        }
                    }
                    Some(FromWorker::Failed { message }) => fail_roles(vision, roles, &message),
                    Some(FromWorker::Model { role, state }) => vision.set_model(role, state),
                    Some(FromWorker::Result { outcomes, .. }) => {
                        busy.set(false);
                        let t_s = now_ms() / 1e3;
                        for RoleResult {
                            role,
                            outcome,
                            ms,
                            model_ms,
                        } in outcomes
                        {
                            vision.stats.update(|s| {
                                s.model_run((role.name(), role.model_timing()), t_s, ms, model_ms)
                            });
                            vision.last_model_run.set(Some((role, ms)));
                            match (role, outcome) {
                                (Role::Person, Outcome::Detections { detections }) => {
                                    let now = now_ms();
                                    let mut inbox = inbox.borrow_mut();
                                    let wanted_since = inbox.wanted_since_ms.take();
                                    vision.stats.update(|s| {
                                        s.detect_latency_ms = Some(now - sent_at_ms.get());
                                        s.detect_delay_ms = wanted_since.map(|t| now - t);
                                    });
                                    vision.people.set(detections.clone());
                                    inbox.people = Some(detections);
                                }
                                (Role::Objects, Outcome::Detections { detections }) => {
                                    vision.objects.set(detections)
                                }
                                (Role::Classify, Outcome::Labels { labels }) => vision.labels.set(labels),
                                (role, Outcome::Failed { message }) => {
                                    vision.problem.set(Some(format!("{}: {message}", role.name())))
                                }
                                _ => {}
                            }
                        }
                    }
                    // Profiles are asked for by benchmarks, not by this page.
                    Some(FromWorker::Profile { .. }) => {}
                    None => vision.problem.set(Some(
                        "the inference worker sent a message we do not understand".into(),
                    )),
                }
            })
        };
        worker.set_onmessage(Some(on_message.as_ref().unchecked_ref()));
        let on_error = Closure::<dyn FnMut(web_sys::ErrorEvent)>::new(move |event: web_sys::ErrorEvent| {
            let text = format!("the inference worker failed: {}", event.message());
            fail_roles(vision, roles, &text);
        });
        worker.set_onerror(Some(on_error.as_ref().unchecked_ref()));
        Ok(Self {
            worker,
            roles,
            vision,
            busy,
            sent_at_ms,
            next_id: Cell::new(0),
            _on_message: on_message,
            _on_error: on_error,
        })
    }

    pub fn busy(&self) -> bool {
        self.busy.get()
    }

    /// The worker's first message: its compiled wasm, which it instantiates (shared with the page's
    /// other workers: one compile for all). Once running, the worker says it is ready.
    pub fn give_module(&self, module: &JsValue) {
        let object = Object::new();
        Reflect::set(&object, &"module".into(), module).ok();
        if let Err(error) = self.worker.post_message(&object) {
            let message = format!("the inference worker did not take its wasm: {error:?}");
            fail_roles(self.vision, self.roles, &message);
        }
    }

    /// Fails this worker's roles with `message` (its wasm could not be had).
    pub fn fail(&self, message: &str) {
        fail_roles(self.vision, self.roles, message);
    }

    /// Sends a captured frame for `roles`, handing over (transferring, not copying) its JS buffer, which
    /// the caller must not use afterwards; does nothing while a frame is in the worker.
    pub fn send(&self, captured: &Captured, (width, height): (u32, u32), roles: Vec<Role>, threshold: f32) {
        if self.busy.get() || roles.is_empty() {
            return;
        }
        let id = self.next_id.get();
        self.next_id.set(id + 1);
        let frame = ToWorker::Frame {
            id,
            width: width as usize,
            height: height as usize,
            layout: captured.layout,
            roles,
            threshold,
        };
        let Ok(json) = serde_json::to_string(&frame) else {
            return;
        };
        let object = message(&json);
        let buffer = captured.pixels.buffer();
        Reflect::set(&object, &"pixels".into(), &buffer).ok();
        let transfer = Array::of1(&buffer);
        if self.worker.post_message_with_transfer(&object, &transfer).is_ok() {
            self.busy.set(true);
            self.sent_at_ms.set(now_ms());
        }
    }
}
