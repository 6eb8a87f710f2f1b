//! Guard: the repository stands alone. The team's machines have a folder of shared material beside the
//! clone; a user's clone never does, so no tracked file may point into it, except the two asset
//! scripts, which may use it as an optional cache (`scripts/models.sh`, `scripts/media.sh`). Test data
//! lives in `tests/data/`, specs in `docs/`.
#![cfg(test)]

use std::path::Path;
use std::process::Command;

/// The files allowed to name the shared folder.
const ASSET_SCRIPTS: [&str; 2] = ["scripts/models.sh", "scripts/media.sh"];

/// The relative path of the shared folder, assembled so that this file does not contain it.
fn needle() -> String {
    ["..", "shared"].join("/")
}

#[test]
fn no_tracked_file_but_the_asset_scripts_names_the_shared_folder() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let listed = Command::new("git")
        .args(["ls-files", "-z"])
        .current_dir(&root)
        .output()
        .expect("git runs (the guard reads the tracked files)");
    assert!(
        listed.status.success(),
        "git ls-files failed: {}",
        String::from_utf8_lossy(&listed.stderr)
    );
    let needle = needle();
    let files: Vec<&str> = std::str::from_utf8(&listed.stdout)
        .expect("UTF-8 file names")
        .split('\0')
        .filter(|name| !name.is_empty())
        .collect();
    assert!(files.len() > 100, "git listed only {} files", files.len());
    let offenders: Vec<String> = files
        .iter()
        .filter(|name| !ASSET_SCRIPTS.contains(name))
        .filter_map(|name| {
            // A tracked file deleted in the work tree is not read (git will report it).
            let bytes = std::fs::read(root.join(name)).ok()?;
            let text = String::from_utf8_lossy(&bytes);
            let lines: Vec<usize> = text
                .lines()
                .enumerate()
                .filter(|(_, line)| line.contains(&needle))
                .map(|(number, _)| number + 1)
                .collect();
            (!lines.is_empty()).then(|| format!("{name}: lines {lines:?}"))
        })
        .collect();
    assert!(
        offenders.is_empty(),
        "these tracked files name {needle}, which a user's clone does not have (copy what is needed \
         into tests/data/ or docs/):\n{}",
        offenders.join("\n")
    );
}
