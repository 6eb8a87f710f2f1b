//! The worker's browser side: message loop, fetching models with progress, posting results.

use std::cell::RefCell;
use std::rc::Rc;

use cobotsense_core::models::card::LabelSource;
use cobotsense_core::models::{Labels, ModelCard, Profile};
use cobotsense_core::worker_protocol::{FromWorker, ModelState, Role, ToWorker};
use js_sys::{Object, Reflect, Uint8Array};
use wasm_bindgen::JsCast;
use wasm_bindgen::prelude::*;
use wasm_bindgen_futures::JsFuture;
use web_sys::{DedicatedWorkerGlobalScope, MessageEvent, ReadableStreamDefaultReader, Response};

use crate::engine::Engine;

fn scope() -> DedicatedWorkerGlobalScope {
    js_sys::global().unchecked_into()
}

fn now_ms() -> f64 {
    scope().performance().map_or(0.0, |p| p.now())
}

fn post(message: &FromWorker) {
    let Ok(json) = serde_json::to_string(message) else {
        return;
    };
    let object = Object::new();
    Reflect::set(&object, &"json".into(), &json.into()).ok();
    scope().post_message(&object).ok();
}

fn js_error(error: JsValue) -> String {
    error
        .dyn_ref::<js_sys::Error>()
        .map(|e| String::from(e.message()))
        .or_else(|| error.as_string())
        .unwrap_or_else(|| format!("{error:?}"))
}

async fn response(url: &str) -> Result<Response, String> {
    let response: Response = JsFuture::from(scope().fetch_with_str(url))
        .await
        .map_err(|e| format!("{url}: {}", js_error(e)))?
        .dyn_into()
        .map_err(|_| format!("{url}: not a response"))?;
    if !response.ok() {
        return Err(format!(
            "{url}: HTTP {} {}",
            response.status(),
            response.status_text()
        ));
    }
    Ok(response)
}

async fn text(url: &str) -> Result<String, String> {
    let promise = response(url).await?.text().map_err(js_error)?;
    JsFuture::from(promise)
        .await
        .map_err(js_error)?
        .as_string()
        .ok_or_else(|| format!("{url}: not text"))
}

/// The body of `url`, telling `progress` (received, total) about every few hundred KB.
async fn bytes(url: &str, progress: impl Fn(u64, Option<u64>)) -> Result<Vec<u8>, String> {
    let response = response(url).await?;
    let total = response
        .headers()
        .get("content-length")
        .ok()
        .flatten()
        .and_then(|v| v.parse::<u64>().ok());
    let Some(body) = response.body() else {
        return Ok(Vec::new());
    };
    let reader: ReadableStreamDefaultReader = body.get_reader().unchecked_into();
    let mut bytes = Vec::with_capacity(total.unwrap_or(0) as usize);
    let mut reported = 0u64;
    loop {
        let chunk = JsFuture::from(reader.read())
            .await
            .map_err(|e| format!("{url}: {}", js_error(e)))?;
        if Reflect::get(&chunk, &"done".into())
            .ok()
            .and_then(|d| d.as_bool())
            == Some(true)
        {
            break;
        }
        let value: Uint8Array = Reflect::get(&chunk, &"value".into())
            .map_err(js_error)?
            .unchecked_into();
        let start = bytes.len();
        bytes.resize(start + value.length() as usize, 0);
        value.copy_to(&mut bytes[start..]);
        if bytes.len() as u64 - reported > 512 * 1024 {
            reported = bytes.len() as u64;
            progress(reported, total);
        }
    }
    progress(bytes.len() as u64, total);
    Ok(bytes)
}

/// `card_url` resolved against itself: the files a card names sit beside it.
fn beside(card_url: &str, file: &str) -> String {
    match card_url.rfind('/') {
        Some(slash) => format!("{}/{file}", &card_url[..slash]),
        None => file.to_owned(),
    }
}

async fn load(engine: Rc<RefCell<Engine>>, role: Role, card_url: String) -> Result<ModelState, String> {
    let state = |state| post(&FromWorker::Model { role, state });
    let started = now_ms();
    let card = ModelCard::from_json(&text(&card_url).await?).map_err(|e| format!("{card_url}: {e}"))?;
    let labels_text = match &card.labels {
        LabelSource::File(file) => Some(text(&beside(&card_url, file)).await?),
        LabelSource::Inline(_) => None,
    };
    let labels = Labels::from_source(&card.labels, labels_text.as_deref()).map_err(|e| e.to_string())?;
    let onnx = bytes(&beside(&card_url, &card.file), |received, total| {
        state(ModelState::Downloading { received, total })
    })
    .await?;
    let downloaded = now_ms();
    state(ModelState::Compiling);
    let name = engine
        .borrow_mut()
        .load(role, &card, &onnx, labels)
        .map_err(|e| format!("{}: {e}", beside(&card_url, &card.file)))?;
    Ok(ModelState::Ready {
        name,
        download_ms: downloaded - started,
        compile_ms: now_ms() - downloaded,
    })
}

fn handle(engine: &Rc<RefCell<Engine>>, event: &MessageEvent) {
    let data = event.data();
    let message = Reflect::get(&data, &"json".into())
        .ok()
        .and_then(|j| j.as_string())
        .and_then(|j| serde_json::from_str::<ToWorker>(&j).ok());
    match message {
        Some(ToWorker::Load { role, card_url }) => {
            let engine = engine.clone();
            wasm_bindgen_futures::spawn_local(async move {
                let state = load(engine, role, card_url)
                    .await
                    .unwrap_or_else(|message| ModelState::Failed { message });
                post(&FromWorker::Model { role, state });
            });
        }
        Some(ToWorker::Frame {
            id,
            width,
            height,
            layout,
            roles,
            threshold,
        }) => {
            let pixels = Reflect::get(&data, &"pixels".into())
                .map(|p| Uint8Array::new(&p).to_vec())
                .unwrap_or_default();
            let result =
                engine
                    .borrow_mut()
                    .run(id, (width, height), (layout, &pixels), &roles, threshold, now_ms);
            post(&result);
        }
        Some(ToWorker::Profile { role, runs }) => {
            let (profile, problem) = match engine.borrow().profile(role, runs, now_ms) {
                Ok(profile) => (profile, None),
                Err(problem) => (Profile::default(), Some(problem)),
            };
            post(&FromWorker::Profile {
                role,
                kinds: profile.kinds,
                slowest: profile.slowest,
                problem,
            });
        }
        None => web_sys::console::warn_1(&"cobotsense worker: a message it does not understand".into()),
    }
}

#[wasm_bindgen(start)]
pub fn start() {
    console_error_panic_hook::set_once();
    let engine = Rc::new(RefCell::new(Engine::default()));
    let on_message =
        Closure::<dyn FnMut(MessageEvent)>::new(move |event: MessageEvent| handle(&engine, &event));
    scope().set_onmessage(Some(on_message.as_ref().unchecked_ref()));
    // The handler lives as long as the worker.
    on_message.forget();
    post(&FromWorker::Ready);
}
