// The ray tracer's scene as its kernels see it: the set 0 bindings (records from src/abi/records.rs,
// filled by src/raytrace/gpu/scene_set.rs), the push constants, and the specialization constants that
// make a kernel for one scene (src/raytrace/gpu/variant.rs), with the questions they answer.
#ifndef RAYTRACE_BINDINGS_GLSL
#define RAYTRACE_BINDINGS_GLSL

// [[unroll]] on the object and light loops (see OBJECT_KINDS_LO).
#extension GL_EXT_control_flow_attributes : require

#include "frame.glsl"

// The records (RtObject, RtMaterial, GpuNode, RtTriangle, AreaLightRecord, TracePush) and OBJ_*
// (RtObject.info.x: OBJ_SPHERE is the unit sphere in object space, which a non-uniform scale made
// an ellipsoid; OBJ_SPHERE_WORLD a sphere under a similarity transform, params = world centre and
// radius), FLAG_*, AREA_*, MAX_TEXTURES and BVH_STACK come from src/abi/ (records.rs,
// constants.rs) through the generated abi.glsl.
#include "abi.glsl"

layout(std430, set = 0, binding = 1) readonly buffer Objects { RtObject objects[]; };
layout(std430, set = 0, binding = 2) readonly buffer Materials { RtMaterial materials[]; };
layout(std430, set = 0, binding = 3) readonly buffer PolygonVertices { vec4 polygon_vertices[]; };
// The BVH nodes and the triangles, each in up to STORAGE_CHUNKS buffers (the first at 4 and 5,
// the others at 8 … and 8 + STORAGE_CHUNKS − 1 …: src/raytrace/gpu/scene_set.rs), so that none is
// larger than the device's maxStorageBufferRange; read through node_at and triangle_at
// (raytrace/records.glsl).
layout(std430, set = 0, binding = 4) readonly buffer Nodes { GpuNode nodes[]; };
layout(std430, set = 0, binding = 5) readonly buffer Triangles { RtTriangle triangles[]; };
#define MORE_NODES(k, b) layout(std430, set = 0, binding = b) readonly buffer Nodes##k { GpuNode nodes##k[]; };
#define MORE_TRIANGLES(k, b) \
    layout(std430, set = 0, binding = b) readonly buffer Triangles##k { RtTriangle triangles##k[]; };
MORE_NODES(1, 8) MORE_NODES(2, 9) MORE_NODES(3, 10) MORE_NODES(4, 11)
MORE_NODES(5, 12) MORE_NODES(6, 13) MORE_NODES(7, 14)
MORE_TRIANGLES(1, 15) MORE_TRIANGLES(2, 16) MORE_TRIANGLES(3, 17) MORE_TRIANGLES(4, 18)
MORE_TRIANGLES(5, 19) MORE_TRIANGLES(6, 20) MORE_TRIANGLES(7, 21)
layout(set = 0, binding = 6) uniform sampler2D textures[MAX_TEXTURES];
// The small records every ray reads, in a uniform buffer (src/raytrace/gpu/scene_set.rs): the first
// KNOWN_KINDS objects, which a kernel that knows their kinds copies from here (read_objects), every
// light's area-sampling record, and the first KNOWN_MATERIALS materials (material_record).
// WORKAROUND(lavapipe 22.3): llvmpipe loads a storage buffer lane by lane under the mask, a
// uniform buffer more cheaply (docs/bench.md#records-in-a-uniform-buffer).
layout(std140, set = 0, binding = 7) uniform SceneRecords {
    RtObject known_objects[KNOWN_KINDS];
    AreaLightRecord area_lights[MAX_LIGHTS];
    RtMaterial known_materials[KNOWN_MATERIALS];
};

// TOP_UNIFORM: the top-level BVH nodes TopNodes holds (src/raytrace/gpu/chunks.rs's top_uniform),
// or 0: the kernel reads them from the node buffers (top_node_at in raytrace/records.glsl).
layout(constant_id = 18) const uint TOP_UNIFORM = 0u;
layout(std140, set = 0, binding = 22) uniform TopNodes { GpuNode top_nodes[TOP_UNIFORM > 0u ? TOP_UNIFORM : 1u]; };

layout(push_constant) uniform TracePushBlock { TracePush pc; };

// The kernel's variant, chosen per scene and render by src/raytrace/gpu/variant.rs: "model no
// more than a scene needs". Code a scene does not use is not compiled, where a test of a uniform
// value would leave it in the kernel (and on lavapipe run both sides under a mask:
// docs/bench.md#masked-branches). The defaults are the generic kernel (everything, counts from
// the push constants), which rays.comp and the comparison runs use.
// KINDS: bit OBJ_* set for each object kind the scene holds.
layout(constant_id = 0) const uint KINDS = 0xffffffffu;
// FEATURES: VARIANT_* bits.
layout(constant_id = 1) const uint FEATURES = 0xffffffffu;
// LIGHTS: the number of lights (a constant trip count), or VARIANT_DYNAMIC for frame.light_count.
layout(constant_id = 2) const uint LIGHTS = VARIANT_DYNAMIC;
// AREA_LIGHTS: bit i set if light i may be an area light.
layout(constant_id = 3) const uint AREA_LIGHTS = 0xffffffffu;
// AA: the sampling strategy (AA_*), or VARIANT_DYNAMIC for pc.aa.
layout(constant_id = 4) const uint AA = VARIANT_DYNAMIC;
// OBJECTS: the number of objects, or VARIANT_DYNAMIC for pc.object_count.
layout(constant_id = 5) const uint OBJECTS = VARIANT_DYNAMIC;
// OBJECT_KINDS_LO / _HI: with a constant OBJECTS ≤ KNOWN_KINDS, object i's kind (OBJ_*) in bits
// 4i..4i+3 of objects 0–7 / 8–15. The object loops are unrolled, so each copy of object_hit tests
// one known kind, where a test of a run-time kind keeps every kind's test (on lavapipe, run under
// a mask).
layout(constant_id = 6) const uint OBJECT_KINDS_LO = 0u;
layout(constant_id = 7) const uint OBJECT_KINDS_HI = 0u;
// AREA_SHAPES: area light i's shape (AREA_RECTANGLE, _DISC, _SPHERE as 1–3) in bits 2i..2i+1 of
// lights 0–15, 0 to read it at run time: area_sample's other shapes (the sphere's cone: a square
// root, a basis and two sines) are then not compiled, where a run-time shape ran all three.
layout(constant_id = 8) const uint AREA_SHAPES = 0u;
// LIGHT_SAMPLES: the shadow samples per area light (pc.light_samples), or VARIANT_DYNAMIC: a
// constant 1 takes the per-light sample loop out.
layout(constant_id = 9) const uint LIGHT_SAMPLES = VARIANT_DYNAMIC;
// SPP: the samples per pixel (pc.spp), or VARIANT_DYNAMIC; CMJ_M / CMJ_M_LIGHT: cmj_columns of
// spp and of spp × light_samples. Known, CMJ's and the strata's divisions and remainders by them
// compile to multiplies and shifts (and to masks for powers of two), and a permutation of a
// power of two ends its loop in one round; at run time x86 has no vector integer division, so
// each is eight scalar ones.
layout(constant_id = 10) const uint SPP = VARIANT_DYNAMIC;
layout(constant_id = 11) const uint CMJ_M = VARIANT_DYNAMIC;
layout(constant_id = 12) const uint CMJ_M_LIGHT = VARIANT_DYNAMIC;
// MATERIALS: KNOWN_MATERIALS where the scene has at most that many materials, read from the
// uniform buffer (material_record); VARIANT_DYNAMIC: from the storage buffer.
layout(constant_id = 13) const uint MATERIALS = VARIANT_DYNAMIC;
// NODE_CHUNK / TRI_CHUNK: BVH nodes / triangles per buffer, NODE_CHUNKS / TRI_CHUNKS: how many
// buffers hold them (src/raytrace/gpu/chunks.rs). With one, node_at and triangle_at read the first
// buffer as an unsplit scene always did; past one, element i is at i % NODE_CHUNK of buffer
// i / NODE_CHUNK (a division by a constant: a multiply and a shift), one branch per buffer.
layout(constant_id = 14) const uint NODE_CHUNK = 0xffffffffu;
layout(constant_id = 15) const uint NODE_CHUNKS = 1u;
layout(constant_id = 16) const uint TRI_CHUNK = 0xffffffffu;
layout(constant_id = 17) const uint TRI_CHUNKS = 1u;
// TEXTURES: how many of the array's textures the scene's materials sample, rounded up to a power
// of two (scenes with about as many share a kernel); albedo compiles no case past it.
layout(constant_id = 19) const uint TEXTURES = MAX_TEXTURES;

bool has_kind(uint kind) {
    return (KINDS & (1u << kind)) != 0u;
}
bool has_feature(uint feature) {
    return (FEATURES & feature) != 0u;
}
uint object_count() {
    return OBJECTS == VARIANT_DYNAMIC ? pc.object_count : OBJECTS;
}
bool kinds_known() {
    return OBJECTS != VARIANT_DYNAMIC && OBJECTS <= KNOWN_KINDS;
}
uint light_samples() {
    return LIGHT_SAMPLES == VARIANT_DYNAMIC ? pc.light_samples : LIGHT_SAMPLES;
}
bool naive_sphere() {
    return has_feature(VARIANT_NAIVE_SPHERE) && (pc.flags & FLAG_NAIVE_SPHERE) != 0u;
}
bool naive_offset() {
    return has_feature(VARIANT_NAIVE_OFFSET) && (pc.flags & FLAG_NAIVE_OFFSET) != 0u;
}

#endif
