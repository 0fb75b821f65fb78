#version 450
// The skybox: the environment cube map looked up along the eye ray through this pixel.
#include "frame.glsl"

layout(constant_id = 0) const float FAR_DEPTH = 0.0;

layout(set = 1, binding = 0) uniform samplerCube environment;

layout(location = 0) in vec2 in_ndc;
layout(location = 0) out vec4 out_color;

void main() {
    // The pixel's point on the near plane (depth 1 − FAR_DEPTH), back through the inverse
    // projection and view; the ray runs from the eye through it.
    vec4 p = inverse(frame.proj * frame.view) * vec4(in_ndc, 1.0 - FAR_DEPTH, 1.0);
    vec3 dir = normalize(p.xyz / p.w - frame.camera_position.xyz);
    out_color = vec4(texture(environment, dir).rgb, 1.0);
}
