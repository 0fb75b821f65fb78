// The ray tracer's scene in storage buffers (set 0), whose records are src/abi/records.rs, and the
// queries on it: closest hit, shadow transmittance, and the surface at a hit.
#ifndef RT_SCENE_GLSL
#define RT_SCENE_GLSL

// [[unroll]] on the object loops (see OBJECT_KINDS_LO).
#extension GL_EXT_control_flow_attributes : require

#include "frame.glsl"
#include "intersect.glsl"

// The records (RtObject, RtMaterial, GpuNode, RtTriangle, AreaLightRecord, TracePush) and OBJ_*
// (RtObject.info.x: OBJ_SPHERE is the unit sphere in object space, which a non-uniform scale made
// an ellipsoid; OBJ_SPHERE_WORLD a sphere under a similarity transform, params = world centre and
// radius), FLAG_*, AREA_*, MAX_TEXTURES and BVH_STACK come from src/abi/ (records.rs,
// constants.rs) through the generated abi.glsl.
#include "abi.glsl"

layout(std430, set = 0, binding = 1) readonly buffer Objects { RtObject objects[]; };
layout(std430, set = 0, binding = 2) readonly buffer Materials { RtMaterial materials[]; };
layout(std430, set = 0, binding = 3) readonly buffer PolygonVertices { vec4 polygon_vertices[]; };
layout(std430, set = 0, binding = 4) readonly buffer Nodes { GpuNode nodes[]; };
layout(std430, set = 0, binding = 5) readonly buffer Triangles { RtTriangle triangles[]; };
layout(set = 0, binding = 6) uniform sampler2D textures[MAX_TEXTURES];
// The small records every ray reads, in a uniform buffer (src/raytrace/gpu/scene.rs): the first
// KNOWN_KINDS objects, which a kernel that knows their kinds copies from here (read_objects), every
// light's area-sampling record, and the first KNOWN_MATERIALS materials (material_record). On
// lavapipe a storage-buffer load is made lane by lane under the mask; a uniform buffer's is
// cheaper, at a constant index (each object's test) and even more at a per-lane one (the surface
// at each lane's hit): 4-7% and 17-18% of a sample on the twins (docs/bench.md).
layout(std140, set = 0, binding = 7) uniform SceneRecords {
    RtObject known_objects[KNOWN_KINDS];
    AreaLightRecord area_lights[MAX_LIGHTS];
    RtMaterial known_materials[KNOWN_MATERIALS];
};

layout(push_constant) uniform TracePushBlock { TracePush pc; };

// The kernel's variant, chosen per scene and render by src/raytrace/gpu/variant.rs: "model no
// more than a scene needs". On lavapipe a branch on a uniform value runs both sides under a mask,
// so code a scene does not use costs time unless it is not compiled at all; with these constants
// it is not. The defaults are the generic kernel (everything, counts from the push constants),
// which rays.comp and the comparison runs use.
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
// one known kind: on lavapipe an `if` on a run-time kind runs every kind's test under a mask.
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
// The records of a kernel that knows its objects (kinds_known()), copied by read_objects at the top
// of main, before any branch: lavapipe loads a uniform word with one scalar load only where it
// knows lane 0 is live, and gathers it lane by lane, with a bounds test, inside any loop or
// branch, which every ray's object tests are (the note on read_uniforms in trace.comp). Only
// the fields the kernel uses stay alive. Indexed only at constants (the unrolled object loops)
// or through hit_object's selects, so the array stays in registers: a private array indexed
// per lane would go to scratch memory, which made an earlier copy slower (docs/bench.md).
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
// buffer. Measured, 4 spp, against the gather: 6 objects 11% faster, 8 5%, 16 16% slower.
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
uint light_samples() {
    return LIGHT_SAMPLES == VARIANT_DYNAMIC ? pc.light_samples : LIGHT_SAMPLES;
}
// Area light i's shape (AREA_*): a constant where AREA_SHAPES knows it and i is (an unrolled
// light loop's index).
float area_shape(uint i, AreaLightRecord a) {
    uint code = i < 16u ? (AREA_SHAPES >> (2u * i)) & 3u : 0u;
    return code == 0u ? a.kind_radius.x : float(code);
}
bool naive_sphere() {
    return has_feature(VARIANT_NAIVE_SPHERE) && (pc.flags & FLAG_NAIVE_SPHERE) != 0u;
}
bool naive_offset() {
    return has_feature(VARIANT_NAIVE_OFFSET) && (pc.flags & FLAG_NAIVE_OFFSET) != 0u;
}

// The shutter time of the camera ray being traced, shared by its whole ray tree: every object
// is at its position at this time (Cook, Porter & Carpenter 1984, motion blur).
float g_time = 0.0;

// Rays traced so far by this invocation (primary, shadow and secondary), for rays/second.
uint g_rays = 0u;

// The closest hit: t, object, and for meshes the triangle and its barycentrics.
struct Hit {
    float t;
    uint object;
    uint prim;
    vec2 bary;
};

vec3 obj_point(RtObject ob, vec3 p) {
    return (ob.world_to_object * vec4(p, 1.0)).xyz;
}
vec3 obj_vector(RtObject ob, vec3 v) {
    return mat3(ob.world_to_object) * v;
}

// Ray/box slab test (entry distance, or NO_HIT), exit widened by 1 + 2γ₃ (Ize, "Robust BVH Ray
// Traversal", JCGT 2(2), 2013) so rounding never culls a box the ray touches.
float slab(GpuNode n, vec3 o, vec3 inv, float t_min, float t_max) {
    vec3 t0 = (n.min_corner - o) * inv;
    vec3 t1 = (n.max_corner - o) * inv;
    vec3 tn = min(t0, t1);
    vec3 tf = max(t0, t1);
    float near = max(t_min, max(max(tn.x, tn.y), tn.z));
    float far = min(t_max, min(min(tf.x, tf.y), tf.z) * (1.0 + 2.0 * 3.0 * 5.9604645e-8 / (1.0 - 3.0 * 5.9604645e-8)));
    return near <= far ? near : NO_HIT;
}


// Loops whose first test always passes test at the bottom (do … while). lavapipe runs a loop's
// exit test as a mask, not a branch: the pass in which every lane leaves runs the whole body
// under an empty mask before the loop ends, so a test at the top costs one more pass than the
// loop makes (the sample loop of trace.comp: one more sample per dispatch, measured; here one
// more node and one more triangle per leaf).

// Closest triangle of a mesh's BVH in (t_min, t_max); `any` stops at the first hit (shadows).
// The stack holds 32 entries: an SAH tree over n triangles with leaves of ≤ 8 is far shallower
// for any mesh a scene loads (gpu.rs checks the depth on upload).
float mesh_hit(RtObject ob, vec3 o, vec3 d, float t_min, float t_max, bool any, inout uint prim, inout vec2 bary) {
    uint node_base = ob.info.z;
    uint tri_base = ob.info.w;
    vec3 inv = 1.0 / d;
    uint stack[BVH_STACK];
    int sp = 0;
    stack[sp++] = 0u;
    float best = NO_HIT;
    // Both loops test at the bottom (the note above): the stack starts with the root, and a
    // leaf has at least one triangle.
    do {
        GpuNode n = nodes[node_base + stack[--sp]];
        if (slab(n, o, inv, t_min, t_max) == NO_HIT) {
            continue;
        }
        if (n.count > 0u) {
            uint i = 0u;
            do {
                uint ti = tri_base + n.left_or_first + i;
                RtTriangle tri = triangles[ti];
                vec3 h = triangle_hit(o, d, tri.p[0].xyz, tri.p[1].xyz, tri.p[2].xyz, t_min, t_max);
                if (h.x != NO_HIT) {
                    t_max = h.x;
                    best = h.x;
                    prim = ti;
                    bary = h.yz;
                    if (any) {
                        return best;
                    }
                }
                ++i;
            } while (i < n.count);
            continue;
        }
        uint l = n.left_or_first;
        float tl = slab(nodes[node_base + l], o, inv, t_min, t_max);
        float tr = slab(nodes[node_base + l + 1u], o, inv, t_min, t_max);
        // Push the farther child first so the nearer one is visited first.
        bool left_first = (tl == NO_HIT ? 1e30 : tl) <= (tr == NO_HIT ? 1e30 : tr);
        if (sp + 2 <= BVH_STACK) {
            stack[sp++] = left_first ? l + 1u : l;
            stack[sp++] = left_first ? l : l + 1u;
        }
    } while (sp > 0);
    return best;
}

// Even-odd (crossing number) test of an object-space point of the polygon's plane (polygon.rs).
bool polygon_contains(RtObject ob, vec3 p) {
    int drop = max_axis(abs(ob.params.xyz));
    vec2 q = drop_axis(p, drop);
    uint first = ob.info.z;
    uint count = ob.info.w;
    bool inside = false;
    // A polygon has at least three vertices: the test at the bottom (the note above mesh_hit).
    uint i = 0u;
    do {
        vec2 a = drop_axis(polygon_vertices[first + i].xyz, drop);
        vec2 b = drop_axis(polygon_vertices[first + (i + 1u) % count].xyz, drop);
        if ((a.y > q.y) != (b.y > q.y)) {
            float x = a.x + (q.y - a.y) * (b.x - a.x) / (b.y - a.y);
            if (x > q.x) {
                inside = !inside;
            }
        }
        ++i;
    } while (i < count);
    return inside;
}

// The hit of world ray o + t·d with object i in (t_min, t_max), or NO_HIT. Object-space shapes
// get the ray transformed by the inverse model matrix with d left unnormalised, so t is the same
// parameter in both frames.
float object_hit(uint i, vec3 o, vec3 d, float t_min, float t_max, bool any, inout uint prim, inout vec2 bary) {
    RtObject ob = tested_object(i);
    uint kind = object_kind(i, ob);
    // An object moved by v·t is the ray moved by −v·t.
    if (has_feature(VARIANT_MOTION)) {
        o -= ob.velocity.xyz * g_time;
    }
    // Each kind is tested only in a variant that has it (has_kind folds to a constant).
    if (has_kind(OBJ_SPHERE_WORLD) && kind == OBJ_SPHERE_WORLD) {
        return naive_sphere()
            ? sphere_naive(o, d, ob.params.xyz, ob.params.w, t_min, t_max)
            : sphere_stable(o, d, ob.params.xyz, ob.params.w, t_min, t_max);
    }
    vec3 oo = obj_point(ob, o);
    vec3 od = obj_vector(ob, d);
    if (has_kind(OBJ_SPHERE) && kind == OBJ_SPHERE) {
        return naive_sphere()
            ? sphere_naive(oo, od, vec3(0.0), 1.0, t_min, t_max)
            : sphere_stable(oo, od, vec3(0.0), 1.0, t_min, t_max);
    }
    if (has_kind(OBJ_PLANE) && kind == OBJ_PLANE) {
        return square_hit(oo, od, t_min, t_max);
    }
    if (has_kind(OBJ_DISC) && kind == OBJ_DISC) {
        return disc_hit(oo, od, t_min, t_max);
    }
    if (has_kind(OBJ_CUBE) && kind == OBJ_CUBE) {
        return cube_hit(oo, od, t_min, t_max);
    }
    if (has_kind(OBJ_TORUS) && kind == OBJ_TORUS) {
        return torus_hit(oo, od, ob.params.x, ob.params.y, t_min, t_max);
    }
    if ((has_kind(OBJ_CYLINDER) && kind == OBJ_CYLINDER) || (has_kind(OBJ_CONE) && kind == OBJ_CONE)) {
        bool cone = kind == OBJ_CONE;
        // prim says which part was hit: 0 the side, 1 the bottom cap, 2 the top cap.
        float t = cone ? cone_side(oo, od, t_min, t_max) : cylinder_side(oo, od, t_min, t_max);
        prim = 0u;
        if (ob.params.x > 0.5) {
            float tb = cap_hit(oo, od, -1.0, 1.0, t_min, t == NO_HIT ? t_max : t);
            if (tb != NO_HIT) {
                t = tb;
                prim = 1u;
            }
            if (!cone) {
                float tt = cap_hit(oo, od, 1.0, 1.0, t_min, t == NO_HIT ? t_max : t);
                if (tt != NO_HIT) {
                    t = tt;
                    prim = 2u;
                }
            }
        }
        return t;
    }
    if (has_kind(OBJ_POLYGON) && kind == OBJ_POLYGON) {
        // The notes: the plane N·P + d = 0 of the polygon, then the inside test.
        vec3 n = ob.params.xyz;
        float denom = dot(n, od);
        if (denom == 0.0) {
            return NO_HIT;
        }
        float t = -(ob.params.w + dot(n, oo)) / denom;
        if (!(t > t_min && t < t_max)) {
            return NO_HIT;
        }
        return polygon_contains(ob, oo + t * od) ? t : NO_HIT;
    }
    if (has_kind(OBJ_MESH) && kind == OBJ_MESH) {
        return mesh_hit(ob, oo, od, t_min, t_max, any, prim, bary);
    }
    return NO_HIT;
}

// The closest hit over all objects (brute force over objects; meshes have their own BVH).
Hit closest_hit(vec3 o, vec3 d, float t_min, float t_max) {
    g_rays += 1u;
    Hit h = Hit(NO_HIT, 0xffffffffu, 0u, vec2(0.0));
    [[unroll]] for (uint i = 0u; i < object_count(); ++i) {
        uint prim = 0u;
        vec2 bary = vec2(0.0);
        float t = object_hit(i, o, d, t_min, t_max, false, prim, bary);
        if (t != NO_HIT) {
            t_max = t;
            h = Hit(t, i, prim, bary);
        }
    }
    return h;
}

// The fraction of light that reaches along o + t·d, t in (0, t_max): each object in the way
// lets its material's transparency through (once per object, not per surface crossed; no
// refraction of shadow rays, the usual Whitted simplification). `skip` is an object to ignore
// (only for the test reference, FLAG_SHADOW_SKIP_SELF).
float transmittance(vec3 o, vec3 d, float t_max, uint skip) {
    g_rays += 1u;
    float through = 1.0;
    [[unroll]] for (uint i = 0u; i < object_count(); ++i) {
        if (has_feature(VARIANT_SKIP_SELF) && i == skip) {
            continue;
        }
        uint prim = 0u;
        vec2 bary = vec2(0.0);
        if (object_hit(i, o, d, 0.0, t_max, true, prim, bary) != NO_HIT) {
            if (!has_feature(VARIANT_TRANSPARENT)) {
                return 0.0;
            }
            through *= material_record(tested_object(i).info.y).rti.y;
            if (through == 0.0) {
                return 0.0;
            }
        }
    }
    return through;
}

// What shading needs at a hit.
struct Surface {
    vec3 p;       // world position, as accurate as the shape allows (re-projected where it can be)
    vec3 n;       // unit world shading normal, outward
    vec3 ng;      // unit world geometric normal, outward
    vec2 uv;
    uint material;
    float err;    // a bound on p's distance from the surface along ng, as object_hit sees it
};

#define TAU 6.28318530718
#define PI 3.14159265359

// Roundings of the shape's own arithmetic on a ray leaving its surface, in magnitudes up to the
// object's size: the re-projection onto the surface, then object_hit's quadratic, slab test,
// quartic (solved to 4 ulps, torus_hit) or watertight triangle test. The stability study
// (src/raytrace/stability.rs) measured the margin of the whole bound: half of it still left no
// acne anywhere; a quarter, acne on the torus ground (the tightest shape); a sixteenth, also on
// the torus and the ellipsoid.
#define SHAPE_ROUNDINGS 16.0

// |m|·v, the matrix's entries by absolute value.
vec3 abs_times(mat3 m, vec3 v) {
    return mat3(abs(m[0]), abs(m[1]), abs(m[2])) * v;
}

// A bound on the distance, along the world normal, between p_w = M·p + t (unshifted), computed
// from the object-space surface point p with unit outward normal n, and the surface as
// object_hit sees it from a ray that leaves p_w: the model transform's rounding,
// γ₃(|M||p| + |t|) (PBRT 3rd ed. §3.9.4), the inverse transform's rounding of the new origin,
// γ₃(|M⁻¹||p_w| + |M⁻¹t|), and the shape's own arithmetic, γ(|p| + its size); each widened by
// one rounding for the stored matrices, and the motion shift's sum. An object-space distance
// along n is the world distance times |M⁻ᵀn| (nm: the normal matrix).
float object_point_error(RtObject ob, mat3 nm, vec3 p, vec3 n, vec3 p_w, vec3 shift) {
    vec3 fwd = gamma_n(4.0) * (abs_times(mat3(ob.object_to_world), abs(p)) + abs(ob.object_to_world[3].xyz) + abs(p_w) + abs(shift));
    vec3 back = gamma_n(4.0) * (abs_times(mat3(ob.world_to_object), abs(p_w)) + abs(ob.world_to_object[3].xyz))
        + gamma_n(SHAPE_ROUNDINGS) * (abs(p) + ob.velocity.w);
    vec3 nw = nm * n;
    return (dot(abs(nw), fwd) + dot(abs(n), back)) / length(nw);
}

// The surface at hit h of ray o + t·d: object-space normal and texture coordinates per shape
// (the coordinates match the rasterizer's tessellations in src/geometry/mesh.rs), then to world space with
// the normal matrix. Every shape's point is re-projected onto its surface (or, for meshes, taken
// from the barycentrics), so that its error follows from the object's centre, size and transform
// (s.err, for spawn_origin), not from the distance the ray travelled.
Surface surface_at(Hit h, vec3 o, vec3 d) {
    RtObject ob = hit_object(h.object);
    vec3 shift = has_feature(VARIANT_MOTION) ? ob.velocity.xyz * g_time : vec3(0.0);
    o -= shift;
    Surface s;
    s.err = 0.0;
    s.material = ob.info.y;
    uint kind = ob.info.x;
    mat3 nm = mat3(ob.normal_cols[0].xyz, ob.normal_cols[1].xyz, ob.normal_cols[2].xyz);
    if (has_kind(OBJ_SPHERE_WORLD) && kind == OBJ_SPHERE_WORLD) {
        vec3 c = ob.params.xyz;
        vec3 dir = normalize(o + h.t * d - c);
        // Re-projected onto the sphere: p from the surface, not o + t·d (Wächter & Binder §6.2.2).
        s.p = naive_offset() ? o + h.t * d : c + ob.params.w * dir;
        // c + R·d̂: the sum's rounding, γ(|c| + |p|), and radially a few roundings of R: d̂'s length,
        // R·d̂, and object_hit's f = o − c and its compensated f·f − R².
        s.err = dot(abs(dir), gamma_n(4.0) * (abs(c) + abs(s.p) + abs(shift))) + gamma_n(SHAPE_ROUNDINGS) * ob.params.w;
        s.n = dir;
        s.ng = dir;
        // Object-space direction: the model's 3×3 is s·R, so its transpose maps back up to s.
        vec3 local = normalize(transpose(mat3(ob.object_to_world)) * dir);
        s.uv = vec2(fract(atan(-local.z, local.x) / TAU), acos(clamp(local.y, -1.0, 1.0)) / PI);
        s.p += shift;
        return s;
    }
    vec3 oo = obj_point(ob, o);
    vec3 od = obj_vector(ob, d);
    vec3 p = oo + h.t * od;
    vec3 n = vec3(0.0, 1.0, 0.0);
    vec3 shading = n;
    vec2 uv = vec2(0.0);
    // Only the kinds of the variant (has_kind): a switch on the object's kind would run every case.
    if (has_kind(OBJ_SPHERE) && kind == OBJ_SPHERE) {
        p = normalize(p);
        n = p;
        uv = vec2(fract(atan(-p.z, p.x) / TAU), acos(clamp(p.y, -1.0, 1.0)) / PI);
    } else if ((has_kind(OBJ_PLANE) && kind == OBJ_PLANE) || (has_kind(OBJ_DISC) && kind == OBJ_DISC)) {
        p.y = 0.0;
        uv = vec2(0.5 * (p.x + 1.0), 0.5 * (p.z + 1.0));
    } else if (has_kind(OBJ_CUBE) && kind == OBJ_CUBE) {
        vec3 a = abs(p);
        int k = max_axis(a);
        n = vec3(0.0);
        n[k] = sign(p[k]);
        p[k] = n[k]; // re-projected onto the face
        uv = 0.5 * (drop_axis(p, k) + 1.0);
    } else if ((has_kind(OBJ_CYLINDER) && kind == OBJ_CYLINDER) || (has_kind(OBJ_CONE) && kind == OBJ_CONE)) {
        if (h.prim != 0u) {
            p.y = h.prim == 1u ? -1.0 : 1.0;
            n = vec3(0.0, p.y, 0.0);
            uv = 0.5 * (p.xz + 1.0);
        } else {
            // Re-projected radially onto the side: x² + z² = 1 (cylinder) or ((1 − y)/2)² (cone).
            // o + t·d carries the error of the ray's far origin (ulps of |o|, not of |p|), which
            // the offset of spawn_origin does not cover: shadow rays then started inside and hit
            // the side again at t ≈ 0 (speckles on the lit side).
            float r = length(p.xz);
            float want = kind == OBJ_CYLINDER ? 1.0 : 0.5 * (1.0 - p.y);
            if (r > 0.0) {
                p.xz *= want / r;
            }
            n = kind == OBJ_CYLINDER ? vec3(p.x, 0.0, p.z) : vec3(2.0 * p.x, 0.5 * (1.0 - p.y), 2.0 * p.z);
            n = normalize(n);
            uv = vec2(fract(atan(-p.z, p.x) / TAU), 0.5 * (1.0 - p.y));
        }
    } else if (has_kind(OBJ_TORUS) && kind == OBJ_TORUS) {
        n = torus_normal(p, ob.params.x);
        // Re-projected onto the tube: the nearest point of its centre circle plus r·n.
        float l = length(p.xz);
        vec3 ring = l > 0.0 ? vec3(p.x / l, 0.0, p.z / l) * ob.params.x : vec3(0.0);
        p = ring + ob.params.y * n;
        uv = vec2(fract(atan(-p.z, p.x) / TAU), fract(atan(p.y, length(p.xz) - ob.params.x) / TAU));
    } else if (has_kind(OBJ_POLYGON) && kind == OBJ_POLYGON) {
        n = normalize(ob.params.xyz);
        p -= (dot(ob.params.xyz, p) + ob.params.w) * ob.params.xyz; // onto the plane (unit normal)
        uv = drop_axis(p, max_axis(abs(n)));
    } else if (has_kind(OBJ_MESH) && kind == OBJ_MESH) {
        RtTriangle tri = triangles[h.prim];
        float b0 = 1.0 - h.bary.x - h.bary.y;
        // p from the barycentrics, not o + t·d (Wächter & Binder §6.2.2).
        p = b0 * tri.p[0].xyz + h.bary.x * tri.p[1].xyz + h.bary.y * tri.p[2].xyz;
        n = normalize(cross(tri.p[1].xyz - tri.p[0].xyz, tri.p[2].xyz - tri.p[0].xyz));
        vec3 sn = b0 * tri.n[0].xyz + h.bary.x * tri.n[1].xyz + h.bary.y * tri.n[2].xyz;
        shading = dot(sn, sn) > 0.0 ? normalize(sn) : n;
        uv = b0 * vec2(tri.p[0].w, tri.n[0].w) + h.bary.x * vec2(tri.p[1].w, tri.n[1].w) + h.bary.y * vec2(tri.p[2].w, tri.n[2].w);
    }
    if (kind != OBJ_MESH) {
        shading = n;
    }
    s.p = (ob.object_to_world * vec4(p, 1.0)).xyz;
    s.err = object_point_error(ob, nm, p, n, s.p, shift);
    if (naive_offset()) {
        // The textbook pairing the ε-offset comparison stands for: p = o + t·d, not re-projected.
        s.p = o + h.t * d;
    }
    s.p += shift;
    s.ng = normalize(nm * n);
    s.n = normalize(nm * shading);
    s.uv = uv;
    return s;
}

// The material's albedo texture at uv (linear; the sRGB texture decodes on sampling). Compute
// shaders have no derivatives, so level 0 is sampled; supersampling is the filter. Each case has
// a constant index: descriptorIndexing is off on lavapipe, so no non-uniform indexing.
vec3 albedo(RtMaterial m, vec2 uv) {
    int i = int(m.rti.w);
    vec2 st = m.uv_rect.xy + uv * m.uv_scale_flags.xy * (m.uv_rect.zw - m.uv_rect.xy);
    switch (i) {
    case 0: return textureLod(textures[0], st, 0.0).rgb;
    case 1: return textureLod(textures[1], st, 0.0).rgb;
    case 2: return textureLod(textures[2], st, 0.0).rgb;
    case 3: return textureLod(textures[3], st, 0.0).rgb;
    }
    return vec3(1.0);
}

// The secondary-ray origin off surface s on the side of `n_side` (±s.ng): moved past the bound on
// its point's error, or (FLAG_NAIVE_OFFSET, the comparison) p + ε·n with one world-space ε.
vec3 spawn_origin(Surface s, vec3 n_side) {
    return naive_offset() ? s.p + pc.naive_epsilon * n_side : offset_by_error(s.p, n_side, s.err);
}

#endif
