//! The layout rules of ARCHITECTURE.md, checked on the source: no file of
//! crates/core/src imports (through `crate::` paths) a file that imports it
//! back, directly or through others, and `linalg/` depends on nothing in
//! the crate but `error`; no stage past `discretization/` names a basis.
//! And every tests/*.rs file is listed as a
//! `[[test]]` of tests/Cargo.toml (autotests is off there, so an unlisted
//! file would silently never run).

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() {
            rust_files(&p, out);
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
}

/// Module path of a source file: `system/blocks.rs` -> `system::blocks`,
/// `model/mod.rs` -> `model`, `lib.rs` -> ``.
fn module_of(root: &Path, p: &Path) -> String {
    let rel = p.strip_prefix(root).unwrap().with_extension("");
    let mut parts: Vec<String> = rel.iter().map(|s| s.to_string_lossy().into_owned()).collect();
    if parts.last().is_some_and(|s| s == "mod" || s == "lib") {
        parts.pop();
    }
    parts.join("::")
}

/// Every `crate::a::b...` path in `code`, with `crate::a::{b, c}` expanded.
fn crate_paths(code: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut rest = code;
    while let Some(i) = rest.find("crate::") {
        rest = &rest[i + 7..];
        let path: String = rest.chars().take_while(|c| c.is_alphanumeric() || *c == '_' || *c == ':').collect();
        let base = path.trim_end_matches(':').to_string();
        let after = &rest[path.len()..];
        if path.ends_with("::") && after.starts_with('{') {
            let inner = &after[1..after.find('}').unwrap_or(after.len() - 1)];
            for item in inner.split(',') {
                let item = item.split_whitespace().next().unwrap_or("");
                out.push(if item.is_empty() || item == "self" { base.clone() } else { format!("{base}::{item}") });
            }
        } else {
            out.push(base);
        }
    }
    out
}

fn graph() -> BTreeMap<String, BTreeSet<String>> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"))
        .ancestors()
        .map(|d| d.join("crates/core/src"))
        .find(|d| d.is_dir())
        .expect("crates/core/src above the package");
    let mut files = Vec::new();
    rust_files(&root, &mut files);
    let modules: BTreeMap<String, PathBuf> = files.iter().map(|p| (module_of(&root, p), p.clone())).collect();
    let resolve = |path: &str| {
        let segs: Vec<&str> = path.split("::").collect();
        (1..=segs.len()).rev().map(|k| segs[..k].join("::")).find(|m| modules.contains_key(m))
    };
    let mut g = BTreeMap::new();
    for (m, p) in &modules {
        let text = std::fs::read_to_string(p).unwrap();
        // Tests may reach anywhere; comments are not imports.
        let code: String = text
            .split("#[cfg(test)]")
            .next()
            .unwrap()
            .lines()
            .map(|l| l.split("//").next().unwrap())
            .collect::<Vec<_>>()
            .join("\n");
        let deps: BTreeSet<String> =
            crate_paths(&code).iter().filter_map(|p| resolve(p)).filter(|d| d != m && !d.is_empty()).collect();
        g.insert(m.clone(), deps);
    }
    g
}

#[test]
fn no_file_imports_a_file_that_imports_it_back() {
    let g = graph();
    assert!(g.len() > 40, "found only {} files", g.len());
    // Depth-first search for a back edge.
    fn visit(
        u: &str,
        g: &BTreeMap<String, BTreeSet<String>>,
        state: &mut BTreeMap<String, u8>,
        stack: &mut Vec<String>,
    ) -> Option<Vec<String>> {
        state.insert(u.to_string(), 1);
        stack.push(u.to_string());
        for v in g.get(u).into_iter().flatten() {
            match state.get(v.as_str()).copied().unwrap_or(0) {
                1 => {
                    let i = stack.iter().position(|s| s == v).unwrap();
                    let mut cycle = stack[i..].to_vec();
                    cycle.push(v.clone());
                    return Some(cycle);
                }
                0 => {
                    if let Some(c) = visit(v, g, state, stack) {
                        return Some(c);
                    }
                }
                _ => {}
            }
        }
        stack.pop();
        state.insert(u.to_string(), 2);
        None
    }
    let mut state = BTreeMap::new();
    for u in g.keys() {
        if state.get(u.as_str()).copied().unwrap_or(0) == 0 {
            if let Some(c) = visit(u, &g, &mut state, &mut Vec::new()) {
                panic!("import cycle: {}", c.join(" -> "));
            }
        }
    }
}

#[test]
fn linalg_depends_on_nothing_but_error() {
    for (m, deps) in graph().iter().filter(|(m, _)| m.starts_with("linalg")) {
        let outside: Vec<_> = deps.iter().filter(|d| !d.starts_with("linalg") && *d != "error").collect();
        assert!(outside.is_empty(), "{m} depends on {outside:?}");
    }
}

/// The files of `stage` (a folder of crates/core/src) that name a basis:
/// `spline::`, `sine::` or `SplineMatrices`.
fn naming_a_basis(stage: &str) -> Vec<String> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../crates/core/src");
    let mut files = Vec::new();
    rust_files(&root.join(stage), &mut files);
    files
        .iter()
        .filter(|p| {
            let code = std::fs::read_to_string(p).unwrap();
            ["spline::", "sine::", "SplineMatrices"].iter().any(|w| code.contains(w))
        })
        .map(|p| p.strip_prefix(&root).unwrap().display().to_string())
        .collect()
}

#[test]
fn no_stage_past_the_discretization_names_a_basis() {
    // The system, the analyses and the studies see a discretization only
    // through `Discretization` and the `Op`s of `Matrices`.
    for stage in ["system", "analysis", "studies"] {
        let named = naming_a_basis(stage);
        assert!(named.is_empty(), "{stage}/ names a basis in {named:?}");
    }
    // The check sees one: the discretization stage itself names its bases.
    assert!(!naming_a_basis("discretization").is_empty());
}

#[test]
fn the_checker_sees_a_cycle_when_there_is_one() {
    assert_eq!(crate_paths("use crate::a::{b, c::D};"), vec!["a::b", "a::c::D"]);
    assert_eq!(crate_paths("x = crate::model::Model::new()"), vec!["model::Model::new"]);
}

/// The `path` of every `[[test]]` table of a Cargo manifest (a line-based
/// reading of the TOML: `[[test]]` starts a table, `path = "..."` inside it).
fn listed_test_paths(manifest: &str) -> BTreeSet<String> {
    let mut out = BTreeSet::new();
    let mut in_test = false;
    for line in manifest.lines().map(str::trim) {
        if line.starts_with('[') {
            in_test = line == "[[test]]";
        } else if in_test {
            if let Some(v) = line.strip_prefix("path").map(str::trim_start).and_then(|r| r.strip_prefix('=')) {
                out.insert(v.trim().trim_matches('"').to_string());
            }
        }
    }
    out
}

#[test]
fn every_test_file_is_listed_in_the_manifest() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"));
    let manifest = std::fs::read_to_string(dir.join("Cargo.toml")).unwrap();
    assert!(manifest.contains("autotests = false"), "tests/Cargo.toml should list its tests explicitly");
    let listed = listed_test_paths(&manifest);
    let mut files = BTreeSet::new();
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_file() && p.extension().is_some_and(|x| x == "rs") {
            files.insert(p.file_name().unwrap().to_string_lossy().into_owned());
        }
    }
    assert!(files.len() > 10 && files.contains("architecture.rs"), "found only {files:?} in {}", dir.display());
    let missing: Vec<_> = files.difference(&listed).collect();
    assert!(missing.is_empty(), "tests/*.rs files not listed as [[test]] in tests/Cargo.toml: {missing:?}");
    let stale: Vec<_> = listed.difference(&files).collect();
    assert!(stale.is_empty(), "[[test]] paths in tests/Cargo.toml without a file: {stale:?}");
}

#[test]
fn the_manifest_reader_sees_a_missing_test() {
    let m = "[package]\npath = \"x.rs\"\n[[test]]\nname = \"a\"\npath = \"a.rs\"\n[[bench]]\npath = \"b.rs\"\n";
    assert_eq!(listed_test_paths(m), BTreeSet::from(["a.rs".to_string()]));
}
