//! Correlated multi-jittered sampling (Kensler 2013, "Correlated Multi-Jittered Sampling", Pixar
//! Technical Memo 13-01): `m × n` points, one in each cell of an `m × n` grid and one in each of
//! the `N = m·n` rows and columns of the fine grid (multi-jittered, Chiu, Shirley & Wang 1994);
//! "correlated": one shuffle of the fine positions shared by every coarse column (and row), which
//! Kensler measured to lower the variance further. The whole pattern comes from hashes of the
//! sample index and a pattern number, so any sample is made on its own, in any order, without
//! state: the GPU (shaders/include/raytrace/patterns.glsl) computes the same points in f32.

/// A permutation of `0..l` chosen by `p`: Kensler's hash, cycle-walked to stay below `l`
/// (Listing 3 of the memo).
pub fn permute(mut i: u32, l: u32, p: u32) -> u32 {
    let mut w = l.wrapping_sub(1);
    w |= w >> 1;
    w |= w >> 2;
    w |= w >> 4;
    w |= w >> 8;
    w |= w >> 16;
    loop {
        i ^= p;
        i = i.wrapping_mul(0xe170893d);
        i ^= p >> 16;
        i ^= (i & w) >> 4;
        i ^= p >> 8;
        i = i.wrapping_mul(0x0929eb3f);
        i ^= p >> 23;
        i ^= (i & w) >> 1;
        i = i.wrapping_mul(1 | p >> 27);
        i = i.wrapping_mul(0x6935fa69);
        i ^= (i & w) >> 11;
        i = i.wrapping_mul(0x74dcb303);
        i ^= (i & w) >> 2;
        i = i.wrapping_mul(0x9e501cc3);
        i ^= (i & w) >> 2;
        i = i.wrapping_mul(0xc860a3df);
        i &= w;
        i ^= i >> 5;
        if i < l {
            break;
        }
    }
    (i.wrapping_add(p)) % l
}

/// A hash of `i` to `[0, 1)` chosen by `p` (the memo's `randfloat`), as the top 24 bits so that
/// it is exact in f32 and below 1.
pub fn randfloat(mut i: u32, p: u32) -> f32 {
    i ^= p;
    i ^= i >> 17;
    i ^= i >> 10;
    i = i.wrapping_mul(0xb36534e5);
    i ^= i >> 12;
    i ^= i >> 21;
    i = i.wrapping_mul(0x93fc4795);
    i ^= 0xdf6e307f;
    i ^= i >> 17;
    i = i.wrapping_mul(1 | p >> 18);
    (i >> 8) as f32 * (1.0 / (1u32 << 24) as f32)
}

/// The grid of a pattern of `n` points: `m × (n / m)` with `m` the largest divisor of `n` not
/// above √n, so that every `n` gets exactly `n` points (a prime `n`: one row, still one point in
/// each of the `n` fine rows and columns).
pub fn grid(n: u32) -> (u32, u32) {
    let n = n.max(1);
    let m = (1..=(n as f64).sqrt() as u32).rev().find(|m| n.is_multiple_of(*m)).unwrap_or(1);
    (m, n / m)
}

/// Sample `s` of pattern `p` of `m × n` points in `[0, 1)²` (the memo's Listing 5, without its
/// shuffle of `s`: the samples are used all together, so their order does not matter).
/// Coarse cell: column `s mod m`, row `s div m`; within it the fine column and row are shared
/// permutations of the other axis's coarse index, plus a jitter.
pub fn sample(s: u32, m: u32, n: u32, p: u32) -> [f32; 2] {
    let (col, row) = (s % m, s / m);
    let sx = permute(col, m, p.wrapping_mul(0xa511e9b3));
    let sy = permute(row, n, p.wrapping_mul(0x63d83595));
    let jx = randfloat(s, p.wrapping_mul(0xa399d265));
    let jy = randfloat(s, p.wrapping_mul(0x711ad6a5));
    // x: coarse column col of m, fine column sy of n within it; y: coarse row, fine row sx.
    let x = (col as f32 + (sy as f32 + jx) / n as f32) / m as f32;
    let y = (row as f32 + (sx as f32 + jy) / m as f32) / n as f32;
    // Rounding may reach the cell's upper edge: keep the point inside.
    [x.min(1.0f32.next_down()), y.min(1.0f32.next_down())]
}

/// All `n` points of pattern `p`.
pub fn pattern(n: u32, p: u32) -> Vec<[f32; 2]> {
    let (m, rows) = grid(n);
    (0..m * rows).map(|s| sample(s, m, rows, p)).collect()
}

/// Pair `d ≥ 1` of sample `s` of `m × n` points of pattern `p` (a further dimension pair: the
/// lens, a light; the shader's `cmj_pair`): pattern `pair_scramble(p, d)`, so that the pair is
/// stratified like the first, at the sample's index shuffled by a permutation of its own (the
/// memo's permuted index), so that a sample's coarse cell in one pair says nothing of its cell in
/// another.
pub fn pair(s: u32, m: u32, n: u32, p: u32, d: u32) -> [f32; 2] {
    let q = super::sobol::hash_combine(p, d.wrapping_mul(0x9e37_79b9));
    sample(permute(s, m * n, q.wrapping_mul(0x5163_3e2d)), m, n, q)
}
