//! Embeds the built web app in the `cobotsense` binary, so a copied binary serves the page.
//!
//! `COBOTSENSE_WEB_DIST=DIR` (set by `scripts/build-bridge.sh`, `make demo` and `make test` after
//! `scripts/build-web.sh`) names the built app; every file under it except `models/` and `media/` (they
//! stay files, found at run time) is embedded with its precompressed `.br` / `.gz` siblings (made at
//! build time by `build-web.sh`) and a content hash for its ETag. Without the variable, or with a folder
//! that has no `index.html`, the binary is built without the app and the bridge says at `/` how to get
//! it. Writes `$OUT_DIR/web_app.rs`: `pub static FILES: &[EmbeddedFile]`.
#![allow(
    clippy::expect_used,
    reason = "a build script fails the build, and its message says why"
)]

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

const DIST_VARIABLE: &str = "COBOTSENSE_WEB_DIST";
/// Folders of the built app that are served from disk, never embedded.
const NOT_EMBEDDED: [&str; 2] = ["models", "media"];

fn main() {
    println!("cargo::rerun-if-env-changed={DIST_VARIABLE}");
    println!("cargo::rerun-if-changed=build.rs");
    let out = PathBuf::from(std::env::var_os("OUT_DIR").expect("cargo sets OUT_DIR"));
    let dist = std::env::var_os(DIST_VARIABLE)
        .filter(|dir| !dir.is_empty())
        .map(PathBuf::from);
    let mut code = String::from("pub static FILES: &[EmbeddedFile] = &[\n");
    match dist {
        Some(dist) if dist.join("index.html").is_file() => {
            println!("cargo::rerun-if-changed={}", dist.display());
            let mut files = Vec::new();
            collect(&dist, &dist, &mut files);
            files.sort();
            for file in &files {
                entry(&dist, file, &mut code);
            }
        }
        Some(dist) => {
            println!("cargo::rerun-if-changed={}", dist.display());
            println!(
                "cargo::warning={DIST_VARIABLE}={} has no index.html: building without the web app",
                dist.display()
            );
        }
        None => {}
    }
    code.push_str("];\n");
    std::fs::write(out.join("web_app.rs"), code).expect("writing OUT_DIR/web_app.rs");
}

/// Every embeddable file under `dir`: not in `models/` or `media/`, not a precompressed sibling.
fn collect(root: &Path, dir: &Path, files: &mut Vec<PathBuf>) {
    let entries = std::fs::read_dir(dir).unwrap_or_else(|e| panic!("reading {}: {e}", dir.display()));
    for entry in entries {
        let path = entry.expect("a folder entry").path();
        let relative = path.strip_prefix(root).expect("under the root");
        if path.is_dir() {
            let top = relative.components().next().and_then(|c| c.as_os_str().to_str());
            if !top.is_some_and(|top| NOT_EMBEDDED.contains(&top)) {
                collect(root, &path, files);
            }
        } else if !matches!(path.extension().and_then(|e| e.to_str()), Some("br" | "gz")) {
            files.push(path);
        }
    }
}

/// One `EmbeddedFile { .. }` line for `file`.
fn entry(root: &Path, file: &Path, code: &mut String) {
    let relative = file.strip_prefix(root).expect("under the root");
    let url_path: String = relative
        .components()
        .map(|c| format!("/{}", c.as_os_str().to_string_lossy()))
        .collect();
    let bytes = std::fs::read(file).unwrap_or_else(|e| panic!("reading {}: {e}", file.display()));
    let sibling = |suffix: &str| {
        let mut name = file.as_os_str().to_owned();
        name.push(suffix);
        let path = PathBuf::from(name);
        // A stale sibling (older than the file) would serve old content: leave it out.
        let fresh = modified(&path).zip(modified(file)).is_some_and(|(s, f)| s >= f);
        match fresh {
            true => format!("Some(include_bytes!({:?}))", path.display().to_string()),
            false => "None".to_owned(),
        }
    };
    writeln!(
        code,
        "    EmbeddedFile {{ path: {url_path:?}, etag: \"\\\"{:016x}\\\"\", identity: include_bytes!({:?}), br: {}, gzip: {} }},",
        fnv1a(&bytes),
        file.display().to_string(),
        sibling(".br"),
        sibling(".gz"),
    )
    .expect("writing to a String");
}

fn modified(path: &Path) -> Option<std::time::SystemTime> {
    std::fs::metadata(path).and_then(|m| m.modified()).ok()
}

/// FNV-1a, 64 bits: a content hash for the ETag (not for security: the bytes are our own build's).
fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |hash, byte| {
        (hash ^ u64::from(*byte)).wrapping_mul(0x0100_0000_01b3)
    })
}
