//! cobotsense-worker: the page's inference worker. The page starts `worker.js` as a module Web Worker;
//! it loads this wasm, which answers [`ToWorker`] messages with [`FromWorker`] ones: models are fetched
//! (with progress) and compiled once, then each frame message runs the roles it asks for. Inference
//! therefore never blocks the page. `engine` is the pure part; the browser glue is wasm32 only.
//!
//! [`ToWorker`]: cobotsense_core::worker_protocol::ToWorker
//! [`FromWorker`]: cobotsense_core::worker_protocol::FromWorker

pub mod engine;

#[cfg(target_arch = "wasm32")]
mod browser;
