//! Numbers and TOML values that break things: the leaves every generated document is made of.

use proptest::prelude::*;
use toml::Value;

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

pub fn hostile_int() -> impl Strategy<Value = i64> {
    prop_oneof![
        4 => -3..20i64,
        1 => prop::sample::select(vec![0, 1, 8, 9, 16, 17, 16384, 16385, 65536, u32::MAX as i64, u32::MAX as i64 + 1, i64::MAX, i64::MIN, -1]),
    ]
}

/// Paths a scene might name: the case's own files, missing ones, a device, a directory.
pub const PATHS: &[&str] = &[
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

pub const WORDS: &[&str] = &[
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
