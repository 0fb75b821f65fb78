// Per-frame data, set 0 binding 0: camera and lights (`FrameUniforms`, src/abi/records.rs).
#ifndef FRAME_GLSL
#define FRAME_GLSL

// FrameUniforms, LightUniform, MAX_LIGHTS and LIGHT_* come from the generated abi.glsl.
#include "abi.glsl"

layout(set = 0, binding = 0) uniform FrameBlock { FrameUniforms frame; };

// The notes' L (unit vector from the surface point towards the light) and I_i (the light's
// intensity arriving at the point): I_i = colour × intensity for a directional light,
// colour × intensity / d² for a point light, and for a point of a one-sided Lambertian emitter
// (the rasterizer's stand-in for an area light, or one sample of it in the ray tracer) also
// × max(0, cos θ) from the emitter's normal: radiance L over area A seen at θ has intensity
// L·A·cos θ (Lambert's cosine law), and L·A = colour × intensity.
void light_at(LightUniform light, vec3 p, out vec3 L, out vec3 intensity) {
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
