#version 450
// `--show shadow-map`: one light's shadow maps as the picture (src/raster/shadow/show.rs), each
// layer a square tile, left to right then top to bottom, grey gutters between them. Linear depth
// from the light, white at its near plane to black at its far plane (where nothing was drawn).
#include "frame.glsl"

layout(set = 0, binding = 2) uniform sampler2DArray shadow_depths;

layout(push_constant) uniform ShadowMapShowPush {
    // x: the light, y: tiles per row, z: its layers.
    ivec4 grid;
    // x: a tile's side in pixels.
    vec4 tile;
} pc;

// fullscreen.vert's texture coordinates (unused: the tiles are laid out in pixels).
layout(location = 0) in vec2 in_uv;
layout(location = 0) out vec4 out_color;

void main() {
    ShadowLightUniform s = frame.shadow_lights[pc.grid.x];
    vec2 at = gl_FragCoord.xy / pc.tile.x;
    ivec2 cell = ivec2(at);
    int index = cell.y * pc.grid.y + cell.x;
    vec2 local = fract(at);
    if (cell.x >= pc.grid.y || index >= pc.grid.z) {
        out_color = vec4(0.0, 0.0, 0.0, 1.0);
        return;
    }
    // The gutter: each tile's first pixel row and column.
    if (any(lessThan(local * pc.tile.x, vec2(1.0)))) {
        out_color = vec4(vec3(0.3), 1.0);
        return;
    }
    float d = textureLod(shadow_depths, vec3(local, float(s.info.x + index)), 0.0).r;
    float g;
    if (frame.lights[pc.grid.x].position_or_direction.w == LIGHT_POINT) {
        // A cube face is a perspective view (glam's perspective_rh): back to distance along the
        // face's axis, d = f/(f−n)·(1 − n/z) ⇒ z = n f / (f − d (f − n)), then 0..1 over n..f.
        float near = s.params.w, far = s.cascade_end.x;
        float z = near * far / (far - d * (far - near));
        g = 1.0 - clamp((z - near) / (far - near), 0.0, 1.0);
    } else {
        // A cascade is orthographic: its depth is already linear, 0 at its near plane.
        g = 1.0 - d;
    }
    // The colour attachment is sRGB: decode so that the picture's values are g itself.
    out_color = vec4(vec3(pow(g, 2.2)), 1.0);
}
