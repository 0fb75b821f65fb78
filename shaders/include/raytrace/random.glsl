// Random numbers: PCG with a 32-bit state (the RXS-M-XS output of O'Neill 2014, as "pcg" in
// Jarzynski & Olano, "Hash Functions for GPU Rendering", JCGT 9(3), 2020). The CPU Rng is the
// 64-bit pcg32; these shaders have no 64-bit integers (shaderInt64 is not enabled), so the GPU
// stream is reproducible for a seed but not the same numbers as the CPU's.
#ifndef RAYTRACE_RANDOM_GLSL
#define RAYTRACE_RANDOM_GLSL

// The RXS-M-XS permutation of a 32-bit state.
uint pcg_output(uint state) {
    uint word = ((state >> ((state >> 28u) + 4u)) ^ state) * 277803737u;
    return (word >> 22u) ^ word;
}

// One step of the state: an LCG mod 2³² (full period: odd increment, multiplier ≡ 1 mod 4).
uint pcg_step(uint state) {
    return state * 747796405u + 2891336453u;
}

// A hash of v (a seed, a pixel index): the output of one step from v.
uint pcg_hash(uint v) {
    return pcg_output(pcg_step(v));
}

// The next number of the stream whose state is `state`, uniform in [0, 1): the top 24 bits, exact
// in f32 and below 1 (as sampling::Rng::next_f32). The stream steps the LCG and permutes its
// state; iterating the hash itself instead would walk the cycles of one fixed permutation, some
// short: 64 and 1024 samples then plateaued at the same biased pixel values (RMSE 13 levels
// against each other).
float pcg_next(inout uint state) {
    uint x = state;
    state = pcg_step(state);
    return float(pcg_output(x) >> 8) * (1.0 / 16777216.0);
}

#endif
