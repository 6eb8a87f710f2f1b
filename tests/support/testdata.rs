//! The project's test data, `tests/data/` (its README gives each file's source, licence and the tool that
//! made each reference output), for the native tests and benches of every crate (`#[path]`-included).
//! A missing file fails the test and names the command that makes it: nothing is skipped.
#![allow(dead_code)] // each including test uses the part it needs

use std::path::{Path, PathBuf};

/// The command that completes `tests/data/` (derives the Y4M clip, checks every file's sha256).
pub const MAKE: &str = "scripts/testdata.sh";

/// `tests/data/` of this checkout: found above the including crate's manifest folder.
pub fn root() -> PathBuf {
    let manifest = Path::new(env!("CARGO_MANIFEST_DIR"));
    manifest
        .ancestors()
        .map(|folder| folder.join("tests/data"))
        .find(|data| data.join("SHA256SUMS").is_file())
        .unwrap_or_else(|| {
            panic!(
                "no tests/data/SHA256SUMS above {}: this checkout is incomplete",
                manifest.display()
            )
        })
}

/// `tests/data/<relative>`; fails, naming the command that makes it, when the file is missing.
pub fn path(relative: &str) -> PathBuf {
    let path = root().join(relative);
    assert!(
        path.exists(),
        "test data {} is missing: run {MAKE} (tests/data/README.md says what it is)",
        path.display()
    );
    path
}

/// The bytes of `tests/data/<relative>`.
pub fn read(relative: &str) -> Vec<u8> {
    let path = path(relative);
    std::fs::read(&path).unwrap_or_else(|error| panic!("{}: {error}", path.display()))
}

/// The text of `tests/data/<relative>`.
pub fn read_string(relative: &str) -> String {
    String::from_utf8(read(relative)).unwrap_or_else(|_| panic!("tests/data/{relative} is not UTF-8"))
}
