// Per-frame data, set 0 binding 0: camera and lights. Mirrors `FrameUniforms` in src/gpu/frame.rs.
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

// A light's shadow map (`ShadowLight` in src/shadow/uniform.rs; read by shadow.glsl).
struct ShadowLight {
    // x: its first layer in the shadow-map array (< 0: casts no shadow), y: its layers (1 per
    // cascade of a directional light, 6 cube faces of a point light), z: SHADOW_HARD / _PCF /
    // _PCSS, w: the PCF kernel's width n (n×n taps).
    ivec4 info;
    // x: normal offset in texels, y: the light's radius (PCSS), z: a texel's world size (a
    // directional light: per cascade in `cascade_texel`; a point light: at unit distance along
    // the face's axis), w: the near plane of a point light's faces.
    vec4 params;
    // A directional light's cascades: the camera distances where cascades 0..3 end.
    vec4 cascade_end;
    // A directional light's cascades: the world size of one texel of each.
    vec4 cascade_texel;
};

layout(set = 0, binding = 0) uniform Frame {
    mat4 view;
    mat4 proj;
    vec4 camera_position;
    vec4 ambient;       // rgb: I_a
    uvec4 light_count;  // x
    Light lights[MAX_LIGHTS];
    // Shadow maps (src/shadow/): per light, and each layer's world → light clip matrix.
    ShadowLight shadow_lights[MAX_LIGHTS];
    mat4 shadow_matrices[MAX_SHADOW_VIEWS];
} frame;

// The notes' L (unit vector from the surface point towards the light) and I_i (the light's
// intensity arriving at the point): I_i = colour × intensity for a directional light,
// colour × intensity / d² for a point light, and for a point of a one-sided Lambertian emitter
// (the rasterizer's stand-in for an area light, or one sample of it in the ray tracer) also
// × max(0, cos θ) from the emitter's normal: radiance L over area A seen at θ has intensity
// L·A·cos θ (Lambert's cosine law), and L·A = colour × intensity.
void light_at(Light light, vec3 p, out vec3 L, out vec3 intensity) {
    if (light.position_or_direction.w == LIGHT_POINT) {
        vec3 to_light = light.position_or_direction.xyz - p;
        float d2 = max(dot(to_light, to_light), 1e-12);
        L = to_light * inversesqrt(d2);
        intensity = light.radiance.rgb / d2;
        if (light.emitter.w > 0.5) {
            intensity *= max(0.0, dot(light.emitter.xyz, -L));
        }
    } else {
        L = -normalize(light.position_or_direction.xyz);
        intensity = light.radiance.rgb;
    }
}

#endif
