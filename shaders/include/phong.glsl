// The notes' illumination model, one implementation for every renderer:
//   I = I_a k_a + Σ_i I_i k_d (L_i·N) + Σ_i I_i k_s (R_i·V)^n
// with R_i = 2(N·L_i)N − L_i the perfect reflection of L_i about N, V the unit vector towards the
// viewer, and n Phong's roughness exponent (Phong 1975, CACM 18(6)).
#ifndef PHONG_GLSL
#define PHONG_GLSL

struct PhongMaterial {
    vec3 ka;
    vec3 kd;
    vec3 ks;
    float shininess;
};

// The ambient term I_a k_a.
vec3 phong_ambient(PhongMaterial m, vec3 ia) {
    return ia * m.ka;
}

// One light's weights in the notes' terms, I_i k_d (L·N) = k_d (I_i w_d) and
// I_i k_s (R·V)^n = k_s (I_i w_s): w_d = L·N and w_s = (R·V)^n (or Blinn's (N·H)^n when `blinn`:
// Blinn 1977, with the half-vector H = (L + V)/|L + V|; cheaper, no reflection, the highlight
// stays round at grazing angles, and for the same n it is wider, since the angle between N and H
// is about half that between R and V). Scalars, so that the colours k_d, k_s and I_i multiply a
// sum over the lights once instead of every term (light_sum): fewer operations, the same values.
// If L·N < 0 the light is behind the surface and both weights are 0 (the notes'
// cos θ < 0 case); the specular term is also gated on it, since (R·V) can be positive for a light
// below the horizon.
// `power`: the shininess n as a whole number in 1..=1023 when the caller knows it at compile time
// (the rasterizer's POWER), so that c^n is repeated squaring, unrolled and folded to
// ⌊log2 n⌋ + popcount(n) − 1 multiplies; 0: pow(c, shininess). WORKAROUND(lavapipe 22.3):
// llvmpipe's pow is exp2(n log2 c), two polynomials (docs/bench.md#integer-power).
void phong_weights(vec3 N, vec3 V, vec3 L, float shininess, bool blinn, uint power, out float wd, out float ws) {
    float ndotl = dot(N, L);
    float c;
    if (blinn) {
        c = max(dot(N, normalize(L + V)), 0.0);
    } else {
        vec3 R = 2.0 * ndotl * N - L;
        c = max(dot(R, V), 0.0);
    }
    // pow(0, 0) is undefined in GLSL; a shininess of 0 means a constant specular term.
    float spec;
    if (power != 0u) {
        // c^n = Π over the set bits b of n of c^(2^b).
        spec = 1.0;
        float sq = c;
        for (uint b = 0u; b < 10u; ++b) {
            spec = ((power >> b) & 1u) != 0u ? spec * sq : spec;
            sq *= sq;
        }
    } else {
        spec = shininess > 0.0 ? pow(c, shininess) : 1.0;
    }
    // Selected, not branched on. WORKAROUND(lavapipe 22.3): llvmpipe runs both sides of a branch
    // under a mask anyway, and the early return cost more than the select
    // (docs/bench.md#masked-branches).
    bool above = ndotl > 0.0;
    wd = above ? ndotl : 0.0;
    ws = above ? spec : 0.0;
}

// One light's diffuse term I_i k_d (L·N) and specular term I_i k_s (R·V)^n (phong_weights), kept
// apart so that a texture can modulate the diffuse part only and Gouraud shading can interpolate
// each.
void phong_terms(PhongMaterial m, vec3 N, vec3 V, vec3 L, vec3 intensity, bool blinn, uint power,
                 out vec3 diffuse, out vec3 specular) {
    float wd, ws;
    phong_weights(N, V, L, m.shininess, blinn, power, wd, ws);
    diffuse = intensity * m.kd * wd;
    specular = intensity * m.ks * ws;
}

// Which way the shading normal faces, as the notes define one- and two-sided surfaces.
// A one-sided surface is lit only on the side its normal points to: seen from behind it gets no
// direct light. The notes say its back is black; here it keeps the ambient term, the notes' own
// stand-in for light from other surfaces, which reaches the back as well as the front (so a
// back face reads as dark, not as a hole). A
// two-sided surface is lit on whichever side the viewer is: the normal is turned to face them.
// `front` says whether the viewer is on the normal's side of the geometric surface.
// Returns false when the viewer sees the unlit back of a one-sided surface.
bool phong_orient(inout vec3 N, bool front, bool two_sided) {
    if (front) {
        return true;
    }
    if (two_sided) {
        N = -N;
        return true;
    }
    return false;
}

#endif
