#version 450
// A batch of given rays against the scene: closest hit distance, world normal and object id per
// ray, for comparing the GPU intersections with the f64 CPU reference (tests/raytrace.rs).
#include "raytrace/scene.glsl"

layout(local_size_x = 64) in;

// RayIn and HitOut: src/abi/records.rs.
layout(std430, set = 1, binding = 0) readonly buffer Rays { RayIn rays[]; };
layout(std430, set = 1, binding = 1) writeonly buffer Hits { HitOut hits[]; };

void main() {
    // The objects' copies (a no-op in this generic kernel, whose object kinds are not known).
    read_objects();
    uint i = gl_GlobalInvocationID.x;
    if (i >= pc.width) {
        return;
    }
    RayIn r = rays[i];
    // At shutter time 0: the rays are the scene's at rest.
    Hit h = closest_hit(r.origin.xyz, r.dir.xyz, r.origin.w, r.dir.w, 0.0);
    if (h.t == NO_HIT) {
        hits[i] = HitOut(vec4(0.0, 0.0, 0.0, NO_HIT), uvec4(0xffffffffu));
        return;
    }
    Surface s = surface_at(h, r.origin.xyz, r.dir.xyz, 0.0);
    hits[i] = HitOut(vec4(s.ng, h.t), uvec4(h.object, h.prim, 0u, 0u));
}
