// The surface at a hit: its point re-projected onto the shape, a bound on that point's error,
// the shading and geometric normals and texture coordinates, and the origin of a ray that leaves
// it (src/raytrace/cpu/offset.rs is the f64 reference for the bounds).
#ifndef RAYTRACE_SURFACE_GLSL
#define RAYTRACE_SURFACE_GLSL

#include "math.glsl"
#include "raytrace/traversal.glsl"

// What shading needs at a hit.
struct Surface {
    vec3 p;       // world position, as accurate as the shape allows (re-projected where it can be)
    vec3 n;       // unit world shading normal, outward
    vec3 ng;      // unit world geometric normal, outward
    vec2 uv;
    // World ∂P/∂u and ∂P/∂v, where VARIANT_BUMP asks for them (bump mapping): 0 for a shape
    // without texture directions here.
    vec3 dpdu, dpdv;
    uint material;
    float err;    // a bound on p's distance from the surface along ng, as object_hit sees it
};

// Roundings of the shape's own arithmetic on a ray leaving its surface, in magnitudes up to the
// object's size: the re-projection onto the surface, then object_hit's quadratic, slab test,
// quartic (solved to 4 ulps, torus_hit) or watertight triangle test. The ray tracer's stability
// study (issue 8) measured the margin of the whole bound: half of it still left no acne anywhere;
// a quarter, acne on the torus ground (the tightest shape); a sixteenth, also on the torus and
// the ellipsoid.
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

// ∂P/∂u and ∂P/∂v on the unit sphere at p, for uv = (atan(−z, x)/2π, acos(y)/π) (the
// rasterizer's UV sphere), mapped by m: 2π(z, 0, −x) and π(xy/r, −r, zy/r), r = √(x² + z²);
// 0 at the poles, where u has no direction.
void sphere_directions(vec3 p, mat3 m, out vec3 dpdu, out vec3 dpdv) {
    float r = length(p.xz);
    dpdu = r > 0.0 ? m * (TAU * vec3(p.z, 0.0, -p.x)) : vec3(0.0);
    dpdv = r > 0.0 ? m * (PI * vec3(p.x * p.y / r, -r, p.z * p.y / r)) : vec3(0.0);
}

// The surface at hit h of ray o + t·d at shutter time `time`: object-space normal and texture coordinates per shape
// (the coordinates match the rasterizer's tessellations in src/geometry/mesh.rs), then to world space with
// the normal matrix. Every shape's point is re-projected onto its surface (or, for meshes, taken
// from the barycentrics), so that its error follows from the object's centre, size and transform
// (s.err, for spawn_origin), not from the distance the ray travelled.
Surface surface_at(Hit h, vec3 o, vec3 d, float time) {
    RtObject ob = hit_object(h.object);
    vec3 shift = has_feature(VARIANT_MOTION) ? ob.velocity.xyz * time : vec3(0.0);
    o -= shift;
    Surface s;
    s.err = 0.0;
    s.dpdu = vec3(0.0);
    s.dpdv = vec3(0.0);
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
        if (has_feature(VARIANT_BUMP)) {
            sphere_directions(local, mat3(ob.object_to_world), s.dpdu, s.dpdv);
        }
        s.p += shift;
        return s;
    }
    vec3 oo = obj_point(ob, o);
    vec3 od = obj_vector(ob, d);
    vec3 p = oo + h.t * od;
    vec3 n = vec3(0.0, 1.0, 0.0);
    vec3 shading = n;
    vec2 uv = vec2(0.0);
    vec3 dpdu = vec3(0.0), dpdv = vec3(0.0);
    // Only the kinds of the variant (has_kind): a switch on the object's kind would run every case.
    if (has_kind(OBJ_SPHERE) && kind == OBJ_SPHERE) {
        p = normalize(p);
        n = p;
        uv = vec2(fract(atan(-p.z, p.x) / TAU), acos(clamp(p.y, -1.0, 1.0)) / PI);
        if (has_feature(VARIANT_BUMP)) {
            sphere_directions(p, mat3(1.0), dpdu, dpdv);
        }
    } else if ((has_kind(OBJ_PLANE) && kind == OBJ_PLANE) || (has_kind(OBJ_DISC) && kind == OBJ_DISC)) {
        p.y = 0.0;
        uv = vec2(0.5 * (p.x + 1.0), 0.5 * (p.z + 1.0));
        dpdu = vec3(2.0, 0.0, 0.0);
        dpdv = vec3(0.0, 0.0, 2.0);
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
        RtTriangle tri = triangle_at(h.prim);
        float b0 = 1.0 - h.bary.x - h.bary.y;
        // p from the barycentrics, not o + t·d (Wächter & Binder §6.2.2).
        p = b0 * tri.p[0].xyz + h.bary.x * tri.p[1].xyz + h.bary.y * tri.p[2].xyz;
        n = normalize(cross(tri.p[1].xyz - tri.p[0].xyz, tri.p[2].xyz - tri.p[0].xyz));
        vec3 sn = b0 * tri.n[0].xyz + h.bary.x * tri.n[1].xyz + h.bary.y * tri.n[2].xyz;
        shading = dot(sn, sn) > 0.0 ? normalize(sn) : n;
        uv = b0 * vec2(tri.p[0].w, tri.n[0].w) + h.bary.x * vec2(tri.p[1].w, tri.n[1].w) + h.bary.y * vec2(tri.p[2].w, tri.n[2].w);
        if (has_feature(VARIANT_BUMP)) {
            // [∂P/∂u ∂P/∂v] = [e1 e2]·[Δuv1 Δuv2]⁻¹ over the triangle (0 where its uvs are degenerate).
            vec3 e1 = tri.p[1].xyz - tri.p[0].xyz, e2 = tri.p[2].xyz - tri.p[0].xyz;
            vec2 d1 = vec2(tri.p[1].w - tri.p[0].w, tri.n[1].w - tri.n[0].w);
            vec2 d2 = vec2(tri.p[2].w - tri.p[0].w, tri.n[2].w - tri.n[0].w);
            float det = d1.x * d2.y - d1.y * d2.x;
            if (det != 0.0) {
                dpdu = (d2.y * e1 - d1.y * e2) / det;
                dpdv = (d1.x * e2 - d2.x * e1) / det;
            }
        }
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
    if (has_feature(VARIANT_BUMP)) {
        s.dpdu = mat3(ob.object_to_world) * dpdu;
        s.dpdv = mat3(ob.object_to_world) * dpdv;
    }
    return s;
}

// ---- Robust secondary-ray origins (src/raytrace/cpu/offset.rs) ----

// The next float above x (PBRT's NextFloatUp); 0 steps to the smallest normal float, which
// lavapipe does not flush.
float next_float_up(float x) {
    if (x == 0.0) {
        return 1.17549435e-38;
    }
    return intBitsToFloat(floatBitsToInt(x) + (x > 0.0 ? 1 : -1));
}

// A secondary-ray origin off p, a point whose distance from the surface (as the intersection
// code sees it) is at most `err` along the unit geometric normal n (on the side the new ray
// leaves from): p + err·n, then each coordinate one float further the same way, so that the
// rounding of the sum cannot bring it back inside the bound (PBRT 3rd ed. §3.9.5,
// OffsetRayOrigin). `err` comes from how p was computed (surface_at): an offset scaled to p's
// own coordinates instead (Wächter & Binder, Ray Tracing Gems ch. 6) is too small where p is
// near the origin but its object is large or far (a ground sphere of radius 1000: error ≈ 6e-5,
// offset 1.5e-5), and too large in a small scene (a fixed 1/65536 near the origin).
vec3 offset_by_error(vec3 p, vec3 n, float err) {
    vec3 o = p + err * n;
    for (int i = 0; i < 3; ++i) {
        if (n[i] > 0.0) {
            o[i] = next_float_up(o[i]);
        } else if (n[i] < 0.0) {
            o[i] = -next_float_up(-o[i]);
        }
    }
    return o;
}

// The secondary-ray origin off surface s on the side of `n_side` (±s.ng): moved past the bound on
// its point's error, or (FLAG_NAIVE_OFFSET, the comparison) p + ε·n with one world-space ε.
vec3 spawn_origin(Surface s, vec3 n_side) {
    return naive_offset() ? s.p + pc.naive_epsilon * n_side : offset_by_error(s.p, n_side, s.err);
}

#endif
