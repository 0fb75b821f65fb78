// Sampling an area light (src/scene/area_light.rs): a point of the emitter per shadow ray, weighted so
// that "a point light of w·I there" (light_at) is an unbiased estimate of the emitter's light.
#ifndef RAYTRACE_AREA_LIGHT_GLSL
#define RAYTRACE_AREA_LIGHT_GLSL

#include "math.glsl"
#include "raytrace/bindings.glsl"

// Rectangles by solid angle unless --area-sampling area. A specialised kernel has
// VARIANT_SOLID_ANGLE only when asked (and some light is a rectangle), so it does not read the
// flag; the generic kernel must.
bool solid_angle() {
    bool asked = FEATURES != 0xffffffffu || (pc.flags & FLAG_AREA_BY_AREA) == 0u;
    return has_feature(VARIANT_SOLID_ANGLE) && asked;
}

// A point of the rectangle c ± u ± v uniform over the directions it fills seen from p (Ureña,
// Fajardo & King, "An Area-Preserving Parametrization for Spherical Rectangles", EGSR 2013,
// §3–4, the paper's SphQuadInit and SphQuadSample): pdf 1/S in solid angle, S the rectangle's
// solid angle, so a sample is L·S per unit of cos θ_s, and as a point light at distance r
// (light_at applies the emitter's cos θ_e = |z0|/r and 1/r²) its factor on I = L·A is
// w = S r² / (A cos θ_e) = S r³ / (A |z0|). Area-preserving, so st's stratification carries
// over. Where S is tiny or p nearly in the light's plane the angles lose their digits; there
// `by_area` (PBRT-v4 falls back the same way).
vec4 rectangle_by_solid_angle(AreaLightRecord a, vec3 c, vec3 p, vec2 st, vec4 by_area) {
    vec3 ex = 2.0 * a.u.xyz;
    vec3 ey = 2.0 * a.v.xyz;
    float exl = length(ex);
    float eyl = length(ey);
    vec3 x = ex / exl;
    vec3 y = ey / eyl;
    vec3 z = cross(x, y);
    vec3 d = c - a.u.xyz - a.v.xyz - p; // to the corner c − u − v
    float z0 = dot(d, z);
    // z away from p's side, so that z0 ≤ 0 (the paper's flip).
    if (z0 > 0.0) {
        z = -z;
        z0 = -z0;
    }
    float x0 = dot(d, x);
    float y0 = dot(d, y);
    float x1 = x0 + exl;
    float y1 = y0 + eyl;
    // The inner normals of the spherical rectangle's edges, and its angles.
    vec3 n0 = normalize(vec3(0.0, z0, -y0));
    vec3 n1 = normalize(vec3(-z0, 0.0, x1));
    vec3 n2 = normalize(vec3(0.0, -z0, y1));
    vec3 n3 = normalize(vec3(z0, 0.0, -x0));
    float g0 = acos(clamp(-dot(n0, n1), -1.0, 1.0));
    float g1 = acos(clamp(-dot(n1, n2), -1.0, 1.0));
    float g2 = acos(clamp(-dot(n2, n3), -1.0, 1.0));
    float g3 = acos(clamp(-dot(n3, n0), -1.0, 1.0));
    float b0 = n0.z;
    float b1 = n2.z;
    float k = TAU - g2 - g3;
    float S = g0 + g1 - k;
    // u: the azimuth that cuts off the fraction s of S, then the point's x.
    float au = st.x * S + k;
    float fu = (cos(au) * b0 - b1) / sin(au);
    float cu = clamp((fu > 0.0 ? 1.0 : -1.0) * inversesqrt(fu * fu + b0 * b0), -1.0, 1.0);
    float xu = clamp(-(cu * z0) * inversesqrt(max(1.0 - cu * cu, 1e-12)), x0, x1);
    // v: linear in the cosine's height between the two edges at xu.
    float dd = sqrt(xu * xu + z0 * z0);
    float h0 = y0 / sqrt(dd * dd + y0 * y0);
    float h1 = y1 / sqrt(dd * dd + y1 * y1);
    float hv = h0 + st.y * (h1 - h0);
    float hv2 = hv * hv;
    float yv = hv2 < 1.0 - 1e-6 ? hv * dd * inversesqrt(1.0 - hv2) : y1;
    vec3 q = p + xu * x + yv * y + z0 * z;
    vec3 to_q = q - p;
    float r2 = dot(to_q, to_q);
    float w = S * r2 * sqrt(r2) / (exl * eyl * -z0);
    bool usable = S > 1e-4 && -z0 > 1e-4 * max(exl, eyl) && !isnan(w) && !isinf(w);
    return usable ? vec4(q, w) : by_area;
}

// One sample of the Lambertian area light centred at c (src/scene/area_light.rs: radiance
// L = I / A, I its colour × intensity) for the shaded point p: xyz a point of the emitter, w the
// factor on I that makes "a point light of w·I there" (light_at) an unbiased estimate of the
// emitter's light at p.
// - Rectangle c + s·u + t·v (s, t in [−1, 1]) and disc (radius R√a, angle 2πb): uniform over the
//   area, pdf 1/A, so a sample is L·A·cos θ_e / r² = I cos θ_e / r², the area measure's
//   L cos θ_s cos θ_e / r² × A: w = 1, and light_at applies the emitter's cos θ_e.
// - Sphere of radius R: uniform over the cone of directions it fills seen from p (half-angle
//   θ_max, sin θ_max = R/d; PBRT 3rd ed. §14.2.2), pdf 1/Ω with Ω = 2π(1 − cos θ_max), so a
//   sample is L·Ω per unit of cos θ_s: a point light at distance r with w = Ω r² / (πR²). Unlike
//   uniform points of the surface, a small or distant sphere gets the same value from every
//   sample. p inside the sphere sees none of it (w = 0).
// `shape` is area_shape's: a constant in a specialised kernel, so only that shape's code is
// compiled.
vec4 area_sample(AreaLightRecord a, float shape, vec3 c, vec3 p, vec2 st) {
    float s = st.x;
    float t = st.y;
    if (shape == AREA_RECTANGLE) {
        vec4 by_area = vec4(c + (2.0 * s - 1.0) * a.u.xyz + (2.0 * t - 1.0) * a.v.xyz, 1.0);
        return solid_angle() ? rectangle_by_solid_angle(a, c, p, st, by_area) : by_area;
    }
    if (shape == AREA_DISC) {
        float r = sqrt(s);
        float phi = TAU * t;
        return vec4(c + r * (cos(phi) * a.u.xyz + sin(phi) * a.v.xyz), 1.0);
    }
    float R = a.kind_radius.y;
    vec3 to_c = c - p;
    float d2 = dot(to_c, to_c);
    if (d2 <= R * R) {
        return vec4(c, 0.0);
    }
    vec3 w = to_c * inversesqrt(d2);
    // 1 − cos θ as sin²θ / (1 + cos θ): for a small sphere cos θ_max rounds to 1.
    float sin2_max = R * R / d2;
    float one_minus_cos_max = sin2_max / (1.0 + sqrt(max(0.0, 1.0 - sin2_max)));
    float one_minus_cos = s * one_minus_cos_max;
    float cos_t = 1.0 - one_minus_cos;
    float sin_t = sqrt(max(0.0, one_minus_cos * (2.0 - one_minus_cos)));
    float phi = TAU * t;
    vec3 bu, bv;
    basis(w, bu, bv);
    vec3 dir = cos_t * w + sin_t * (cos(phi) * bu + sin(phi) * bv);
    // The nearer of the line's two points on the sphere.
    float r = sqrt(d2) * cos_t - sqrt(max(0.0, R * R - d2 * sin_t * sin_t));
    return vec4(p + r * dir, TAU * one_minus_cos_max * r * r / (PI * R * R));
}

#endif
