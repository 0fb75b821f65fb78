//! The trace kernel's start-up guard (docs/bench.md#one-call-site-per-stage): lavapipe inlines every call of
//! the kernel before it folds the specialization constants, so each call site of the hit and
//! shading code is compiled whether or not the scene's kernel can reach it. A second, dead copy
//! of the ray tree once doubled `vkCreateComputePipelines` (direct twin: 1.0 → 1.8 s). This counts,
//! in the SPIR-V that build.rs embeds, how many copies of each function full inlining makes from
//! the entry point, and holds the expensive ones to one copy per live use.

use std::collections::HashMap;

mod common;
use common::spirv::{self, OP_ENTRY_POINT, OP_FUNCTION, OP_FUNCTION_CALL, OP_FUNCTION_END, OP_NAME};

/// Function name (up to its '(') → how many times full inlining copies it into the entry point.
fn inlined_copies(spirv: &[u8]) -> HashMap<String, u64> {
    let instructions = spirv::instructions(spirv);
    let names: HashMap<u32, String> = spirv::names(&instructions)
        .into_iter()
        .map(|(id, name)| (id, name.split('(').next().unwrap().to_string()))
        .collect();
    let mut calls: HashMap<u32, Vec<u32>> = HashMap::new();
    let (mut entry, mut current) = (None, None);
    for (op, args) in &instructions {
        match *op {
            OP_ENTRY_POINT => entry = Some(args[1]),
            OP_FUNCTION => current = Some(args[1]),
            OP_FUNCTION_END => current = None,
            OP_FUNCTION_CALL => calls.entry(current.expect("a call outside a function")).or_default().push(args[2]),
            _ => {}
        }
    }
    // The call graph is acyclic (GLSL has no recursion): walk it, multiplying call counts.
    fn walk(f: u32, calls: &HashMap<u32, Vec<u32>>, copies: &mut HashMap<u32, u64>) {
        *copies.entry(f).or_default() += 1;
        for &g in calls.get(&f).map(Vec::as_slice).unwrap_or_default() {
            walk(g, calls, copies);
        }
    }
    let mut copies = HashMap::new();
    walk(entry.expect("no entry point"), &calls, &mut copies);
    copies.into_iter().map(|(id, n)| (names.get(&id).cloned().unwrap_or_else(|| format!("%{id}")), n)).collect()
}

#[test]
fn the_trace_kernel_inlines_one_copy_of_each_stage_of_a_ray() {
    // Both builds: the usual one and the one for devices without subgroup arithmetic.
    for spirv in [ashlar::shaders::RAYTRACE_TRACE_COMP, ashlar::shaders::RAYTRACE_TRACE_COMP_NO_SUBGROUP_ARITHMETIC] {
        one_copy_of_each_stage(spirv);
    }
}

fn one_copy_of_each_stage(spirv: &[u8]) {
    let copies = inlined_copies(spirv);
    // object_hit once in closest_hit and once in transmittance, which shade_local's every-light
    // loop and its one-light path (`--light-selection one`) share.
    for (name, most) in [
        ("camera_sample", 1),
        ("radiance", 1),
        ("closest_hit", 1),
        ("surface_light", 1),
        ("shade_local", 1),
        ("transmittance", 1),
        ("object_hit", 2),
    ] {
        let n = copies.get(name).copied().unwrap_or(0);
        assert!(n >= 1, "{name} is not called from the trace kernel (renamed? update this test)");
        assert!(n <= most, "{name} is inlined {n} times into the trace kernel (at most {most}): {copies:?}");
    }
}

#[test]
fn the_counter_sees_a_second_call_site() {
    // The counter itself, on a module built by hand whose entry point calls one function twice
    // (as main's two sample loops once called camera_sample).
    let mut w: Vec<u32> = vec![0x0723_0203, 0x0001_0000, 0, 100, 0];
    let op = |count: u32, code: u32| (count << 16) | code;
    let name = |id: u32, s: &str| {
        let mut bytes = s.as_bytes().to_vec();
        bytes.resize((bytes.len() / 4 + 1) * 4, 0);
        let mut v = vec![op(2 + bytes.len() as u32 / 4, OP_NAME), id];
        v.extend(bytes.chunks(4).map(|c| u32::from_le_bytes(c.try_into().unwrap())));
        v
    };
    w.extend([op(4, OP_ENTRY_POINT), 5, 1, 0]); // GLCompute %1, an empty name
    w.extend(name(1, "main("));
    w.extend(name(2, "radiance(vf3;vf3;"));
    w.extend([op(5, OP_FUNCTION), 9, 2, 0, 8, op(1, OP_FUNCTION_END)]);
    w.extend([op(5, OP_FUNCTION), 9, 1, 0, 8]);
    w.extend([op(4, OP_FUNCTION_CALL), 9, 3, 2, op(4, OP_FUNCTION_CALL), 9, 4, 2]);
    w.push(op(1, OP_FUNCTION_END));
    let bytes: Vec<u8> = w.iter().flat_map(|x| x.to_le_bytes()).collect();
    let copies = inlined_copies(&bytes);
    assert_eq!(copies.get("radiance"), Some(&2));
    assert_eq!(copies.get("main"), Some(&1));
}
