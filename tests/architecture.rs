//! The layout docs/architecture.md promises, checked from the source: every module has a rank
//! and imports only modules of its rank or below ([`RANKS`]); no module of `src/` imports one
//! that imports it back (directly or through others), no folder (layer) does either; Vulkan is
//! called only from `src/vk/`; and no file passes 700 lines. The edges are every `crate::a::b`
//! path and `super::` path in code (comments are skipped; `use crate::{…}` groups are expanded).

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

/// Every source file of `src/` with its module name (`lib` and `main` included) and text.
fn sources() -> Vec<(PathBuf, String, String)> {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = Vec::new();
    rust_files(&src, &mut files);
    files.sort();
    files
        .into_iter()
        .map(|f| {
            let text = std::fs::read_to_string(&f).unwrap();
            (f.clone(), module_name(&src, &f), text)
        })
        .collect()
}

/// A line without its comment (from the first `//` on: no path or call in this crate's code is
/// inside a string that holds `//`).
fn code(line: &str) -> &str {
    line.split("//").next().unwrap_or("")
}

fn graph() -> (Graph, Vec<(PathBuf, usize)>) {
    let mut texts = BTreeMap::new();
    let mut lengths = Vec::new();
    for (f, name, text) in sources() {
        lengths.push((f, text.lines().count()));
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
            let code = code(line);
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
    // own (the f64 reference is below the GPU tracer).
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

/// The layers, bottom up: each module's rank is that of the longest prefix listed (a folder's
/// modules share its rank unless listed themselves). A module imports only modules of a lower
/// rank, or of its own rank in its own folder (a technique's files use each other); the only
/// layer whose folders import each other sideways is the methods' (colour, sampling, shading and
/// filtering share one rank and may use each other, without cycles). docs/architecture.md draws
/// the same table.
const RANKS: &[(&str, u32)] = &[
    // User errors; the bounds on what is read; files from disk or embedded.
    ("error", 0),
    ("limits", 1),
    ("assets", 2),
    // The thin Vulkan layer: the only code that calls Vulkan.
    ("vk", 3),
    // The Rust/GLSL interface, written once.
    ("abi", 4),
    // The course's methods, no Vulkan.
    ("colour", 5),
    ("sampling", 5),
    ("shading", 5),
    ("filtering", 5),
    // Camera, transforms, meshes; the checked scene (its area lights' radiometry with it).
    ("geometry", 6),
    ("scene", 7),
    // What both techniques share on the device.
    ("gpu", 8),
    // The f64 reference ray tracer, below the GPU one that packs its BVH.
    ("raytrace::cpu", 9),
    // The two techniques.
    ("raster", 10),
    ("raytrace", 10),
    // The one headless entry point, then the commands and the window.
    ("headless", 11),
    ("app", 12),
];

/// The folders whose modules may import each other at one rank (see [`RANKS`]).
const SIDEWAYS: &[&str] = &["colour", "sampling", "shading", "filtering"];

fn rank(module: &str) -> Option<(&'static str, u32)> {
    let segs: Vec<&str> = module.split("::").collect();
    (1..=segs.len()).rev().find_map(|k| {
        let prefix = segs[..k].join("::");
        RANKS.iter().find(|(m, _)| *m == prefix).map(|&(m, r)| (m, r))
    })
}

#[test]
fn every_import_points_down_the_ranks() {
    let (g, _) = graph();
    let unranked: Vec<&String> = g.modules.iter().filter(|m| rank(m).is_none()).collect();
    assert!(unranked.is_empty(), "modules without a rank in tests/architecture.rs' RANKS: {unranked:?}");
    let mut up = Vec::new();
    let mut checked = 0;
    for (a, bs) in &g.edges {
        let (la, ra) = rank(a).unwrap();
        for b in bs {
            let (lb, rb) = rank(b).unwrap();
            checked += 1;
            let sideways = ra == rb && (la == lb || (SIDEWAYS.contains(&la) && SIDEWAYS.contains(&lb)));
            if rb > ra || (rb == ra && !sideways) {
                up.push(format!("{a} (rank {ra}, {la}) imports {b} (rank {rb}, {lb})"));
            }
        }
    }
    assert!(checked > 100, "only {checked} imports checked: is the parser broken?");
    assert!(up.is_empty(), "imports that point up or sideways across layers:\n{}", up.join("\n"));
}

/// Whether `text` holds `token` where an identifier or path starts (`cmd_x` but not `record_cmd_x`).
fn holds(text: &str, token: &str) -> bool {
    text.match_indices(token).any(|(i, _)| {
        let before = text[..i].chars().last();
        token.starts_with('.') || before.is_none_or(|c| !(c.is_ascii_alphanumeric() || c == '_'))
    })
}

/// What only the Vulkan layer may write: `ash`'s and ash-window's paths (its loaders, calls and
/// types: code above names Vulkan's types through `crate::vk::types`), a call through a `raw`
/// loader (`device.raw.create_…`, `instance.raw.…`) and a command (`cmd_…`).
const VULKAN_CALLS: [&str; 4] = ["ash::", "ash_window::", ".raw.", "cmd_"];

#[test]
fn vulkan_is_called_only_from_the_vulkan_layer() {
    let mut outside = Vec::new();
    let mut inside = 0;
    for (f, module, text) in sources() {
        let in_vk = module == "vk" || module.starts_with("vk::");
        for (n, line) in text.lines().enumerate() {
            let code = code(line);
            for token in VULKAN_CALLS {
                if holds(code, token) {
                    if in_vk {
                        inside += 1;
                    } else {
                        outside.push(format!("{}:{}: `{token}` in {}", f.display(), n + 1, line.trim()));
                    }
                }
            }
        }
    }
    // The scan finds the layer's own calls: it would find them anywhere else.
    assert!(inside > 100, "only {inside} Vulkan calls found in src/vk/: is the scan broken?");
    assert!(outside.is_empty(), "Vulkan called outside src/vk/:\n{}", outside.join("\n"));
}

#[test]
fn the_loaders_are_private_to_the_vulkan_layer() {
    let loaders = ["ash::Device", "ash::Instance", "ash::Entry", "ash::khr::", "ash::ext::"];
    let mut public = Vec::new();
    let mut fields = 0;
    for (f, module, text) in sources() {
        if !(module == "vk" || module.starts_with("vk::")) {
            continue;
        }
        for (n, line) in text.lines().enumerate() {
            let code = code(line).trim();
            // A struct field of a loader's type: `name: ash::…,` or `name: Option<ash::…>,`.
            let Some((head, ty)) = code.split_once(": ") else { continue };
            if !code.ends_with(',') || !loaders.iter().any(|l| ty.trim_start_matches("Option<").starts_with(l)) {
                continue;
            }
            fields += 1;
            if head.starts_with("pub ") || head.starts_with("pub(crate) ") {
                public.push(format!("{}:{}: {code}", f.display(), n + 1));
            }
        }
    }
    assert!(fields >= 6, "only {fields} loader fields found in src/vk/: is the scan broken?");
    assert!(public.is_empty(), "Vulkan loaders visible outside src/vk/:\n{}", public.join("\n"));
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
