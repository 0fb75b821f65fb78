#version 450
// Whitted ray tracing (Whitted 1980, "An Improved Illumination Model for Shaded Display", CACM
// 23(6)), one invocation per pixel, 8×8 workgroups: the notes' sampling strategies over the pixel
// (sampling.glsl), a camera ray per sample (camera.glsl), and along it the ray tree
// (ray_tree.glsl): Phong at each hit with a shadow ray to every light (shading.glsl), mirror
// reflection and refraction to `max_depth`. Writes sRGB-encoded 8-bit colour to a storage image.
#ifndef NO_SUBGROUP_ARITHMETIC
#extension GL_KHR_shader_subgroup_arithmetic : require
#endif
// The build with RAY_QUERY traces through Vulkan's acceleration structures (raytrace/ray_query.glsl).
#ifdef RAY_QUERY
#extension GL_EXT_ray_query : require
#endif
#include "colour.glsl"
#include "raytrace/camera.glsl"
#include "raytrace/ray_tree.glsl"

layout(local_size_x = 8, local_size_y = 8) in;

// Set 1 is the kernel's own (src/raytrace/gpu/compute.rs); binding 1, the Poisson-disc
// patterns, is sampling.glsl's.
layout(set = 1, binding = 0, rgba8) uniform writeonly image2D out_image;
// The ray counters, STATS_SLOTS slots of STATS_SLOT_WORDS words: in each, the camera rays shot
// (for adaptive's average) and all rays traced, summed by the host.
layout(std430, set = 1, binding = 2) buffer Stats { uint words[]; } stats;
// Progressive accumulation (the window): rgb the sum of every sample so far, a their count.
layout(set = 1, binding = 3, rgba32f) uniform image2D accum;
// A headless render in several submissions (src/raytrace/gpu/batches.rs): each pixel's random
// state between them, so that the samples, and their sum in `accum`, are those of one dispatch.
// An image, not a buffer: a storage buffer's range is limited (128 MiB on lavapipe).
layout(set = 1, binding = 4, r32ui) uniform uimage2D rng_state;

// One camera sample through sub-pixel position `pixel`: its ray, traced. One call of radiance
// for the pinhole and the lens alike, so that the ray tree is compiled once (the note on
// radiance) and traced once per sample.
vec3 camera_sample(Camera cam, vec2 pixel, vec2 size, inout Sampler smp) {
    vec3 o, d;
    camera_ray(cam, pixel, size, smp, o, d);
    return radiance(o, d, smp);
}

void main() {
    // First, before the early return below puts everything after it under a mask (the note on
    // read_lights).
    read_lights();
    Camera camera = read_camera();
    read_objects();
    uvec2 size = uvec2(pc.width, pc.height);
    uvec2 px = gl_GlobalInvocationID.xy;
    if (px.x >= size.x || px.y >= size.y) {
        return;
    }
    Sampler smp = pixel_sampler(px, size.x);
    uint spp = smp.spp;
    // This submission traces samples [n, end) of the pixel's spp; a later one goes on where the
    // last stopped, with the same random stream and the same running sum (bit for bit the
    // single dispatch's: the sum is carried, not a sum of per-batch sums).
    uint n = min(pc.batch_first, spp);
    uint end = min(n + pc.batch_count, spp);
    // The carried state and the window's accumulation only in kernels that use them
    // (VARIANT_BATCHES, VARIANT_PROGRESSIVE): behind a test of a push constant, lavapipe makes the
    // image accesses whichever way the test goes (docs/bench.md#masked-branches).
    bool carry_in = has_feature(VARIANT_BATCHES) && (pc.batch_flags & BATCH_CARRY_IN) != 0u;
    vec3 sum = carry_in ? imageLoad(accum, ivec2(px)).rgb : vec3(0.0);
    if (carry_in) {
        smp.rng = imageLoad(rng_state, ivec2(px)).r;
    }
    // Adaptive super-sampling (the notes): a few rays, then more while the variance of the
    // pixel's estimate, s²/n (sampling::needs_more), exceeds the threshold; its samples are not
    // split into batches. Welford's running mean and sum of squares of the luminance. One loop
    // and one call site of camera_sample for every strategy (the note on radiance).
    bool adaptive = smp.pattern == AA_ADAPTIVE;
    uint first = min(4u, spp);
    float y_mean = 0.0;
    float m2 = 0.0;
    uint stop = adaptive ? spp : end;
    // The test at the bottom (the note on loops in traversal.glsl).
    if (n < stop) do {
        smp.sample_index = n;
        vec2 sp = sample_position(smp);
        vec3 c = camera_sample(camera, vec2(px) + sp, vec2(size), smp);
        sum += c;
        n += 1u;
        if (adaptive) {
            float y = luminance(c);
            float delta = y - y_mean;
            y_mean += delta / float(n);
            m2 += delta * (y - y_mean);
            if (n >= first && n >= 2u && (m2 / float(n - 1u)) / float(n) <= pc.threshold) {
                break;
            }
        }
    } while (n < stop);
    // The ray counters: one atomic add per subgroup, not per invocation, and to the workgroup's
    // slot (a cache line of its own), not to one pair of words for the whole dispatch
    // (docs/bench.md#ray-counters). build.rs also builds this kernel with NO_SUBGROUP_ARITHMETIC,
    // for a device without subgroupAdd in compute shaders.
    uint camera_rays = n - min(pc.batch_first, spp);
    uint slot = ((gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x) % STATS_SLOTS) * STATS_SLOT_WORDS;
#ifdef NO_SUBGROUP_ARITHMETIC
    atomicAdd(stats.words[slot], camera_rays);
    atomicAdd(stats.words[slot + 1u], g_rays);
#else
    camera_rays = subgroupAdd(camera_rays);
    uint all_rays = subgroupAdd(g_rays);
    if (subgroupElect()) {
        atomicAdd(stats.words[slot], camera_rays);
        atomicAdd(stats.words[slot + 1u], all_rays);
    }
#endif
    vec3 mean = sum / float(n);
    if (has_feature(VARIANT_BATCHES) && (pc.batch_flags & BATCH_CARRY_OUT) != 0u) {
        imageStore(accum, ivec2(px), vec4(sum, float(n)));
        imageStore(rng_state, ivec2(px), uvec4(smp.rng));
    }
    if (has_feature(VARIANT_PROGRESSIVE) && pc.accumulate != 0u) {
        // Progressive: add this frame's samples to those of the frames before (pc.accumulated
        // of them; 0 starts afresh, after a camera move) and show the mean of all.
        vec4 acc = pc.accumulated > 0u ? imageLoad(accum, ivec2(px)) : vec4(0.0);
        acc += vec4(sum, float(n));
        imageStore(accum, ivec2(px), acc);
        mean = acc.rgb / acc.a;
    }
    vec3 encoded = srgb_encode(mean);
    // pc.blue_first: the target stores blue first (a BGRA swapchain image, copied to bit for bit).
    imageStore(out_image, ivec2(px), vec4(pc.blue_first != 0u ? encoded.bgr : encoded, 1.0));
}
