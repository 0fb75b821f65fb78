#version 450
// Whitted ray tracing (Whitted 1980, "An Improved Illumination Model for Shaded Display", CACM
// 23(6)), one invocation per pixel, 8×8 workgroups: Phong at the nearest hit from the shared
// include, shadow rays to every light, mirror reflection and refraction to `max_depth`, and the
// notes' sampling strategies over the pixel. Writes sRGB-encoded 8-bit colour to a storage image.
#ifndef NO_SUBGROUP_ARITHMETIC
#extension GL_KHR_shader_subgroup_arithmetic : require
#endif
#include "rt_scene.glsl"
#include "phong.glsl"
#include "fresnel.glsl"
#include "samplers.glsl"

layout(local_size_x = 8, local_size_y = 8) in;

layout(set = 1, binding = 0, rgba8) uniform writeonly image2D out_image;
// Precomputed Poisson-disc patterns (sampling::poisson_disc): POISSON_PATTERNS × spp points.
layout(std430, set = 1, binding = 1) readonly buffer Poisson { vec2 poisson[]; };
// The ray counters, STATS_SLOTS slots of STATS_SLOT_WORDS words: in each, the camera rays shot
// (for adaptive's average) and all rays traced, summed by the host.
layout(std430, set = 1, binding = 2) buffer Stats { uint words[]; } stats;
// Progressive accumulation (the window): rgb the sum of every sample so far, a their count.
layout(set = 1, binding = 3, rgba32f) uniform image2D accum;
// A headless render in several submissions (src/raytrace/gpu/batches.rs): each pixel's random
// state between them, so that the samples, and their sum in `accum`, are those of one dispatch.
// An image, not a buffer: a storage buffer's range is limited (128 MiB on lavapipe).
layout(set = 1, binding = 4, r32ui) uniform uimage2D rng_state;

// POISSON_PATTERNS and AA_* come from src/abi/constants.rs (abi.glsl, through rt_scene.glsl).

// ---- Random numbers: PCG, 32-bit state (the RXS-M-XS output of O'Neill 2014, as "pcg" in
// Jarzynski & Olano, "Hash Functions for GPU Rendering", JCGT 9(3), 2020). The CPU Rng is the
// 64-bit pcg32; GPU shaders here have no 64-bit integers (shaderInt64 is not enabled), so the GPU
// stream is reproducible for a seed but not the same numbers as the CPU's.
uint pcg_hash(uint v) {
    uint state = v * 747796405u + 2891336453u;
    uint word = ((state >> ((state >> 28u) + 4u)) ^ state) * 277803737u;
    return (word >> 22u) ^ word;
}

// The generator's state: an LCG mod 2³² (full period: odd increment, multiplier ≡ 1 mod 4),
// output through the RXS-M-XS permutation. Iterating the hash itself instead would walk the
// cycles of one fixed permutation, some short: measured, 64 and 1024 samples then plateaued at
// the same biased pixel values (RMSE 13 levels against each other).
uint g_rng;

// Uniform in [0, 1): the top 24 bits, exact in f32 and below 1 (as sampling::Rng::next_f32).
float rnd() {
    uint state = g_rng;
    g_rng = g_rng * 747796405u + 2891336453u;
    uint word = ((state >> ((state >> 28u) + 4u)) ^ state) * 277803737u;
    return float(((word >> 22u) ^ word) >> 8) * (1.0 / 16777216.0);
}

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

// The pixel's own CMJ pattern or Sobol' seed, and CMJ's m (set in main).
uint g_scramble;
uint g_cmj_m;
// zsobol's pixel (its Morton code) and the image's seed.
uint g_morton;
uint g_zseed;
// The strategy, the camera sample being traced, of how many, and CMJ's m for the shadow samples
// of an area light (spp × light_samples of them): set in main, for sample_pair.
uint g_pattern;
uint g_sample;
uint g_spp;
uint g_cmj_m_light;

// The lights, their area records, the ambient light, the camera and the objects (read_objects),
// read once at the top of main (read_uniforms), before any branch. lavapipe loads a uniform
// word with one scalar load only where it knows lane 0 is live, outside all control flow.
// Inside a loop or a branch, and after main's early return, each word is a per-lane gather with
// a bounds test, and the sample loop read these again for every sample and shadow ray. Read once: direct twin at 16 spp 37.6 →
// 28.8 ms (docs/bench.md). The generic kernel, whose light count is no constant, reads
// frame.lights itself rather than index a private array with it.
LightUniform g_lights[MAX_LIGHTS];
AreaLightRecord g_area_lights[MAX_LIGHTS];
vec3 g_ambient;
vec3 g_eye, g_right, g_up, g_forward;
// proj[0][0] = f/aspect and −proj[1][1] = f (camera_dir).
vec2 g_focal;

void read_uniforms() {
    if (LIGHTS != VARIANT_DYNAMIC) {
        // A constant trip count: unrolled, so no loop is around the loads.
        for (uint i = 0u; i < LIGHTS; ++i) {
            g_lights[i] = frame.lights[i];
            g_area_lights[i] = area_lights[i];
        }
    }
    g_ambient = frame.ambient.rgb;
    g_eye = frame.camera_position.xyz;
    // The view's rows are the world-space right, up and forward axes (camera_dir).
    g_right = vec3(frame.view[0][0], frame.view[1][0], frame.view[2][0]);
    g_up = vec3(frame.view[0][1], frame.view[1][1], frame.view[2][1]);
    g_forward = vec3(frame.view[0][2], frame.view[1][2], frame.view[2][2]);
    g_focal = vec2(frame.proj[0][0], -frame.proj[1][1]);
    read_objects();
}

// Light i and its area record (if/else: glslang's ?: on structs fails spirv-val).
LightUniform light_record(uint i) {
    if (LIGHTS == VARIANT_DYNAMIC) {
        return frame.lights[i];
    }
    return g_lights[i];
}

AreaLightRecord area_record(uint i) {
    if (LIGHTS == VARIANT_DYNAMIC) {
        return area_lights[i];
    }
    return g_area_lights[i];
}

// Two numbers in [0, 1)² for pair d ≥ 1 of the camera sample's dimensions (the lens: 1; area
// light i's shadow sample k: 2 + i, of spp × light_samples): cmj, sobol and zsobol stratify it as they
// do the pixel position; the other strategies draw two random numbers.
vec2 sample_pair(uint d, uint k, uint per_sample) {
    uint i = g_sample * per_sample + k;
    uint n = g_spp * per_sample;
    if (g_pattern == AA_CMJ) {
        uint m = per_sample == 1u ? g_cmj_m : g_cmj_m_light;
        return cmj_pair(i, m, n / m, g_scramble, d);
    }
    if (g_pattern == AA_SOBOL) {
        return sobol_pair(i, g_scramble, d);
    }
    if (g_pattern == AA_ZSOBOL) {
        return zsobol_pair(g_morton, i, n, g_zseed, d);
    }
    float a = rnd();
    return vec2(a, rnd());
}

// The sub-pixel position of sample i of n, in [0, 1)².
//
// Grid and jittered visit their n strata in the order i·7919 mod n (7919 is prime, so this is a
// permutation for any n ≤ 4096), not row by row. The set of samples, hence the estimate, is the
// same; but on lavapipe (Mesa 22.3.6) the row-by-row order made the image drift with n: at 1024
// spp grid and jittered were 1.5% darker on average than random, and than themselves in this
// order (RMSE 13 levels on the edge scene), growing smoothly from ~300 spp. Measured: each
// sample's radiance is deterministic (two calls agree), the camera rays' hits do not depend on
// the order, exact integer sums of the samples drift the same way (so it is not the float sum),
// and it stays with shadow rays off and with the ray counter removed. So the shaded values
// themselves depend on the order the loop visits them in; the cause (a compiler or driver
// effect?) is not found: treat it as an open issue, and re-check on another driver. It is
// likely the same effect as the one that caps a dispatch at MAX_BATCH samples
// (src/raytrace/gpu/batches.rs): on lavapipe an invocation's samples past the first ~64 of
// its loop come out different, and that measurement was made with unbatched renders.
vec2 sample_position(uint i, uint n, uint pattern, uint poisson_pattern) {
    if (pattern == AA_GRID || pattern == AA_JITTERED) {
        i = (i * 7919u) % n;
    }
    switch (pattern) {
    case AA_GRID: {
        vec4 c = stratum(i, n);
        return 0.5 * (c.xy + c.zw);
    }
    case AA_RANDOM:
    case AA_ADAPTIVE:
        return vec2(rnd(), rnd());
    case AA_POISSON:
        return poisson[poisson_pattern * n + i];
    case AA_JITTERED: {
        vec4 c = stratum(i, n);
        return min(mix(c.xy, c.zw, vec2(rnd(), rnd())), c.zw - 1e-7);
    }
    case AA_CMJ:
        return cmj_sample(i, g_cmj_m, n / g_cmj_m, g_scramble);
    case AA_SOBOL:
        return sobol_sample(i, g_scramble);
    case AA_ZSOBOL:
        return zsobol_sample(g_morton, i, n, g_zseed);
    }
    return vec2(0.5);
}

// Two unit vectors completing unit n to an orthonormal basis (scene::basis: Duff et al.,
// "Building an Orthonormal Basis, Revisited", JCGT 6(1), 2017).
void basis(vec3 n, out vec3 b1, out vec3 b2) {
    float sign = n.z >= 0.0 ? 1.0 : -1.0;
    float a = -1.0 / (sign + n.z);
    float b = n.x * n.y * a;
    b1 = vec3(1.0 + sign * n.x * n.x * a, sign * b, -sign * n.x);
    b2 = vec3(b, sign + n.y * n.y * a, -n.y);
}

// Rectangles by solid angle unless --area-sampling area. A specialised kernel has
// VARIANT_SOLID_ANGLE only when asked (and some light is a rectangle), so it does not read the
// flag; the generic kernel must.
bool solid_angle() {
    bool asked = FEATURES != 0xffffffffu || (pc.flags & FLAG_AREA_BY_AREA) == 0u;
    return has_feature(VARIANT_SOLID_ANGLE) && asked;
}

// A point of the rectangle c ± u ± v uniform over the directions it fills seen from p (Ureña,
// Fajardo & King, "An Area-Preserving Parametrization for Spherical Rectangles", EGSR 2013,
// §3–4, the paper's SphQuadInit and SphQuadSample): pdf 1/S in solid angle, S the rectangle's
// solid angle, so a sample is L·S per unit of cos θ_s, and as a point light at distance r
// (light_at applies the emitter's cos θ_e = |z0|/r and 1/r²) its factor on I = L·A is
// w = S r² / (A cos θ_e) = S r³ / (A |z0|). Area-preserving, so st's stratification carries
// over. Where S is tiny or p nearly in the light's plane the angles lose their digits; there
// `by_area` (PBRT-v4 falls back the same way).
vec4 rectangle_by_solid_angle(AreaLightRecord a, vec3 c, vec3 p, vec2 st, vec4 by_area) {
    vec3 ex = 2.0 * a.u.xyz;
    vec3 ey = 2.0 * a.v.xyz;
    float exl = length(ex);
    float eyl = length(ey);
    vec3 x = ex / exl;
    vec3 y = ey / eyl;
    vec3 z = cross(x, y);
    vec3 d = c - a.u.xyz - a.v.xyz - p; // to the corner c − u − v
    float z0 = dot(d, z);
    // z away from p's side, so that z0 ≤ 0 (the paper's flip).
    if (z0 > 0.0) {
        z = -z;
        z0 = -z0;
    }
    float x0 = dot(d, x);
    float y0 = dot(d, y);
    float x1 = x0 + exl;
    float y1 = y0 + eyl;
    // The inner normals of the spherical rectangle's edges, and its angles.
    vec3 n0 = normalize(vec3(0.0, z0, -y0));
    vec3 n1 = normalize(vec3(-z0, 0.0, x1));
    vec3 n2 = normalize(vec3(0.0, -z0, y1));
    vec3 n3 = normalize(vec3(z0, 0.0, -x0));
    float g0 = acos(clamp(-dot(n0, n1), -1.0, 1.0));
    float g1 = acos(clamp(-dot(n1, n2), -1.0, 1.0));
    float g2 = acos(clamp(-dot(n2, n3), -1.0, 1.0));
    float g3 = acos(clamp(-dot(n3, n0), -1.0, 1.0));
    float b0 = n0.z;
    float b1 = n2.z;
    float k = TAU - g2 - g3;
    float S = g0 + g1 - k;
    // u: the azimuth that cuts off the fraction s of S, then the point's x.
    float au = st.x * S + k;
    float fu = (cos(au) * b0 - b1) / sin(au);
    float cu = clamp((fu > 0.0 ? 1.0 : -1.0) * inversesqrt(fu * fu + b0 * b0), -1.0, 1.0);
    float xu = clamp(-(cu * z0) * inversesqrt(max(1.0 - cu * cu, 1e-12)), x0, x1);
    // v: linear in the cosine's height between the two edges at xu.
    float dd = sqrt(xu * xu + z0 * z0);
    float h0 = y0 / sqrt(dd * dd + y0 * y0);
    float h1 = y1 / sqrt(dd * dd + y1 * y1);
    float hv = h0 + st.y * (h1 - h0);
    float hv2 = hv * hv;
    float yv = hv2 < 1.0 - 1e-6 ? hv * dd * inversesqrt(1.0 - hv2) : y1;
    vec3 q = p + xu * x + yv * y + z0 * z;
    vec3 to_q = q - p;
    float r2 = dot(to_q, to_q);
    float w = S * r2 * sqrt(r2) / (exl * eyl * -z0);
    bool usable = S > 1e-4 && -z0 > 1e-4 * max(exl, eyl) && !isnan(w) && !isinf(w);
    return usable ? vec4(q, w) : by_area;
}

// One sample of the Lambertian area light centred at c (src/area_light.rs: radiance
// L = I / A, I its colour × intensity) for the shaded point p: xyz a point of the emitter, w the
// factor on I that makes "a point light of w·I there" (light_at) an unbiased estimate of the
// emitter's light at p.
// - Rectangle c + s·u + t·v (s, t in [−1, 1]) and disc (radius R√a, angle 2πb): uniform over the
//   area, pdf 1/A, so a sample is L·A·cos θ_e / r² = I cos θ_e / r², the area measure's
//   L cos θ_s cos θ_e / r² × A: w = 1, and light_at applies the emitter's cos θ_e.
// - Sphere of radius R: uniform over the cone of directions it fills seen from p (half-angle
//   θ_max, sin θ_max = R/d; PBRT 3rd ed. §14.2.2), pdf 1/Ω with Ω = 2π(1 − cos θ_max), so a
//   sample is L·Ω per unit of cos θ_s: a point light at distance r with w = Ω r² / (πR²). Unlike
//   uniform points of the surface, a small or distant sphere gets the same value from every
//   sample. p inside the sphere sees none of it (w = 0).
// `shape` is area_shape's: a constant in a specialised kernel, so only that shape's code is
// compiled.
vec4 area_sample(AreaLightRecord a, float shape, vec3 c, vec3 p, vec2 st) {
    float s = st.x;
    float t = st.y;
    if (shape == AREA_RECTANGLE) {
        vec4 by_area = vec4(c + (2.0 * s - 1.0) * a.u.xyz + (2.0 * t - 1.0) * a.v.xyz, 1.0);
        return solid_angle() ? rectangle_by_solid_angle(a, c, p, st, by_area) : by_area;
    }
    if (shape == AREA_DISC) {
        float r = sqrt(s);
        float phi = TAU * t;
        return vec4(c + r * (cos(phi) * a.u.xyz + sin(phi) * a.v.xyz), 1.0);
    }
    float R = a.kind_radius.y;
    vec3 to_c = c - p;
    float d2 = dot(to_c, to_c);
    if (d2 <= R * R) {
        return vec4(c, 0.0);
    }
    vec3 w = to_c * inversesqrt(d2);
    // 1 − cos θ as sin²θ / (1 + cos θ): for a small sphere cos θ_max rounds to 1.
    float sin2_max = R * R / d2;
    float one_minus_cos_max = sin2_max / (1.0 + sqrt(max(0.0, 1.0 - sin2_max)));
    float one_minus_cos = s * one_minus_cos_max;
    float cos_t = 1.0 - one_minus_cos;
    float sin_t = sqrt(max(0.0, one_minus_cos * (2.0 - one_minus_cos)));
    float phi = TAU * t;
    vec3 bu, bv;
    basis(w, bu, bv);
    vec3 dir = cos_t * w + sin_t * (cos(phi) * bu + sin(phi) * bv);
    // The nearer of the line's two points on the sphere.
    float r = sqrt(d2) * cos_t - sqrt(max(0.0, R * R - d2 * sin_t * sin_t));
    return vec4(p + r * dir, TAU * one_minus_cos_max * r * r / (PI * R * R));
}

// Light i's shadow sample k of `samples` at s (an area light's point from sample_pair and
// area_sample; any other light its one sample): the direction L to it and the intensity that
// arrives (light_at), and the shadow ray o + t·d, t in (0, t_max), that decides whether it does.
// False where the light cannot reach s's lit side.
bool light_sample(uint i, float shape, uint k, uint samples, Surface s, vec3 N, vec3 Ng, out vec3 L,
                  out vec3 intensity, out vec3 o, out vec3 d, out float t_max) {
    LightUniform light = light_record(i);
    if (shape != AREA_NONE) {
        // The notes' distributed ray tracing: each shadow ray goes to one point of the
        // emitter, weighted as a point light there.
        vec2 st = sample_pair(2u + i, k, samples);
        vec4 sample_point = area_sample(area_record(i), shape, light.position_or_direction.xyz, s.p, st);
        light.position_or_direction.xyz = sample_point.xyz;
        light.radiance.rgb *= sample_point.w;
        if (samples > 1u) {
            light.radiance.rgb /= float(samples);
        }
    }
    light_at(light, s.p, L, intensity);
    if (dot(N, L) <= 0.0 || max(intensity.r, max(intensity.g, intensity.b)) <= 0.0) {
        return false;
    }
    // Leave from the side of the geometric surface the light is on.
    vec3 side = dot(Ng, L) >= 0.0 ? Ng : -Ng;
    o = spawn_origin(s, side);
    bool point = light.position_or_direction.w == LIGHT_POINT;
    // A point light: the ray to it with t in (0, 1); a directional one: to infinity.
    d = point ? light.position_or_direction.xyz - o : L;
    t_max = point ? 1.0 : 1e30;
    return true;
}

// Light i's shape (AREA_*; AREA_NONE for a point or directional light).
float light_shape(uint i) {
    return (AREA_LIGHTS & (1u << i)) != 0u ? area_shape(i, area_record(i)) : AREA_NONE;
}

// Phong's diffuse and specular terms of one light; without VARIANT_SPECULAR every k_s is 0, so
// the specular term is +0 and is not compiled.
vec3 lit(PhongMaterial pm, vec3 N, vec3 V, vec3 L, vec3 intensity) {
    vec3 diffuse, specular;
    phong_terms(pm, N, V, L, intensity, false, 0u, diffuse, specular);
    return has_feature(VARIANT_SPECULAR) ? diffuse + specular : diffuse;
}

// One light per camera sample (--light-selection one) where the scene has more than one. A
// specialised kernel has VARIANT_ONE_LIGHT only when asked, so it does not read the flag: a
// test of it would run the all-lights path too, under a mask (only the generic kernel must).
bool one_light(uint lights) {
    bool asked = FEATURES != 0xffffffffu || (pc.flags & FLAG_ONE_LIGHT) != 0u;
    return has_feature(VARIANT_ONE_LIGHT) && asked && lights > 1u;
}

// Direct light at a surface: the notes' I_a k_a + Σ visible lights (diffuse + specular), from
// phong.glsl, with a shadow ray to each light; or, with one_light, the sum estimated from one
// light chosen uniformly per camera sample (pdf 1/N, so its term × N: an unbiased estimate of
// the sum, as Mitsuba's `direct` integrator does), one shadow ray instead of N.
vec3 shade_local(Surface s, uint object, vec3 V, RtMaterial m, vec3 texel) {
    PhongMaterial pm = PhongMaterial(m.ka.rgb * texel, m.kd.rgb * texel, m.ks_n.rgb, m.ks_n.a);
    vec3 color = phong_ambient(pm, g_ambient);
    vec3 N = s.n;
    vec3 Ng = s.ng;
    bool front = dot(Ng, V) > 0.0;
    if (!phong_orient(N, front, m.uv_scale_flags.z > 0.5)) {
        return color;
    }
    if (!front) {
        Ng = -Ng;
    }
    uint skip = (pc.flags & FLAG_SHADOW_SKIP_SELF) != 0u ? object : 0xffffffffu;
    // A constant trip count in a specialised kernel, unrolled, so each light's index is a
    // constant and with it its area shape (below).
    uint lights = LIGHTS == VARIANT_DYNAMIC ? frame.light_count.x : LIGHTS;
    // Every light in turn, or with one_light one round for the chosen one (from its own
    // stratified dimension pair, after the area lights' 2 + i), weighted by the light count.
    // One shadow-ray call site for both (lavapipe compiles each call site's copy, dead or not).
    bool one = one_light(lights);
    uint chosen = one ? min(uint(sample_pair(2u + lights, 0u, 1u).x * float(lights)), lights - 1u) : 0u;
    uint rounds = one ? 1u : lights;
    float weight = one ? float(lights) : 1.0;
    [[unroll]] for (uint j = 0u; j < rounds; ++j) {
        // An area light takes light_samples() shadow rays here, averaged (an unbiased estimate
        // whatever the count, its variance over the count); any other light one.
        uint samples = (one ? AREA_LIGHTS != 0u : light_shape(j) != AREA_NONE) ? light_samples() : 1u;
        // At least one: the test at the bottom (the note on loops in rt_scene.glsl).
        uint k = 0u;
        do {
            bool found = false;
            vec3 L, intensity, o, d;
            float t_max;
            if (one) {
                // Every light's sample is made (each a few operations) and the chosen one kept,
                // so that one shadow ray is traced: on lavapipe a per-lane choice of which light
                // to trace would run all of them under a mask.
                [[unroll]] for (uint i = 0u; i < lights; ++i) {
                    float shape = light_shape(i);
                    uint n = shape != AREA_NONE ? samples : 1u;
                    vec3 Li, Ii, oi, di;
                    float ti;
                    if (i == chosen && k < n && light_sample(i, shape, k, n, s, N, Ng, Li, Ii, oi, di, ti)) {
                        found = true;
                        L = Li;
                        intensity = Ii;
                        o = oi;
                        d = di;
                        t_max = ti;
                    }
                }
            } else {
                found = light_sample(j, light_shape(j), k, samples, s, N, Ng, L, intensity, o, d, t_max);
            }
            if (found) {
                float vis = transmittance(o, d, t_max, skip);
                if (vis > 0.0) {
                    color += weight * vis * lit(pm, N, V, L, intensity);
                }
            }
            ++k;
        } while (k < samples);
    }
    return color;
}

// A pending ray of the Whitted tree: its weight in the pixel and its depth.
struct Pending {
    vec3 o;
    vec3 d;
    vec3 weight;
    uint depth;
};

// Max depth is clamped to this on the CPU; a depth-first walk pushes at most 2 rays per level
// and pops one, so MAX_DEPTH (src/abi/constants.rs) + 2 entries suffice.
#define STACK (MAX_DEPTH + 2)

// The light that hit h's surface sends back along d itself, (1 − k_t)·local; s and m its surface
// and material.
vec3 surface_light(Hit h, vec3 o, vec3 d, out Surface s, out RtMaterial m) {
    s = surface_at(h, o, d);
    m = material_record(s.material);
    vec3 texel = has_feature(VARIANT_TEXTURES) && m.rti.w >= 0.0 ? albedo(m, s.uv) : vec3(1.0);
    float kt = m.rti.y;
    return kt < 1.0 ? (1.0 - kt) * shade_local(s, h.object, -normalize(d), m, texel) : vec3(0.0);
}

// The colour seen along a camera ray: the Whitted tree walked depth-first with an explicit stack.
//   I = (1 − k_t)·local + (k_r + k_t F)·I_reflected + k_t (1 − F)·I_refracted
// k_r the reflectivity, k_t the transparency, F the Fresnel reflectance (1 under total internal
// reflection). Branches whose weight falls below 1/1024 are cut.
//
// One copy of the hit and the shading for the root and the secondary rays alike: lavapipe inlines
// every call site before it folds the specialization constants, so a second copy compiles as
// slowly as a live one even where it is dead (docs/bench.md, start-up). The ray being traced is
// held apart from the stack, which only secondary rays touch: without VARIANT_SECONDARY the stack
// is never indexed and the loop runs once (on lavapipe a local array indexed at run time lives
// in memory, each lane's entry loaded and stored apart).
vec3 radiance(vec3 o, vec3 d) {
    Pending stack[STACK];
    int sp = 0;
    Pending r = Pending(o, d, vec3(1.0), 0u);
    vec3 color = vec3(0.0);
    do {
        Hit h = closest_hit(r.o, r.d, 0.0, 1e30);
        if (h.t == NO_HIT) {
            color += r.weight * pc.background;
        } else {
            Surface s;
            RtMaterial m;
            color += r.weight * surface_light(h, r.o, r.d, s, m);
            vec3 dn = normalize(r.d);
            vec3 V = -dn;
            float kr = m.rti.x;
            float kt = m.rti.y;
            if (has_feature(VARIANT_SECONDARY) && r.depth + 1u < pc.max_depth && (kr > 0.0 || kt > 0.0)) {
                // Which side the ray arrives from: outside (against the outward normal) or inside.
                bool entering = dot(dn, s.ng) < 0.0;
                vec3 ng = entering ? s.ng : -s.ng;  // geometric normal on the incident side
                vec3 n = entering ? s.n : -s.n;
                if (dot(n, V) <= 0.0) {
                    n = ng; // an interpolated normal facing away: fall back to the geometric one
                }
                float cos_i = dot(n, V);
                float F = 0.0;
                float cos_t = 0.0;
                float eta = entering ? 1.0 / m.rti.z : m.rti.z;
                if (kt > 0.0) {
                    F = fresnel_dielectric(cos_i, eta, cos_t);
                }
                vec3 w_reflect = r.weight * (kr + kt * F);
                vec3 w_refract = r.weight * kt * (1.0 - F);
                // Mirror direction R = D − 2(D·N)N; Snell: T = ηD + (η cos θᵢ − cos θₜ)N.
                if (max(w_refract.r, max(w_refract.g, w_refract.b)) > 1.0 / 1024.0 && sp < STACK) {
                    vec3 t = eta * dn + (eta * cos_i - cos_t) * n;
                    stack[sp++] = Pending(spawn_origin(s, -ng), t, w_refract, r.depth + 1u);
                }
                if (max(w_reflect.r, max(w_reflect.g, w_reflect.b)) > 1.0 / 1024.0 && sp < STACK) {
                    vec3 refl = dn - 2.0 * dot(dn, n) * n;
                    stack[sp++] = Pending(spawn_origin(s, ng), refl, w_reflect, r.depth + 1u);
                }
            }
        }
        if (!has_feature(VARIANT_SECONDARY) || sp == 0) {
            break;
        }
        r = stack[--sp];
    } while (true);
    return color;
}

// The camera ray through sub-pixel position (x, y) in pixels, from the raster path's own view
// and projection (frame.glsl, read_uniforms): view rows are the world-space right, up and
// forward axes, and proj[0][0] = f/aspect, proj[1][1] = −f with f = cot(fov_y/2), so both
// methods see one frustum.
vec3 camera_dir(vec2 pixel, vec2 size) {
    vec2 ndc = vec2(2.0 * pixel.x / size.x - 1.0, 1.0 - 2.0 * pixel.y / size.y);
    return g_forward + ndc.x / g_focal.x * g_right + ndc.y / g_focal.y * g_up;
}

// One camera sample: a shutter time, and for a thin lens (Cook et al. 1984) a point of the lens
// disc (uniform: radius R√u, angle 2πv) aimed at where the pinhole ray meets the plane of focus.
// camera_dir's forward component is 1, so eye + focus·dir lies on that plane.
vec3 camera_sample(vec2 pixel, vec2 size) {
    vec3 eye = g_eye;
    vec3 dir = camera_dir(pixel, size);
    if (has_feature(VARIANT_MOTION) && pc.shutter_close > pc.shutter_open) {
        g_time = mix(pc.shutter_open, pc.shutter_close, rnd());
    } else {
        g_time = pc.shutter_open;
    }
    // One radiance call for both cameras: on lavapipe a branch on the uniform lens radius runs
    // both sides, so a call in each traced every camera ray twice (docs/bench.md).
    vec3 o = eye;
    vec3 d = dir;
    if (has_feature(VARIANT_LENS) && pc.lens_radius > 0.0) {
        vec2 uv = sample_pair(1u, 0u, 1u);
        float r = pc.lens_radius * sqrt(uv.x);
        float a = TAU * uv.y;
        o = eye + r * cos(a) * g_right + r * sin(a) * g_up;
        d = eye + pc.focus_distance * dir - o;
    }
    return radiance(o, d);
}

float luminance(vec3 c) {
    return dot(c, vec3(0.2126, 0.7152, 0.0722)); // Rec. 709 / sRGB primaries
}

// The sRGB transfer function (IEC 61966-2-1), done here because lavapipe offers no sRGB storage
// images.
vec3 srgb_encode(vec3 c) {
    c = clamp(c, 0.0, 1.0);
    return mix(12.92 * c, 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055, greaterThan(c, vec3(0.0031308)));
}

void main() {
    // First, before the early return below puts everything after it under a mask.
    read_uniforms();
    uvec2 size = uvec2(pc.width, pc.height);
    uvec2 px = gl_GlobalInvocationID.xy;
    if (px.x >= size.x || px.y >= size.y) {
        return;
    }
    uint pixel = px.y * size.x + px.x;
    g_rng = pcg_hash(pixel ^ pcg_hash(pc.seed));
    uint pattern = AA == VARIANT_DYNAMIC ? pc.aa : AA;
    uint spp = pattern == AA_CENTRE ? 1u : SPP != VARIANT_DYNAMIC ? SPP : max(pc.spp, 1u);
    uint poisson_pattern = pcg_hash(g_rng + 0x9e3779b9u) % POISSON_PATTERNS;
    g_scramble = pcg_hash(g_rng ^ 0x85ebca6bu);
    g_morton = zsobol_morton(px);
    g_zseed = pcg_hash(pc.seed ^ 0x85ebca6bu);
    g_cmj_m = pattern != AA_CMJ ? 1u : CMJ_M != VARIANT_DYNAMIC ? CMJ_M : cmj_columns(spp);
    g_cmj_m_light = pattern != AA_CMJ || light_samples() == 1u ? g_cmj_m
                    : CMJ_M_LIGHT != VARIANT_DYNAMIC ? CMJ_M_LIGHT : cmj_columns(spp * light_samples());
    g_pattern = pattern;
    g_spp = spp;
    // This submission traces samples [n, end) of the pixel's spp; a later one goes on where the
    // last stopped, with the same random stream and the same running sum (bit for bit the
    // single dispatch's: the sum is carried, not a sum of per-batch sums).
    uint n = min(pc.batch_first, spp);
    uint end = min(n + pc.batch_count, spp);
    // The carried state and the window's accumulation only in kernels that use them: lavapipe
    // runs an image access under a branch on a push constant whichever way it goes.
    bool carry_in = has_feature(VARIANT_BATCHES) && (pc.batch_flags & BATCH_CARRY_IN) != 0u;
    vec3 sum = carry_in ? imageLoad(accum, ivec2(px)).rgb : vec3(0.0);
    if (carry_in) {
        g_rng = imageLoad(rng_state, ivec2(px)).r;
    }
    // Adaptive super-sampling (the notes): a few rays, then more while the variance of the
    // pixel's estimate, s²/n (sampling::needs_more), exceeds the threshold; its samples are not
    // split into batches. Welford's running mean and sum of squares of the luminance. One loop
    // and one call site of camera_sample for every strategy (see radiance).
    bool adaptive = pattern == AA_ADAPTIVE;
    uint first = min(4u, spp);
    float y_mean = 0.0;
    float m2 = 0.0;
    uint stop = adaptive ? spp : end;
    // The test at the bottom (the note on loops in rt_scene.glsl): at the top, the pass in which
    // every lane leaves would trace one more sample under a mask.
    if (n < stop) do {
        g_sample = n;
        vec2 sp = sample_position(n, spp, pattern, poisson_pattern);
        vec3 c = camera_sample(vec2(px) + sp, vec2(size));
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
    // The ray counters: one atomic add per subgroup, not per invocation, and to the slot (its
    // own cache line) of the workgroup, not to one pair of words for the whole dispatch. On
    // lavapipe every invocation's add to the same two words cost 0.6-0.9 ms per dispatch of the
    // 256×192 twins (measured: 5.3 → 4.7 ms at 1 spp); then each subgroup's add to them still
    // 6% of a 1-spp trace's samples (perf), the line passed between the cores at every add. The
    // slots: direct twin, 1 spp, 2.42 → 2.34 ms (docs/bench.md). build.rs also builds this kernel with
    // NO_SUBGROUP_ARITHMETIC, for a device that lacks subgroupAdd in compute shaders.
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
        imageStore(rng_state, ivec2(px), uvec4(g_rng));
    }
    if (has_feature(VARIANT_PROGRESSIVE) && pc.accumulate != 0u) {
        // Progressive: add this frame's samples to those of the frames before (misc.y of them;
        // 0 starts afresh, after a camera move) and show the mean of all.
        vec4 acc = pc.accumulated > 0u ? imageLoad(accum, ivec2(px)) : vec4(0.0);
        acc += vec4(sum, float(n));
        imageStore(accum, ivec2(px), acc);
        mean = acc.rgb / acc.a;
    }
    vec3 encoded = srgb_encode(mean);
    // misc.z: the target stores blue first (a BGRA swapchain image, copied to bit for bit).
    imageStore(out_image, ivec2(px), vec4(pc.blue_first != 0u ? encoded.bgr : encoded, 1.0));
}
