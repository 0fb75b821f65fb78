//! OBJ and MTL text: every kind of line, numbers and indices in and out of range.

use proptest::prelude::*;

use super::values::{hostile_f64, PATHS};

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
