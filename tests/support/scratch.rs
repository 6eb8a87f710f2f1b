//! A fresh scratch folder for a test's outputs (`#[path]`-included by the test crates that write files):
//! `cobotsense-<group>-<name>-<pid>` under the temp dir, emptied first.
#![allow(dead_code)] // not every including test writes files

use std::path::PathBuf;

/// The folder, created empty.
pub fn dir(group: &str, name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("cobotsense-{group}-{name}-{}", std::process::id()));
    if let Err(error) = std::fs::remove_dir_all(&dir) {
        // Absent is the usual case; anything else shows when the folder is created.
        assert_eq!(
            error.kind(),
            std::io::ErrorKind::NotFound,
            "cannot empty {}: {error}",
            dir.display()
        );
    }
    std::fs::create_dir_all(&dir).unwrap_or_else(|error| panic!("cannot create {}: {error}", dir.display()));
    dir
}
