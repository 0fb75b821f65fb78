// Shadow maps (src/shadow/): how much of light i reaches P, from the light's depth map(s).
// A shadow map stores, per texel, the depth of the surface nearest the light; P is lit when its
// own depth from the light is no greater (Williams 1978, "Casting curved shadows on curved
// surfaces"). Every light's maps are layers of one array: a directional light has one layer per
// cascade (orthographic), a point or area light six cube faces (perspective, 90° and a margin).
#ifndef SHADOW_GLSL
#define SHADOW_GLSL

#include "frame.glsl"

// The filter (SHADOW_HARD / _PCF / _PCSS) and PCF's n, one for every light of a render
// (`--shadow-filter`, `--shadow-kernel`): specialization constants (src/raster/pass.rs), so that
// only the chosen filter is compiled and PCF's n×n loop unrolls, where as uniforms every fragment
// ran every filter's code and a loop of unknown length (docs/bench.md#masked-branches).
layout(constant_id = 11) const int SHADOW_FILTER = SHADOW_PCF;
layout(constant_id = 12) const int SHADOW_KERNEL = 3;
// The comparison sampler weighs its four comparisons bilinearly (the depth format's
// SAMPLED_IMAGE_FILTER_LINEAR: src/vk/device.rs `depth_compare`): PCF one comparison per pair
// of texels (shadow_pcf_pairs).
layout(constant_id = 14) const bool SHADOW_PAIRS = false;
// PCSS's blocker search reads a sparse subset first, and stops where it agrees (shadow_pcss;
// `--shadow-pcss-early`).
layout(constant_id = 15) const bool SHADOW_EARLY = true;

// The depth comparison done by the sampler (LESS_OR_EQUAL: 1 where lit), bilinearly weighted
// for PCF and PCSS (a NEAREST sampler for hard shadows).
layout(set = 0, binding = 1) uniform sampler2DArrayShadow shadow_maps;
// The same depths, read as numbers: PCSS's blocker search averages them.
layout(set = 0, binding = 2) uniform sampler2DArray shadow_depths;

// Lookups with explicit (zero) gradients: the single-level maps need no LOD, and so they work in
// any stage (Gouraud lights per vertex) and in the non-uniform control flow of the light loop.
float shadow_tap(vec2 uv, float layer, float ref) {
    return textureGrad(shadow_maps, vec4(uv, layer, ref), vec2(0.0), vec2(0.0));
}

// Percentage-closer filtering (Reeves, Salesin & Cook 1987): the fraction of n×n comparisons,
// spaced `step` texels apart around uv, that find P lit.
float shadow_pcf(vec2 uv, float layer, float ref, int n, float step) {
    vec2 texel = 1.0 / vec2(textureSize(shadow_maps, 0).xy);
    float sum = 0.0;
    for (int y = 0; y < n; ++y) {
        for (int x = 0; x < n; ++x) {
            vec2 o = (vec2(x, y) - 0.5 * float(n - 1)) * step * texel;
            sum += shadow_tap(uv + o, layer, ref);
        }
    }
    return sum / float(n * n);
}

// Pair j of `pairs` along one axis in shadow_pcf_pairs: its weight w_2j + w_2j+1 and where in
// it to compare, the fraction w_2j+1 / (w_2j + w_2j+1) past texel 2j's centre.
vec2 shadow_pair(int j, int pairs, float f) {
    float a = j == 0 ? 1.0 - f : 1.0;
    float b = j == pairs - 1 ? f : 1.0;
    return vec2(a + b, b / (a + b));
}

// shadow_pcf at step 1 with half the comparisons per axis. Its n×n bilinear comparisons one
// texel apart weigh the (n + 1)² texels around uv by separable weights w_0 = 1 − f, w_1 … w_n−1
// = 1, w_n = f (f: how far uv lies past a texel centre, per axis), over n². One bilinear
// comparison a fraction p past a texel's centre weighs that texel 1 − p and the next p; so one
// per pair of texels (2j, 2j + 1), at p = w_2j+1 / (w_2j + w_2j+1) and weighted by
// w_2j + w_2j+1, gives the same sum: ((n + 1) / 2)² comparisons for n² (4 for 3×3).
float shadow_pcf_pairs(vec2 uv, float layer, float ref, int n) {
    vec2 size = vec2(textureSize(shadow_maps, 0).xy);
    vec2 t = uv * size - 0.5;
    vec2 first = floor(t);
    vec2 f = t - first;
    first -= float((n - 1) / 2);
    int pairs = (n + 1) / 2;
    float sum = 0.0;
    for (int y = 0; y < pairs; ++y) {
        vec2 py = shadow_pair(y, pairs, f.y);
        for (int x = 0; x < pairs; ++x) {
            vec2 px = shadow_pair(x, pairs, f.x);
            vec2 at = (first + 2.0 * vec2(x, y) + vec2(px.y, py.y) + 0.5) / size;
            sum += px.x * py.x * shadow_tap(at, layer, ref);
        }
    }
    return sum / float(n * n);
}

// A point-light face's stored depth d (glam's perspective_rh: d = f/(f−n)·(1 − n/z)) back to the
// distance z along the face's axis.
float shadow_linear_depth(float d, float near, float far) {
    return near * far / (far - d * (far - near));
}

// One tap of PCSS's blocker search: where the stored depth d is nearer the light than the
// receiver's, a blocker, and its distance added to zb.
void shadow_blocker(vec3 at, float ref, float near, float far, inout float blockers, inout float zb) {
    float d = textureGrad(shadow_depths, at, vec2(0.0), vec2(0.0)).r;
    if (d < ref) {
        blockers += 1.0;
        zb += shadow_linear_depth(d, near, far);
    }
}

// Percentage-closer soft shadows (Fernando 2005): search the map around uv for blockers
// (depths nearer than the receiver's), average their distance z_b, and filter over the
// penumbra the light's width w_L casts at the receiver's distance z_r: w_p = w_L (z_r − z_b) / z_b
// (similar triangles), in texels of this face at z_r. `texel_at_1`: a texel's world size at unit
// distance; `zr`: the receiver's distance along the face's axis.
//
// With SHADOW_EARLY the search reads the 5×5 grid's four corners and centre first. None a
// blocker: the region is taken as lit (1, without the other 20 reads and the filter). All five:
// as wholly behind blockers, their mean distance standing for the whole search's, and where the
// filter would reach no farther than the search did, shadowed (0, without the filter). A blocker
// thinner than the corners' spacing can be missed: the error this makes against the full search
// is measured in docs/bench.md#pcss-early-exit.
float shadow_pcss(vec2 uv, float layer, float ref, ShadowLightUniform s, float zr) {
    const int SEARCH = 5;
    const float MAX_TEXELS = 24.0;
    float near = s.params.w, far = s.cascade_end.x, width = 2.0 * s.params.y;
    vec2 texel = 1.0 / vec2(textureSize(shadow_maps, 0).xy);
    // Blockers lie in the cone from P to the light: at the near plane it spans
    // w_L (z_r − near) / z_r of world, i.e. that over (texel_at_1 · near) texels.
    float search = clamp(width * (zr - near) / (zr * s.params.z * near), 1.0, MAX_TEXELS);
    vec2 step = (search / float(SEARCH - 1)) * 2.0 * texel;
    float half_grid = 0.5 * float(SEARCH - 1);
    float blockers = 0.0, zb = 0.0;
    bool every = false;
    if (SHADOW_EARLY) {
        const int E = SEARCH - 1, M = (SEARCH - 1) / 2;
        const ivec2 sparse[5] = ivec2[](ivec2(0, 0), ivec2(E, 0), ivec2(0, E), ivec2(E, E), ivec2(M, M));
        for (int k = 0; k < 5; ++k) {
            vec2 o = (vec2(sparse[k]) - half_grid) * step;
            shadow_blocker(vec3(uv + o, layer), ref, near, far, blockers, zb);
        }
        if (blockers == 0.0) {
            return 1.0;
        }
        every = blockers == 5.0;
    }
    if (!every) {
        for (int y = 0; y < SEARCH; ++y) {
            for (int x = 0; x < SEARCH; ++x) {
                bool corner = (x == 0 || x == SEARCH - 1) && (y == 0 || y == SEARCH - 1);
                bool centre = 2 * x == SEARCH - 1 && 2 * y == SEARCH - 1;
                if (SHADOW_EARLY && (corner || centre)) {
                    continue;
                }
                vec2 o = (vec2(x, y) - half_grid) * step;
                shadow_blocker(vec3(uv + o, layer), ref, near, far, blockers, zb);
            }
        }
    }
    if (blockers == 0.0) {
        return 1.0;
    }
    zb /= blockers;
    float penumbra = width * (zr - zb) / zb / (s.params.z * zr);
    float radius = clamp(0.5 * penumbra, 1.0, MAX_TEXELS);
    if (every && radius <= search) {
        return 0.0;
    }
    int n = max(SHADOW_KERNEL, 3);
    return shadow_pcf(uv, layer, ref, n, 2.0 * radius / float(n - 1));
}

// The fraction of light i that reaches P (1: lit, 0: shadowed). N: the unit normal on the side
// the light is; L: the unit vector towards the light.
float shadow_visibility(uint i, vec3 P, vec3 N, vec3 L) {
    ShadowLightUniform s = frame.shadow_lights[i];
    if (s.info.x < 0) {
        return 1.0;
    }
    int layer = s.info.x;
    float texel, zr = 0.0;
    if (frame.lights[i].position_or_direction.w == LIGHT_POINT) {
        // The cube face P is on: the major axis of P − light, in the order +x −x +y −y +z −z.
        vec3 d = P - frame.lights[i].position_or_direction.xyz;
        vec3 a = abs(d);
        int face;
        if (a.x >= a.y && a.x >= a.z) {
            face = d.x > 0.0 ? 0 : 1;
            zr = a.x;
        } else if (a.y >= a.z) {
            face = d.y > 0.0 ? 2 : 3;
            zr = a.y;
        } else {
            face = d.z > 0.0 ? 4 : 5;
            zr = a.z;
        }
        layer += face;
        texel = s.params.z * zr;
    } else {
        // The cascade whose slice of the view holds P (by its distance along the view axis).
        float dist = (frame.view * vec4(P, 1.0)).z;
        int c = 0;
        while (c < s.info.y - 1 && dist > s.cascade_end[c]) {
            ++c;
        }
        layer += c;
        texel = s.cascade_texel[c];
    }
    // Normal offset (Holbein 2011, "Normal offset shadows"): look the map up from a point moved
    // off the surface along N, by texels × sin θ (θ between N and L), so that the texels a
    // sloped surface's depths were stored in do not shadow the surface itself. The filter reads
    // texels as far as its reach (one for a hard lookup, (n − 1)/2 + 1 for n×n bilinear PCF), and
    // the depth bias covers one texel's slope only: the offset grows with the reach.
    float reach = SHADOW_FILTER == SHADOW_HARD ? 1.0 : 0.5 * float(SHADOW_KERNEL - 1) + 1.0;
    float cos_t = clamp(dot(N, L), 0.0, 1.0);
    vec3 Po = P + N * (s.params.x * reach * texel * sqrt(1.0 - cos_t * cos_t));
    vec4 clip = frame.shadow_matrices[layer] * vec4(Po, 1.0);
    if (clip.w <= 0.0) {
        return 1.0;
    }
    vec3 ndc = clip.xyz / clip.w;
    vec2 uv = ndc.xy * 0.5 + 0.5;
    // Outside the map nothing was drawn that could shadow P.
    if (any(lessThan(uv, vec2(0.0))) || any(greaterThan(uv, vec2(1.0))) || ndc.z > 1.0) {
        return 1.0;
    }
    if (SHADOW_FILTER == SHADOW_HARD) {
        return shadow_tap(uv, float(layer), ndc.z);
    }
    if (SHADOW_FILTER == SHADOW_PCSS && s.params.y > 0.0 && zr > 0.0) {
        return shadow_pcss(uv, float(layer), ndc.z, s, zr);
    }
    if (SHADOW_PAIRS) {
        return shadow_pcf_pairs(uv, float(layer), ndc.z, SHADOW_KERNEL);
    }
    return shadow_pcf(uv, float(layer), ndc.z, SHADOW_KERNEL, 1.0);
}

#endif
