// What mesh.vert and mesh.frag share: the per-object push constants, the material block, the
// shading-model switch and the sum over the frame's lights.
#ifndef MESH_INTERFACE_GLSL
#define MESH_INTERFACE_GLSL

#include "frame.glsl"
#include "phong.glsl"

// The shading model, one pipeline per value a scene uses (ShadingModel in src/shading.rs;
// SHADING_* and SHOW_* come from src/abi/constants.rs through frame.glsl's abi.glsl).
layout(constant_id = 0) const uint SHADING = SHADING_PHONG;

// What the fragment stage writes (Show in src/shading.rs): the shaded colour, or for inspection
// the z-buffer (linearised) or the shading normal.
layout(constant_id = 1) const uint SHOW = SHOW_SHADED;

// ObjectPush and MaterialUniform: src/abi/records.rs.
layout(push_constant) uniform ObjectBlock { ObjectPush object; };

// The height map of displacement (mesh.tese) or bump mapping (mesh.frag).
layout(set = 1, binding = 2) uniform sampler2D height_map;

layout(set = 1, binding = 0) uniform MaterialBlock { MaterialUniform material; };

// The texture coordinate of mesh coordinate `uv` in the material's textures: scaled by
// `uv_scale`, then mapped into the atlas sub-rectangle `uv_rect` (the whole image by default).
vec2 material_uv(vec2 uv) {
    return material.uv_rect.xy + uv * material.uv_scale_flags.xy * (material.uv_rect.zw - material.uv_rect.xy);
}

PhongMaterial untextured_material() {
    return PhongMaterial(material.ka.rgb, material.kd.rgb, material.ks_shininess.rgb, material.ks_shininess.a);
}

bool material_two_sided() {
    return material.uv_scale_flags.z > 0.5;
}

// Σ_i over the frame's lights of the diffuse and specular terms at P (normal N, towards the
// viewer V), with Blinn's half-vector for SHADING_BLINN_PHONG. N is already oriented; a surface
// seen from its unlit back passes `lit = false` and gets neither term.
void light_sum(PhongMaterial m, vec3 P, vec3 N, vec3 V, bool lit, out vec3 diffuse, out vec3 specular) {
    diffuse = vec3(0.0);
    specular = vec3(0.0);
    if (!lit) {
        return;
    }
    for (uint i = 0u; i < frame.light_count.x; ++i) {
        vec3 L, intensity, d, s;
        light_at(frame.lights[i], P, L, intensity);
        phong_terms(m, N, V, L, intensity, SHADING == SHADING_BLINN_PHONG, d, s);
        diffuse += d;
        specular += s;
    }
}

// Gouraud shading's per-vertex work: the diffuse and specular sums for the front (fd, fs) and
// the back (bd, bs) of the surface at `world`. A vertex cannot know which side its triangle
// will show, so it lights both and the fragment stage picks by gl_FrontFacing.
void gouraud_vertex(vec3 world, vec3 normal, out vec3 fd, out vec3 fs, out vec3 bd, out vec3 bs) {
    PhongMaterial m = untextured_material();
    vec3 V = normalize(frame.camera_position.xyz - world);
    vec3 front = normalize(normal);
    vec3 back = front;
    light_sum(m, world, front, V, phong_orient(front, true, material_two_sided()), fd, fs);
    light_sum(m, world, back, V, phong_orient(back, false, material_two_sided()), bd, bs);
}

#endif
