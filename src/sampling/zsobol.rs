//! Owen-scrambled Sobol' spread over the image in Z order: a sampler whose error is blue noise
//! across pixels (Ahmed & Wonka 2020, "Screen-Space Blue-Noise Diffusion of Monte Carlo Sampling
//! Error via Hierarchical Ordering of Pixels"; pbrt-v4's `ZSobolSampler` is the same idea).
//!
//! Every other pattern gives each pixel its own sequence, so neighbouring pixels' errors are
//! independent: white noise. Here the whole image shares one sequence ([`super::sobol`]): the
//! pixels are ranked along a Morton (Z) curve, and the pixel of rank r takes the points
//! [r·2^L, r·2^L + spp) of it, L = ⌈log₂ spp⌉. At a power-of-two spp, an aligned 2^k × 2^k block
//! of pixels is a run of 4^k ranks, so it holds an aligned block of 4^k·2^L points, which in a
//! (0, 2)-sequence is a (0, 2k + L, 2)-net: the block's samples are stratified together, and each
//! pixel's own points are a (0, L, 2)-net. (At another spp each pixel takes the first spp points of
//! its block of 2^L: the blocks are still disjoint, but not nets.) The error of neighbouring pixels
//! then tends to cancel; what is left is at high spatial frequencies, which the eye (and FLIP's
//! contrast sensitivity filter) sees least. Per pixel the variance is [`super::sobol`]'s, so
//! RMSE hardly changes; the perceived error does (docs/bench.md).
//!
//! The index shuffle of [`super::sobol::sample`] (a nested uniform scramble of the index) maps
//! every aligned block of 2^j indices onto another, so the Z order keeps its blocks while each
//! dimension pair gets its own random order of them (Burley 2020 §4): the pairs are not
//! correlated, and the curve's visible order (an unscrambled Z) is gone. This base-2 scramble
//! of the Morton rank is Vegdahl's simplification (psychopath.io, 2022, "Owen-scrambling based
//! dithered blue noise sampling") of the paper's random base-4 digit permutations, which pbrt-v4
//! keeps; it needs no table, and the net property tested here holds for both.
//!
//! 32-bit indices: the Morton rank is taken within tiles of 2^t × 2^t pixels, 2t + L ≤ 32 and
//! t ≤ [`TILE_BITS`], and each tile has its own seed (tiles are independent, as pixels are in
//! the other patterns). Stateless, as the GPU needs it: sample s of a pixel from the pixel, s,
//! spp and the image's seed (shaders/include/raytrace/patterns.glsl computes the same points;
//! raytrace/sampling.glsl derives the image's seed from `--seed` as `pcg_hash(seed ^ 0x85ebca6b)`).

use super::sobol;

/// The largest tile's side, in bits: 256 × 256 pixels (16 bits of rank). The blue noise is a
/// matter of a few pixels; larger tiles would leave fewer bits for the samples.
pub const TILE_BITS: u32 = crate::abi::ZSOBOL_TILE_BITS;

/// L = ⌈log₂ n⌉: the bits of a pixel's run of indices (0 for one sample).
pub fn sample_bits(n: u32) -> u32 {
    32 - n.max(1).saturating_sub(1).leading_zeros()
}

/// The tile's side in bits for n samples per pixel: 2t + L ≤ 32.
pub fn tile_bits(n: u32) -> u32 {
    TILE_BITS.min((32 - sample_bits(n)) / 2)
}

/// The Morton (Z-order) code of a pixel: x's bits at the even positions, y's at the odd, of the
/// low 16 bits of each: enough, as images are at most `limits::MAX_IMAGE_SIZE` (16384) wide.
pub fn morton(x: u32, y: u32) -> u32 {
    let spread = |v: u32| {
        let mut v = v & 0xffff;
        v = (v | (v << 8)) & 0x00ff_00ff;
        v = (v | (v << 4)) & 0x0f0f_0f0f;
        v = (v | (v << 2)) & 0x3333_3333;
        (v | (v << 1)) & 0x5555_5555
    };
    spread(x) | (spread(y) << 1)
}

/// Sample `s` of `n` of the pixel whose Morton code is `z`: its index in the shared sequence
/// and the seed of the pixel's tile.
pub fn locate(z: u32, s: u32, n: u32, seed: u32) -> (u32, u32) {
    let rank_bits = 2 * tile_bits(n); // at most 16
    let rank = z & ((1u32 << rank_bits) - 1);
    // checked: L = 32 (over 2^31 samples) leaves no rank bits, and rank is 0.
    let index = rank.checked_shl(sample_bits(n)).unwrap_or(0).wrapping_add(s);
    (index, sobol::hash_combine(seed, z >> rank_bits))
}

/// The pixel position of sample `s` of `n` in pixel `(x, y)`, in `[0, 1)²`.
pub fn sample(x: u32, y: u32, s: u32, n: u32, seed: u32) -> [f32; 2] {
    let (index, seed) = locate(morton(x, y), s, n, seed);
    sobol::sample(index, seed)
}

/// Pair `d ≥ 1` (the lens, a light) of sample `s` of `n` in pixel `(x, y)`: [`super::sobol::pair`],
/// whose index shuffle gives the pair its own order of the blocks.
pub fn pair(x: u32, y: u32, s: u32, n: u32, seed: u32, d: u32) -> [f32; 2] {
    let (index, seed) = locate(morton(x, y), s, n, seed);
    sobol::pair(index, seed, d)
}

/// The `n` points of pixel `(x, y)`.
pub fn pattern(x: u32, y: u32, n: u32, seed: u32) -> Vec<[f32; 2]> {
    (0..n.max(1)).map(|s| sample(x, y, s, n, seed)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bits_and_tiles() {
        assert_eq!([1, 2, 3, 4, 5, 16, 17].map(sample_bits), [0, 1, 2, 2, 3, 4, 5]);
        assert_eq!(sample_bits(0), 0);
        assert_eq!(sample_bits(u32::MAX), 32);
        assert_eq!(tile_bits(1), TILE_BITS);
        assert_eq!(tile_bits(1 << 16), TILE_BITS);
        assert_eq!(tile_bits((1 << 16) + 1), 7);
        assert_eq!(tile_bits(u32::MAX), 0);
        assert_eq!(morton(0b11, 0b01), 0b0111);
        assert_eq!(morton(0xffff, 0), 0x5555_5555);
    }
}
