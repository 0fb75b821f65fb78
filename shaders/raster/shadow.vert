#version 450
// The shadow pass (src/shadow/): depth only, from a light. The mesh vertex layout's position
// (the other attributes are not read), through the object's model and the layer's world →
// light clip matrix.
layout(location = 0) in vec3 in_position;

layout(push_constant) uniform ShadowPush {
    mat4 model;
    mat4 light_clip;
} push;

void main() {
    gl_Position = push.light_clip * (push.model * vec4(in_position, 1.0));
}
