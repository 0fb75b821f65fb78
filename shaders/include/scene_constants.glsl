// What the rasterizer's pipelines compile in of the scene (specialization constants; the data
// is made by src/raster/specialize.rs): each light's values, the ambient light, and the draw's
// material (its colours only in a scene of few materials: MAX_COMPILED_MATERIALS in
// src/raster/specialize.rs). A scene's lights and materials are fixed for the life of its
// renderer, and its pipelines are specialised for their kinds already (LIGHT_COUNT, POWER, ...
// in mesh_interface.glsl).
// WORKAROUND(lavapipe 22.3): not read from the uniform buffers, because llvmpipe loads every
// uniform word a fragment shader reads with a per-lane gather and a bounds test (it cannot assume
// lane 0 is live there): docs/bench.md#fragment-uniforms.
//   constant_id 16 + 9 i to 24 + 9 i: light i's position_or_direction.xyz, radiance.rgb and
//     emitter.xyz (LightUniform, src/abi/records.rs), i < MAX_LIGHTS;
//   88 to 90: the ambient light I_a;
//   91 to 102: the material's k_a, k_d, k_s, shininess n, two-sidedness, and whether the
//     colours are here (else draw_material reads them from the material's uniform buffer).
#ifndef SCENE_CONSTANTS_GLSL
#define SCENE_CONSTANTS_GLSL

#include "frame.glsl"

#define SPEC_VEC3(name, id)                                                                     \
    layout(constant_id = id) const float name##_X = 0.0;                                        \
    layout(constant_id = id + 1) const float name##_Y = 0.0;                                    \
    layout(constant_id = id + 2) const float name##_Z = 0.0;                                    \
    const vec3 name = vec3(name##_X, name##_Y, name##_Z);
#define SCENE_LIGHT(i, id)                                                                      \
    SPEC_VEC3(LIGHT##i##_P, id)                                                                 \
    SPEC_VEC3(LIGHT##i##_R, id + 3)                                                             \
    SPEC_VEC3(LIGHT##i##_E, id + 6)

SCENE_LIGHT(0, 16)
SCENE_LIGHT(1, 25)
SCENE_LIGHT(2, 34)
SCENE_LIGHT(3, 43)
SCENE_LIGHT(4, 52)
SCENE_LIGHT(5, 61)
SCENE_LIGHT(6, 70)
SCENE_LIGHT(7, 79)
#if MAX_LIGHTS != 8
#error "scene_constants.glsl declares MAX_LIGHTS = 8 lights"
#endif

SPEC_VEC3(SCENE_AMBIENT, 88)

SPEC_VEC3(MATERIAL_KA, 91)
SPEC_VEC3(MATERIAL_KD, 94)
SPEC_VEC3(MATERIAL_KS, 97)
layout(constant_id = 100) const float MATERIAL_SHININESS = 0.0;
layout(constant_id = 101) const bool MATERIAL_TWO_SIDED = false;
layout(constant_id = 102) const bool MATERIAL_COMPILED = false;

#define SCENE_LIGHT_CASE(i)                                                                     \
    case i:                                                                                     \
        return LightUniform(vec4(LIGHT##i##_P, 0.0), vec4(LIGHT##i##_R, 0.0), vec4(LIGHT##i##_E, 0.0));

// Light i of the scene. Its kind is not here (w = 0): the callers know it from LIGHT_POINTS and
// LIGHT_EMITTERS. The light loops have a constant trip count and unroll, so i is a constant and
// the switch folds to one case.
LightUniform scene_light(uint i) {
    switch (int(i)) {
        SCENE_LIGHT_CASE(0)
        SCENE_LIGHT_CASE(1)
        SCENE_LIGHT_CASE(2)
        SCENE_LIGHT_CASE(3)
        SCENE_LIGHT_CASE(4)
        SCENE_LIGHT_CASE(5)
        SCENE_LIGHT_CASE(6)
        default:
            return LightUniform(vec4(LIGHT7_P, 0.0), vec4(LIGHT7_R, 0.0), vec4(LIGHT7_E, 0.0));
    }
}

#endif
