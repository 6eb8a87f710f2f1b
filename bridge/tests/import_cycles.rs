//! Guard: the modules of each crate import in one direction. A module is a file (`a/mod.rs` is `a`,
//! `a/b.rs` is `a::b`); an edge is any `crate::` or `super::` path in it, in a `use` or inline,
//! outside `mod tests` (and outside files that are test modules); a path from a module into its own
//! descendants does not count (a parent re-exporting its children is how Rust modules are built).
//! The test fails on any cycle of such edges and names one, e.g. `cli -> config -> cli`.
#![cfg(test)]

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// The crates' source roots, relative to the workspace.
const CRATES: [&str; 4] = ["core/src", "bridge/src", "web/src", "web/worker/src"];

type Module = Vec<String>;

#[test]
fn no_crate_has_an_import_cycle_between_its_modules() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let mut report = Vec::new();
    for source in CRATES {
        let graph = crate_graph(&root.join(source));
        assert!(graph.len() >= 2, "{source}: only {} modules found", graph.len());
        for cycle in cycles(&graph) {
            report.push(format!("{source}: {cycle}"));
        }
    }
    assert!(
        report.is_empty(),
        "import cycles between modules (break each by moving the shared item down a layer):\n{}",
        report.join("\n")
    );
}

#[test]
fn the_scanner_sees_use_trees_inline_paths_and_skips_tests() {
    let text = r#"
        //! docs mention crate::nowhere
        use crate::{alpha::One, beta::{Two, gamma}};
        use super::delta::*;
        fn f() { let s = "crate::in_a_string"; crate::epsilon::run(); }
        #[cfg(test)]
        mod tests { use crate::zeta::Z; }
    "#;
    let module: Module = vec!["m".into(), "n".into()];
    let found: Vec<String> = paths(&strip(text), &module)
        .into_iter()
        .map(|p| p.join("::"))
        .collect();
    assert_eq!(
        found,
        [
            "alpha::One",
            "beta::Two",
            "beta::gamma",
            "m::delta",
            "epsilon::run"
        ]
    );
}

/// Module -> the modules it imports, for one crate.
fn crate_graph(source_root: &Path) -> BTreeMap<Module, BTreeSet<Module>> {
    let files = rust_files(source_root);
    let modules: BTreeSet<Module> = files.iter().map(|f| module_of(source_root, f)).collect();
    let mut graph = BTreeMap::new();
    for file in &files {
        let module = module_of(source_root, file);
        if module.last().is_some_and(|name| name == "tests") {
            continue;
        }
        let text = std::fs::read_to_string(file).unwrap_or_else(|e| panic!("{}: {e}", file.display()));
        let targets: BTreeSet<Module> = paths(&strip(&text), &module)
            .into_iter()
            .filter_map(|path| longest_module_prefix(&modules, &path))
            .filter(|target| !target.starts_with(&module))
            .collect();
        graph.insert(module, targets);
    }
    graph
}

fn rust_files(dir: &Path) -> Vec<PathBuf> {
    let mut files = Vec::new();
    let entries = std::fs::read_dir(dir).unwrap_or_else(|e| panic!("{}: {e}", dir.display()));
    for entry in entries.flatten() {
        let path = entry.path();
        if path.is_dir() {
            files.extend(rust_files(&path));
        } else if path.extension().is_some_and(|e| e == "rs") {
            files.push(path);
        }
    }
    files.sort();
    files
}

/// `a/b.rs` -> `[a, b]`, `a/mod.rs` -> `[a]`, `lib.rs` / `main.rs` -> `[]`.
fn module_of(source_root: &Path, file: &Path) -> Module {
    let relative = file
        .strip_prefix(source_root)
        .expect("file under its source root");
    let mut segments: Module = relative
        .with_extension("")
        .components()
        .map(|c| c.as_os_str().to_string_lossy().into_owned())
        .collect();
    if matches!(segments.last().map(String::as_str), Some("mod")) {
        segments.pop();
    }
    if segments.len() == 1 && matches!(segments[0].as_str(), "lib" | "main") {
        segments.clear();
    }
    segments
}

fn longest_module_prefix(modules: &BTreeSet<Module>, path: &[String]) -> Option<Module> {
    (0..=path.len())
        .rev()
        .map(|n| path[..n].to_vec())
        .find(|prefix| modules.contains(prefix))
}

/// The source without comments, string and char literals, and `mod tests { ... }` blocks.
fn strip(text: &str) -> String {
    let chars: Vec<char> = text.chars().collect();
    let mut out = String::with_capacity(text.len());
    let mut i = 0;
    while i < chars.len() {
        let rest = &chars[i..];
        if rest.starts_with(&['/', '/']) {
            while i < chars.len() && chars[i] != '\n' {
                i += 1;
            }
        } else if rest.starts_with(&['/', '*']) {
            let mut depth = 0;
            while i < chars.len() {
                if chars[i..].starts_with(&['/', '*']) {
                    depth += 1;
                    i += 2;
                } else if chars[i..].starts_with(&['*', '/']) {
                    depth -= 1;
                    i += 2;
                    if depth == 0 {
                        break;
                    }
                } else {
                    i += 1;
                }
            }
        } else if let Some(end) = raw_string_end(&chars, i) {
            out.push_str("\"\"");
            i = end;
        } else if chars[i] == '"' {
            i += 1;
            while i < chars.len() && chars[i] != '"' {
                i += if chars[i] == '\\' { 2 } else { 1 };
            }
            out.push_str("\"\"");
            i += 1;
        } else if chars[i] == '\'' && char_literal_end(&chars, i).is_some() {
            i = char_literal_end(&chars, i).unwrap_or(i + 1);
            out.push_str("' '");
        } else {
            out.push(chars[i]);
            i += 1;
        }
    }
    without_test_modules(&out)
}

/// Where a raw string literal (`r"..."`, `r#"..."#`, `br"..."`) starting at `start` ends.
fn raw_string_end(chars: &[char], start: usize) -> Option<usize> {
    let previous_is_ident = start > 0 && (chars[start - 1].is_alphanumeric() || chars[start - 1] == '_');
    let mut i = start;
    if chars.get(i) == Some(&'b') {
        i += 1;
    }
    if previous_is_ident || chars.get(i) != Some(&'r') {
        return None;
    }
    i += 1;
    let hashes = chars[i..].iter().take_while(|&&c| c == '#').count();
    i += hashes;
    if chars.get(i) != Some(&'"') {
        return None;
    }
    i += 1;
    while i < chars.len() {
        if chars[i] == '"' && chars[i + 1..].iter().take(hashes).filter(|&&c| c == '#').count() == hashes {
            return Some(i + 1 + hashes);
        }
        i += 1;
    }
    Some(chars.len())
}

/// Where a char literal (`'a'`, `'\n'`, `'\u{1F600}'`) starting at `start` ends; `None` for a
/// lifetime or label.
fn char_literal_end(chars: &[char], start: usize) -> Option<usize> {
    match chars.get(start + 1)? {
        '\\' => {
            // The escaped character, then the closing quote (`'\''`, `'\n'`, `'\u{1F600}'`).
            let close = chars.get(start + 3..)?.iter().position(|&c| c == '\'')?;
            Some(start + 3 + close + 1)
        }
        _ if chars.get(start + 2) == Some(&'\'') => Some(start + 3),
        _ => None,
    }
}

fn without_test_modules(text: &str) -> String {
    let mut out = text.to_owned();
    while let Some(at) = find_word(&out, "mod tests") {
        let after = &out[at + "mod tests".len()..];
        let trimmed = after.trim_start();
        if !trimmed.starts_with('{') {
            // `mod tests;`: the file is skipped as a test module; drop the declaration only.
            let end = at + "mod tests".len() + after.find(';').map_or(0, |p| p + 1);
            out.replace_range(at..end, "");
            continue;
        }
        let open = at + "mod tests".len() + (after.len() - trimmed.len());
        let mut depth = 0;
        let mut close = out.len();
        for (offset, c) in out[open..].char_indices() {
            match c {
                '{' => depth += 1,
                '}' => {
                    depth -= 1;
                    if depth == 0 {
                        close = open + offset + 1;
                        break;
                    }
                }
                _ => {}
            }
        }
        out.replace_range(at..close, "");
    }
    out
}

fn find_word(text: &str, word: &str) -> Option<usize> {
    text.match_indices(word).map(|(at, _)| at).find(|&at| {
        let before = text[..at].chars().next_back();
        let after = text[at + word.len()..].chars().next();
        !before.is_some_and(is_ident) && !after.is_some_and(is_ident)
    })
}

fn is_ident(c: char) -> bool {
    c.is_alphanumeric() || c == '_'
}

/// Every `crate::`/`super::` path in `text` (stripped), resolved to absolute segments from the crate
/// root, for a file that is `module`.
fn paths(text: &str, module: &Module) -> Vec<Module> {
    let mut found = Vec::new();
    // `use` trees first (they may group: `use crate::{a::X, b::{Y, c}}`), then inline paths in the rest.
    let mut inline_text = String::with_capacity(text.len());
    let mut rest = text;
    while let Some(at) = find_word(rest, "use") {
        inline_text.push_str(&rest[..at]);
        let statement_end = rest[at..].find(';').map_or(rest.len(), |p| at + p);
        for path in expand_use_tree(&rest[at + "use".len()..statement_end]) {
            found.extend(resolve(&path, module));
        }
        rest = &rest[statement_end..];
    }
    inline_text.push_str(rest);
    found.extend(inline_paths(&inline_text, module));
    found
}

/// `crate::{a::X,b::{Y,c}}` -> `crate::a::X`, `crate::b::Y`, `crate::b::c` (segments).
fn expand_use_tree(tree: &str) -> Vec<Vec<String>> {
    let tree = tree.trim();
    let Some(open) = tree.find('{') else {
        return vec![segments(tree)];
    };
    let prefix = segments(&tree[..open]);
    let inner = &tree[open + 1..tree.rfind('}').unwrap_or(tree.len())];
    let mut items = Vec::new();
    let (mut depth, mut start) = (0, 0);
    for (i, c) in inner.char_indices() {
        match c {
            '{' => depth += 1,
            '}' => depth -= 1,
            ',' if depth == 0 => {
                items.push(&inner[start..i]);
                start = i + 1;
            }
            _ => {}
        }
    }
    items.push(&inner[start..]);
    items
        .into_iter()
        .filter(|item| !item.trim().is_empty())
        .flat_map(expand_use_tree)
        .map(|tail| prefix.iter().cloned().chain(tail).collect())
        .collect()
}

/// `a::b::C as D` -> `[a, b, C]` (`self` and globs dropped: they name the module already listed).
fn segments(path: &str) -> Vec<String> {
    let path = path.split_whitespace().next().unwrap_or_default();
    path.split("::")
        .filter(|s| !s.is_empty() && *s != "*" && *s != "self")
        .map(str::to_owned)
        .collect()
}

fn inline_paths(text: &str, module: &Module) -> Vec<Module> {
    let mut found = Vec::new();
    for keyword in ["crate::", "super::"] {
        for (at, _) in text.match_indices(keyword) {
            if text[..at]
                .chars()
                .next_back()
                .is_some_and(|c| is_ident(c) || c == ':' || c == '$')
            {
                continue;
            }
            let path: String = text[at..]
                .chars()
                .take_while(|&c| is_ident(c) || c == ':')
                .collect();
            found.extend(resolve(&segments(&path), module));
        }
    }
    found
}

/// `crate::a::b` / `super::super::c` from `module` -> absolute segments; other paths -> `None`.
fn resolve(path: &[String], module: &Module) -> Option<Module> {
    let first = path.first()?;
    if first == "crate" {
        return Some(path[1..].to_vec());
    }
    if first != "super" {
        return None;
    }
    let supers = path.iter().take_while(|s| *s == "super").count();
    let base = module.len().checked_sub(supers)?;
    Some(module[..base].iter().chain(&path[supers..]).cloned().collect())
}

/// One cycle per strongly connected component with more than one module (Tarjan), as a path that
/// returns to its start, and the component's modules.
fn cycles(graph: &BTreeMap<Module, BTreeSet<Module>>) -> Vec<String> {
    let names: Vec<&Module> = graph.keys().collect();
    let index_of: BTreeMap<&Module, usize> = names.iter().enumerate().map(|(i, m)| (*m, i)).collect();
    let edges: Vec<Vec<usize>> = names
        .iter()
        .map(|m| {
            graph[*m]
                .iter()
                .filter_map(|t| index_of.get(t).copied())
                .collect()
        })
        .collect();
    let components = strongly_connected(&edges);
    components
        .into_iter()
        .filter(|component| component.len() > 1)
        .map(|component| {
            let members: BTreeSet<usize> = component.iter().copied().collect();
            let start = component[0];
            let cycle: Vec<String> = shortest_cycle(&edges, &members, start)
                .into_iter()
                .map(|i| display(names[i]))
                .collect();
            let all: Vec<String> = component.iter().map(|&i| display(names[i])).collect();
            format!("{} (the cycles join: {})", cycle.join(" -> "), all.join(", "))
        })
        .collect()
}

fn display(module: &Module) -> String {
    if module.is_empty() {
        "crate".into()
    } else {
        module.join("::")
    }
}

fn strongly_connected(edges: &[Vec<usize>]) -> Vec<Vec<usize>> {
    struct State<'a> {
        edges: &'a [Vec<usize>],
        index: Vec<Option<usize>>,
        low: Vec<usize>,
        on_stack: Vec<bool>,
        stack: Vec<usize>,
        next: usize,
        components: Vec<Vec<usize>>,
    }
    fn visit(state: &mut State, v: usize) {
        state.index[v] = Some(state.next);
        state.low[v] = state.next;
        state.next += 1;
        state.stack.push(v);
        state.on_stack[v] = true;
        for &w in &state.edges[v] {
            match state.index[w] {
                None => {
                    visit(state, w);
                    state.low[v] = state.low[v].min(state.low[w]);
                }
                Some(index) if state.on_stack[w] => state.low[v] = state.low[v].min(index),
                Some(_) => {}
            }
        }
        if Some(state.low[v]) == state.index[v] {
            let mut component = Vec::new();
            while let Some(w) = state.stack.pop() {
                state.on_stack[w] = false;
                component.push(w);
                if w == v {
                    break;
                }
            }
            component.sort();
            state.components.push(component);
        }
    }
    let n = edges.len();
    let mut state = State {
        edges,
        index: vec![None; n],
        low: vec![0; n],
        on_stack: vec![false; n],
        stack: Vec::new(),
        next: 0,
        components: Vec::new(),
    };
    for v in 0..n {
        if state.index[v].is_none() {
            visit(&mut state, v);
        }
    }
    state.components
}

/// The shortest path from `start` back to itself inside `members` (breadth first).
fn shortest_cycle(edges: &[Vec<usize>], members: &BTreeSet<usize>, start: usize) -> Vec<usize> {
    let mut previous: BTreeMap<usize, usize> = BTreeMap::new();
    let mut queue = std::collections::VecDeque::from([start]);
    while let Some(v) = queue.pop_front() {
        for &w in &edges[v] {
            if !members.contains(&w) {
                continue;
            }
            if w == start {
                let mut path = vec![start];
                let mut at = v;
                while at != start {
                    path.push(at);
                    at = previous[&at];
                }
                path.push(start);
                let last = path.len() - 1;
                path[1..last].reverse();
                return path;
            }
            if let std::collections::btree_map::Entry::Vacant(entry) = previous.entry(w) {
                entry.insert(v);
                queue.push_back(w);
            }
        }
    }
    vec![start]
}
