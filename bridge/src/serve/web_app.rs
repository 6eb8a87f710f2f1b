//! The web app's files over HTTP: embedded in the binary (`build.rs`), or a folder (`--static DIR`),
//! and the models and media folders (`crate::assets`). Precompressed brotli / gzip where the browser
//! asks for it (made at build time, never per request), revalidation by ETag (embedded files) or
//! Last-Modified (folders) so a reload reuses the 20 MB of models, and 404 for what is not there (the
//! app has no client-side routes: a missing model reads as "not found", never as HTML).

use std::path::{Path, PathBuf};

use axum::Router;
use axum::body::Body;
use axum::http::{HeaderMap, HeaderValue, Method, StatusCode, Uri, header};
use axum::response::{IntoResponse, Response};
use axum::routing::MethodRouter;
use tower_http::services::ServeDir;

use crate::assets::AssetKind;

/// One file of the embedded app (see `build.rs`).
pub struct EmbeddedFile {
    /// URL path, e.g. `/pkg/cobotsense_web_bg.wasm`.
    pub path: &'static str,
    /// Strong ETag of the content (quoted); the encodings add a suffix.
    pub etag: &'static str,
    pub identity: &'static [u8],
    pub br: Option<&'static [u8]>,
    pub gzip: Option<&'static [u8]>,
}

mod bundle {
    use super::EmbeddedFile;
    include!(concat!(env!("OUT_DIR"), "/web_app.rs"));
}

/// Every response of ours is revalidated before reuse (304 when unchanged): a rebuilt app or a
/// remade model is never served stale from the browser's cache.
const CACHE_CONTROL: &str = "no-cache";

/// Read size for files from folders.
const FILE_CHUNK_BYTES: usize = 1 << 20;

/// Where the app's own files (page, wasm, JS, styles) come from.
#[derive(Debug, Clone)]
pub enum AppFiles {
    /// `--static DIR`.
    Folder(PathBuf),
    /// Built into this binary.
    Embedded,
    /// Neither: `/` says how to get the app.
    Missing,
}

impl AppFiles {
    /// `--static DIR` when given; else the embedded app; else `./dist` when it holds a built app (the
    /// folder `make web` builds); else missing.
    pub fn choose(static_dir: Option<&Path>) -> Self {
        match static_dir {
            Some(dir) => Self::Folder(dir.to_owned()),
            None if !bundle::FILES.is_empty() => Self::Embedded,
            None if Path::new("dist/index.html").is_file() => Self::Folder("dist".into()),
            None => Self::Missing,
        }
    }

    /// The folder served, if any (the models are also looked for in it).
    pub fn folder(&self) -> Option<&Path> {
        match self {
            Self::Folder(dir) => Some(dir),
            _ => None,
        }
    }

    pub fn describe(&self) -> String {
        match self {
            Self::Folder(dir) => format!("the web app from {}", dir.display()),
            Self::Embedded => format!(
                "the web app built into this binary ({} files)",
                bundle::FILES.len()
            ),
            Self::Missing => "no web app (this binary was built without it)".into(),
        }
    }
}

/// Routes for the app's files and the asset folders, to be merged under `/ws` and `/`.
pub fn routes<S: Clone + Send + Sync + 'static>(
    app: &AppFiles,
    models: Option<&Path>,
    media: Option<&Path>,
) -> Router<S> {
    let mut router = Router::new();
    for (kind, dir) in [(AssetKind::Models, models), (AssetKind::Media, media)] {
        let prefix = format!("/{}", kind.folder());
        router = match dir {
            Some(dir) => router.nest_service(&prefix, folder_service(dir)),
            None => {
                let missing: MethodRouter = axum::routing::any(move || async move { missing_folder(kind) });
                router.nest_service(&prefix, missing)
            }
        };
    }
    let router = match app {
        AppFiles::Folder(dir) => router.fallback_service(folder_service(dir)),
        AppFiles::Embedded => router.fallback(embedded),
        AppFiles::Missing => router.fallback(|| async { not_found() }),
    };
    router.layer(axum::middleware::map_response(revalidate))
}

/// The app's page for `/` (not a WebSocket upgrade).
pub async fn index(app: &AppFiles, method: Method, headers: &HeaderMap) -> Response {
    match app {
        AppFiles::Folder(dir) => {
            let path = dir.join("index.html");
            match tokio::fs::read(&path).await {
                Ok(page) => ([(header::CONTENT_TYPE, "text/html; charset=utf-8")], page).into_response(),
                Err(error) => (
                    StatusCode::NOT_FOUND,
                    format!("cannot read {}: {error}", path.display()),
                )
                    .into_response(),
            }
        }
        AppFiles::Embedded => serve_embedded("/index.html", &method, headers),
        AppFiles::Missing => without_app_page(),
    }
}

fn folder_service(dir: &Path) -> ServeDir {
    // 1 MiB reads (the default is 64 KiB): 20 MB models at loopback speed, in 20 reads.
    ServeDir::new(dir)
        .precompressed_br()
        .precompressed_gzip()
        .with_buf_chunk_size(FILE_CHUNK_BYTES)
}

async fn embedded(method: Method, uri: Uri, headers: HeaderMap) -> Response {
    serve_embedded(uri.path(), &method, &headers)
}

fn serve_embedded(path: &str, method: &Method, headers: &HeaderMap) -> Response {
    if method != Method::GET && method != Method::HEAD {
        return StatusCode::METHOD_NOT_ALLOWED.into_response();
    }
    let path = if path == "/" { "/index.html" } else { path };
    let Some(file) = bundle::FILES.iter().find(|file| file.path == path) else {
        return not_found();
    };
    let accepted = headers
        .get(header::ACCEPT_ENCODING)
        .and_then(|value| value.to_str().ok())
        .unwrap_or("");
    let (encoding, body) = match (file.br, file.gzip) {
        (Some(br), _) if accepts(accepted, "br") => (Some("br"), br),
        (_, Some(gzip)) if accepts(accepted, "gzip") => (Some("gzip"), gzip),
        _ => (None, file.identity),
    };
    let etag = match encoding {
        // A strong ETag names one representation: each encoding has its own.
        Some(encoding) => format!("{}-{encoding}\"", file.etag.trim_end_matches('"')),
        None => file.etag.to_owned(),
    };
    let mut response = if matches_etag(headers, &etag) {
        StatusCode::NOT_MODIFIED.into_response()
    } else {
        let mut response = Response::new(Body::from(body));
        let response_headers = response.headers_mut();
        response_headers.insert(header::CONTENT_TYPE, HeaderValue::from_static(content_type(path)));
        response_headers.insert(header::CONTENT_LENGTH, HeaderValue::from(body.len()));
        if let Some(encoding) = encoding {
            response_headers.insert(header::CONTENT_ENCODING, HeaderValue::from_static(encoding));
        }
        response
    };
    let response_headers = response.headers_mut();
    if let Ok(value) = HeaderValue::from_str(&etag) {
        response_headers.insert(header::ETAG, value);
    }
    if file.br.is_some() || file.gzip.is_some() {
        response_headers.insert(header::VARY, HeaderValue::from_static("accept-encoding"));
    }
    response
}

/// Whether `Accept-Encoding` (e.g. `gzip, deflate, br;q=0.5`) accepts `coding` (q > 0, or `*`).
fn accepts(accept_encoding: &str, coding: &str) -> bool {
    accept_encoding.split(',').any(|item| {
        let mut parts = item.split(';').map(str::trim);
        let name = parts.next().unwrap_or("");
        let refused = parts.any(|parameter| {
            parameter
                .strip_prefix("q=")
                .and_then(|q| q.trim().parse::<f32>().ok())
                .is_some_and(|q| q <= 0.0)
        });
        (name.eq_ignore_ascii_case(coding) || name == "*") && !refused
    })
}

/// `If-None-Match` lists `etag` (or is `*`).
fn matches_etag(headers: &HeaderMap, etag: &str) -> bool {
    headers
        .get_all(header::IF_NONE_MATCH)
        .iter()
        .filter_map(|value| value.to_str().ok())
        .flat_map(|value| value.split(','))
        .map(|tag| tag.trim().trim_start_matches("W/"))
        .any(|tag| tag == etag || tag == "*")
}

fn content_type(path: &str) -> &'static str {
    match path.rsplit_once('.').map(|(_, extension)| extension) {
        Some("html") => "text/html; charset=utf-8",
        Some("js" | "mjs") => "text/javascript; charset=utf-8",
        Some("wasm") => "application/wasm",
        Some("css") => "text/css; charset=utf-8",
        Some("json" | "map") => "application/json",
        Some("txt" | "md") => "text/plain; charset=utf-8",
        Some("svg") => "image/svg+xml",
        Some("png") => "image/png",
        Some("ico") => "image/x-icon",
        Some("webm") => "video/webm",
        _ => "application/octet-stream",
    }
}

async fn revalidate(mut response: Response) -> Response {
    response
        .headers_mut()
        .entry(header::CACHE_CONTROL)
        .or_insert(HeaderValue::from_static(CACHE_CONTROL));
    response
}

fn not_found() -> Response {
    (StatusCode::NOT_FOUND, "not found").into_response()
}

fn missing_folder(kind: AssetKind) -> Response {
    (
        StatusCode::NOT_FOUND,
        format!(
            "no {} folder: make it with {} or name one ({})",
            kind.folder(),
            kind.made_by(),
            crate::assets::describe(kind)
        ),
    )
        .into_response()
}

/// `/` of a binary built without the app: the bridge still streams; this says how to get the page.
const WITHOUT_APP_PAGE: &str = "<!doctype html><meta charset=utf-8><title>cobotsense bridge</title>\
    <h1>cobotsense bridge: running, without the web app</h1>\
    <p>This <code>cobotsense</code> binary was built without the web app. The sensors still stream on \
    <code>/ws</code>, to Foxglove on this address, and to Zenoh and recordings where enabled.</p>\
    <p>To get the page: in the repository, run <code>make web</code>, then \
    <code>scripts/build-bridge.sh</code> (builds the binary with the app inside), or serve the built \
    app with <code>cobotsense bridge --static dist</code>.</p>";

fn without_app_page() -> Response {
    (
        [(header::CONTENT_TYPE, "text/html; charset=utf-8")],
        WITHOUT_APP_PAGE,
    )
        .into_response()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn accept_encoding_is_read_with_q_values() {
        assert!(accepts("gzip, deflate, br, zstd", "br"));
        assert!(accepts("gzip;q=1.0, br;q=0.5", "br"));
        assert!(!accepts("gzip, br;q=0", "br"));
        assert!(accepts("*", "gzip"));
        assert!(!accepts("", "gzip"));
        assert!(!accepts("identity", "br"));
    }

    #[test]
    fn a_binary_without_the_app_says_how_to_get_it() {
        assert_eq!(without_app_page().status(), StatusCode::OK);
        for step in ["make web", "scripts/build-bridge.sh", "--static dist"] {
            assert!(WITHOUT_APP_PAGE.contains(step), "{step}");
        }
        let missing = missing_folder(AssetKind::Models);
        assert_eq!(missing.status(), StatusCode::NOT_FOUND);
    }

    #[test]
    fn content_types_of_the_apps_files() {
        assert_eq!(content_type("/pkg/cobotsense_web_bg.wasm"), "application/wasm");
        assert_eq!(content_type("/worker.js"), "text/javascript; charset=utf-8");
        assert_eq!(content_type("/index.html"), "text/html; charset=utf-8");
        assert_eq!(content_type("/LICENSE"), "application/octet-stream");
    }

    #[test]
    fn if_none_match_lists_and_weak_tags() {
        let mut headers = HeaderMap::new();
        headers.insert(
            header::IF_NONE_MATCH,
            HeaderValue::from_static("\"a\", W/\"b-br\""),
        );
        assert!(matches_etag(&headers, "\"b-br\""));
        assert!(!matches_etag(&headers, "\"b\""));
    }
}
