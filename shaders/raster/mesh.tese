#version 450
// Displacement mapping, second half: each generated vertex moves along the interpolated normal
// by the height texture times material.displacement.x, and gets the displaced surface's normal.
#include "mesh_interface.glsl"

// cw: with Vulkan's upper-left tessellation domain origin, this keeps the input triangles' winding.
layout(triangles, equal_spacing, cw) in;

layout(location = 0) in vec3 in_world[];
layout(location = 1) in vec3 in_normal[];
layout(location = 2) in vec2 in_uv[];

// As mesh.vert's outputs.
layout(location = 0) out vec3 out_world;
layout(location = 1) out vec3 out_normal;
layout(location = 2) out vec2 out_uv;
layout(location = 3) out vec3 out_front_diffuse;
layout(location = 4) out vec3 out_front_specular;
layout(location = 5) out vec3 out_back_diffuse;
layout(location = 6) out vec3 out_back_specular;
// Normal mapping is not combined with displacement: no tangent here.
layout(location = 7) out vec4 out_tangent;

vec3 position_at(vec3 b) {
    return b.x * in_world[0] + b.y * in_world[1] + b.z * in_world[2];
}

vec2 uv_at(vec3 b) {
    return b.x * in_uv[0] + b.y * in_uv[1] + b.z * in_uv[2];
}

float height_at(vec3 b) {
    // No derivatives here to choose a mip level: level 0.
    // mesh.vert's texture coordinates are the material's already (material_uv).
    return textureLod(height_map, uv_at(b), 0.0).r;
}

void main() {
    vec3 b = gl_TessCoord;
    vec3 n = normalize(b.x * in_normal[0] + b.y * in_normal[1] + b.z * in_normal[2]);
    float s = material.displacement.x;
    vec3 world = position_at(b) + n * s * height_at(b);

    // The displaced normal n' = normalize(n − s ∇h), ∇h the surface gradient of the height from
    // central differences along two directions of the patch: g with g·T1 = Δh1 and g·T2 = Δh2,
    // in the tangent plane (T1, T2 the undisplaced tangents). Where h is flat n' = n, so smooth
    // shading survives.
    float e = 0.25 / max(gl_TessLevelInner[0], 1.0);
    vec3 d1 = vec3(-e, e, 0.0), d2 = vec3(-e, 0.0, e);
    vec3 t1 = position_at(b + d1) - position_at(b - d1);
    vec3 t2 = position_at(b + d2) - position_at(b - d2);
    float dh1 = height_at(b + d1) - height_at(b - d1);
    float dh2 = height_at(b + d2) - height_at(b - d2);
    float det = dot(cross(t1, t2), n);
    vec3 g = abs(det) > 1e-20 ? (dh1 * cross(t2, n) + dh2 * cross(n, t1)) / det : vec3(0.0);
    vec3 normal = normalize(n - s * g);

    out_world = world;
    out_normal = normal;
    out_uv = uv_at(b);
    out_tangent = vec4(0.0);
    gl_Position = frame.proj * frame.view * vec4(world, 1.0);
    out_front_diffuse = vec3(0.0);
    out_front_specular = vec3(0.0);
    out_back_diffuse = vec3(0.0);
    out_back_specular = vec3(0.0);
    if (SHADING == SHADING_GOURAUD) {
        gouraud_vertex(world, normal, out_front_diffuse, out_front_specular, out_back_diffuse, out_back_specular);
    }
}
