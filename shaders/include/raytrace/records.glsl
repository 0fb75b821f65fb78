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

// BVH node i and triangle i of the scene's split arrays (NODE_CHUNK in raytrace/bindings.glsl).
#define CHUNK_READ(array, k, chunks) \
    if (chunks > uint(k) && c == uint(k)) { \
        return array##k[j]; \
    }
GpuNode node_at(uint i) {
    if (NODE_CHUNKS == 1u) {
        return nodes[i];
    }
    uint c = i / NODE_CHUNK;
    uint j = i - c * NODE_CHUNK;
    CHUNK_READ(nodes, 1, NODE_CHUNKS) CHUNK_READ(nodes, 2, NODE_CHUNKS) CHUNK_READ(nodes, 3, NODE_CHUNKS)
    CHUNK_READ(nodes, 4, NODE_CHUNKS) CHUNK_READ(nodes, 5, NODE_CHUNKS) CHUNK_READ(nodes, 6, NODE_CHUNKS)
    CHUNK_READ(nodes, 7, NODE_CHUNKS)
    return nodes[j];
}
// Top-level node i (src/raytrace/gpu/tlas.rs), from TopNodes where it holds them.
// WORKAROUND(lavapipe 25.0): a uniform buffer's words at a per-lane index are gathered, a storage
// buffer's loaded lane by lane (docs/bench.md#ray-tracing-at-scale-issue-22).
GpuNode top_node_at(uint i) {
    if (TOP_UNIFORM > 0u) {
        return top_nodes[i];
    }
    return node_at(i);
}
RtTriangle triangle_at(uint i) {
    if (TRI_CHUNKS == 1u) {
        return triangles[i];
    }
    uint c = i / TRI_CHUNK;
    uint j = i - c * TRI_CHUNK;
    CHUNK_READ(triangles, 1, TRI_CHUNKS) CHUNK_READ(triangles, 2, TRI_CHUNKS) CHUNK_READ(triangles, 3, TRI_CHUNKS)
    CHUNK_READ(triangles, 4, TRI_CHUNKS) CHUNK_READ(triangles, 5, TRI_CHUNKS) CHUNK_READ(triangles, 6, TRI_CHUNKS)
    CHUNK_READ(triangles, 7, TRI_CHUNKS)
    return triangles[j];
}

vec3 obj_point(RtObject ob, vec3 p) {
    return (ob.world_to_object * vec4(p, 1.0)).xyz;
}
vec3 obj_vector(RtObject ob, vec3 v) {
    return mat3(ob.world_to_object) * v;
}

#endif
