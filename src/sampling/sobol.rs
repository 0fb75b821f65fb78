//! The Sobol' sequence's first two dimensions with Owen scrambling, as Burley 2020 does it
//! ("Practical Hash-based Owen Scrambling", JCGT 9(4)): each dimension is scrambled by a nested
//! uniform (Owen) scramble made of a hash (Laine & Karras 2011) between two bit reversals, and the
//! index is scrambled the same way, which shuffles the sequence while keeping every aligned block
//! of 2^k points a (0, k, 2)-net: one point in every elementary interval of area 2^-k. Each pixel
//! gets its own seed, so pixels do not share a pattern (no structured aliasing). Stateless: the
//! GPU (shaders/include/raytrace/patterns.glsl) computes the same points.

/// Laine & Karras's hash, which changes each bit only from the bits below it (Burley's
/// `laine_karras_permutation`, with his improved constants).
fn laine_karras(mut x: u32, seed: u32) -> u32 {
    x = x.wrapping_add(seed);
    x ^= x.wrapping_mul(0x6c50b47c);
    x ^= x.wrapping_mul(0xb82f1e52);
    x ^= x.wrapping_mul(0xc7afe638);
    x ^= x.wrapping_mul(0x8d22f6e6);
    x
}

/// An Owen scramble of a 32-bit fixed-point fraction: each bit flipped by a hash of the bits
/// above it (in the fraction), by reversing so that the hash's "bits below" are those.
pub fn nested_uniform_scramble(x: u32, seed: u32) -> u32 {
    laine_karras(x.reverse_bits(), seed).reverse_bits()
}

/// Sobol' dimension 0 (van der Corput) and 1 (direction numbers v_k = v_{k−1} ⊕ v_{k−1} >> 1 from
/// v_0 = 2^31, the primitive polynomial x + 1), as 32-bit fractions.
///
/// Dimension 1 without the loop over the index's bits: v_k has bit 31 − j set iff C(k, j) is odd,
/// which by Lucas's theorem is iff j's bits are a subset of k's. So bit 31 − j of the point is the
/// XOR of the index's bits k ⊇ j, a superset transform over the 5-bit positions: five
/// shift-mask-XOR steps and one reversal, against up to 32 masked passes of a loop on the GPU
/// (`tests/sampling.rs` checks it against the recurrence).
pub fn sobol2(index: u32) -> [u32; 2] {
    let mut w = index;
    w ^= (w >> 1) & 0x5555_5555;
    w ^= (w >> 2) & 0x3333_3333;
    w ^= (w >> 4) & 0x0f0f_0f0f;
    w ^= (w >> 8) & 0x00ff_00ff;
    w ^= (w >> 16) & 0x0000_ffff;
    [index.reverse_bits(), w.reverse_bits()]
}

/// Burley's `hash_combine` (boost's), for one seed per dimension.
pub fn hash_combine(seed: u32, v: u32) -> u32 {
    seed ^ (v.wrapping_add(seed << 6).wrapping_add(seed >> 2))
}

/// Point `index` of the shuffled, Owen-scrambled sequence of `seed`, in `[0, 1)²` (24 bits,
/// exact in f32).
pub fn sample(index: u32, seed: u32) -> [f32; 2] {
    let i = nested_uniform_scramble(index, seed);
    let [x, y] = sobol2(i);
    let x = nested_uniform_scramble(x, hash_combine(seed, 0));
    let y = nested_uniform_scramble(y, hash_combine(seed, 1));
    let f = |u: u32| (u >> 8) as f32 * (1.0 / (1u32 << 24) as f32);
    [f(x), f(y)]
}

/// The first `n` points of `seed`'s sequence.
pub fn pattern(n: u32, seed: u32) -> Vec<[f32; 2]> {
    (0..n.max(1)).map(|i| sample(i, seed)).collect()
}

/// Pair `d ≥ 1` of point `index` (a further dimension pair; the shader's `sobol_pair`): the
/// sequence of another seed, whose own index shuffle (`sample`'s first scramble) decorrelates
/// the pairs (Burley 2020 §4).
pub fn pair(index: u32, seed: u32, d: u32) -> [f32; 2] {
    sample(index, hash_combine(seed, d.wrapping_mul(0x9e37_79b9)))
}
