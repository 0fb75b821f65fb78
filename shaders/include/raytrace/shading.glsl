// Shading a hit: the notes' Phong model (phong.glsl, shared with the rasterizer) with a shadow
// ray to each light, and the material's albedo texture.
#ifndef RAYTRACE_SHADING_GLSL
#define RAYTRACE_SHADING_GLSL

#include "bump.glsl"
#include "phong.glsl"
#include "raytrace/lights.glsl"

// Texture i of the array at st. Compute shaders have no derivatives, so level 0 is sampled;
// supersampling is the filter.
// WORKAROUND(lavapipe 22.3): each case has a constant index, since without descriptorIndexing the
// texture array cannot be indexed per lane (docs/bench.md#albedo-textures). Cases past the
// scene's TEXTURES fold away when the kernel is specialised.
#define TEXEL_CASE(k) \
    case k: \
        if (uint(k) < TEXTURES) { \
            return textureLod(textures[k], st, 0.0); \
        } \
        break;
vec4 texel_at(int i, vec2 st) {
    switch (i) {
        TEXEL_CASE(0) TEXEL_CASE(1) TEXEL_CASE(2) TEXEL_CASE(3)
        TEXEL_CASE(4) TEXEL_CASE(5) TEXEL_CASE(6) TEXEL_CASE(7)
        TEXEL_CASE(8) TEXEL_CASE(9) TEXEL_CASE(10) TEXEL_CASE(11)
        TEXEL_CASE(12) TEXEL_CASE(13) TEXEL_CASE(14) TEXEL_CASE(15)
    }
    return vec4(1.0);
}
// The switch's cases are the array's elements.
#if MAX_TEXTURES != 16
#error texel_at's TEXEL_CASEs must cover MAX_TEXTURES
#endif

// The material's texture coordinates at the surface's uv: its scale, then its atlas rectangle
// (the rasterizer's material_uv).
vec2 material_st(RtMaterial m, vec2 uv) {
    return m.uv_rect.xy + uv * m.uv_scale_flags.xy * (m.uv_rect.zw - m.uv_rect.xy);
}

// The material's albedo texture at uv (linear; the sRGB texture decodes on sampling).
vec3 albedo(RtMaterial m, vec2 uv) {
    return texel_at(int(m.rti.w), material_st(m, uv)).rgb;
}

// s's shading normal bent by the material's bump map (bump.glsl) along the surface's texture
// directions: the height's derivatives by u and v are forward differences of one texel (level
// 0, as albedo samples), through the chain rule of material_st. A shape without texture
// directions (s.dpdu = s.dpdv = 0) is left as it is.
vec3 bumped_normal(Surface s, RtMaterial m) {
    vec2 st = material_st(m, s.uv);
    int i = int(m.bump.x);
    float h = texel_at(i, st).r;
    float hu = texel_at(i, st + vec2(m.bump.z, 0.0)).r;
    float hv = texel_at(i, st + vec2(0.0, m.bump.w)).r;
    vec2 dst_duv = m.uv_scale_flags.xy * (m.uv_rect.zw - m.uv_rect.xy);
    vec2 dh = m.bump.y * vec2(hu - h, hv - h) / m.bump.zw * dst_duv;
    if (dot(s.dpdu, s.dpdu) == 0.0 || dot(s.dpdv, s.dpdv) == 0.0) {
        return s.n;
    }
    return surface_gradient_bump(s.n, s.dpdu, s.dpdv, dh.x, dh.y);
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
vec3 shade_local(Surface s, uint object, vec3 V, RtMaterial m, vec3 texel, inout Sampler smp) {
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
    // One shadow-ray call site for both: each call site is compiled, dead or not (the note on
    // radiance).
    bool one = one_light(lights);
    uint chosen = 0u;
    float weight = 1.0;
    if (one) {
        float u = sample_pair(smp, 2u + lights, 0u, 1u).x;
        chosen = min(uint(u * float(lights)), lights - 1u);
        weight = float(lights);
        if ((pc.flags & FLAG_LIGHT_POWER) != 0u) {
            // The first light whose cumulative power passes u, its term over its probability
            // (selects over the lights: the chosen one's index differs per lane).
            chosen = lights - 1u;
            float pdf = area_record(lights - 1u).kind_radius.w;
            [[unroll]] for (uint i = lights - 1u; i > 0u; --i) {
                AreaLightRecord a = area_record(i - 1u);
                if (u < a.kind_radius.z) {
                    chosen = i - 1u;
                    pdf = a.kind_radius.w;
                }
            }
            // A light of no power is never chosen, but for u past the sum's rounding.
            weight = pdf > 0.0 ? 1.0 / pdf : 0.0;
        }
    }
    uint rounds = one ? 1u : lights;
    [[unroll]] for (uint j = 0u; j < rounds; ++j) {
        // An area light takes light_samples() shadow rays here, averaged (an unbiased estimate
        // whatever the count, its variance over the count); any other light one.
        uint samples = (one ? AREA_LIGHTS != 0u : light_shape(j) != AREA_NONE) ? light_samples() : 1u;
        // At least one: the test at the bottom (the note on loops in traversal.glsl).
        uint k = 0u;
        do {
            bool found = false;
            vec3 L, intensity, o, d;
            float t_max;
            if (one) {
                // Every light's sample is made (each a few operations) and the chosen one kept,
                // so that one shadow ray is traced: a per-lane choice of which light to trace
                // would run every light's shadow ray under a mask.
                [[unroll]] for (uint i = 0u; i < lights; ++i) {
                    float shape = light_shape(i);
                    uint n = shape != AREA_NONE ? samples : 1u;
                    vec3 Li, Ii, oi, di;
                    float ti;
                    if (i == chosen && k < n && light_sample(i, shape, k, n, s, N, Ng, smp, Li, Ii, oi, di, ti)) {
                        found = true;
                        L = Li;
                        intensity = Ii;
                        o = oi;
                        d = di;
                        t_max = ti;
                    }
                }
            } else {
                found = light_sample(j, light_shape(j), k, samples, s, N, Ng, smp, L, intensity, o, d, t_max);
            }
            if (found) {
                float vis = transmittance(o, d, t_max, smp.time, skip);
                if (vis > 0.0) {
                    color += weight * vis * lit(pm, N, V, L, intensity);
                }
            }
            ++k;
        } while (k < samples);
    }
    return color;
}

// The light that hit h's surface sends back along d itself, (1 − k_t)·local; s and m its surface
// and material.
vec3 surface_light(Hit h, vec3 o, vec3 d, inout Sampler smp, out Surface s, out RtMaterial m) {
    s = surface_at(h, o, d, smp.time);
    m = material_record(s.material);
    if (has_feature(VARIANT_BUMP) && m.bump.x >= 0.0) {
        s.n = bumped_normal(s, m);
    }
    vec3 texel = has_feature(VARIANT_TEXTURES) && m.rti.w >= 0.0 ? albedo(m, s.uv) : vec3(1.0);
    float kt = m.rti.y;
    return kt < 1.0 ? (1.0 - kt) * shade_local(s, h.object, -normalize(d), m, texel, smp) : vec3(0.0);
}

#endif
