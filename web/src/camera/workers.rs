//! The page's inference workers. With two, the person detector runs alone in one (it starts and
//! restarts the track, and never waits behind the other models) and the classifier and the object
//! detector in turn in the other; with one, the three share it. Both layouts run one
//! `WebAssembly.Module`: the page compiles the worker's wasm once (`WebAssembly.compileStreaming`, off the
//! page's thread) and posts it to each worker.
//!
//! Two workers where the browser reports at least [`TWO_WORKERS_FROM_CORES`] cores, else one:
//! measured on 2 cores (`scripts/bench_workers.sh`, BENCHMARKS.md), the second worker gave the classifier
//! and the object detector 0-20 % more runs but made the person detector 1.2-1.6x slower (its runs
//! overlap the other worker's, and the browser's own threads need the cores too). `?workers=1` or
//! `?workers=2` in the page's URL chooses.

use std::cell::RefCell;
use std::rc::Rc;

use cobotsense_core::worker_protocol::Role;
use js_sys::WebAssembly;
use wasm_bindgen::prelude::*;
use wasm_bindgen_futures::JsFuture;

use super::signals::Vision;
use super::worker_link::{Inbox, WorkerLink};

/// The worker's wasm, relative to the page (`scripts/build-web.sh` puts it there).
const WORKER_WASM: &str = "pkg/cobotsense_worker_bg.wasm";
/// The person detector's worker runs this role only.
const PERSON_ROLES: &[Role] = &[Role::Person];
/// The other worker's roles, run in turn.
const SCENE_ROLES: &[Role] = &[Role::Classify, Role::Objects];
/// The fewest cores (`navigator.hardwareConcurrency`) for which the page starts two workers by default.
const TWO_WORKERS_FROM_CORES: f64 = 4.0;

/// How many workers: `?workers=1` / `?workers=2`, else by the browser's core count.
fn two_workers() -> bool {
    match crate::query::param("workers").as_deref() {
        Some("1") => false,
        Some("2") => true,
        _ => {
            web_sys::window().is_some_and(|w| w.navigator().hardware_concurrency() >= TWO_WORKERS_FROM_CORES)
        }
    }
}

pub struct Workers {
    /// The person detector's worker.
    pub person: Rc<WorkerLink>,
    /// The classifier's and the object detector's worker (with `?workers=1`, the same one).
    pub scene: Rc<WorkerLink>,
}

impl Workers {
    /// Starts the workers (one or two: [`two_workers`]); they wait for [`Workers::give_module`].
    pub fn start(vision: Vision, inbox: Rc<RefCell<Inbox>>) -> Result<Self, JsValue> {
        if !two_workers() {
            let all = Rc::new(WorkerLink::start("cobotsense models", &Role::ALL, vision, inbox)?);
            return Ok(Self {
                person: all.clone(),
                scene: all,
            });
        }
        let person = WorkerLink::start("cobotsense person detector", PERSON_ROLES, vision, inbox.clone())?;
        let scene = WorkerLink::start("cobotsense classifier and objects", SCENE_ROLES, vision, inbox)?;
        Ok(Self {
            person: Rc::new(person),
            scene: Rc::new(scene),
        })
    }

    /// Whether one worker runs every role.
    pub fn shared(&self) -> bool {
        Rc::ptr_eq(&self.person, &self.scene)
    }

    /// Each worker once.
    fn links(&self) -> Vec<&WorkerLink> {
        if self.shared() {
            vec![&self.person]
        } else {
            vec![&self.person, &self.scene]
        }
    }

    /// Compiles the workers' wasm and hands it to each; where it cannot be had, their roles fail saying why.
    pub async fn give_module(&self) {
        match compile(WORKER_WASM).await {
            Ok(module) => self.links().iter().for_each(|link| link.give_module(&module)),
            Err(message) => {
                let message = format!("the inference worker's wasm {WORKER_WASM}: {message}");
                self.links().iter().for_each(|link| link.fail(&message));
            }
        }
    }
}

/// `url` fetched and compiled as it streams in, as a `WebAssembly.Module`.
async fn compile(url: &str) -> Result<JsValue, String> {
    let window = web_sys::window().ok_or("no window")?;
    let response = window.fetch_with_str(url);
    JsFuture::from(WebAssembly::compile_streaming(&response))
        .await
        .map_err(|error| {
            error
                .dyn_ref::<js_sys::Error>()
                .map_or_else(|| format!("{error:?}"), |e| String::from(e.message()))
        })
}
