//! Scene documents: every table of the format with values of each key's type (a clean document,
//! made consistent so that it reaches the loaders) or of any type (a hostile one).

use proptest::prelude::*;
use toml::Value;

use super::values::{any_value, hostile_f64, hostile_int, PATHS, WORDS};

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
