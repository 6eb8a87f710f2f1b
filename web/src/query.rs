//! The page URL's query parameters (`?bridge=HOST:PORT`, `?workers=1`; docs/camera.md, docs/protocol.md).

/// The value of `?name=` in the page's URL, if given.
pub fn param(name: &str) -> Option<String> {
    let search = web_sys::window()?.location().search().ok()?;
    web_sys::UrlSearchParams::new_with_str(&search).ok()?.get(name)
}
