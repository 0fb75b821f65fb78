// Real roots of the polynomials the ray tracer's shapes reduce to: GLSL ports of
// src/raytrace/cpu/quadratic.rs and poly.rs (same formulas, same names), in f32. Roots come
// ascending; NO_HIT marks none in a range.
#ifndef RAYTRACE_ROOTS_GLSL
#define RAYTRACE_ROOTS_GLSL

#include "math.glsl"

#define NO_HIT -1.0

// ---- Quadratics (src/raytrace/cpu/quadratic.rs) ----

// The textbook roots (-b ∓ √(b² − 4ac)) / 2a, ascending: the notes' sphere formula, kept as the
// comparison variant. Returns false for no real root.
bool naive_roots(float a, float b, float c, out float t0, out float t1) {
    float disc = b * b - 4.0 * a * c;
    if (disc < 0.0) {
        return false;
    }
    float s = sqrt(disc);
    t0 = (-b - s) / (2.0 * a);
    t1 = (-b + s) / (2.0 * a);
    return true;
}

// The stable roots from b/2 and the quarter discriminant (b/2)² − ac, ascending:
// q = −(b/2 + sign(b)√Δ) never cancels; the roots are q/a and c/q (Numerical Recipes §5.6).
bool stable_roots(float a, float half_b, float quarter_disc, float c, out float t0, out float t1) {
    if (quarter_disc < 0.0) {
        return false;
    }
    float root = sqrt(quarter_disc);
    float q = half_b < 0.0 ? root - half_b : -(half_b + root);
    if (q == 0.0) {
        t0 = 0.0;
        t1 = 0.0;
        return true;
    }
    float r0 = q / a;
    float r1 = c / q;
    t0 = min(r0, r1);
    t1 = max(r0, r1);
    return true;
}

// The first of two ascending roots inside (t_min, t_max), else NO_HIT.
float first_root(float t0, float t1, float t_min, float t_max) {
    if (t0 > t_min && t0 < t_max) {
        return t0;
    }
    if (t1 > t_min && t1 < t_max) {
        return t1;
    }
    return NO_HIT;
}

// ---- Polynomials of degree ≤ 4 (src/raytrace/cpu/poly.rs) ----

// Σ c[i] xⁱ by Horner's rule (degree ≤ 4, ascending powers).
float poly_eval(float c[5], int degree, float x) {
    float acc = 0.0;
    for (int i = degree; i >= 0; --i) {
        acc = acc * x + c[i];
    }
    return acc;
}

// The root of p in [a, b], p(a) and p(b) of opposite signs: Newton steps, replaced by bisection
// whenever a step would leave the bracket (Yuksel 2022), which shrinks every iteration.
float bracketed_newton(float c[5], int degree, float a, float b) {
    bool a_negative = poly_eval(c, degree, a) < 0.0;
    float x = 0.5 * (a + b);
    for (int it = 0; it < 48; ++it) {
        float p = 0.0;
        float dp = 0.0;
        for (int i = degree; i >= 0; --i) {
            dp = dp * x + p;
            p = p * x + c[i];
        }
        if (p == 0.0) {
            return x;
        }
        if ((p < 0.0) == a_negative) {
            a = x;
        } else {
            b = x;
        }
        float newton = x - p / dp;
        float next = (newton > a && newton < b) ? newton : 0.5 * (a + b);
        if (abs(next - x) <= 4.0 * FLOAT_EPSILON * max(abs(x), max(abs(a), abs(b))) || b <= a) {
            return next;
        }
        x = next;
    }
    return x;
}

// The roots in [lo, hi] of p (degree `degree`), ascending, given the ascending roots `crit` of its
// derivative in [lo, hi]: they split the interval into monotonic pieces, each holding a root
// exactly when p changes sign over it. poly.rs's `roots_in`, with its recursion unrolled by the
// caller (GLSL has none).
int roots_between(float c[5], int degree, float crit[4], int ncrit, float lo, float hi, out float roots[4]) {
    float ends[6];
    ends[0] = lo;
    for (int i = 0; i < ncrit; ++i) {
        ends[i + 1] = crit[i];
    }
    ends[ncrit + 1] = hi;
    int n = 0;
    for (int i = 0; i <= ncrit; ++i) {
        float a = ends[i];
        float b = ends[i + 1];
        float pa = poly_eval(c, degree, a);
        float pb = poly_eval(c, degree, b);
        bool found = false;
        float x = 0.0;
        if (pa == 0.0) {
            found = true;
            x = a;
        } else if (pb == 0.0) {
            found = i == ncrit;
            x = b;
        } else if ((pa < 0.0) != (pb < 0.0)) {
            found = true;
            x = bracketed_newton(c, degree, a, b);
        }
        if (found && (n == 0 || roots[n - 1] != x)) {
            roots[n] = x;
            n += 1;
        }
    }
    return n;
}

// The real roots in [lo, hi] of the quartic Σ c[i] xⁱ (c[4] ≠ 0), ascending: the derivative
// chain p⁗ → p‴ → p″ → p′ → p, each level's roots bracketing the next (Yuksel 2022).
int quartic_roots(float c[5], float lo, float hi, out float roots[4]) {
    float d1[5] = float[5](c[1], 2.0 * c[2], 3.0 * c[3], 4.0 * c[4], 0.0);
    float d2[5] = float[5](d1[1], 2.0 * d1[2], 3.0 * d1[3], 0.0, 0.0);
    float crit[4] = float[4](0.0, 0.0, 0.0, 0.0);
    int n = 0;
    // The one root of p‴, the derivative of p″ = d2[0] + d2[1] x + d2[2] x² (c[4] ≠ 0 makes
    // d2[2] = 12 c[4] ≠ 0).
    float x = -d2[1] / (2.0 * d2[2]);
    if (x >= lo && x <= hi) {
        crit[0] = x;
        n = 1;
    }
    float r2[4];
    n = roots_between(d2, 2, crit, n, lo, hi, r2);
    float r1[4];
    n = roots_between(d1, 3, r2, n, lo, hi, r1);
    return roots_between(c, 4, r1, n, lo, hi, roots);
}

#endif
