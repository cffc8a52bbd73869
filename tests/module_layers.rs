//! The library's top-level modules import in one direction: the graph of
//! `crate::MODULE` uses between them has no cycle (docs/design.md, "Layers").
//!
//! The rule is that of `../shared/tools/module-cycles.py`: an edge A -> B is
//! a use of `crate::B` (or `debristrack::B`) in non-test code under
//! `src/A`; test files (`tests*.rs`, `proptests*.rs`, files under a `tests/`
//! folder) and everything after a file's first `#[cfg(test)]` are left out,
//! as are comments, `lib.rs`, `main.rs` and the binary's `cli/`.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// Modules that are not library layers.
const SKIPPED: [&str; 3] = ["lib", "main", "cli"];

fn top_level_modules(src: &Path) -> BTreeSet<String> {
    std::fs::read_dir(src)
        .expect("src/")
        .filter_map(|e| {
            let e = e.ok()?;
            let name = e.file_name().to_string_lossy().into_owned();
            let p = e.path();
            let m = if p.is_dir() {
                name
            } else {
                name.strip_suffix(".rs")?.to_string()
            };
            (!SKIPPED.contains(&m.as_str())).then_some(m)
        })
        .collect()
}

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for e in std::fs::read_dir(dir).expect("a source folder").flatten() {
        let p = e.path();
        if p.is_dir() {
            rust_files(&p, out);
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
}

fn is_test_file(rel: &Path) -> bool {
    let parts: Vec<String> = rel
        .iter()
        .map(|c| c.to_string_lossy().into_owned())
        .collect();
    let name = parts.last().map(String::as_str).unwrap_or("");
    parts[..parts.len() - 1].iter().any(|p| p == "tests")
        || name.starts_with("tests")
        || name.starts_with("proptests")
}

/// The modules named after `crate::` or `debristrack::` in `code`, including
/// those inside a `crate::{a::X, b}` group.
fn named_modules(code: &str, mods: &BTreeSet<String>) -> BTreeSet<String> {
    let mut found = BTreeSet::new();
    for root in ["crate::", "debristrack::"] {
        for (i, _) in code.match_indices(root) {
            let rest = &code[i + root.len()..];
            if let Some(group) = rest.strip_prefix('{') {
                let body = &group[..group.find(';').unwrap_or(group.len())];
                for item in body.split(|c: char| c == ',' || c == '{' || c.is_whitespace()) {
                    let head = item.split("::").next().unwrap_or("");
                    if mods.contains(head) {
                        found.insert(head.to_string());
                    }
                }
            } else {
                let head: String = rest
                    .chars()
                    .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
                    .collect();
                if mods.contains(&head) && rest[head.len()..].starts_with("::") {
                    found.insert(head);
                }
            }
        }
    }
    found
}

fn module_graph(src: &Path) -> BTreeMap<String, BTreeMap<String, PathBuf>> {
    let mods = top_level_modules(src);
    let mut files = Vec::new();
    rust_files(src, &mut files);
    let mut edges: BTreeMap<String, BTreeMap<String, PathBuf>> = BTreeMap::new();
    for p in files {
        let rel = p.strip_prefix(src).expect("under src/").to_path_buf();
        let first = rel.iter().next().expect("a path").to_string_lossy();
        let top = first.strip_suffix(".rs").unwrap_or(&first).to_string();
        if !mods.contains(&top) || is_test_file(&rel) {
            continue;
        }
        let text = std::fs::read_to_string(&p).expect("a source file");
        let code: String = text
            .split("#[cfg(test)]")
            .next()
            .unwrap_or("")
            .lines()
            .filter(|l| !l.trim_start().starts_with("//"))
            .collect::<Vec<_>>()
            .join("\n");
        for target in named_modules(&code, &mods) {
            if target != top {
                edges
                    .entry(top.clone())
                    .or_default()
                    .entry(target)
                    .or_insert_with(|| rel.clone());
            }
        }
    }
    edges
}

/// A cycle through the graph, as `a -> b (file) -> ... -> a`, if any.
fn find_cycle(edges: &BTreeMap<String, BTreeMap<String, PathBuf>>) -> Option<String> {
    fn visit(
        v: &str,
        edges: &BTreeMap<String, BTreeMap<String, PathBuf>>,
        state: &mut BTreeMap<String, u8>,
        path: &mut Vec<String>,
    ) -> Option<String> {
        state.insert(v.to_string(), 1);
        path.push(v.to_string());
        for (w, file) in edges.get(v).into_iter().flatten() {
            match state.get(w.as_str()).copied().unwrap_or(0) {
                1 => {
                    let start = path.iter().position(|p| p == w).unwrap_or(0);
                    let mut text = path[start..].join(" -> ");
                    text.push_str(&format!(" -> {w} (last edge in {})", file.display()));
                    return Some(text);
                }
                0 => {
                    if let Some(c) = visit(w, edges, state, path) {
                        return Some(c);
                    }
                }
                _ => {}
            }
        }
        path.pop();
        state.insert(v.to_string(), 2);
        None
    }
    let mut state = BTreeMap::new();
    for v in edges.keys() {
        if state.get(v.as_str()).copied().unwrap_or(0) == 0 {
            if let Some(c) = visit(v, edges, &mut state, &mut Vec::new()) {
                return Some(c);
            }
        }
    }
    None
}

#[test]
fn top_level_modules_import_in_one_direction() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let edges = module_graph(&src);
    assert!(
        edges.len() > 10,
        "the scan found too few modules: {edges:?}"
    );
    if let Some(c) = find_cycle(&edges) {
        panic!("module cycle: {c}");
    }
}

#[test]
fn a_cycle_is_found_and_named() {
    let mods: BTreeSet<String> = ["a", "b"].map(String::from).into();
    let uses = named_modules("use crate::{a::X, b};\nlet y = debristrack::b::f();", &mods);
    assert_eq!(uses, mods);
    let mut edges: BTreeMap<String, BTreeMap<String, PathBuf>> = BTreeMap::new();
    edges
        .entry("a".into())
        .or_default()
        .insert("b".into(), "a.rs".into());
    assert!(find_cycle(&edges).is_none());
    edges
        .entry("b".into())
        .or_default()
        .insert("a".into(), "b/x.rs".into());
    let c = find_cycle(&edges).expect("a cycle");
    assert!(c.contains("a -> b -> a") && c.contains("b/x.rs"), "{c}");
}
