// Reading the scene's records: each object's and material's record from the uniform buffer where
// the kernel knows it holds them (else from the storage buffers), and the copies of the objects'
// records read once at the top of main.
#ifndef RAYTRACE_RECORDS_GLSL
#define RAYTRACE_RECORDS_GLSL

#include "raytrace/bindings.glsl"

// Object i's record: from the uniform buffer where kinds_known() (i < KNOWN_KINDS), else from
// the storage buffer.
RtObject object_record(uint i) {
    // Not a ?: between the two blocks' records: their types differ in layout decorations, and
    // glslang's select of them fails spirv-val.
    if (kinds_known()) {
        return known_objects[i];
    }
    return objects[i];
}
// The records of a kernel that knows its objects (kinds_known()), copied by read_objects at the
// top of main, before any branch. WORKAROUND(lavapipe 22.3): every ray's object tests are inside
// loops and branches, where llvmpipe gathers each uniform word lane by lane
// (docs/bench.md#uniform-reads). Indexed only at constants (the unrolled object loops) or through
// hit_object's selects, so the array stays in registers: indexed per lane, it would go to
// scratch memory.
RtObject g_objects[KNOWN_KINDS];

void read_objects() {
    if (kinds_known()) {
        [[unroll]] for (uint i = 0u; i < OBJECTS; ++i) {
            g_objects[i] = known_objects[i];
        }
    }
}

// Object i's record at a constant i (each object's test).
RtObject tested_object(uint i) {
    if (kinds_known()) {
        return g_objects[i];
    }
    return object_record(i);
}

// The most objects whose record at a per-lane index (the surface at each lane's hit) is chosen by
// selects over the copies, one per object and field, rather than gathered from the uniform
// buffer. WORKAROUND(lavapipe 22.3): the selects cost one per object and field, and beat the
// gather only up to about 8 objects (docs/bench.md#object-selects).
#define SELECT_OBJECTS 8u

// Object i's record at a per-lane i.
RtObject hit_object(uint i) {
    if (kinds_known() && OBJECTS <= SELECT_OBJECTS) {
        RtObject ob = g_objects[0];
        [[unroll]] for (uint k = 1u; k < OBJECTS; ++k) {
            if (i == k) {
                ob = g_objects[k];
            }
        }
        return ob;
    }
    return object_record(i);
}

// Material i's record, from the uniform buffer where the kernel knows there are few enough.
RtMaterial material_record(uint i) {
    if (MATERIALS != VARIANT_DYNAMIC) {
        return known_materials[i];
    }
    return materials[i];
}
// Object i's kind: a constant where kinds_known() and i is (an unrolled loop's index).
uint object_kind(uint i, RtObject ob) {
    if (!kinds_known()) {
        return ob.info.x;
    }
    uint table = i < 8u ? OBJECT_KINDS_LO : OBJECT_KINDS_HI;
    return (table >> (4u * (i % 8u))) & 15u;
}

// BVH node i and triangle i of the scene's split arrays (NODE_CHUNK in raytrace/bindings.glsl):
// element i of `array` is at i % per of buffer i / per, one branch per buffer past the first.
#define CHUNK_READ(array, k, chunks) \
    if (chunks > uint(k) && c == uint(k)) { \
        return array##k[j]; \
    }
#define CHUNKED_AT(T, name, array, chunks, per) \
    T name(uint i) { \
        if (chunks == 1u) { \
            return array[i]; \
        } \
        uint c = i / per; \
        uint j = i - c * per; \
        CHUNK_READ(array, 1, chunks) CHUNK_READ(array, 2, chunks) CHUNK_READ(array, 3, chunks) \
        CHUNK_READ(array, 4, chunks) CHUNK_READ(array, 5, chunks) CHUNK_READ(array, 6, chunks) \
        CHUNK_READ(array, 7, chunks) \
        return array[j]; \
    }
CHUNKED_AT(GpuNode, node_at, nodes, NODE_CHUNKS, NODE_CHUNK)
CHUNKED_AT(RtTriangle, triangle_at, triangles, TRI_CHUNKS, TRI_CHUNK)

// Top-level node i (src/raytrace/gpu/tlas.rs), from TopNodes where it holds them.
// WORKAROUND(lavapipe 25.0): a uniform buffer's words at a per-lane index are gathered, a storage
// buffer's loaded lane by lane (docs/bench.md#ray-tracing-at-scale-issue-22).
GpuNode top_node_at(uint i) {
    if (TOP_UNIFORM > 0u) {
        return top_nodes[i];
    }
    return node_at(i);
}

vec3 obj_point(RtObject ob, vec3 p) {
    return (ob.world_to_object * vec4(p, 1.0)).xyz;
}
vec3 obj_vector(RtObject ob, vec3 v) {
    return mat3(ob.world_to_object) * v;
}

#endif
