// The Whitted ray tree (Whitted 1980, "An Improved Illumination Model for Shaded Display", CACM
// 23(6)): mirror reflection and refraction from each hit, to `max_depth`.
#ifndef RAYTRACE_RAY_TREE_GLSL
#define RAYTRACE_RAY_TREE_GLSL

#include "fresnel.glsl"
#include "raytrace/shading.glsl"

// A pending ray of the Whitted tree: its weight in the pixel and its depth.
struct Pending {
    vec3 o;
    vec3 d;
    vec3 weight;
    uint depth;
};

// Max depth is clamped to this on the CPU; a depth-first walk pushes at most 2 rays per level
// and pops one, so MAX_DEPTH (src/abi/constants.rs) + 2 entries suffice.
#define STACK (MAX_DEPTH + 2)

// The colour seen along a camera ray: the Whitted tree walked depth-first with an explicit stack.
//   I = (1 − k_t)·local + (k_r + k_t F)·I_reflected + k_t (1 − F)·I_refracted
// k_r the reflectivity, k_t the transparency, F the Fresnel reflectance (1 under total internal
// reflection). Branches whose weight falls below 1/1024 are cut.
//
// One copy of the hit and the shading for the root and the secondary rays alike: the driver
// inlines every call site before it folds the specialization constants, so a second copy costs
// compile time even where it is dead (docs/bench.md#one-call-site-per-stage;
// tests/raytrace_kernel_size.rs holds it). The ray being traced is held apart from the stack,
// which only secondary rays touch: without VARIANT_SECONDARY the stack is never indexed and the
// loop runs once (a local array indexed at run time lives in memory).
vec3 radiance(vec3 o, vec3 d, inout Sampler smp) {
    Pending stack[STACK];
    int sp = 0;
    Pending r = Pending(o, d, vec3(1.0), 0u);
    vec3 color = vec3(0.0);
    do {
        Hit h = closest_hit(r.o, r.d, 0.0, 1e30, smp.time);
        if (h.t == NO_HIT) {
            color += r.weight * pc.background;
        } else {
            Surface s;
            RtMaterial m;
            color += r.weight * surface_light(h, r.o, r.d, smp, s, m);
            vec3 dn = normalize(r.d);
            vec3 V = -dn;
            float kr = m.rti.x;
            float kt = m.rti.y;
            if (has_feature(VARIANT_SECONDARY) && r.depth + 1u < pc.max_depth && (kr > 0.0 || kt > 0.0)) {
                // Which side the ray arrives from: outside (against the outward normal) or inside.
                bool entering = dot(dn, s.ng) < 0.0;
                vec3 ng = entering ? s.ng : -s.ng;  // geometric normal on the incident side
                vec3 n = entering ? s.n : -s.n;
                if (dot(n, V) <= 0.0) {
                    n = ng; // an interpolated normal facing away: fall back to the geometric one
                }
                float cos_i = dot(n, V);
                float F = 0.0;
                float cos_t = 0.0;
                float eta = entering ? 1.0 / m.rti.z : m.rti.z;
                if (kt > 0.0) {
                    F = fresnel_dielectric(cos_i, eta, cos_t);
                }
                vec3 w_reflect = r.weight * (kr + kt * F);
                vec3 w_refract = r.weight * kt * (1.0 - F);
                // Mirror direction R = D − 2(D·N)N; Snell: T = ηD + (η cos θᵢ − cos θₜ)N.
                if (max(w_refract.r, max(w_refract.g, w_refract.b)) > 1.0 / 1024.0 && sp < STACK) {
                    vec3 t = eta * dn + (eta * cos_i - cos_t) * n;
                    stack[sp++] = Pending(spawn_origin(s, -ng), t, w_refract, r.depth + 1u);
                }
                if (max(w_reflect.r, max(w_reflect.g, w_reflect.b)) > 1.0 / 1024.0 && sp < STACK) {
                    vec3 refl = dn - 2.0 * dot(dn, n) * n;
                    stack[sp++] = Pending(spawn_origin(s, ng), refl, w_reflect, r.depth + 1u);
                }
            }
        }
        if (!has_feature(VARIANT_SECONDARY) || sp == 0) {
            break;
        }
        r = stack[--sp];
    } while (true);
    return color;
}

#endif
