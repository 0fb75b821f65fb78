#version 450
// The rasterizer's vertex stage: model, view and projection (MVP), world-space attributes for
// per-fragment lighting, and for Gouraud shading the lighting itself, per vertex.
#include "mesh_interface.glsl"

layout(location = 0) in vec3 in_position;
layout(location = 1) in vec3 in_normal;
layout(location = 2) in vec2 in_uv;
// The MikkTSpace tangent and bitangent sign (zero where no normal map uses the mesh).
layout(location = 3) in vec4 in_tangent;
// Every object's record (ObjectPush), the instance's at gl_InstanceIndex, which counts from the
// draw's first instance (src/raster/instances.rs).
layout(set = 1, binding = 3) readonly buffer ObjectRecords { ObjectPush objects[]; };

layout(location = 0) out vec3 out_world;
layout(location = 1) out vec3 out_normal;
layout(location = 2) out vec2 out_uv;
// Gouraud only: the diffuse and specular sums for the front and the back of the surface
// (gouraud_vertex in mesh_interface.glsl).
layout(location = 3) out vec3 out_front_diffuse;
layout(location = 4) out vec3 out_front_specular;
layout(location = 5) out vec3 out_back_diffuse;
layout(location = 6) out vec3 out_back_specular;
layout(location = 7) out vec4 out_tangent;

void main() {
    mat4 model = objects[gl_InstanceIndex].model;
    vec4 world = model * vec4(in_position, 1.0);
    mat3 normal_matrix = mat3(objects[gl_InstanceIndex].normal_cols[0].xyz, objects[gl_InstanceIndex].normal_cols[1].xyz,
                              objects[gl_InstanceIndex].normal_cols[2].xyz);
    out_world = world.xyz;
    out_normal = normal_matrix * in_normal;
    // In the material's texture (an affine map, so interpolating the result is exact).
    out_uv = material_uv(in_uv);
    // A tangent is a direction along the surface: it transforms with the model matrix itself
    // (not its inverse transpose); a mirroring model flips the bitangent's handedness.
    out_tangent = vec4(mat3(model) * in_tangent.xyz, MIRRORED ? -in_tangent.w : in_tangent.w);
    gl_Position = frame.proj * frame.view * world;

    out_front_diffuse = vec3(0.0);
    out_front_specular = vec3(0.0);
    out_back_diffuse = vec3(0.0);
    out_back_specular = vec3(0.0);
    if (SHADING == SHADING_GOURAUD) {
        gouraud_vertex(world.xyz, out_normal, out_front_diffuse, out_front_specular, out_back_diffuse, out_back_specular);
    }
}
