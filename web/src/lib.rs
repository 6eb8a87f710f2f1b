//! cobotsense-web: the page a user opens. Leptos CSR app, compiled to wasm32.
//!
//! `connection`, `live` and `plot` are plain state and maths (native-testable); the UI and browser glue,
//! and the live state as the page's signals (`live::Live`), only exist on wasm32.

pub mod cells;
pub mod cloud_view;
pub mod connection;
pub mod lab;
pub mod live;
pub mod plot;
pub mod safety_feed;
pub mod tracking;
pub mod vision_stats;

#[cfg(target_arch = "wasm32")]
mod app;
#[cfg(target_arch = "wasm32")]
mod bridge_socket;
#[cfg(target_arch = "wasm32")]
mod camera;
#[cfg(target_arch = "wasm32")]
mod canvas;
#[cfg(target_arch = "wasm32")]
mod clock;
#[cfg(target_arch = "wasm32")]
mod download;
#[cfg(target_arch = "wasm32")]
mod experiment_feed;
#[cfg(target_arch = "wasm32")]
mod panels;
#[cfg(target_arch = "wasm32")]
mod query;
#[cfg(target_arch = "wasm32")]
mod test_hook;
#[cfg(target_arch = "wasm32")]
mod video_source;

#[cfg(target_arch = "wasm32")]
pub use app::{App, ConnectionBadge};

/// Entry point: mounts the app on `<body>` when the wasm module loads, except on a benchmark page
/// (`<body data-cobotsense-bench>`, which uses `cloud_view::bench::CloudBench` alone).
#[cfg(target_arch = "wasm32")]
#[wasm_bindgen::prelude::wasm_bindgen(start)]
pub fn start() {
    console_error_panic_hook::set_once();
    let bench_page = web_sys::window()
        .and_then(|w| w.document())
        .and_then(|d| d.body())
        .is_some_and(|body| body.has_attribute("data-cobotsense-bench"));
    if !bench_page {
        leptos::mount::mount_to_body(App);
    }
}
