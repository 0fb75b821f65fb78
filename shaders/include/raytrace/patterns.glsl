// Sample patterns over [0, 1)², stateless (each sample from its index and a per-pixel seed, or
// for zsobol the pixel's Morton code and the image's seed, so batches and any order give the same
// points): the notes' strata (grid and jittered), and beyond the notes correlated multi-jittered
// (Kensler 2013), Owen-scrambled Sobol' (Burley 2020) and Sobol' shared by the pixels in Z order
// (Ahmed & Wonka 2020). Each is the CPU reference's arithmetic (src/sampling.rs `strata`,
// src/sampling/cmj.rs, sobol.rs, zsobol.rs), which documents it.
#ifndef RAYTRACE_PATTERNS_GLSL
#define RAYTRACE_PATTERNS_GLSL

// ZSOBOL_TILE_BITS (src/abi/constants.rs).
#include "abi.glsl"
#include "math.glsl"

// Cell i of sampling::strata(n): ⌊√n⌋ rows, the first n mod rows of them one cell wider, every
// cell of area exactly 1/n. Returns (x0, y0, x1, y1).
vec4 stratum(uint i, uint n) {
    uint rows = uint(floor(sqrt(float(n))));
    uint base = n / rows;
    uint extra = n % rows;
    uint wide = extra * (base + 1u);
    uint row, col, cols, done;
    if (i < wide) {
        cols = base + 1u;
        row = i / cols;
        col = i % cols;
        done = row * cols;
    } else {
        uint j = i - wide;
        cols = base;
        row = extra + j / base;
        col = j % base;
        done = wide + (row - extra) * base;
    }
    return vec4(float(col) / float(cols), float(done) / float(n), float(col + 1u) / float(cols), float(done + cols) / float(n));
}

// ---- Correlated multi-jittered sampling (src/sampling/cmj.rs, Kensler 2013): the same hashes.
uint cmj_permute(uint i, uint l, uint p) {
    uint w = l - 1u;
    w |= w >> 1u;
    w |= w >> 2u;
    w |= w >> 4u;
    w |= w >> 8u;
    w |= w >> 16u;
    do {
        i ^= p;
        i *= 0xe170893du;
        i ^= p >> 16u;
        i ^= (i & w) >> 4u;
        i ^= p >> 8u;
        i *= 0x0929eb3fu;
        i ^= p >> 23u;
        i ^= (i & w) >> 1u;
        i *= 1u | p >> 27u;
        i *= 0x6935fa69u;
        i ^= (i & w) >> 11u;
        i *= 0x74dcb303u;
        i ^= (i & w) >> 2u;
        i *= 0x9e501cc3u;
        i ^= (i & w) >> 2u;
        i *= 0xc860a3dfu;
        i &= w;
        i ^= i >> 5u;
    } while (i >= l);
    return (i + p) % l;
}

float cmj_randfloat(uint i, uint p) {
    i ^= p;
    i ^= i >> 17u;
    i ^= i >> 10u;
    i *= 0xb36534e5u;
    i ^= i >> 12u;
    i ^= i >> 21u;
    i *= 0x93fc4795u;
    i ^= 0xdf6e307fu;
    i ^= i >> 17u;
    i *= 1u | p >> 18u;
    return float(i >> 8u) * (1.0 / 16777216.0);
}

// cmj::grid's m for n samples: the largest divisor of n not above √n.
uint cmj_columns(uint n) {
    uint m = max(uint(sqrt(float(n))), 1u);
    while (m > 1u && n % m != 0u) {
        m -= 1u;
    }
    return m;
}

// cmj::sample: sample s of pattern p of m × n points.
vec2 cmj_sample(uint s, uint m, uint n, uint p) {
    uint col = s % m;
    uint row = s / m;
    uint sx = cmj_permute(col, m, p * 0xa511e9b3u);
    uint sy = cmj_permute(row, n, p * 0x63d83595u);
    float jx = cmj_randfloat(s, p * 0xa399d265u);
    float jy = cmj_randfloat(s, p * 0x711ad6a5u);
    vec2 q = vec2((float(col) + (float(sy) + jx) / float(n)) / float(m), (float(row) + (float(sx) + jy) / float(m)) / float(n));
    return min(q, vec2(1.0 - UNIT_ROUNDOFF));
}

// ---- Owen-scrambled Sobol' (src/sampling/sobol.rs, Burley 2020): the same hashes.
uint laine_karras(uint x, uint seed) {
    x += seed;
    x ^= x * 0x6c50b47cu;
    x ^= x * 0xb82f1e52u;
    x ^= x * 0xc7afe638u;
    x ^= x * 0x8d22f6e6u;
    return x;
}

uint nested_uniform_scramble(uint x, uint seed) {
    return bitfieldReverse(laine_karras(bitfieldReverse(x), seed));
}

uint hash_combine(uint seed, uint v) {
    return seed ^ (v + (seed << 6u) + (seed >> 2u));
}

vec2 sobol_sample(uint index, uint seed) {
    uint i = nested_uniform_scramble(index, seed);
    // Dimension 1 as sobol::sobol2 computes it (a superset transform, no loop).
    uint y = i;
    y ^= (y >> 1u) & 0x55555555u;
    y ^= (y >> 2u) & 0x33333333u;
    y ^= (y >> 4u) & 0x0f0f0f0fu;
    y ^= (y >> 8u) & 0x00ff00ffu;
    y ^= (y >> 16u) & 0x0000ffffu;
    y = bitfieldReverse(y);
    uint x = nested_uniform_scramble(bitfieldReverse(i), hash_combine(seed, 0u));
    y = nested_uniform_scramble(y, hash_combine(seed, 1u));
    return vec2(float(x >> 8u), float(y >> 8u)) * (1.0 / 16777216.0);
}

// ---- Further dimension pairs (the lens, each area light) of the same sample: pair d ≥ 1 of
// sample s. The pattern of another scramble, so that each pair is stratified like the pixel's,
// and the sample's index shuffled per pair, so that pairs are not correlated with each other (a
// CMJ sample's coarse cell is its index: unshuffled, the lens point would follow the pixel
// position). Kensler 2013 §4 (CMJ's permuted index), Burley 2020 §4 (Sobol' shuffled per pair).
// src/sampling/cmj.rs and sobol.rs `pair` are the CPU reference.
uint pair_scramble(uint p, uint d) {
    return hash_combine(p, d * 0x9e3779b9u);
}

vec2 cmj_pair(uint s, uint m, uint n, uint p, uint d) {
    uint q = pair_scramble(p, d);
    return cmj_sample(cmj_permute(s, m * n, q * 0x51633e2du), m, n, q);
}

vec2 sobol_pair(uint index, uint seed, uint d) {
    return sobol_sample(index, pair_scramble(seed, d));
}

// ---- Sobol' shared by the image's pixels in Z order (src/sampling/zsobol.rs, Ahmed & Wonka
// 2020), which documents it: the same arithmetic. z is the pixel's Morton code.
uint zsobol_morton(uvec2 p) {
    uvec2 v = p & 0xffffu;
    v = (v | (v << 8u)) & 0x00ff00ffu;
    v = (v | (v << 4u)) & 0x0f0f0f0fu;
    v = (v | (v << 2u)) & 0x33333333u;
    v = (v | (v << 1u)) & 0x55555555u;
    return v.x | (v.y << 1u);
}

// zsobol::locate: sample s of n of pixel z's index in the shared sequence, and its tile's seed.
uvec2 zsobol_locate(uint z, uint s, uint n, uint seed) {
    uint l = n <= 1u ? 0u : uint(findMSB(n - 1u)) + 1u;
    uint rank_bits = 2u * min(ZSOBOL_TILE_BITS, (32u - l) / 2u);
    uint rank = z & ((1u << rank_bits) - 1u);
    uint index = (l >= 32u ? 0u : rank << l) + s;
    return uvec2(index, hash_combine(seed, z >> rank_bits));
}

vec2 zsobol_sample(uint z, uint s, uint n, uint seed) {
    uvec2 at = zsobol_locate(z, s, n, seed);
    return sobol_sample(at.x, at.y);
}

vec2 zsobol_pair(uint z, uint s, uint n, uint seed, uint d) {
    uvec2 at = zsobol_locate(z, s, n, seed);
    return sobol_pair(at.x, at.y, d);
}

#endif
