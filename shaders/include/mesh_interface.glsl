// What mesh.vert and mesh.frag share: the per-object push constants, the material block, the
// shading-model switch and the sum over the frame's lights.
#ifndef MESH_INTERFACE_GLSL
#define MESH_INTERFACE_GLSL

#include "frame.glsl"
#include "phong.glsl"
#include "scene_constants.glsl"
#include "shadow.glsl"

// The shading model, one pipeline per value a scene uses (ShadingModel in src/shading.rs;
// SHADING_* and SHOW_* come from src/abi/constants.rs through frame.glsl's abi.glsl).
layout(constant_id = 0) const uint SHADING = SHADING_PHONG;

// What the fragment stage writes (Show in src/shading.rs): the shaded colour, or for inspection
// the z-buffer (linearised) or the shading normal.
layout(constant_id = 1) const uint SHOW = SHOW_SHADED;

// What the material uses and what the scene's lights are, one pipeline per combination
// (PipelineKey in src/raster/specialize.rs, LightLayout in src/gpu/frame.rs): as constants, the
// code a draw does not use is not compiled, where behind a test of a uniform a plain material
// paid for the textured and bumped ones' lookups (docs/bench.md#masked-branches). (constant_id 2
// and 3 are mesh.tesc's.)
layout(constant_id = 4) const bool TEXTURED = false;
layout(constant_id = 5) const uint SURFACE = SURFACE_INTERPOLATED;
// The number of lights (frame.light_count.x, fixed for a scene), and bit i set when light i is
// a point light (else directional) and when it is a one-sided emitter (light_at_kind).
layout(constant_id = 6) const uint LIGHT_COUNT = 0u;
layout(constant_id = 7) const uint LIGHT_POINTS = 0u;
layout(constant_id = 8) const uint LIGHT_EMITTERS = 0u;
// Bit i set when light i has shadow maps. shadow_visibility answers 1 for the others anyway, but
// behind a test its whole lookup (cube face, matrices, comparisons) ran for every light
// (docs/bench.md#masked-branches).
layout(constant_id = 9) const uint LIGHT_SHADOWED = 0u;
// The material's shininess n when it is a whole number in 1..=1023, else 0 (integer_power in
// src/shading.rs): (R·V)^n by repeated squaring instead of pow (phong_weights).
layout(constant_id = 10) const uint POWER = 0u;
// The draw's model matrix mirrors (a negative determinant), which flips its winding; one
// pipeline per value a scene's draws use (constant_id 11, 12 and 14 are shadow.glsl's).
layout(constant_id = 13) const bool MIRRORED = false;

// DrawPush and MaterialUniform: src/abi/records.rs. The object's own record (ObjectPush) comes
// from a storage buffer that mesh.vert reads (src/raster/instances.rs).
layout(push_constant) uniform DrawBlock { DrawPush draw; };

// The height map of displacement (mesh.tese) or bump mapping (mesh.frag).
layout(set = 1, binding = 2) uniform sampler2D height_map;

layout(set = 1, binding = 0) uniform MaterialBlock { MaterialUniform material; };

// The texture coordinate of mesh coordinate `uv` in the material's textures: scaled by
// `uv_scale`, then mapped into the atlas sub-rectangle `uv_rect` (the whole image by default).
// An affine map, so mesh.vert applies it and the interpolated result is exact.
vec2 material_uv(vec2 uv) {
    return material.uv_rect.xy + uv * material.uv_scale.xy * (material.uv_rect.zw - material.uv_rect.xy);
}

// The draw's material: compiled in (scene_constants.glsl; with SCENE_AMBIENT, k_a I_a folds to
// one constant in phong_ambient), or in a scene of many materials from its uniform buffer.
PhongMaterial draw_material() {
    if (MATERIAL_COMPILED) {
        return PhongMaterial(MATERIAL_KA, MATERIAL_KD, MATERIAL_KS, MATERIAL_SHININESS);
    }
    return PhongMaterial(material.ka.rgb, material.kd.rgb, material.ks_shininess.rgb, material.ks_shininess.a);
}

// Σ_i over the scene's lights of the diffuse and specular terms at P (normal N, towards the
// viewer V), with Blinn's half-vector for SHADING_BLINN_PHONG. N is already oriented; a surface
// seen from its unlit back passes `lit = false` and gets neither term. The sums are of the
// lights' colours times scalar weights (phong_weights), and k_d and k_s multiply them once:
// Σ I_i k_d w_i = k_d Σ I_i w_i.
void light_sum(PhongMaterial m, vec3 P, vec3 N, vec3 V, bool lit, out vec3 diffuse, out vec3 specular) {
    vec3 d = vec3(0.0), s = vec3(0.0);
    // A constant trip count: the loop unrolls, and each light's kind is known.
    for (uint i = 0u; i < LIGHT_COUNT; ++i) {
        vec3 L;
        float attenuation, wd, ws;
        bool point = ((LIGHT_POINTS >> i) & 1u) != 0u, emitter = ((LIGHT_EMITTERS >> i) & 1u) != 0u;
        bool shadowed = ((LIGHT_SHADOWED >> i) & 1u) != 0u;
        LightUniform light = scene_light(i);
        light_at_kind(light, point, emitter, P, L, attenuation);
        phong_weights(N, V, L, m.shininess, SHADING == SHADING_BLINN_PHONG, POWER, wd, ws);
        // Shadow maps (shadow.glsl), only where the light would reach.
        // WORKAROUND(lavapipe 22.3): selected, not returned early, as in phong_weights
        // (docs/bench.md#masked-branches).
        float v = shadowed && attenuation * (wd + ws) > 0.0 ? shadow_visibility(i, P, N, L) : 1.0;
        v = lit ? v * attenuation : 0.0;
        d += light.radiance.rgb * (v * wd);
        s += light.radiance.rgb * (v * ws);
    }
    diffuse = m.kd * d;
    specular = m.ks * s;
}

// Gouraud shading's per-vertex work: the diffuse and specular sums for the front (fd, fs) and
// the back (bd, bs) of the surface at `world`. A vertex cannot know which side its triangle
// will show, so it lights both and the fragment stage picks by gl_FrontFacing.
void gouraud_vertex(vec3 world, vec3 normal, out vec3 fd, out vec3 fs, out vec3 bd, out vec3 bs) {
    PhongMaterial m = draw_material();
    vec3 V = normalize(frame.camera_position.xyz - world);
    vec3 front = normalize(normal);
    vec3 back = front;
    light_sum(m, world, front, V, phong_orient(front, true, MATERIAL_TWO_SIDED), fd, fs);
    light_sum(m, world, back, V, phong_orient(back, false, MATERIAL_TWO_SIDED), bd, bs);
}

#endif
