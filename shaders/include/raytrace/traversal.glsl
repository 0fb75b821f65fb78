// Tracing a ray through the scene: the closest hit over the objects (each mesh through its BVH)
// and the transmittance of a shadow ray.
#ifndef RAYTRACE_TRAVERSAL_GLSL
#define RAYTRACE_TRAVERSAL_GLSL

#include "raytrace/intersect.glsl"
#include "raytrace/records.glsl"

// Rays traced so far by this invocation (primary, shadow and secondary), for rays/second.
uint g_rays = 0u;

// The closest hit: t, object, and for meshes the triangle and its barycentrics.
struct Hit {
    float t;
    uint object;
    uint prim;
    vec2 bary;
};

// Ray/box slab test (entry distance, or NO_HIT), exit widened by 1 + 2γ₃ (Ize, "Robust BVH Ray
// Traversal", JCGT 2(2), 2013) so rounding never culls a box the ray touches.
float slab(GpuNode n, vec3 o, vec3 inv, float t_min, float t_max) {
    vec3 t0 = (n.min_corner - o) * inv;
    vec3 t1 = (n.max_corner - o) * inv;
    vec3 tn = min(t0, t1);
    vec3 tf = max(t0, t1);
    float near = max(t_min, max(max(tn.x, tn.y), tn.z));
    float far = min(t_max, min(min(tf.x, tf.y), tf.z) * (1.0 + 2.0 * 3.0 * UNIT_ROUNDOFF / (1.0 - 3.0 * UNIT_ROUNDOFF)));
    return near <= far ? near : NO_HIT;
}

// Loops whose first test always passes test at the bottom (do … while).
// WORKAROUND(lavapipe 22.3): llvmpipe makes a loop's exit test a mask, not a branch, so the pass
// in which every lane leaves runs the whole body under an empty mask: a test at the top costs one
// more pass than the loop makes (docs/bench.md#loops-tested-at-the-bottom). Here one more node,
// and one more triangle per leaf.

// Closest triangle of a mesh's BVH in (t_min, t_max); `any` stops at the first hit (shadows).
// The stack holds 32 entries: an SAH tree over n triangles with leaves of ≤ 8 is far shallower
// for any mesh a scene loads (src/raytrace/gpu/pack.rs checks the depth on upload).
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
        GpuNode n = node_at(node_base + stack[--sp]);
        if (slab(n, o, inv, t_min, t_max) == NO_HIT) {
            continue;
        }
        if (n.count > 0u) {
            uint i = 0u;
            do {
                uint ti = tri_base + n.left_or_first + i;
                RtTriangle tri = triangle_at(ti);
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
        float tl = slab(node_at(node_base + l), o, inv, t_min, t_max);
        float tr = slab(node_at(node_base + l + 1u), o, inv, t_min, t_max);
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

// The hit of world ray o + t·d at shutter time `time` with object i in (t_min, t_max), or NO_HIT.
// Object-space shapes get the ray transformed by the inverse model matrix with d left
// unnormalised, so t is the same parameter in both frames.
float object_hit(uint i, vec3 o, vec3 d, float t_min, float t_max, float time, bool any, inout uint prim, inout vec2 bary) {
    RtObject ob = tested_object(i);
    uint kind = object_kind(i, ob);
    // An object moved by v·t is the ray moved by −v·t.
    if (has_feature(VARIANT_MOTION)) {
        o -= ob.velocity.xyz * time;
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

#ifdef RAY_QUERY
#include "raytrace/ray_query.glsl"
#else
// The objects along o + t·d, t in (t_min, t_max), at shutter time `time`: each compiled-in object
// in turn, or those whose world boxes the ray enters, through the top-level BVH
// (src/raytrace/gpu/tlas.rs: nodes[0 ..], a leaf per object, threaded); meshes
// have their own BVH below either. `any`: the transmittance of a shadow ray, in `through` (each
// object in the way lets its material's transparency through, once per object, not per surface
// crossed; no refraction of shadow rays, the usual Whitted simplification), skipping object
// `skip` (only for the test reference, FLAG_SHADOW_SKIP_SELF); else the closest hit. One call of
// object_hit for both ways of finding the objects (tests/raytrace_kernel_size.rs).
Hit trace_objects(vec3 o, vec3 d, float t_min, float t_max, float time, bool any, uint skip, out float through) {
    Hit h = Hit(NO_HIT, 0xffffffffu, 0u, vec2(0.0));
    through = 1.0;
    vec3 inv = 1.0 / d;
    // The next top-level node (src/raytrace/gpu/tlas.rs's threaded order: no stack).
    uint next = !kinds_known() && object_count() > 0u ? 0u : TLAS_END;
    // Each object at most once; through the tree (2n − 1 nodes: a leaf is one object) one node a
    // pass, into an entered node's children, else past its subtree, testing the object of an
    // entered leaf. A pass per node measured faster than a loop down to each leaf under the
    // objects' loop (docs/bench.md#ray-tracing-at-scale-issue-22).
    [[unroll]] for (uint k = 0u; k < (kinds_known() ? object_count() : 2u * object_count()); ++k) {
        uint i = k;
        if (!kinds_known()) {
            if (next == TLAS_END) {
                break;
            }
            GpuNode n = top_node_at(next);
            bool enter = slab(n, o, inv, t_min, t_max) != NO_HIT;
            bool leaf = (n.count & TLAS_LEAF) != 0u;
            next = enter && !leaf ? next + 1u : n.count & ~TLAS_LEAF;
            if (!(enter && leaf)) {
                continue;
            }
            i = n.left_or_first;
        }
        if (any && has_feature(VARIANT_SKIP_SELF) && i == skip) {
            continue;
        }
        uint prim = 0u;
        vec2 bary = vec2(0.0);
        float t = object_hit(i, o, d, t_min, t_max, time, any, prim, bary);
        if (t == NO_HIT) {
            continue;
        }
        if (!any) {
            t_max = t;
            h = Hit(t, i, prim, bary);
            continue;
        }
        if (!has_feature(VARIANT_TRANSPARENT)) {
            through = 0.0;
            break;
        }
        through *= material_record(tested_object(i).info.y).rti.y;
        if (through == 0.0) {
            break;
        }
    }
    return h;
}
#endif

// The closest hit over all objects at shutter time `time`.
Hit closest_hit(vec3 o, vec3 d, float t_min, float t_max, float time) {
    g_rays += 1u;
    float unused;
    return trace_objects(o, d, t_min, t_max, time, false, 0u, unused);
}

// The fraction of light that reaches along o + t·d, t in (0, t_max) (trace_objects).
float transmittance(vec3 o, vec3 d, float t_max, float time, uint skip) {
    g_rays += 1u;
    float through;
    trace_objects(o, d, 0.0, t_max, time, true, skip, through);
    return through;
}

#endif
