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
// `point` and `emitter` say what the light is (its w fields); the rasterizer passes them as
// specialization constants (LIGHT_POINTS, LIGHT_EMITTERS in mesh_interface.glsl), so that only
// the branch a light needs is compiled. light_at_kind gives I_i as the scalar attenuation a,
// I_i = (colour × intensity) a, so that a sum over lights can weigh the colours by scalars
// (light_sum in mesh_interface.glsl); light_at gives I_i itself.
void light_at_kind(LightUniform light, bool point, bool emitter, vec3 p, out vec3 L, out float attenuation) {
    if (point) {
        vec3 to_light = light.position_or_direction.xyz - p;
        float d2 = max(dot(to_light, to_light), 1e-12);
        L = to_light * inversesqrt(d2);
        // One reciprocal, not three divisions.
        attenuation = 1.0 / d2;
        if (emitter) {
            attenuation *= max(0.0, dot(light.emitter.xyz, -L));
        }
    } else {
        // The direction is a unit vector already (light_uniforms in src/gpu/frame.rs), so no
        // fragment normalises it again.
        L = -light.position_or_direction.xyz;
        attenuation = 1.0;
    }
}

void light_at(LightUniform light, vec3 p, out vec3 L, out vec3 intensity) {
    float attenuation;
    light_at_kind(light, light.position_or_direction.w == LIGHT_POINT, light.emitter.w > 0.5, p, L, attenuation);
    intensity = light.radiance.rgb * attenuation;
}

#endif
