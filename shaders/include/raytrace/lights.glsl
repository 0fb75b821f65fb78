// The scene's lights as the trace kernel reads them, and one shadow sample of a light at a
// surface point: its direction, the intensity that arrives, and the shadow ray that decides it.
#ifndef RAYTRACE_LIGHTS_GLSL
#define RAYTRACE_LIGHTS_GLSL

#include "raytrace/area_light.glsl"
#include "raytrace/sampling.glsl"
#include "raytrace/scene.glsl"

// The lights, their area records and the ambient light, copied at the top of main before any
// branch (read_lights; the camera and the objects likewise, read_camera and read_objects).
// WORKAROUND(lavapipe 22.3): llvmpipe loads a uniform word with one scalar load only outside all
// control flow; inside a loop or a branch each word is a per-lane gather with a bounds test
// (docs/bench.md#uniform-reads). The generic kernel, whose light count is no constant, reads
// frame.lights itself: a private array indexed at run time would go to scratch memory.
LightUniform g_lights[MAX_LIGHTS];
AreaLightRecord g_area_lights[MAX_LIGHTS];
vec3 g_ambient;

void read_lights() {
    if (LIGHTS != VARIANT_DYNAMIC) {
        // A constant trip count: unrolled, so no loop is around the loads.
        for (uint i = 0u; i < LIGHTS; ++i) {
            g_lights[i] = frame.lights[i];
            g_area_lights[i] = area_lights[i];
        }
    }
    g_ambient = frame.ambient.rgb;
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

// Area light i's shape (AREA_*): a constant where AREA_SHAPES knows it and i is (an unrolled
// light loop's index).
float area_shape(uint i, AreaLightRecord a) {
    uint code = i < 16u ? (AREA_SHAPES >> (2u * i)) & 3u : 0u;
    return code == 0u ? a.kind_radius.x : float(code);
}

// Light i's shape (AREA_*; AREA_NONE for a point or directional light).
float light_shape(uint i) {
    return (AREA_LIGHTS & (1u << i)) != 0u ? area_shape(i, area_record(i)) : AREA_NONE;
}

// Light i's shadow sample k of `samples` at s (an area light's point from sample_pair and
// area_sample; any other light its one sample): the direction L to it and the intensity that
// arrives (light_at), and the shadow ray o + t·d, t in (0, t_max), that decides whether it does.
// False where the light cannot reach s's lit side.
bool light_sample(uint i, float shape, uint k, uint samples, Surface s, vec3 N, vec3 Ng, inout Sampler smp,
                  out vec3 L, out vec3 intensity, out vec3 o, out vec3 d, out float t_max) {
    LightUniform light = light_record(i);
    if (shape != AREA_NONE) {
        // The notes' distributed ray tracing: each shadow ray goes to one point of the
        // emitter, weighted as a point light there.
        vec2 st = sample_pair(smp, 2u + i, k, samples);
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

#endif
