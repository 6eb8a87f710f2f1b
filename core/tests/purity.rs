//! Guard: `core` stays pure. It must never pull in a platform crate, on wasm32 or natively, so the
//! maths stays testable and identical in the bridge and the browser. Based on `cargo tree`.
#![cfg(not(target_arch = "wasm32"))]
#![cfg(test)]

use std::process::Command;

const FORBIDDEN: &[&str] = &["web-sys", "wgpu", "leptos", "tokio", "serialport"];

fn dependency_names(target: &str) -> Vec<String> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let output = Command::new(cargo)
        .args([
            "tree",
            "-p",
            "cobotsense-core",
            "--edges",
            "normal,build",
            "--prefix",
            "none",
        ])
        .args(["--format", "{p}", "--target", target])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("cargo tree runs");
    assert!(
        output.status.success(),
        "cargo tree failed: {}",
        String::from_utf8_lossy(&output.stderr)
    );
    let tree = String::from_utf8(output.stdout).expect("cargo tree prints UTF-8");
    tree.lines()
        .filter_map(|line| line.split_whitespace().next())
        .map(str::to_owned)
        .collect()
}

fn assert_pure(target: &str) {
    let names = dependency_names(target);
    assert!(
        names.iter().any(|name| name == "cobotsense-core"),
        "cargo tree listed nothing: {names:?}"
    );
    let leaked: Vec<&String> = names
        .iter()
        .filter(|name| FORBIDDEN.contains(&name.as_str()))
        .collect();
    assert!(
        leaked.is_empty(),
        "cobotsense-core depends on {leaked:?} for {target}; keep it pure"
    );
}

#[test]
fn core_has_no_platform_dependencies_on_wasm32() {
    assert_pure("wasm32-unknown-unknown");
}

#[test]
fn core_has_no_platform_dependencies_natively() {
    assert_pure("x86_64-unknown-linux-gnu");
}
