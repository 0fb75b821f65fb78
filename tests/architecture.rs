//! The layout docs/architecture.md promises, checked from the source: no module of `src/` imports
//! one that imports it back (directly or through others), no folder (layer) does either, and no
//! file passes 700 lines. The edges are every `crate::a::b` path and `super::` path in code
//! (comments are skipped; `use crate::{…}` groups are expanded).

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            rust_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

/// `src/raster/pass.rs` → `raster::pass`; `src/raster/mod.rs` → `raster`.
fn module_name(src: &Path, file: &Path) -> String {
    let rel = file.strip_prefix(src).unwrap().with_extension("");
    let mut parts: Vec<String> = rel.iter().map(|p| p.to_string_lossy().into_owned()).collect();
    if parts.last().is_some_and(|p| p == "mod") {
        parts.pop();
    }
    parts.join("::")
}

fn is_ident(c: char) -> bool {
    c.is_ascii_alphanumeric() || c == '_'
}

/// The module paths a line names after `crate::` or `super::` (with `{a, b::c}` groups expanded).
fn paths_after(line: &str, prefix: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut rest = line;
    while let Some(i) = rest.find(prefix) {
        let before_ok = rest[..i].chars().last().is_none_or(|c| !is_ident(c));
        rest = &rest[i + prefix.len()..];
        if !before_ok {
            continue;
        }
        let end = rest.find(|c: char| !(is_ident(c) || c == ':')).unwrap_or(rest.len());
        let base = rest[..end].trim_end_matches(':').to_string();
        if rest[end..].starts_with('{') && rest[..end].ends_with("::") {
            let close = rest[end..].find('}').map_or(rest.len(), |j| end + j);
            for item in rest[end + 1..close].split(',') {
                let item = item.trim().split(' ').next().unwrap_or("");
                if !item.is_empty() {
                    out.push(format!("{base}::{item}"));
                }
            }
        }
        out.push(base);
    }
    out
}

struct Graph {
    modules: BTreeSet<String>,
    edges: BTreeMap<String, BTreeSet<String>>,
}

fn graph() -> (Graph, Vec<(PathBuf, usize)>) {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = Vec::new();
    rust_files(&src, &mut files);
    let mut texts = BTreeMap::new();
    let mut lengths = Vec::new();
    for f in &files {
        let name = module_name(&src, f);
        let text = std::fs::read_to_string(f).unwrap();
        lengths.push((f.clone(), text.lines().count()));
        if name != "lib" && name != "main" {
            texts.insert(name, text);
        }
    }
    let modules: BTreeSet<String> = texts.keys().cloned().collect();
    // The longest module that a path starts with.
    let owner = |path: &str| -> Option<String> {
        let segs: Vec<&str> = path.split("::").collect();
        (1..=segs.len()).rev().map(|k| segs[..k].join("::")).find(|m| modules.contains(m))
    };
    let mut edges: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    for (m, text) in &texts {
        let parent = m.rsplit_once("::").map_or("", |(p, _)| p);
        for line in text.lines() {
            let code = line.split("//").next().unwrap_or("");
            let mut refs = paths_after(code, "crate::");
            for p in paths_after(code, "super::") {
                refs.push(if parent.is_empty() { p } else { format!("{parent}::{p}") });
            }
            for r in refs {
                if let Some(o) = owner(&r) {
                    let nested = m.starts_with(&format!("{o}::")) || o.starts_with(&format!("{m}::"));
                    if o != *m && !nested {
                        edges.entry(m.clone()).or_default().insert(o);
                    }
                }
            }
        }
    }
    (Graph { modules, edges }, lengths)
}

/// The strongly connected components with more than one member (Tarjan).
fn cycles(nodes: &BTreeSet<String>, edges: &BTreeMap<String, BTreeSet<String>>) -> Vec<Vec<String>> {
    struct State<'a> {
        edges: &'a BTreeMap<String, BTreeSet<String>>,
        index: BTreeMap<String, usize>,
        low: BTreeMap<String, usize>,
        stack: Vec<String>,
        on: BTreeSet<String>,
        next: usize,
        found: Vec<Vec<String>>,
    }
    fn visit(s: &mut State, v: &str) {
        s.index.insert(v.into(), s.next);
        s.low.insert(v.into(), s.next);
        s.next += 1;
        s.stack.push(v.into());
        s.on.insert(v.into());
        for w in s.edges.get(v).cloned().unwrap_or_default() {
            if !s.index.contains_key(&w) {
                visit(s, &w);
                let l = s.low[v].min(s.low[&w]);
                s.low.insert(v.into(), l);
            } else if s.on.contains(&w) {
                let l = s.low[v].min(s.index[&w]);
                s.low.insert(v.into(), l);
            }
        }
        if s.low[v] == s.index[v] {
            let mut comp = Vec::new();
            loop {
                let w = s.stack.pop().unwrap();
                s.on.remove(&w);
                let done = w == v;
                comp.push(w);
                if done {
                    break;
                }
            }
            if comp.len() > 1 {
                s.found.push(comp);
            }
        }
    }
    let mut s = State {
        edges,
        index: BTreeMap::new(),
        low: BTreeMap::new(),
        stack: Vec::new(),
        on: BTreeSet::new(),
        next: 0,
        found: Vec::new(),
    };
    for n in nodes {
        if !s.index.contains_key(n) {
            visit(&mut s, n);
        }
    }
    s.found
}

#[test]
fn no_module_imports_one_that_imports_it_back() {
    let (g, _) = graph();
    assert!(g.modules.len() > 50, "found only {} modules: is the walk of src/ broken?", g.modules.len());
    assert!(g.edges.values().map(|e| e.len()).sum::<usize>() > 100, "too few import edges: is the parser broken?");
    let found = cycles(&g.modules, &g.edges);
    assert!(found.is_empty(), "import cycles between modules: {found:?}");
}

#[test]
fn no_layer_imports_one_that_imports_it_back() {
    let (g, _) = graph();
    // A layer is a top-level folder or file of src/; raytrace's cpu/ and gpu/ are layers of their
    // own (the f64 reference is below the GPU tracer, the stability study above it).
    let layer = |m: &str| {
        let segs: Vec<&str> = m.split("::").collect();
        if segs[0] == "raytrace" && segs.len() > 1 {
            segs[..2].join("::")
        } else {
            segs[0].to_string()
        }
    };
    let nodes: BTreeSet<String> = g.modules.iter().map(|m| layer(m)).collect();
    let mut edges: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    for (a, bs) in &g.edges {
        for b in bs {
            if layer(a) != layer(b) {
                edges.entry(layer(a)).or_default().insert(layer(b));
            }
        }
    }
    let found = cycles(&nodes, &edges);
    let detail: Vec<String> = found
        .iter()
        .flatten()
        .map(|l| format!("{l} -> {:?}", edges.get(l).map(|e| e.iter().collect::<Vec<_>>())))
        .collect();
    assert!(found.is_empty(), "import cycles between layers: {found:?}\n{}", detail.join("\n"));
}

#[test]
fn no_source_file_is_past_700_lines() {
    let (_, lengths) = graph();
    let long: Vec<String> =
        lengths.iter().filter(|(_, n)| *n > 700).map(|(f, n)| format!("{} ({n} lines)", f.display())).collect();
    assert!(long.is_empty(), "files past 700 lines: {long:?}");
}

/// Every text file under `dir` (recursively; binary files such as the golden PNGs are skipped),
/// with its line count.
fn text_files(dir: &Path, out: &mut Vec<(PathBuf, usize)>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            text_files(&path, out);
        } else if let Ok(text) = std::fs::read_to_string(&path) {
            out.push((path, text.lines().count()));
        }
    }
}

#[test]
fn no_shader_past_400_lines_and_no_test_file_past_700() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut long = Vec::new();
    for (dir, most) in [("shaders", 400), ("tests", 700)] {
        let mut files = Vec::new();
        text_files(&root.join(dir), &mut files);
        assert!(files.len() > 20, "found only {} files under {dir}/: is the walk broken?", files.len());
        long.extend(files.into_iter().filter(|&(_, n)| n > most).map(|(f, n)| format!("{} ({n} lines)", f.display())));
    }
    assert!(long.is_empty(), "files past their bound (a shader 400 lines, a test file 700): {long:?}");
}
