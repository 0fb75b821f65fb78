#version 450
// Displacement mapping, first half: how finely each triangle is cut, from its edges' lengths on
// screen, so that the displaced surface has about TESS_EDGE_PX pixels per edge wherever it is.
#include "mesh_interface.glsl"

layout(vertices = 3) out;

// `--tess-edge-px` and the device's maxTessellationGenerationLevel.
layout(constant_id = 2) const float TESS_EDGE_PX = 8.0;
layout(constant_id = 3) const float TESS_MAX_LEVEL = 64.0;

layout(location = 0) in vec3 in_world[];
layout(location = 1) in vec3 in_normal[];
layout(location = 2) in vec2 in_uv[];
layout(location = 0) out vec3 out_world[];
layout(location = 1) out vec3 out_normal[];
layout(location = 2) out vec2 out_uv[];

vec2 to_pixels(vec3 world) {
    vec4 clip = frame.proj * frame.view * vec4(world, 1.0);
    // A point behind the eye has no place on screen; far away, its edges get the finest level.
    if (clip.w <= 1e-6) {
        return vec2(1e9);
    }
    return (clip.xy / clip.w * 0.5 + 0.5) * vec2(draw.viewport_width, draw.viewport_height);
}

float level(vec2 a, vec2 b) {
    return clamp(distance(a, b) / TESS_EDGE_PX, 1.0, TESS_MAX_LEVEL);
}

void main() {
    out_world[gl_InvocationID] = in_world[gl_InvocationID];
    out_normal[gl_InvocationID] = in_normal[gl_InvocationID];
    out_uv[gl_InvocationID] = in_uv[gl_InvocationID];
    if (gl_InvocationID == 0) {
        vec2 p0 = to_pixels(in_world[0]), p1 = to_pixels(in_world[1]), p2 = to_pixels(in_world[2]);
        // Outer level i is the edge opposite corner i; both triangles that share an edge compute
        // the same level for it, so the cut surface has no cracks.
        gl_TessLevelOuter[0] = level(p1, p2);
        gl_TessLevelOuter[1] = level(p2, p0);
        gl_TessLevelOuter[2] = level(p0, p1);
        gl_TessLevelInner[0] = max(gl_TessLevelOuter[0], max(gl_TessLevelOuter[1], gl_TessLevelOuter[2]));
    }
}
