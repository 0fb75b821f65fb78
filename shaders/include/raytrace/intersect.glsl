// Ray/shape intersections for the compute ray tracer: GLSL ports of the f64 reference in
// src/raytrace/cpu/ (same formulas, same names), in f32. Every function takes a ray o + t·d with
// d not necessarily unit, and returns the smallest root t with t_min < t < t_max (or NO_HIT for
// none) and the unit outward normal in the shape's own frame.
#ifndef RAYTRACE_INTERSECT_GLSL
#define RAYTRACE_INTERSECT_GLSL

#include "math.glsl"
#include "raytrace/roots.glsl"

// ---- Sphere (src/raytrace/cpu/sphere.rs) ----

// x² as the unevaluated sum hi + lo, exactly: Dekker's product ("A floating-point technique for
// extending the available precision", Numer. Math. 18, 1971) with Veltkamp's split of x into
// 12-bit halves (4097 = 2¹² + 1). `precise` forbids contraction and re-association, which would
// undo it. WORKAROUND(lavapipe 22.3): fma(x, x, −hi) would give lo in one step where fma is fused,
// but llvmpipe's is not, so the split is spelt out (docs/bench.md#unfused-fma).
void two_square(float x, out float hi, out float lo) {
    precise float c = 4097.0 * x;
    precise float xh = c - (c - x);
    precise float xl = x - xh;
    hi = x * x;
    precise float e = ((xh * xh - hi) + 2.0 * xh * xl) + xl * xl;
    lo = e;
}

// a + b as hi + lo, exactly (Knuth's TwoSum).
void two_sum(float a, float b, out float hi, out float lo) {
    precise float s = a + b;
    precise float bb = s - a;
    precise float err = (a - (s - bb)) + (b - bb);
    hi = s;
    lo = err;
}

// f·f − r², compensated: every square and sum is carried as hi + lo, so the difference of two
// nearly equal numbers keeps the digits it has (the CPU reference's `norm2_minus_sq`, see its
// comment: 5.5e-4 → 3e-6 relative error in the near root at r = 10⁴, height 1).
float norm2_minus_sq(vec3 f, float r) {
    float hi, lo, p, p_lo, s, s_lo;
    two_square(f.x, hi, lo);
    two_square(f.y, p, p_lo);
    two_sum(hi, p, s, s_lo);
    precise float acc = lo + p_lo + s_lo;
    two_square(f.z, p, p_lo);
    two_sum(s, p, hi, s_lo);
    acc += p_lo + s_lo;
    float rr, rr_lo;
    two_square(r, rr, rr_lo);
    precise float diff = hi - rr; // exact by Sterbenz's lemma when hi and rr are within 2×
    precise float result = diff + (acc - rr_lo);
    return result;
}

// Haines, Günther & Akenine-Möller, "Precision Improvements for Ray/Sphere Intersection", Ray
// Tracing Gems 2019, listing 7-1: Δ/4 = r² − |f − (f·d̂)d̂|² from a short vector, q never cancels.
float sphere_stable(vec3 o, vec3 d, vec3 centre, float radius, float t_min, float t_max) {
    float len = length(d);
    vec3 dn = d / len;
    vec3 f = o - centre;
    float half_b = dot(f, dn);
    vec3 fd = f - half_b * dn;
    float quarter_disc = radius * radius - dot(fd, fd);
    float t0, t1;
    if (!stable_roots(1.0, half_b, quarter_disc, norm2_minus_sq(f, radius), t0, t1)) {
        return NO_HIT;
    }
    return first_root(t0 / len, t1 / len, t_min, t_max);
}

// The notes' textbook quadratic: a = D·D, b = 2D·(O − C), c = (O − C)² − r² (comparison variant).
float sphere_naive(vec3 o, vec3 d, vec3 centre, float radius, float t_min, float t_max) {
    vec3 f = o - centre;
    float t0, t1;
    if (!naive_roots(dot(d, d), 2.0 * dot(d, f), dot(f, f) - radius * radius, t0, t1)) {
        return NO_HIT;
    }
    return first_root(t0, t1, t_min, t_max);
}

// ---- Plane, square, disc, polygon (plane.rs, disc.rs, polygon.rs) ----

// The notes' s = −(d + N·O) / (N·D) for the plane y = 0 (N = +y, d = 0) in object space.
float plane_y0(vec3 o, vec3 d) {
    return d.y != 0.0 ? -o.y / d.y : NO_HIT;
}

// The square [−1, 1]² of the xz-plane (the scene's `plane`).
float square_hit(vec3 o, vec3 d, float t_min, float t_max) {
    float t = plane_y0(o, d);
    if (!(t > t_min && t < t_max)) {
        return NO_HIT;
    }
    vec3 p = o + t * d;
    return (abs(p.x) <= 1.0 && abs(p.z) <= 1.0) ? t : NO_HIT;
}

// The unit disc of the xz-plane: the plane, then the distance from the centre (the notes).
float disc_hit(vec3 o, vec3 d, float t_min, float t_max) {
    float t = plane_y0(o, d);
    if (!(t > t_min && t < t_max)) {
        return NO_HIT;
    }
    vec3 p = o + t * d;
    return dot(p.xz, p.xz) <= 1.0 ? t : NO_HIT;
}

// ---- Cylinder and cone (cylinder.rs; the cone has no CPU reference yet) ----

// The side of the cylinder x² + z² = 1, −1 < y < 1 (the notes' equation with p₁ = (0, −1, 0),
// v_a = +y), in the stable form with a = |D_xz|², b/2 = O_xz·D_xz, c = |O_xz|² − 1.
float cylinder_side(vec3 o, vec3 d, float t_min, float t_max) {
    float a = dot(d.xz, d.xz);
    if (a == 0.0) {
        return NO_HIT;
    }
    float half_b = dot(o.xz, d.xz);
    float c = dot(o.xz, o.xz) - 1.0;
    float t0, t1;
    if (!stable_roots(a, half_b, half_b * half_b - a * c, c, t0, t1)) {
        return NO_HIT;
    }
    float ys[2] = float[2](o.y + t0 * d.y, o.y + t1 * d.y);
    if (t0 > t_min && t0 < t_max && abs(ys[0]) < 1.0) {
        return t0;
    }
    if (t1 > t_min && t1 < t_max && abs(ys[1]) < 1.0) {
        return t1;
    }
    return NO_HIT;
}

// A cap of radius 1 in the plane y = h: the notes' (v_a, q − pᵢ) = 0, (q − pᵢ)² < r².
float cap_hit(vec3 o, vec3 d, float h, float radius, float t_min, float t_max) {
    if (d.y == 0.0) {
        return NO_HIT;
    }
    float t = (h - o.y) / d.y;
    if (!(t > t_min && t < t_max)) {
        return NO_HIT;
    }
    vec2 p = o.xz + t * d.xz;
    return dot(p, p) < radius * radius ? t : NO_HIT;
}

// The cone x² + z² = ((1 − y)/2)², −1 < y < 1 (apex at y = 1, base radius 1 at y = −1). a can be
// zero or negative (a ray parallel to the slant), so the general quadratic is used with the
// stable q, and the linear case separately.
float cone_side(vec3 o, vec3 d, float t_min, float t_max) {
    float k = 1.0 - o.y;
    float a = dot(d.xz, d.xz) - 0.25 * d.y * d.y;
    float half_b = dot(o.xz, d.xz) + 0.25 * k * d.y;
    float c = dot(o.xz, o.xz) - 0.25 * k * k;
    float t0, t1;
    if (abs(a) < 1e-12) {
        if (half_b == 0.0) {
            return NO_HIT;
        }
        t0 = -c / (2.0 * half_b);
        t1 = t0;
    } else {
        float qd = half_b * half_b - a * c;
        if (qd < 0.0) {
            return NO_HIT;
        }
        float root = sqrt(qd);
        float q = half_b < 0.0 ? root - half_b : -(half_b + root);
        float r0 = q / a;
        float r1 = q != 0.0 ? c / q : r0;
        t0 = min(r0, r1);
        t1 = max(r0, r1);
    }
    if (t0 > t_min && t0 < t_max && abs(o.y + t0 * d.y) < 1.0) {
        return t0;
    }
    if (t1 > t_min && t1 < t_max && abs(o.y + t1 * d.y) < 1.0) {
        return t1;
    }
    return NO_HIT;
}

// ---- Cube: the slab test on [−1, 1]³ ----

float cube_hit(vec3 o, vec3 d, float t_min, float t_max) {
    vec3 inv = 1.0 / d;
    vec3 ta = (-1.0 - o) * inv;
    vec3 tb = (1.0 - o) * inv;
    vec3 tn = min(ta, tb);
    vec3 tf = max(ta, tb);
    float near = max(max(tn.x, tn.y), tn.z);
    float far = min(min(tf.x, tf.y), tf.z);
    if (near > far) {
        return NO_HIT;
    }
    return first_root(near, far, t_min, t_max);
}

// ---- Torus (torus.rs; its quartic in roots.glsl) ----

// Half-width of the root search in the scaled frame (torus.rs's SEARCH).
#define TORUS_SEARCH (1.0 + 1.0 / 64.0)

// The torus (x² + y² + z² + R² − r²)² = 4R²(x² + z²) about the y axis: torus.rs's robust solve.
// The origin moves to the point of the ray's line closest to the centre and the frame is scaled
// by 1/(R + r), so the torus fits the unit ball, the cubic coefficient vanishes, every
// coefficient is O(1) and every root lies in [−1, 1] (searched slightly beyond).
float torus_hit(vec3 o, vec3 d, float major, float minor, float t_min, float t_max) {
    float len = length(d);
    vec3 dn = d / len;
    float t_closest = -dot(o, dn);
    float scale = 1.0 / (major + minor);
    vec3 lo = (o + t_closest * dn) * scale;
    if (dot(lo, lo) > 1.0) {
        return NO_HIT;
    }
    float R = major * scale;
    float r = minor * scale;
    // torus.rs `quartic` with a = |d|² = 1.
    float b = dot(lo, dn);
    float m = dot(lo, lo) + R * R - r * r;
    float r4 = 4.0 * R * R;
    float dxz = dn.x * dn.x + dn.z * dn.z;
    float oxz = lo.x * lo.x + lo.z * lo.z;
    float odxz = lo.x * dn.x + lo.z * dn.z;
    float c[5] = float[5](m * m - r4 * oxz, 4.0 * b * m - 2.0 * r4 * odxz, 2.0 * m + 4.0 * b * b - r4 * dxz, 4.0 * b, 1.0);
    float roots[4];
    int n = quartic_roots(c, -TORUS_SEARCH, TORUS_SEARCH, roots);
    for (int i = 0; i < n; ++i) {
        float t = (t_closest + roots[i] / scale) / len;
        if (t > t_min && t < t_max) {
            return t;
        }
    }
    return NO_HIT;
}

// Unit outward normal of the torus at p: away from the nearest point of the tube's centre circle.
vec3 torus_normal(vec3 p, float major) {
    vec2 xz = p.xz;
    float l = length(xz);
    vec3 ring = l > 0.0 ? vec3(xz.x / l, 0.0, xz.y / l) * major : vec3(0.0);
    return normalize(p - ring);
}

// ---- Triangle (triangle.rs): Woop, Benthin & Wald, "Watertight Ray/Triangle Intersection",
// JCGT 2(1), 2013 ----

// Translate to the ray origin, permute so the ray's dominant axis is z (swapping x and y when it
// is negative, keeping the winding), shear so the ray is +z, and take the 2D edge functions at
// the origin: neighbours share bit-identical edge functions, so no ray slips between them. The
// paper recomputes an exactly-zero edge function in double; this port does not (shaderFloat64
// is not enabled), so a ray exactly through an edge may report both triangles, never neither.
// Returns (t, b1, b2): the hit distance and the barycentric weights of v1 and v2 (NO_HIT in x
// for a miss).
vec3 triangle_hit(vec3 o, vec3 d, vec3 v0, vec3 v1, vec3 v2, float t_min, float t_max) {
    int kz = max_axis(abs(d));
    int kx = (kz + 1) % 3;
    int ky = (kz + 2) % 3;
    if (d[kz] < 0.0) {
        int tmp = kx;
        kx = ky;
        ky = tmp;
    }
    float sx = d[kx] / d[kz];
    float sy = d[ky] / d[kz];
    float sz = 1.0 / d[kz];
    vec3 a = v0 - o;
    vec3 b = v1 - o;
    vec3 cc = v2 - o;
    float ax = a[kx] - sx * a[kz];
    float ay = a[ky] - sy * a[kz];
    float bx = b[kx] - sx * b[kz];
    float by = b[ky] - sy * b[kz];
    float cx = cc[kx] - sx * cc[kz];
    float cy = cc[ky] - sy * cc[kz];
    precise float u = cx * by - cy * bx;
    precise float v = ax * cy - ay * cx;
    precise float w = bx * ay - by * ax;
    if ((u < 0.0 || v < 0.0 || w < 0.0) && (u > 0.0 || v > 0.0 || w > 0.0)) {
        return vec3(NO_HIT);
    }
    float det = u + v + w;
    if (det == 0.0) {
        return vec3(NO_HIT);
    }
    float t_scaled = u * (sz * a[kz]) + v * (sz * b[kz]) + w * (sz * cc[kz]);
    float det_abs = abs(det);
    t_scaled = det < 0.0 ? -t_scaled : t_scaled;
    // The range test before the division, as in the paper.
    if (!(t_scaled > t_min * det_abs && t_scaled < t_max * det_abs)) {
        return vec3(NO_HIT);
    }
    float inv = 1.0 / det;
    // u weighs v0, v weighs v1, w weighs v2.
    return vec3(t_scaled / det_abs, v * inv, w * inv);
}

#endif
