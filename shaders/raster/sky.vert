#version 450
// The skybox as one full-screen triangle at the far plane (depth FAR_DEPTH: 0 under reverse-Z,
// 1 under standard Z), so it shows only where no surface was drawn.
layout(constant_id = 0) const float FAR_DEPTH = 0.0;

layout(location = 0) out vec2 out_ndc;

void main() {
    vec2 uv = vec2((gl_VertexIndex << 1) & 2, gl_VertexIndex & 2);
    out_ndc = uv * 2.0 - 1.0;
    gl_Position = vec4(out_ndc, FAR_DEPTH, 1.0);
}
