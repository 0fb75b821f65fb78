//! In-process fuzzing on stable Rust (`cargo fuzz` needs nightly): proptest strategies that
//! generate *structured* hostile input for the scene parser, the OBJ/MTL loader and the image
//! decoder, and the check each case must pass: no panic, and a refusal is a one-line
//! [`UserError`] that names the file. `tests/fuzz.rs` runs a short round in the suite;
//! `examples/fuzz.rs` runs a long one on demand and reports its figures.
#![allow(dead_code)]

use std::path::{Path, PathBuf};

use ashlar::error::UserError;
use ashlar::limits::{Budget, ImageUse, TextureBudget};
use proptest::prelude::*;
use toml::Value;

// ---- Numbers and TOML values ----

/// Floats that break things: zeros of both signs, the ends of f32 and f64, subnormals,
/// non-finite values, and ordinary ones.
pub fn hostile_f64() -> impl Strategy<Value = f64> {
    prop_oneof![
        6 => -10.0..10.0f64,
        1 => prop::sample::select(vec![
            0.0, -0.0, 1.0, -1.0, 0.5, 1e-300, 1e-45, 1.4e-45, f64::MIN_POSITIVE, 1e-7, 1e6,
            1e38, 3.4e38, 3.5e38, 1e39, 1e308, -1e308, f64::MAX, f64::NAN, f64::INFINITY,
            f64::NEG_INFINITY, 179.999, 180.0, 16384.0, 16385.0,
        ]),
        1 => any::<f64>(),
    ]
}

fn hostile_int() -> impl Strategy<Value = i64> {
    prop_oneof![
        4 => -3..20i64,
        1 => prop::sample::select(vec![0, 1, 8, 9, 16, 17, 16384, 16385, 65536, u32::MAX as i64, u32::MAX as i64 + 1, i64::MAX, i64::MIN, -1]),
    ]
}

/// Paths a scene might name: the case's own files, missing ones, a device, a directory.
const PATHS: &[&str] = &[
    "m.obj",
    "t.png",
    "t.png",
    "m.obj",
    "m.mtl",
    "missing.png",
    "missing.obj",
    "/dev/zero",
    "/dev/null",
    ".",
    "",
    "../m.obj",
    "t.png/x",
    "sub/../t.png",
];

const WORDS: &[&str] = &[
    "sphere",
    "plane",
    "cube",
    "mesh",
    "disc",
    "cylinder",
    "cone",
    "torus",
    "polygon",
    "triangle",
    "directional",
    "point",
    "area",
    "rectangle",
    "a",
    "b",
    "(default)",
    "nearest",
    "bilinear",
    "trilinear",
    "anisotropic",
    "repeat",
    "clamp",
    "mirror",
    "flat",
    "gouraud",
    "phong",
    "blinn-phong",
    "",
    "é",
    "\u{0}",
];

fn leaf() -> BoxedStrategy<Value> {
    prop_oneof![
        3 => hostile_f64().prop_map(Value::Float),
        2 => hostile_int().prop_map(Value::Integer),
        1 => any::<bool>().prop_map(Value::Boolean),
        2 => prop::sample::select(WORDS).prop_map(|s| Value::String(s.to_string())),
        1 => prop::sample::select(PATHS).prop_map(|s| Value::String(s.to_string())),
        1 => ".{0,12}".prop_map(Value::String),
    ]
    .boxed()
}

/// Any TOML value, a few levels deep.
pub fn any_value() -> BoxedStrategy<Value> {
    leaf()
        .prop_recursive(3, 24, 6, |inner| {
            prop_oneof![
                prop::collection::vec(inner.clone(), 0..6).prop_map(Value::Array),
                prop::collection::btree_map("[a-z_]{1,8}", inner, 0..4)
                    .prop_map(|m| Value::Table(m.into_iter().collect())),
            ]
        })
        .boxed()
}

/// The type a key of the scene format expects, so that most values get past serde into the
/// scene's own checks.
#[derive(Clone, Copy, Debug)]
enum Ty {
    /// A number, in a clean document within [lo, hi).
    R(f64, f64),
    /// `n` numbers, each within [lo, hi) in a clean document.
    Rs(usize, f64, f64),
    /// An interval [a, b] with a ≤ b in a clean document (`shutter`).
    Interval,
    /// `uv_rect`: [u0, v0, u1, v1], ordered in a clean document.
    UvRect,
    Int,
    Bool,
    /// One of these words (a hostile document: or any word).
    Word(&'static [&'static str]),
    /// One of these files (a hostile document: or any path).
    File(&'static [&'static str]),
    Rotate,
    Scale,
    Vertices,
    Environment,
}

/// How a document is generated: `Clean` keeps every value to its key's type and vocabulary, so
/// that it reaches the scene's own checks and the loaders; `Hostile` also puts in values of
/// any type, wrong lengths, unknown keys and words, and paths to devices and missing files.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Mode {
    Clean,
    Hostile,
}

fn ranged(lo: f64, hi: f64, mode: Mode) -> BoxedStrategy<Value> {
    match mode {
        Mode::Clean => {
            prop_oneof![60 => (lo..hi).prop_map(Value::Float), 1 => hostile_f64().prop_map(Value::Float)].boxed()
        }
        Mode::Hostile => prop_oneof![
            12 => (lo..hi).prop_map(Value::Float),
            4 => hostile_f64().prop_map(Value::Float),
            1 => hostile_int().prop_map(Value::Integer),
        ]
        .boxed(),
    }
}

fn ranged_n(n: usize, lo: f64, hi: f64, mode: Mode) -> BoxedStrategy<Value> {
    let len = match mode {
        Mode::Clean => Just(n).boxed(),
        Mode::Hostile => prop_oneof![10 => Just(n), 1 => 0..6usize].boxed(),
    };
    len.prop_flat_map(move |k| prop::collection::vec(ranged(lo, hi, mode), k).prop_map(Value::Array)).boxed()
}

/// Numbers as a clean document orders them: each pair (a, b) with a < b.
fn ordered(pairs: usize, lo: f64, hi: f64, mode: Mode) -> BoxedStrategy<Value> {
    if mode == Mode::Hostile {
        return ranged_n(2 * pairs, lo, hi, mode);
    }
    prop::collection::vec((lo..hi, lo..hi), pairs)
        .prop_map(|v| {
            let (a, b): (Vec<f64>, Vec<f64>) = v.into_iter().map(|(x, y)| (x.min(y), x.max(y) + 1e-3)).unzip();
            Value::Array(a.into_iter().chain(b).map(Value::Float).collect())
        })
        .boxed()
}

fn words(list: &'static [&'static str], mode: Mode) -> BoxedStrategy<Value> {
    let chosen = prop::sample::select(list).prop_map(|s| Value::String(s.to_string()));
    match mode {
        Mode::Clean => chosen.boxed(),
        Mode::Hostile => {
            prop_oneof![6 => chosen, 1 => prop::sample::select(WORDS).prop_map(|s| Value::String(s.to_string()))]
                .boxed()
        }
    }
}

fn typed(ty: Ty, mode: Mode) -> BoxedStrategy<Value> {
    match ty {
        Ty::R(lo, hi) => ranged(lo, hi, mode),
        Ty::Rs(n, lo, hi) => ranged_n(n, lo, hi, mode),
        Ty::Interval => ordered(1, 0.0, 1.0, mode),
        Ty::UvRect => ordered(2, 0.0, 1.0, mode),
        Ty::Int => match mode {
            Mode::Clean => (1..64i64).prop_map(Value::Integer).boxed(),
            Mode::Hostile => hostile_int().prop_map(Value::Integer).boxed(),
        },
        Ty::Bool => any::<bool>().prop_map(Value::Boolean).boxed(),
        Ty::Word(list) => words(list, mode),
        Ty::File(list) => match mode {
            Mode::Clean => words(list, mode),
            Mode::Hostile => prop_oneof![2 => words(list, mode), 1 => words(PATHS, mode)].boxed(),
        },
        Ty::Rotate => prop_oneof![
            ranged_n(3, -180.0, 180.0, mode),
            (ranged_n(3, -1.0, 1.0, mode), ranged(-180.0, 180.0, mode)).prop_map(|(axis, angle)| {
                let mut t = toml::Table::new();
                t.insert("axis".into(), axis);
                t.insert("angle".into(), angle);
                Value::Table(t)
            }),
        ]
        .boxed(),
        Ty::Scale => prop_oneof![ranged(0.1, 3.0, mode), ranged_n(3, 0.1, 3.0, mode)].boxed(),
        Ty::Vertices => {
            // A few corners usually, now and then more than a polygon may have.
            let len = prop_oneof![30 => 3..8usize, 2 => 0..3usize, 1 => 1000..1100usize];
            let flat = prop_oneof![3 => Just(true), 1 => Just(false)];
            (len, flat)
                .prop_flat_map(move |(n, flat)| {
                    let corner = if flat {
                        (-2.0..2.0f64, -2.0..2.0f64)
                            .prop_map(|(x, z)| Value::Array(vec![Value::Float(x), Value::Float(0.0), Value::Float(z)]))
                            .boxed()
                    } else {
                        ranged_n(3, -2.0, 2.0, mode)
                    };
                    prop::collection::vec(corner, n).prop_map(Value::Array)
                })
                .boxed()
        }
        Ty::Environment => prop_oneof![
            typed(Ty::File(IMAGES), mode),
            prop::collection::vec(typed(Ty::File(IMAGES), mode), 6..7).prop_map(Value::Array),
            prop::collection::vec(typed(Ty::File(IMAGES), mode), 0..8).prop_map(Value::Array),
        ]
        .boxed(),
    }
}

/// Material names: objects name them too, and `(default)` is the one made for objects without.
const NAMES: &[&str] = &["a", "b", "c", "(default)"];
const IMAGES: &[&str] = &["t.png"];
const MESHES: &[&str] = &["m.obj"];

const V: Ty = Ty::Rs(3, -5.0, 5.0);
const UNIT: Ty = Ty::Rs(3, -1.0, 1.0);
const RGB: Ty = Ty::Rs(3, 0.0, 1.0);

const CAMERA: &[(&str, Ty)] = &[
    ("eye", V),
    ("look", V),
    ("up", UNIT),
    ("fov_y", Ty::R(1.0, 170.0)),
    ("near", Ty::R(0.01, 1.0)),
    ("far", Ty::R(10.0, 1000.0)),
    ("aperture", Ty::R(0.0, 0.5)),
    ("focus_distance", Ty::R(0.5, 10.0)),
    ("shutter", Ty::Interval),
];
const RENDER: &[(&str, Ty)] = &[
    ("width", Ty::Int),
    ("height", Ty::Int),
    ("background", RGB),
    ("ambient", RGB),
    ("max_depth", Ty::Int),
    ("sky", Ty::Bool),
    ("environment", Ty::Environment),
];
const LIGHT: &[(&str, Ty)] = &[
    ("kind", Ty::Word(&["directional", "point", "area"])),
    ("direction", UNIT),
    ("position", V),
    ("color", Ty::Rs(3, 0.0, 2.0)),
    ("temperature", Ty::R(1000.0, 20000.0)),
    ("intensity", Ty::R(0.0, 5.0)),
    ("shape", Ty::Word(&["rectangle", "disc", "sphere"])),
    ("size", Ty::Rs(2, 0.1, 2.0)),
    ("radius", Ty::R(0.05, 1.0)),
    ("normal", UNIT),
];
const MATERIAL: &[(&str, Ty)] = &[
    ("name", Ty::Word(NAMES)),
    ("ambient", RGB),
    ("diffuse", RGB),
    ("specular", RGB),
    ("shininess", Ty::R(0.0, 128.0)),
    ("texture", Ty::File(IMAGES)),
    ("uv_scale", Ty::Rs(2, 0.1, 4.0)),
    ("uv_rect", Ty::UvRect),
    ("two_sided", Ty::Bool),
    ("shading", Ty::Word(&["flat", "gouraud", "phong", "blinn-phong"])),
    ("filter", Ty::Word(&["nearest", "bilinear", "trilinear", "anisotropic"])),
    ("anisotropy", Ty::R(1.0, 16.0)),
    ("mipmaps", Ty::Bool),
    ("wrap", Ty::Word(&["repeat", "mirrored-repeat", "clamp"])),
    ("reflectivity", Ty::R(0.0, 1.0)),
    ("transparency", Ty::R(0.0, 1.0)),
    ("ior", Ty::R(1.0, 2.0)),
    ("displacement", Ty::File(IMAGES)),
    ("displacement_scale", Ty::R(-1.0, 1.0)),
    ("bump", Ty::File(IMAGES)),
    ("bump_scale", Ty::R(-1.0, 1.0)),
    ("normal_map", Ty::File(IMAGES)),
];
const OBJECT: &[(&str, Ty)] = &[
    (
        "shape",
        Ty::Word(&["sphere", "plane", "cube", "mesh", "disc", "cylinder", "cone", "torus", "polygon", "triangle"]),
    ),
    ("path", Ty::File(MESHES)),
    ("caps", Ty::Bool),
    ("major_radius", Ty::R(0.2, 2.0)),
    ("minor_radius", Ty::R(0.05, 0.5)),
    ("vertices", Ty::Vertices),
    ("material", Ty::Word(NAMES)),
    ("translate", V),
    ("rotate", Ty::Rotate),
    ("scale", Ty::Scale),
    ("velocity", UNIT),
];

/// The keys without which a table is refused at once.
const REQUIRED: &[&str] = &["eye", "look", "kind", "name", "shape"];

/// A table of the format: each known key present (with probability `presence`) or not, with a
/// value of its type; in a hostile document sometimes any value, and a key the format lacks.
fn table(keys: &'static [(&'static str, Ty)], presence: f64, mode: Mode) -> BoxedStrategy<toml::Table> {
    let entries: Vec<BoxedStrategy<Option<(String, Value)>>> = keys
        .iter()
        .map(|&(k, ty)| {
            let value = match mode {
                Mode::Clean => typed(ty, mode),
                Mode::Hostile => prop_oneof![20 => typed(ty, mode), 1 => any_value()].boxed(),
            };
            let presence = match (REQUIRED.contains(&k), mode) {
                (true, Mode::Clean) => 1.0,
                (true, Mode::Hostile) => 0.98,
                (false, _) => presence,
            };
            let entry = if presence >= 1.0 {
                value.prop_map(Some).boxed()
            } else {
                prop::option::weighted(presence, value).boxed()
            };
            entry.prop_map(move |v| v.map(|v| (k.to_string(), v))).boxed()
        })
        .collect();
    let unknown = match mode {
        Mode::Clean => Just(None).boxed(),
        Mode::Hostile => prop::option::weighted(0.05, ("[a-z]{1,6}".prop_map(String::from), any_value())).boxed(),
    };
    (entries, unknown).prop_map(|(entries, unknown)| entries.into_iter().flatten().chain(unknown).collect()).boxed()
}

fn tables(
    keys: &'static [(&'static str, Ty)],
    presence: f64,
    counts: BoxedStrategy<usize>,
    mode: Mode,
) -> BoxedStrategy<Vec<toml::Table>> {
    counts.prop_flat_map(move |n| prop::collection::vec(table(keys, presence, mode), n)).boxed()
}

/// A scene document: `[camera]`, `[render]`, and arrays of lights, materials and objects, each
/// count sometimes large. A clean document names its materials once each.
pub fn scene_toml(mode: Mode) -> BoxedStrategy<String> {
    let objects = prop_oneof![12 => 0..12usize, 1 => 100..400usize].boxed();
    (
        prop::option::weighted(0.97, table(CAMERA, 0.5, mode)),
        prop::option::weighted(0.6, table(RENDER, 0.3, mode)),
        tables(LIGHT, 0.4, prop_oneof![8 => 0..4usize, 1 => 8..11usize].boxed(), mode),
        tables(MATERIAL, 0.2, prop_oneof![8 => 0..4usize, 1 => 50..120usize].boxed(), mode),
        tables(OBJECT, 0.35, objects, mode),
        match mode {
            Mode::Clean => Just(None).boxed(),
            Mode::Hostile => prop::option::weighted(0.1, any::<prop::sample::Index>()).boxed(),
        },
    )
        .prop_map(move |(camera, mut render, mut lights, mut materials, mut objects, cut)| {
            if mode == Mode::Clean {
                lights.iter_mut().for_each(clean_light);
                materials.iter_mut().for_each(clean_material);
                objects.iter_mut().for_each(clean_object);
                if let Some(r) = render.as_mut() {
                    clean_render(r);
                }
                let names: Vec<String> = (0..materials.len()).map(|i| format!("m{i}")).collect();
                for (m, name) in materials.iter_mut().zip(&names) {
                    m.insert("name".into(), Value::String(name.clone()));
                }
                for (i, o) in objects.iter_mut().enumerate() {
                    if o.contains_key("material") {
                        match names.get(i % (names.len() + 1)) {
                            Some(n) => o.insert("material".into(), Value::String(n.clone())),
                            None => o.remove("material"),
                        };
                    }
                }
            }
            let mut doc = toml::Table::new();
            camera.map(|c| doc.insert("camera".into(), Value::Table(c)));
            render.map(|r| doc.insert("render".into(), Value::Table(r)));
            for (key, list) in [("light", lights), ("material", materials), ("object", objects)] {
                if !list.is_empty() {
                    doc.insert(key.into(), Value::Array(list.into_iter().map(Value::Table).collect()));
                }
            }
            let mut text = toml::to_string(&doc).unwrap_or_default();
            // Now and then a document cut short, for the syntax errors.
            if let Some(i) = cut {
                let mut at = i.index(text.len() + 1);
                while !text.is_char_boundary(at) {
                    at -= 1;
                }
                text.truncate(at);
            }
            text
        })
        .boxed()
}

// A clean document's tables, made consistent the way the format's checks want, so that its
// cases get past them to the loaders and the tessellator.

fn three(x: f64, y: f64, z: f64) -> Value {
    Value::Array(vec![Value::Float(x), Value::Float(y), Value::Float(z)])
}

fn clean_light(l: &mut toml::Table) {
    if l.contains_key("color") {
        l.remove("temperature");
    }
    let kind = l.get("kind").and_then(Value::as_str).unwrap_or("").to_string();
    if kind == "directional" {
        l.entry("direction").or_insert_with(|| three(0.0, -1.0, -0.5));
    } else {
        l.entry("position").or_insert_with(|| three(0.0, 3.0, 2.0));
    }
    if kind == "area" {
        l.entry("shape").or_insert_with(|| Value::String("sphere".into()));
        l.entry("size").or_insert_with(|| Value::Array(vec![Value::Float(1.0), Value::Float(1.0)]));
        l.entry("radius").or_insert(Value::Float(0.5));
        let shape = l["shape"].as_str().unwrap_or("").to_string();
        if shape != "rectangle" {
            l.remove("size");
        }
        if shape == "rectangle" {
            l.remove("radius");
        }
    } else {
        for k in ["shape", "size", "radius", "normal"] {
            l.remove(k);
        }
    }
}

fn clean_material(m: &mut toml::Table) {
    if m.get("filter").and_then(Value::as_str) != Some("anisotropic") {
        m.remove("anisotropy");
    }
    // At most one of displacement, bump and normal_map.
    let mut seen = false;
    for k in ["displacement", "bump", "normal_map"] {
        if m.contains_key(k) {
            if seen {
                m.remove(k);
            }
            seen = true;
        }
    }
}

fn clean_object(o: &mut toml::Table) {
    let shape = o.get("shape").and_then(Value::as_str).unwrap_or("").to_string();
    let keep = |k: &str| match k {
        "caps" => matches!(shape.as_str(), "cylinder" | "cone"),
        "major_radius" | "minor_radius" => shape == "torus",
        "vertices" => matches!(shape.as_str(), "polygon" | "triangle"),
        "path" => shape == "mesh",
        _ => true,
    };
    o.retain(|k, _| keep(k));
    match shape.as_str() {
        "mesh" => {
            o.entry("path").or_insert_with(|| Value::String("m.obj".into()));
        }
        "triangle" => {
            o.insert(
                "vertices".into(),
                Value::Array(vec![three(0.0, 0.0, 0.0), three(1.0, 0.0, 0.0), three(0.0, 1.0, 0.0)]),
            );
        }
        "polygon" => {
            o.entry("vertices").or_insert_with(|| {
                Value::Array(vec![
                    three(0.0, 0.0, 0.0),
                    three(1.0, 0.0, 0.0),
                    three(1.0, 1.0, 0.0),
                    three(0.0, 1.0, 0.0),
                ])
            });
        }
        _ => {}
    }
}

fn clean_render(r: &mut toml::Table) {
    if let Some(Value::Integer(d)) = r.get_mut("max_depth") {
        *d = d.rem_euclid(16) + 1;
    }
    if let Some(Value::Array(faces)) = r.get("environment") {
        if faces.len() != 6 {
            r.insert("environment".into(), Value::String("t.png".into()));
        }
    }
}

// ---- OBJ and MTL ----

fn obj_number() -> BoxedStrategy<String> {
    prop_oneof![
        30 => (-4.0..4.0f64).prop_map(|x| format!("{x}")),
        6 => hostile_f64().prop_map(|x| format!("{x}")),
        1 => prop::sample::select(vec!["nan", "inf", "-inf", "1e999", "x", "", "0x10", "1,5"]).prop_map(str::to_string),
    ]
    .boxed()
}

fn obj_index() -> BoxedStrategy<String> {
    let i = prop_oneof![300 => 1..5i64, 8 => -3..0i64, 3 => 5..12i64, 1 => Just(0i64), 1 => Just(i64::MAX), 1 => Just(i64::MIN), 1 => Just(1 << 32)];
    let small = prop_oneof![300 => 1..3i64, 1 => Just(0i64), 1 => 3..6i64, 1 => Just(i64::MAX)];
    let slot = prop_oneof![2 => Just(None), 3 => small.prop_map(Some)];
    (i, slot.clone(), slot)
        .prop_map(|(v, vt, vn)| match (vt, vn) {
            (None, None) => format!("{v}"),
            (Some(t), None) => format!("{v}/{t}"),
            (None, Some(n)) => format!("{v}//{n}"),
            (Some(t), Some(n)) => format!("{v}/{t}/{n}"),
        })
        .boxed()
}

fn obj_line() -> BoxedStrategy<String> {
    let nums = |k: std::ops::Range<usize>| prop::collection::vec(obj_number(), k).prop_map(|v| v.join(" "));
    prop_oneof![
        12 => nums(3..4).prop_map(|n| format!("v {n}")),
        1 => nums(0..6).prop_map(|n| format!("v {n}")),
        2 => nums(2..3).prop_map(|n| format!("vt {n}")),
        2 => prop_oneof![3 => nums(3..4), 1 => Just("0 0 0".to_string()), 1 => Just("nan 0 0".to_string())].prop_map(|n| format!("vn {n}")),
        8 => prop::collection::vec(obj_index(), 3..5).prop_map(|c| format!("f {}", c.join(" "))),
        1 => prop::collection::vec(obj_index(), 0..8).prop_map(|c| format!("f {}", c.join(" "))),
        1 => prop::collection::vec(obj_index(), 0..5).prop_map(|c| format!("l {}", c.join(" "))),
        1 => prop::sample::select(vec!["o a", "g b", "s 1", "s off", "usemtl a", "usemtl b", "usemtl zz", "mtllib m.mtl",
            "mtllib missing.mtl", "mtllib /dev/zero", "# comment", "", "   ", "vp 0.5", "p 1", "\u{feff}v 0 0 0", "f\t1\t2\t3", "f 1 2 3 \\",
            "f\u{3000}1 2", "l\u{3000}1 2 3", "f 1 2 3\r", " \u{a0}f 1 2"])
            .prop_map(str::to_string),
        1 => ".{0,20}",
    ]
    .boxed()
}

/// OBJ text: four vertices first (so that most faces have corners to name), then lines of
/// every kind.
pub fn obj_text() -> BoxedStrategy<Vec<u8>> {
    prop_oneof![
        8 => prop::collection::vec(obj_line(), 0..40),
        1 => prop::collection::vec(obj_line(), 300..1200),
    ]
    .prop_map(|lines| {
        ("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 1\nvn 0 0 1\n".to_string() + &lines.join("\n") + "\n")
            .into_bytes()
    })
    .boxed()
}

fn mtl_line() -> BoxedStrategy<String> {
    let rgb = prop::collection::vec(obj_number(), 0..5).prop_map(|v| v.join(" "));
    prop_oneof![
        2 => prop::sample::select(vec!["a", "b", "zz", ""]).prop_map(|n| format!("newmtl {n}")),
        3 => (prop::sample::select(vec!["Ka", "Kd", "Ks", "Ke"]), rgb).prop_map(|(k, v)| format!("{k} {v}")),
        2 => (prop::sample::select(vec!["Ns", "Ni", "d", "Tr", "illum"]), obj_number()).prop_map(|(k, v)| format!("{k} {v}")),
        2 => prop::sample::select(PATHS).prop_map(|p| format!("map_Kd {p}")),
        1 => ".{0,20}",
    ]
    .boxed()
}

pub fn mtl_text() -> BoxedStrategy<Vec<u8>> {
    prop::collection::vec(mtl_line(), 0..16).prop_map(|lines| lines.join("\n").into_bytes()).boxed()
}

// ---- Images ----

/// The CRC-32 of a PNG chunk (ISO 3309, as zlib computes it), over its type and data.
pub fn crc32(bytes: &[u8]) -> u32 {
    let mut crc = !0u32;
    for &b in bytes {
        crc ^= b as u32;
        for _ in 0..8 {
            crc = if crc & 1 != 0 { (crc >> 1) ^ 0xEDB8_8320 } else { crc >> 1 };
        }
    }
    !crc
}

fn chunk(out: &mut Vec<u8>, kind: &[u8; 4], data: &[u8], good_crc: bool) {
    out.extend_from_slice(&(data.len() as u32).to_be_bytes());
    let start = out.len();
    out.extend_from_slice(kind);
    out.extend_from_slice(data);
    let crc = crc32(&out[start..]) ^ if good_crc { 0 } else { 1 };
    out.extend_from_slice(&crc.to_be_bytes());
}

/// A zlib stream of stored (uncompressed) blocks: RFC 1950 / 1951.
fn zlib_stored(data: &[u8]) -> Vec<u8> {
    let mut out = vec![0x78, 0x01];
    let blocks: Vec<&[u8]> = if data.is_empty() { vec![&[]] } else { data.chunks(65535).collect() };
    for (i, block) in blocks.iter().enumerate() {
        out.push((i + 1 == blocks.len()) as u8);
        let len = block.len() as u16;
        out.extend_from_slice(&len.to_le_bytes());
        out.extend_from_slice(&(!len).to_le_bytes());
        out.extend_from_slice(block);
    }
    let (mut a, mut b) = (1u32, 0u32);
    for &x in data {
        a = (a + x as u32) % 65521;
        b = (b + a) % 65521;
    }
    out.extend_from_slice(&((b << 16) | a).to_be_bytes());
    out
}

fn dimension() -> BoxedStrategy<u32> {
    prop_oneof![
        4 => 1..24u32,
        1 => prop::sample::select(vec![0, 1, 4096, 16384, 16385, 32768, 65535, 1 << 20, 1 << 31, u32::MAX]),
        1 => any::<u32>(),
    ]
    .boxed()
}

/// A PNG built chunk by chunk: a header of any size and format, image data that may or may not
/// fit it, checksums that may be wrong.
fn synthetic_png() -> BoxedStrategy<Vec<u8>> {
    (
        dimension(),
        dimension(),
        prop::sample::select(vec![1u8, 2, 4, 8, 16, 3, 0]),
        prop::sample::select(vec![0u8, 2, 3, 4, 6, 1, 7]),
        0..2u8,
        prop::collection::vec(any::<u8>(), 0..600),
        prop::bool::weighted(0.9),
        prop::bool::weighted(0.3),
    )
        .prop_map(|(w, h, depth, colour, interlace, data, good_crc, with_plte)| {
            let mut png = b"\x89PNG\r\n\x1a\n".to_vec();
            let mut ihdr = Vec::new();
            ihdr.extend_from_slice(&w.to_be_bytes());
            ihdr.extend_from_slice(&h.to_be_bytes());
            ihdr.extend_from_slice(&[depth, colour, 0, 0, interlace]);
            chunk(&mut png, b"IHDR", &ihdr, good_crc);
            if with_plte {
                chunk(&mut png, b"PLTE", &[255, 0, 0, 0, 255, 0], true);
            }
            chunk(&mut png, b"IDAT", &zlib_stored(&data), true);
            chunk(&mut png, b"IEND", &[], true);
            png
        })
        .boxed()
}

/// A real small PNG or JPEG from the `image` encoder.
fn encoded_image() -> BoxedStrategy<Vec<u8>> {
    (1..20u32, 1..20u32, any::<u64>(), prop::bool::ANY)
        .prop_map(|(w, h, seed, jpeg)| {
            let img = image::RgbaImage::from_fn(w, h, |x, y| {
                let v = seed.wrapping_mul(x as u64 * 31 + y as u64 * 17 + 1);
                image::Rgba([v as u8, (v >> 8) as u8, (v >> 16) as u8, (v >> 24) as u8])
            });
            let mut bytes = std::io::Cursor::new(Vec::new());
            if jpeg {
                image::DynamicImage::ImageRgba8(img).to_rgb8().write_to(&mut bytes, image::ImageFormat::Jpeg).unwrap();
            } else {
                img.write_to(&mut bytes, image::ImageFormat::Png).unwrap();
            }
            bytes.into_inner()
        })
        .boxed()
}

/// Image bytes: encoded or synthetic, then sometimes cut short or with bytes flipped.
pub fn image_bytes() -> BoxedStrategy<Vec<u8>> {
    let base = prop_oneof![3 => encoded_image(), 3 => synthetic_png(), 1 => prop::collection::vec(any::<u8>(), 0..64)];
    (
        base,
        prop::option::weighted(0.3, any::<prop::sample::Index>()),
        prop::collection::vec((any::<prop::sample::Index>(), any::<u8>()), 0..3),
    )
        .prop_map(|(mut bytes, cut, flips)| {
            if let Some(i) = cut {
                bytes.truncate(i.index(bytes.len() + 1));
            }
            if !bytes.is_empty() {
                for (i, b) in flips {
                    let at = i.index(bytes.len());
                    bytes[at] ^= b;
                }
            }
            bytes
        })
        .boxed()
}

// ---- Cases and the check ----

#[derive(Clone, Debug)]
pub enum Case {
    /// A scene and the files it may name (`m.obj`, `m.mtl`, `t.png`), loaded as the rasterizer
    /// loads it, with `max_error` px and a small triangle budget.
    Scene { toml: String, obj: Vec<u8>, mtl: Vec<u8>, png: Vec<u8>, max_error: f32 },
    /// An OBJ and its MTL, loaded with its materials, and the ray tracer's BVH built over it.
    Obj { obj: Vec<u8>, mtl: Vec<u8> },
    /// Image bytes decoded as a texture, a cube face or an equirectangular environment.
    Image { bytes: Vec<u8>, usage: ImageUse },
}

/// A scene case: half clean (a document of the right types, a good OBJ, MTL and PNG), half hostile.
pub fn scene_case() -> BoxedStrategy<Case> {
    let max_error = prop_oneof![4 => Just(0.5f32), 1 => prop::sample::select(vec![1e-9f32, 1e-3, 10.0, 1e30])];
    let clean = (
        scene_toml(Mode::Clean),
        prop_oneof![3 => Just(GOOD_OBJ.as_bytes().to_vec()), 1 => obj_text()],
        Just(GOOD_MTL.as_bytes().to_vec()),
        encoded_image(),
    );
    let hostile = (scene_toml(Mode::Hostile), obj_text(), mtl_text(), image_bytes());
    (prop_oneof![clean, hostile], max_error)
        .prop_map(|((toml, obj, mtl, png), max_error)| Case::Scene { toml, obj, mtl, png, max_error })
        .boxed()
}

/// A unit quad with UVs and normals in two MTL materials (one textured).
const GOOD_OBJ: &str =
    "mtllib m.mtl\nv -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvn 0 0 1\n\
    usemtl a\nf 1/1/1 2/2/1 3/3/1\nusemtl b\nf 1/1/1 3/3/1 4/4/1\n";
const GOOD_MTL: &str = "newmtl a\nKd 0.8 0.2 0.2\nnewmtl b\nKd 0.2 0.8 0.2\nmap_Kd t.png\n";

pub fn obj_case() -> BoxedStrategy<Case> {
    (obj_text(), mtl_text()).prop_map(|(obj, mtl)| Case::Obj { obj, mtl }).boxed()
}

pub fn image_case() -> BoxedStrategy<Case> {
    let usage = prop::sample::select(vec![ImageUse::Texture, ImageUse::CubeFace, ImageUse::Equirect]);
    (image_bytes(), usage).prop_map(|(bytes, usage)| Case::Image { bytes, usage }).boxed()
}

/// The texture limits of the runs: lavapipe's image dimensions, and a budget small enough that
/// a case cannot make the fuzzer itself hold gigabytes.
pub const FUZZ_TEXTURE_BYTES: u64 = 64 << 20;
/// A triangle budget that keeps every case's tessellation quick.
pub const FUZZ_TRIANGLES: u64 = 200_000;

fn budget() -> Budget {
    Budget { textures: TextureBudget::new(16384, 16384, FUZZ_TEXTURE_BYTES), triangles: FUZZ_TRIANGLES }
}

/// What a case came to (a refusal with its message).
#[derive(Debug, PartialEq, Eq)]
pub enum Outcome {
    Accepted,
    Refused(String),
}

/// Runs `case` with its files in `dir`. `Err` when a refusal breaks the rules: more than one
/// line, or a message that does not name the file.
pub fn run_case(case: &Case, dir: &Path) -> Result<Outcome, String> {
    let named = |e: UserError, file: &str| {
        let m = e.to_string();
        if m.is_empty() || m.contains('\n') {
            Err(format!("refusal is not one line: {m:?}"))
        } else if m.trim_end().ends_with(':') {
            Err(format!("refusal names the place but says nothing: {m:?}"))
        } else if !m.contains(file) {
            Err(format!("refusal does not name {file:?}: {m:?}"))
        } else {
            Ok(Outcome::Refused(m))
        }
    };
    let dir_name = dir.display().to_string();
    match case {
        Case::Scene { toml, obj, mtl, png, max_error } => {
            write(dir, &[("scene.toml", toml.as_bytes()), ("m.obj", obj), ("m.mtl", mtl), ("t.png", png)]);
            let loaded = ashlar::scene::Scene::load(&dir.join("scene.toml")).and_then(|scene| {
                let height = scene.height.min(4096);
                let view = ashlar::raster::tessellate::ViewBound::new(&scene.camera, height, *max_error);
                let mut budget = budget();
                // With the levels of detail: the window's load, the one that makes the most.
                ashlar::raster::scene::SceneData::load(&scene, &view, true, &mut budget)?;
                scene.check_files()?;
                if scene.sky || scene.environment.is_some() {
                    ashlar::raster::sky::environment_faces(&scene, &mut budget.textures)?;
                }
                Ok(())
            });
            match loaded {
                Ok(()) => Ok(Outcome::Accepted),
                Err(e) => named(e, &dir_name),
            }
        }
        Case::Obj { obj, mtl } => {
            write(dir, &[("m.obj", obj), ("m.mtl", mtl), ("t.png", b"")]);
            let source = ashlar::assets::Source::Dir(dir.to_path_buf());
            match ashlar::geometry::obj::load_obj_parts(&source, "m.obj", true) {
                Ok(file) => {
                    let mesh = file.merged();
                    check_mesh(&mesh)?;
                    let v = |i: u32| glam::DVec3::from(glam::Vec3::from(mesh.vertices[i as usize].position));
                    let tris: Vec<_> = mesh
                        .indices
                        .chunks_exact(3)
                        .enumerate()
                        .map(|(k, t)| {
                            ashlar::raytrace::cpu::triangle::Triangle::new(v(t[0]), v(t[1]), v(t[2]), k as u32)
                        })
                        .collect();
                    ashlar::raytrace::cpu::bvh::Bvh::build(&tris);
                    Ok(Outcome::Accepted)
                }
                Err(e) => named(e, &dir_name),
            }
        }
        Case::Image { bytes, usage } => {
            let mut budget = TextureBudget::new(16384, 16384, FUZZ_TEXTURE_BYTES);
            match ashlar::gpu::texture::decode(bytes, "fuzz-image.png", &mut budget, *usage) {
                Ok(img) => {
                    let spent = budget.total - budget.left;
                    if spent != img.width() as u64 * img.height() as u64 * 4 {
                        return Err(format!("charged {spent} bytes for a {}×{} image", img.width(), img.height()));
                    }
                    Ok(Outcome::Accepted)
                }
                Err(e) => named(e, "fuzz-image.png"),
            }
        }
    }
}

/// What an accepted mesh promises the renderers: indices in range, whole triangles, finite
/// positions, and unit-length-able normals (a zero one was replaced by the face normal) except
/// on triangles of no area.
fn check_mesh(mesh: &ashlar::geometry::mesh::MeshData) -> Result<(), String> {
    if !mesh.indices.len().is_multiple_of(3) {
        return Err(format!("{} indices is not whole triangles", mesh.indices.len()));
    }
    if let Some(i) = mesh.indices.iter().find(|&&i| i as usize >= mesh.vertices.len()) {
        return Err(format!("index {i} of {} vertices", mesh.vertices.len()));
    }
    for t in mesh.indices.chunks_exact(3) {
        let p = |i: u32| glam::Vec3::from(mesh.vertices[i as usize].position);
        if !(p(t[0]).is_finite() && p(t[1]).is_finite() && p(t[2]).is_finite()) {
            return Err("a non-finite position was accepted".into());
        }
        let area = (p(t[1]) - p(t[0])).cross(p(t[2]) - p(t[0]));
        let has_area = area.try_normalize().is_some();
        for &i in t {
            let n = glam::Vec3::from(mesh.vertices[i as usize].normal);
            if has_area && n.try_normalize().is_none() {
                return Err(format!("vertex {i} of a triangle with area has the normal {n}"));
            }
        }
    }
    Ok(())
}

fn write(dir: &Path, files: &[(&str, &[u8])]) {
    for (name, bytes) in files {
        std::fs::write(dir.join(name), bytes).expect("writing a fuzz case");
    }
}

/// A fresh scratch directory for one runner.
pub fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("ashlar-fuzz-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("a scratch directory");
    dir
}

/// The peak resident set of this process, in KiB (VmHWM).
pub fn peak_rss_kib() -> u64 {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| {
            s.lines().find_map(|l| {
                l.strip_prefix("VmHWM:").map(|v| v.trim().trim_end_matches("kB").trim().parse().unwrap_or(0))
            })
        })
        .unwrap_or(0)
}
