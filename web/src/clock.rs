//! The page's monotonic clock (`performance.now()`), ms since the page loaded.

pub fn now_ms() -> f64 {
    web_sys::window()
        .and_then(|w| w.performance())
        .map_or(0.0, |p| p.now())
}
