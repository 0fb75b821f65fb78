//! Reading the SPIR-V that build.rs embeds: its instructions, and the debug names and
//! specialization-constant ids they declare (SPIR-V 1.6 specification, §2.3 and §3.52).

use std::collections::HashMap;

pub const OP_NAME: u32 = 5;
pub const OP_ENTRY_POINT: u32 = 15;
pub const OP_FUNCTION: u32 = 54;
pub const OP_FUNCTION_END: u32 = 56;
pub const OP_FUNCTION_CALL: u32 = 57;
pub const OP_DECORATE: u32 = 71;
/// OpDecorate's SpecId decoration.
const DECORATION_SPEC_ID: u32 = 1;

/// Each instruction of `spirv` past the header, as (opcode, operands).
pub fn instructions(spirv: &[u8]) -> Vec<(u32, Vec<u32>)> {
    let words: Vec<u32> = spirv.chunks_exact(4).map(|c| u32::from_le_bytes(c.try_into().unwrap())).collect();
    assert_eq!(words[0], 0x0723_0203, "not SPIR-V");
    let mut out = Vec::new();
    let mut i = 5; // past the header
    while i < words.len() {
        let (count, op) = ((words[i] >> 16) as usize, words[i] & 0xffff);
        assert!(count > 0 && i + count <= words.len(), "bad SPIR-V instruction at word {i}");
        out.push((op, words[i + 1..i + count].to_vec()));
        i += count;
    }
    out
}

/// Result id → its OpName (the string up to its end).
pub fn names(instructions: &[(u32, Vec<u32>)]) -> HashMap<u32, String> {
    instructions
        .iter()
        .filter(|(op, _)| *op == OP_NAME)
        .map(|(_, args)| {
            let bytes: Vec<u8> = args[1..].iter().flat_map(|w| w.to_le_bytes()).take_while(|&b| b != 0).collect();
            (args[0], String::from_utf8_lossy(&bytes).into_owned())
        })
        .collect()
}

/// Name → constant_id of every specialization constant `spirv` declares.
pub fn spec_ids(spirv: &[u8]) -> HashMap<String, u32> {
    let instructions = instructions(spirv);
    let names = names(&instructions);
    instructions
        .iter()
        .filter(|(op, args)| *op == OP_DECORATE && args[1] == DECORATION_SPEC_ID)
        .map(|(_, args)| (names.get(&args[0]).cloned().unwrap_or_else(|| format!("%{}", args[0])), args[2]))
        .collect()
}
