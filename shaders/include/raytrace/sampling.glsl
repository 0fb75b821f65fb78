// A pixel's sampling state, passed to whatever draws from it, and the strategies over it: where
// in the pixel each camera sample goes (the notes' strategies and those of patterns.glsl), and
// the further dimension pairs of that sample (the lens, each area light).
#ifndef RAYTRACE_SAMPLING_GLSL
#define RAYTRACE_SAMPLING_GLSL

#include "raytrace/bindings.glsl"
#include "raytrace/patterns.glsl"
#include "raytrace/random.glsl"

// Precomputed Poisson-disc patterns (sampling::poisson_disc): POISSON_PATTERNS × spp points.
layout(std430, set = 1, binding = 1) readonly buffer Poisson { vec2 poisson[]; };

struct Sampler {
    uint rng;          // the pixel's random stream (random.glsl)
    uint pattern;      // the strategy, AA_*
    uint spp;          // the pixel's camera samples
    uint sample_index; // the camera sample being traced
    float time;        // its shutter time, shared by its whole ray tree (motion blur)
    uint scramble;     // the pixel's CMJ pattern or Sobol' seed
    uint cmj_m;        // CMJ's columns for the spp camera samples,
    uint cmj_m_light;  // and for the spp × light_samples shadow samples of an area light
    uint morton;       // zsobol: the pixel's Morton code,
    uint zseed;        // and the image's seed
    uint poisson;      // the pixel's Poisson-disc pattern
};

// The sampling state of the pixel at px, for an image `width` wide, before its first sample.
Sampler pixel_sampler(uvec2 px, uint width) {
    Sampler smp;
    uint pixel = px.y * width + px.x;
    smp.rng = pcg_hash(pixel ^ pcg_hash(pc.seed));
    smp.pattern = AA == VARIANT_DYNAMIC ? pc.aa : AA;
    smp.spp = smp.pattern == AA_CENTRE ? 1u : SPP != VARIANT_DYNAMIC ? SPP : max(pc.spp, 1u);
    smp.sample_index = 0u;
    smp.time = 0.0;
    smp.poisson = pcg_hash(smp.rng + 0x9e3779b9u) % POISSON_PATTERNS;
    smp.scramble = pcg_hash(smp.rng ^ 0x85ebca6bu);
    smp.morton = zsobol_morton(px);
    smp.zseed = pcg_hash(pc.seed ^ 0x85ebca6bu);
    smp.cmj_m = smp.pattern != AA_CMJ ? 1u : CMJ_M != VARIANT_DYNAMIC ? CMJ_M : cmj_columns(smp.spp);
    smp.cmj_m_light = smp.pattern != AA_CMJ || light_samples() == 1u ? smp.cmj_m
                      : CMJ_M_LIGHT != VARIANT_DYNAMIC ? CMJ_M_LIGHT : cmj_columns(smp.spp * light_samples());
    return smp;
}

// The next number of the pixel's random stream, uniform in [0, 1).
float rnd(inout Sampler smp) {
    return pcg_next(smp.rng);
}

// Two numbers in [0, 1)² for pair d ≥ 1 of the camera sample's dimensions (the lens: 1; area
// light i's shadow sample k of per_sample: 2 + i): cmj, sobol and zsobol stratify it over the
// spp × per_sample samples as they do the pixel position; the other strategies draw two random
// numbers.
vec2 sample_pair(inout Sampler smp, uint d, uint k, uint per_sample) {
    uint i = smp.sample_index * per_sample + k;
    uint n = smp.spp * per_sample;
    if (smp.pattern == AA_CMJ) {
        uint m = per_sample == 1u ? smp.cmj_m : smp.cmj_m_light;
        return cmj_pair(i, m, n / m, smp.scramble, d);
    }
    if (smp.pattern == AA_SOBOL) {
        return sobol_pair(i, smp.scramble, d);
    }
    if (smp.pattern == AA_ZSOBOL) {
        return zsobol_pair(smp.morton, i, n, smp.zseed, d);
    }
    float a = rnd(smp);
    return vec2(a, rnd(smp));
}

// The sub-pixel position, in [0, 1)², of the camera sample being traced. Grid and jittered
// visit their strata row by row (docs/bench.md#stratum-order: the permuted order lavapipe 22.3
// once needed is the batch cap's defect, which that driver's batches now avoid).
vec2 sample_position(inout Sampler smp) {
    uint i = smp.sample_index;
    uint n = smp.spp;
    uint pattern = smp.pattern;
    switch (pattern) {
    case AA_GRID: {
        vec4 c = stratum(i, n);
        return 0.5 * (c.xy + c.zw);
    }
    case AA_RANDOM:
    case AA_ADAPTIVE:
        return vec2(rnd(smp), rnd(smp));
    case AA_POISSON:
        return poisson[smp.poisson * n + i];
    case AA_JITTERED: {
        vec4 c = stratum(i, n);
        return min(mix(c.xy, c.zw, vec2(rnd(smp), rnd(smp))), c.zw - 1e-7);
    }
    case AA_CMJ:
        return cmj_sample(i, smp.cmj_m, n / smp.cmj_m, smp.scramble);
    case AA_SOBOL:
        return sobol_sample(i, smp.scramble);
    case AA_ZSOBOL:
        return zsobol_sample(smp.morton, i, n, smp.zseed);
    }
    return vec2(0.5);
}

#endif
