//! Every repository path named in the documentation exists: in every
//! Markdown file (`*.md`, outside build output) and in every doc comment
//! (`///`, `//!`) of `crates/**/*.rs`. A path is a word like
//! `crates/core/src/error.rs`, `docs/RESULTS.md`, `data/*.csv` or
//! `tests/golden/` whose first folder is one of the repository's top-level
//! folders, or a core module's path like `analysis/search.rs` (first folder
//! a module folder of `crates/core/src`), ending in a file extension or a
//! `/`. Placeholders (`tests/NAME.rs`) and globs with no match count as
//! missing only when no file matches.

use std::path::{Path, PathBuf};

/// Top-level folders a path may start with (resolved from the root, or
/// from the crate of the file that names it: `tests/` in `crates/cli`).
const ROOTS: &[&str] = &["crates", "tests", "docs", "data", "scripts", "python", "examples", "benches", "src"];
/// Module folders of the core (resolved from `crates/core/src`).
const MODULES: &[&str] = &["analysis", "discretization", "input", "linalg", "model", "studies", "system"];
const EXTENSIONS: &[&str] =
    &["rs", "md", "toml", "csv", "json", "txt", "py", "pyi", "yml", "yaml", "sh", "svg", "png", "lock", "cfg", "ini"];
/// Folders not searched: build output, virtual environments, caches, VCS.
const SKIP: &[&str] = &["target", "site", "node_modules", "__pycache__", "venv", "dist", "build"];

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).parent().unwrap().to_path_buf()
}

fn walk(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else { return };
    for e in entries.flatten() {
        let p = e.path();
        let name = e.file_name().to_string_lossy().into_owned();
        if p.is_dir() {
            if !name.starts_with('.') && !name.starts_with("target") && !SKIP.contains(&name.as_str()) {
                walk(&p, out);
            }
        } else {
            out.push(p);
        }
    }
}

/// The words of `line` that name a path (see the module docs).
fn paths_in(line: &str) -> Vec<String> {
    let word = |c: char| c.is_ascii_alphanumeric() || "_./*-".contains(c);
    let mut out = Vec::new();
    let chars: Vec<char> = line.chars().collect();
    let mut i = 0;
    while i < chars.len() {
        if !word(chars[i]) {
            i += 1;
            continue;
        }
        let start = i;
        while i < chars.len() && word(chars[i]) {
            i += 1;
        }
        // Part of a URL or of a longer name (`https://x/docs/a.md`, `crate::a/b`).
        if start > 0 && ":@\\~$".contains(chars[start - 1]) {
            continue;
        }
        let w: String = chars[start..i].iter().collect();
        let w = w.trim_end_matches(['.', ',', '-']).trim_start_matches("./").to_string();
        let Some((first, _)) = w.split_once('/') else { continue };
        if !(ROOTS.contains(&first) || MODULES.contains(&first)) {
            continue;
        }
        let last = w.rsplit('/').next().unwrap_or("");
        let is_dir = w.ends_with('/');
        let has_ext = last.rsplit_once('.').is_some_and(|(_, e)| EXTENSIONS.contains(&e));
        if !(is_dir || has_ext) || w.contains("..") {
            continue;
        }
        out.push(w);
    }
    out
}

/// Whether `path` (possibly with `*` in its last part) names an existing file or folder under `base`.
fn exists(base: &Path, path: &str) -> bool {
    let path = path.trim_end_matches('/');
    let (dir, last) = path.rsplit_once('/').unwrap_or(("", path));
    let folder = base.join(dir);
    if !last.contains('*') {
        return folder.join(last).exists();
    }
    let (pre, post) = last.split_once('*').unwrap_or((last, ""));
    std::fs::read_dir(&folder).is_ok_and(|mut it| {
        it.any(|e| {
            e.ok().is_some_and(|e| {
                let n = e.file_name().to_string_lossy().into_owned();
                n.starts_with(pre) && n.ends_with(post) && n.len() >= pre.len() + post.len()
            })
        })
    })
}

/// Where a path named in `file` may be: the root, the crate of `file`,
/// `crates/core/src` for a module path, and `file`'s own folder.
fn bases(root: &Path, file: &Path, path: &str) -> Vec<PathBuf> {
    let mut b = vec![root.to_path_buf()];
    let rel = file.strip_prefix(root).unwrap_or(file);
    let parts: Vec<_> = rel.components().collect();
    if parts.len() > 2 && parts[0].as_os_str() == "crates" {
        b.push(root.join(parts[0]).join(parts[1]));
    }
    if MODULES.iter().any(|m| path.starts_with(&format!("{m}/"))) {
        b.push(root.join("crates/core/src"));
    }
    if let Some(d) = file.parent() {
        b.push(d.to_path_buf());
    }
    b
}

#[test]
fn every_path_named_in_docs_and_doc_comments_exists() {
    let root = root();
    let mut files = Vec::new();
    walk(&root, &mut files);
    let mut missing = Vec::new();
    let mut checked = 0;
    for f in &files {
        let rel = f.strip_prefix(&root).unwrap_or(f).to_string_lossy().into_owned();
        let md = rel.ends_with(".md");
        let doc_rs = rel.starts_with("crates/") && rel.ends_with(".rs");
        if !(md || doc_rs) {
            continue;
        }
        let Ok(text) = std::fs::read_to_string(f) else { continue };
        for (n, line) in text.lines().enumerate() {
            let t = line.trim_start();
            if doc_rs && !(t.starts_with("///") || t.starts_with("//!")) {
                continue;
            }
            for p in paths_in(line) {
                checked += 1;
                // A placeholder in capitals (`tests/NAME.rs`, `FILE.svg`) names no file.
                let placeholder = p.split('/').any(|c| {
                    let stem = c.split('.').next().unwrap_or("");
                    stem.len() >= 2
                        && stem.chars().all(|ch| ch.is_ascii_uppercase() || ch == '_')
                        && !["README", "CHANGELOG", "ARCHITECTURE", "RESULTS", "CONTRIBUTING", "MODEL", "LICENSE"]
                            .contains(&stem)
                });
                if !placeholder && !bases(&root, f, &p).iter().any(|b| exists(b, &p)) {
                    missing.push(format!("{rel}:{}: {p}", n + 1));
                }
            }
        }
    }
    assert!(checked > 100, "only {checked} paths found: is the scan broken?");
    assert!(missing.is_empty(), "{} paths named that do not exist:\n{}", missing.len(), missing.join("\n"));
}

#[test]
fn the_scan_finds_paths_and_not_other_words() {
    let found =
        paths_in("see [`Error`](crates/core/src/error.rs), `data/*.csv`, tests/golden/ and analysis/search.rs.");
    assert_eq!(found, ["crates/core/src/error.rs", "data/*.csv", "tests/golden/", "analysis/search.rs"]);
    assert!(paths_in("https://example.invalid/docs/a.md and/or input/output, 3/4 crate::a::b").is_empty());
    let root = root();
    assert!(exists(&root, "data/*.csv") && exists(&root, "tests/golden/") && !exists(&root, "data/*.nosuch"));
    assert!(!exists(&root, "crates/core/src/no_such_file.rs"));
}
