//! The layout rules of ARCHITECTURE.md, checked on the source of
//! crates/core/src (through its `crate::` paths):
//! - every edge points down the layer table [`LAYERS`] (or stays inside
//!   one layer), so the pipeline's stages never reach back up;
//! - no file imports a file that imports it back, directly or through others;
//! - `linalg/` depends on nothing in the crate but `error`;
//! - no stage past `discretization/` names a basis.
//!
//! And every tests/*.rs file is listed as a `[[test]]` of tests/Cargo.toml
//! (autotests is off there, so an unlisted file would silently never run).
//! The checkers are tested on small synthetic graphs, so each rule is seen
//! to fail when it is broken, not only to pass on today's tree.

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

type Graph = BTreeMap<String, BTreeSet<String>>;

/// The import graph of crates/core/src: for each file module, the file
/// modules its `crate::` paths name (outside `#[cfg(test)]` and comments),
/// as uses and as re-exports.
fn graph() -> Imports {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"))
        .ancestors()
        .map(|d| d.join("crates/core/src"))
        .find(|d| d.is_dir())
        .expect("crates/core/src above the package");
    let mut files = Vec::new();
    rust_files(&root, &mut files);
    let sources: BTreeMap<String, String> =
        files.iter().map(|p| (module_of(&root, p), std::fs::read_to_string(p).unwrap())).collect();
    graph_of(&sources)
}

/// A file's edges in two kinds. A re-export (`pub use crate::...;`, also
/// `pub(crate)`) keeps an item's path where it was before it moved: it
/// names the item without using it, so the facade `a` re-exporting `a::b`'s
/// items while `a::b` uses `a`'s types is no cycle. It is still an edge for
/// the layers: a file may not re-export from a higher layer.
struct Imports {
    uses: Graph,
    reexports: Graph,
}

impl Imports {
    /// Uses and re-exports together.
    fn all(&self) -> Graph {
        let mut g = self.uses.clone();
        for (m, d) in &self.reexports {
            g.entry(m.clone()).or_default().extend(d.iter().cloned());
        }
        g
    }
}

/// The re-export statements of `code` (`pub use crate::...;` and
/// `pub(crate) use crate::...;`), and the code without them.
fn split_reexports(code: &str) -> (String, String) {
    let (mut rest, mut reexports) = (String::new(), String::new());
    let mut s = code;
    loop {
        let at = ["pub use crate::", "pub(crate) use crate::"].iter().filter_map(|p| s.find(p)).min();
        let Some(i) = at else { break };
        let end = s[i..].find(';').map_or(s.len(), |j| i + j + 1);
        rest.push_str(&s[..i]);
        reexports.push_str(&s[i..end]);
        reexports.push('\n');
        s = &s[end..];
    }
    rest.push_str(s);
    (rest, reexports)
}

/// The import graph of `sources` (module path -> file text).
fn graph_of(sources: &BTreeMap<String, String>) -> Imports {
    let resolve = |path: &str| {
        let segs: Vec<&str> = path.split("::").collect();
        (1..=segs.len()).rev().map(|k| segs[..k].join("::")).find(|m| sources.contains_key(m))
    };
    let mut imports = Imports { uses: Graph::new(), reexports: Graph::new() };
    for (m, text) in sources {
        // Tests may reach anywhere; comments are not imports.
        let code: String = text
            .split("#[cfg(test)]")
            .next()
            .unwrap()
            .lines()
            .map(|l| l.split("//").next().unwrap())
            .collect::<Vec<_>>()
            .join("\n");
        let (code, reexports) = split_reexports(&code);
        let deps = |code: &str| -> BTreeSet<String> {
            crate_paths(code).iter().filter_map(|p| resolve(p)).filter(|d| d != m && !d.is_empty()).collect()
        };
        imports.uses.insert(m.clone(), deps(&code));
        imports.reexports.insert(m.clone(), deps(&reexports));
    }
    imports
}

/// The layers of crates/core/src, lowest first: a file may use files of
/// its own layer or of a lower one, never of a higher one. An entry
/// `name` ranks the module `name` and everything under it; `name::*` ranks
/// only what is under it (so `model::*`, the physics, and `model`, the
/// `Model` of model/mod.rs, sit in different layers). The most specific
/// entry wins. ARCHITECTURE.md ("Layers") gives the reasons.
const LAYERS: &[(&str, usize)] = &[
    // Typed errors: used by all, uses nothing.
    ("error", 0),
    // Dense eigen-solvers, QR, expm, partition: numbers only.
    ("linalg", 1),
    // The physical description: geometry, materials, plies, laminate,
    // patches, control law, piston theory, prestress, theory, limits,
    // `Structure`.
    ("model::*", 2),
    // Bases that turn a `Structure` into matrices.
    ("discretization", 3),
    // The case: schema, overrides, presets, checks, validation. It builds a
    // `Model` with its discretization (so it ranks above discretization),
    // and the `Model` keeps the `Config` it was built from (so the two
    // share a layer).
    ("input", 4),
    ("model", 4),
    // Structural modes, the aeroelastic system, blocks, cost.
    ("system", 5),
    // Spectra, searches, flutter, tracking, buckling, response.
    ("analysis", 6),
    // Convergence, parameter studies, reuse, reproduce, charts, tables.
    ("studies", 7),
    // The crate root: module declarations and re-exports of every layer.
    ("", 8),
];

/// Upward edges that exist today and are being removed, each with why
/// (none now: the buckling check moved into `system/`).
const KNOWN_UPWARD: &[(&str, &str)] = &[];

/// The layer of module `m` in `layers`: the most specific entry (the module
/// itself, then `prefix::*` or `prefix` for each shorter prefix), or `None`.
fn layer_of(m: &str, layers: &[(&str, usize)]) -> Option<usize> {
    let find = |k: &str| layers.iter().find(|(n, _)| *n == k).map(|&(_, r)| r);
    if let Some(r) = find(m) {
        return Some(r);
    }
    let segs: Vec<&str> = m.split("::").collect();
    (1..segs.len()).rev().find_map(|k| {
        let prefix = segs[..k].join("::");
        find(&format!("{prefix}::*")).or_else(|| find(&prefix))
    })
}

/// An edge up the layer table: `from`, `to` and their layers.
type Upward = (String, String, usize, usize);

/// The edges of `g` that point to a higher layer, except those in
/// `allowed`; and the modules without a layer.
fn upward_edges(g: &Graph, layers: &[(&str, usize)], allowed: &[(&str, &str)]) -> (Vec<Upward>, Vec<String>) {
    let mut up = Vec::new();
    let mut unranked = BTreeSet::new();
    for (from, deps) in g {
        let Some(rf) = layer_of(from, layers) else {
            unranked.insert(from.clone());
            continue;
        };
        for to in deps {
            match layer_of(to, layers) {
                None => {
                    unranked.insert(to.clone());
                }
                Some(rt) if rt > rf && !allowed.contains(&(from.as_str(), to.as_str())) => {
                    up.push((from.clone(), to.clone(), rf, rt));
                }
                Some(_) => {}
            }
        }
    }
    (up, unranked.into_iter().collect())
}

/// A cycle of `g` (its modules in order, the first repeated at the end), if any.
fn find_cycle(g: &Graph) -> Option<Vec<String>> {
    // Depth-first search for a back edge.
    fn visit(u: &str, g: &Graph, state: &mut BTreeMap<String, u8>, stack: &mut Vec<String>) -> Option<Vec<String>> {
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
            if let Some(c) = visit(u, g, &mut state, &mut Vec::new()) {
                return Some(c);
            }
        }
    }
    None
}

#[test]
fn no_file_imports_a_file_that_imports_it_back() {
    let g = graph().uses;
    assert!(g.len() > 40, "found only {} files", g.len());
    if let Some(c) = find_cycle(&g) {
        panic!("import cycle: {}", c.join(" -> "));
    }
}

#[test]
fn every_edge_points_down_the_layers() {
    let g = graph().all();
    assert!(g.len() > 40, "found only {} files", g.len());
    let (up, unranked) = upward_edges(&g, LAYERS, KNOWN_UPWARD);
    assert!(unranked.is_empty(), "modules without a layer in LAYERS: {unranked:?}");
    let shown: Vec<String> = up.iter().map(|(f, t, rf, rt)| format!("{f} (layer {rf}) -> {t} (layer {rt})")).collect();
    assert!(shown.is_empty(), "edges up the layer table:\n{}", shown.join("\n"));
}

#[test]
fn the_known_upward_edges_still_exist() {
    // An exception that no longer happens is removed from the list, so the
    // list cannot hide a new edge of the same name later.
    let g = graph().all();
    for (from, to) in KNOWN_UPWARD {
        assert!(g.get(*from).is_some_and(|d| d.contains(*to)), "{from} -> {to} is gone: remove it from KNOWN_UPWARD");
    }
}

/// A graph from `(from, to)` edges (every named module a node).
fn synthetic(edges: &[(&str, &str)]) -> Graph {
    let mut g = Graph::new();
    for (f, t) in edges {
        g.entry(f.to_string()).or_default().insert(t.to_string());
        g.entry(t.to_string()).or_default();
    }
    g
}

#[test]
fn the_layer_checker_sees_an_upward_edge() {
    let layers = &[("low", 0), ("mid::*", 1), ("mid", 2), ("high", 3)];
    // Down and sideways (inside a layer) edges pass.
    let ok = synthetic(&[("high::a", "mid::b"), ("mid::b", "low"), ("mid", "mid::b"), ("high::a", "high::c")]);
    assert_eq!(upward_edges(&ok, layers, &[]), (vec![], vec![]));
    // One edge up is found, with its layers; allowed, it is not.
    let bad = synthetic(&[("high::a", "mid::b"), ("low::x", "high::a")]);
    assert_eq!(upward_edges(&bad, layers, &[]).0, vec![("low::x".into(), "high::a".into(), 0, 3)]);
    assert_eq!(upward_edges(&bad, layers, &[("low::x", "high::a")]).0, vec![]);
    // `mid::*` ranks what is under `mid`, `mid` itself ranks higher.
    let under = synthetic(&[("mid::b", "mid")]);
    assert_eq!(upward_edges(&under, layers, &[]).0, vec![("mid::b".into(), "mid".into(), 1, 2)]);
    // A module no entry ranks is reported.
    assert_eq!(upward_edges(&synthetic(&[("other", "low")]), layers, &[]).1, vec!["other".to_string()]);
}

#[test]
fn the_layer_lookup_takes_the_most_specific_entry() {
    assert_eq!(layer_of("model", LAYERS), Some(4));
    assert_eq!(layer_of("model::ply", LAYERS), Some(2));
    assert_eq!(layer_of("input::config", LAYERS), Some(4));
    assert_eq!(layer_of("discretization::spline::knots", LAYERS), Some(3));
    assert_eq!(layer_of("nowhere", LAYERS), None);
}

#[test]
fn the_cycle_checker_sees_a_cycle() {
    assert_eq!(find_cycle(&synthetic(&[("a", "b"), ("b", "c"), ("a", "c")])), None);
    let c = find_cycle(&synthetic(&[("a", "b"), ("b", "c"), ("c", "a"), ("d", "a")])).expect("a cycle");
    assert_eq!(c.first(), c.last());
    assert_eq!(c.iter().map(String::as_str).collect::<BTreeSet<_>>(), BTreeSet::from(["a", "b", "c"]));
}

#[test]
fn the_graph_reader_follows_crate_paths() {
    // Braces expand, a path resolves to the longest module that exists,
    // comments and tests are not edges.
    let src = |pairs: &[(&str, &str)]| pairs.iter().map(|(m, t)| (m.to_string(), t.to_string())).collect();
    let g = graph_of(&src(&[
        ("a", "use crate::b::{c::X, Y};\n// use crate::d::Z;\n#[cfg(test)]\nmod t { use crate::d::Z; }"),
        ("b", ""),
        ("b::c", ""),
        ("d", "fn f() { crate::a::g() }"),
    ]));
    assert_eq!(g.uses["a"], BTreeSet::from(["b".to_string(), "b::c".to_string()]));
    assert_eq!(g.uses["d"], BTreeSet::from(["a".to_string()]));
    // A cycle through real text is found.
    let cyc = graph_of(&src(&[("a", "use crate::b::X;"), ("b", "use crate::a::Y;")]));
    assert!(find_cycle(&cyc.uses).is_some());
    // A facade's re-export is no cycle, but it is an edge for the layers.
    let facade = graph_of(&src(&[
        ("a", "pub use crate::a::b::{X,\n    Y};\nuse crate::c::Z;"),
        ("a::b", "use crate::a::T;"),
        ("c", ""),
    ]));
    assert_eq!(facade.uses["a"], BTreeSet::from(["c".to_string()]));
    assert_eq!(facade.reexports["a"], BTreeSet::from(["a::b".to_string()]));
    assert_eq!(find_cycle(&facade.uses), None);
    assert!(find_cycle(&facade.all()).is_some());
    let layers = &[("a", 1), ("c", 0)];
    let up = graph_of(&src(&[("c", "pub use crate::a::X;"), ("a", "")]));
    assert_eq!(upward_edges(&up.all(), layers, &[]).0, vec![("c".into(), "a".into(), 0, 1)]);
}

#[test]
fn linalg_depends_on_nothing_but_error() {
    for (m, deps) in graph().all().iter().filter(|(m, _)| m.starts_with("linalg")) {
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
fn the_path_reader_expands_braces() {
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
