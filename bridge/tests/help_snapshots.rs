//! Every `--help` is an interface (users' scripts and docs/cli.md follow it): each is pinned by a
//! snapshot in `bridge/tests/help/` (`cobotsense.txt` for the top level, `NAME.txt` per subcommand).
//! After a deliberate change, `COBOTSENSE_UPDATE_SNAPSHOTS=1 cargo test --test help_snapshots`
//! rewrites them; review the diff.
#![cfg(test)]

use std::path::{Path, PathBuf};
use std::process::Command;

fn snapshots() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/help")
}

fn help(subcommand: Option<&str>) -> String {
    let output = Command::new(env!("CARGO_BIN_EXE_cobotsense"))
        .args(subcommand)
        .arg("--help")
        .output()
        .expect("the binary runs");
    assert!(output.status.success(), "{subcommand:?} --help failed");
    String::from_utf8(output.stdout).expect("UTF-8 help")
}

/// The subcommands `cobotsense --help` lists (the lines under `Commands:`, `help` left out).
fn subcommands(top_level: &str) -> Vec<String> {
    top_level
        .lines()
        .skip_while(|line| !line.starts_with("Commands:"))
        .skip(1)
        .take_while(|line| line.starts_with("  "))
        .filter_map(|line| line.split_whitespace().next())
        .filter(|name| *name != "help")
        .map(str::to_owned)
        .collect()
}

#[test]
fn every_help_text_matches_its_snapshot() {
    let update = std::env::var_os("COBOTSENSE_UPDATE_SNAPSHOTS").is_some();
    let top_level = help(None);
    let names = subcommands(&top_level);
    assert!(names.len() >= 10, "{names:?}");
    let mut changed = Vec::new();
    for (name, text) in std::iter::once(("cobotsense".to_owned(), top_level.clone()))
        .chain(names.iter().map(|name| (name.clone(), help(Some(name)))))
    {
        let path = snapshots().join(format!("{name}.txt"));
        if update {
            std::fs::write(&path, &text).expect("snapshot written");
            continue;
        }
        let pinned = std::fs::read_to_string(&path).unwrap_or_else(|_| {
            panic!(
                "no snapshot {} (run with COBOTSENSE_UPDATE_SNAPSHOTS=1)",
                path.display()
            )
        });
        if pinned != text {
            changed.push(format!(
                "{name}: `cobotsense {name} --help` differs from {}",
                path.display()
            ));
        }
    }
    assert!(changed.is_empty(), "{}", changed.join("\n"));
    // No stale snapshot of a subcommand that is gone.
    let stale: Vec<String> = std::fs::read_dir(snapshots())
        .expect("snapshot folder")
        .flatten()
        .filter_map(|entry| entry.path().file_stem().map(|s| s.to_string_lossy().into_owned()))
        .filter(|stem| stem != "cobotsense" && !names.contains(stem))
        .collect();
    assert!(stale.is_empty(), "snapshots of no subcommand: {stale:?}");
}
