// Per-frame data, set 0 binding 0: camera and lights. Mirrors `FrameUniforms` in src/frame.rs.
#ifndef FRAME_GLSL
#define FRAME_GLSL

// MAX_LIGHTS and LIGHT_* come from src/abi/constants.rs.
#include "abi.glsl"

struct Light {
    // xyz: for a directional light the way the light travels; for a point light its position.
    // w: LIGHT_DIRECTIONAL or LIGHT_POINT.
    vec4 position_or_direction;
    // rgb: colour × intensity (for a point light, the intensity at unit distance).
    vec4 radiance;
    // xyz: the unit normal of a one-sided area emitter standing in as this point light; w: 1 for
    // one (src/area_light.rs), else 0.
    vec4 emitter;
};

layout(set = 0, binding = 0) uniform Frame {
    mat4 view;
    mat4 proj;
    vec4 camera_position;
    vec4 ambient;       // rgb: I_a
    uvec4 light_count;  // x
    Light lights[MAX_LIGHTS];
} frame;

// The notes' L (unit vector from the surface point towards the light) and I_i (the light's
// intensity arriving at the point): I_i = colour × intensity for a directional light,
// colour × intensity / d² for a point light, and for a point of a one-sided Lambertian emitter
// (the rasterizer's stand-in for an area light, or one sample of it in the ray tracer) also
// × max(0, cos θ) from the emitter's normal: radiance L over area A seen at θ has intensity
// L·A·cos θ (Lambert's cosine law), and L·A = colour × intensity.
// `point` and `emitter` say what the light is (its w fields); the rasterizer passes them as
// specialization constants (LIGHT_POINTS, LIGHT_EMITTERS in mesh_interface.glsl), so that only
// the branch a light needs is compiled.
void light_at_kind(Light light, bool point, bool emitter, vec3 p, out vec3 L, out vec3 intensity) {
    if (point) {
        vec3 to_light = light.position_or_direction.xyz - p;
        float d2 = max(dot(to_light, to_light), 1e-12);
        L = to_light * inversesqrt(d2);
        intensity = light.radiance.rgb / d2;
        if (emitter) {
            intensity *= max(0.0, dot(light.emitter.xyz, -L));
        }
    } else {
        L = -normalize(light.position_or_direction.xyz);
        intensity = light.radiance.rgb;
    }
}

void light_at(Light light, vec3 p, out vec3 L, out vec3 intensity) {
    light_at_kind(light, light.position_or_direction.w == LIGHT_POINT, light.emitter.w > 0.5, p, L, intensity);
}

#endif
