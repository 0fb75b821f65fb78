// trace_objects through Vulkan's acceleration structures (VK_KHR_ray_query), the kernel built
// with RAY_QUERY (build.rs; src/raytrace/gpu/accel.rs builds the structures). The top level has
// an instance per triangle mesh (its custom index the object's) and one of a bottom level of
// boxes, box i object i's world box (a point for a mesh traced as triangles), whose candidates
// are tested by object_hit, the compute path's own exact tests, so that the analytic shapes'
// hits are the same. Included by traversal.glsl after object_hit.
#ifndef RAYTRACE_RAY_QUERY_GLSL
#define RAYTRACE_RAY_QUERY_GLSL

layout(set = 0, binding = 23) uniform accelerationStructureEXT scene_structure;

// As the compute path's trace_objects (traversal.glsl), with the objects the ray's query finds.
// Triangles are opaque, committed by the query itself: a mesh goes in as triangles only where it
// is opaque and still (accel.rs), so a shadow ray that meets one is blocked, as the compute
// path's would be. A box's test runs once per ray (NO_DUPLICATE_ANY_HIT), so a shadow ray takes
// each object's transparency once.
Hit trace_objects(vec3 o, vec3 d, float t_min, float t_max, float time, bool any, uint skip, out float through) {
    Hit h = Hit(NO_HIT, 0xffffffffu, 0u, vec2(0.0));
    through = 1.0;
    bool skip_self = any && has_feature(VARIANT_SKIP_SELF);
    uint flags = any && !has_feature(VARIANT_TRANSPARENT) ? gl_RayFlagsTerminateOnFirstHitEXT : gl_RayFlagsNoneEXT;
    // Skipping the object a shadow ray leaves: its triangles come as candidates too.
    if (skip_self) {
        flags |= gl_RayFlagsNoOpaqueEXT;
    }
    rayQueryEXT q;
    rayQueryInitializeEXT(q, scene_structure, flags, 0xffu, o, t_min, d, t_max);
    while (rayQueryProceedEXT(q)) {
        if (rayQueryGetIntersectionTypeEXT(q, false) == gl_RayQueryCandidateIntersectionTriangleEXT) {
            if (rayQueryGetIntersectionInstanceCustomIndexEXT(q, false) != int(skip)) {
                rayQueryConfirmIntersectionEXT(q);
            }
            continue;
        }
        uint i = uint(rayQueryGetIntersectionPrimitiveIndexEXT(q, false));
        if (skip_self && i == skip) {
            continue;
        }
        bool committed = rayQueryGetIntersectionTypeEXT(q, true) != gl_RayQueryCommittedIntersectionNoneEXT;
        float t_now = committed ? rayQueryGetIntersectionTEXT(q, true) : t_max;
        uint prim = 0u;
        vec2 bary = vec2(0.0);
        float t = object_hit(i, o, d, t_min, t_now, time, any, prim, bary);
        if (t == NO_HIT) {
            continue;
        }
        if (!any) {
            h = Hit(t, i, prim, bary);
            rayQueryGenerateIntersectionEXT(q, t);
            continue;
        }
        if (!has_feature(VARIANT_TRANSPARENT)) {
            through = 0.0;
            rayQueryGenerateIntersectionEXT(q, t);
            continue;
        }
        through *= material_record(tested_object(i).info.y).rti.y;
        if (through == 0.0) {
            rayQueryTerminateEXT(q);
        }
    }
    if (rayQueryGetIntersectionTypeEXT(q, true) == gl_RayQueryCommittedIntersectionTriangleEXT) {
        if (any) {
            through = 0.0;
        } else {
            uint i = uint(rayQueryGetIntersectionInstanceCustomIndexEXT(q, true));
            uint prim = object_record(i).info.w + uint(rayQueryGetIntersectionPrimitiveIndexEXT(q, true));
            h = Hit(rayQueryGetIntersectionTEXT(q, true), i, prim, rayQueryGetIntersectionBarycentricsEXT(q, true));
        }
    }
    return h;
}

#endif
