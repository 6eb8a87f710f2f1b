//! The page's end of the inference worker: starts `worker.js` (a module worker running
//! `cobotsense-worker`), asks it to load the three models, sends it at most one frame at a time and
//! routes its answers to the signals and the frame loop's inbox.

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

/// People found in frame `id`, waiting for the frame loop.
#[derive(Debug, Default)]
pub struct Inbox {
    pub people: Option<Vec<Detection>>,
}

pub struct WorkerLink {
    worker: Worker,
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

impl WorkerLink {
    pub fn start(vision: Vision, inbox: Rc<RefCell<Inbox>>) -> Result<Self, JsValue> {
        let options = WorkerOptions::new();
        options.set_type(WorkerType::Module);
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
                        for role in Role::ALL {
                            let load = ToWorker::Load {
                                role,
                                card_url: card_url(role).into(),
                            };
                            if let Ok(json) = serde_json::to_string(&load) {
                                worker.post_message(&message(&json)).ok();
                            }
                        }
                    }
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
                                    let latency = now_ms() - sent_at_ms.get();
                                    vision.stats.update(|s| s.detect_latency_ms = Some(latency));
                                    vision.people.set(detections.clone());
                                    inbox.borrow_mut().people = Some(detections);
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
            for role in Role::ALL {
                vision.set_model(
                    role,
                    ModelState::Failed {
                        message: text.clone(),
                    },
                );
            }
        });
        worker.set_onerror(Some(on_error.as_ref().unchecked_ref()));
        Ok(Self {
            worker,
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
