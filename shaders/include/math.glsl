// Constants and small helpers that more than one shader concern needs, one definition of each.
#ifndef MATH_GLSL
#define MATH_GLSL

#define PI 3.14159265359
#define TAU 6.28318530718

// u = 2⁻²⁴, the unit roundoff of f32 (round to nearest): a rounded operation's relative error is
// at most u.
#define UNIT_ROUNDOFF 5.9604645e-8
// 2⁻²³, the distance from 1 to the next f32.
#define FLOAT_EPSILON 1.1920929e-7

// γ_n = n·u / (1 − n·u): a bound on the relative error of n rounded f32 operations (Higham,
// "Accuracy and Stability of Numerical Algorithms", 2nd ed., §3.1; PBRT 3rd ed. §3.9.1).
float gamma_n(float n) {
    const float u = UNIT_ROUNDOFF;
    return n * u / (1.0 - n * u);
}

// The index (0, 1, 2) of the largest component.
int max_axis(vec3 v) {
    return (v.x >= v.y && v.x >= v.z) ? 0 : (v.y >= v.z ? 1 : 2);
}

// The 2D projection that drops axis `drop` (keeps the projected area largest).
vec2 drop_axis(vec3 v, int drop) {
    return drop == 0 ? v.yz : (drop == 1 ? v.zx : v.xy);
}

// Two unit vectors completing unit n to an orthonormal basis (scene::basis: Duff et al.,
// "Building an Orthonormal Basis, Revisited", JCGT 6(1), 2017).
void basis(vec3 n, out vec3 b1, out vec3 b2) {
    float sign = n.z >= 0.0 ? 1.0 : -1.0;
    float a = -1.0 / (sign + n.z);
    float b = n.x * n.y * a;
    b1 = vec3(1.0 + sign * n.x * n.x * a, sign * b, -sign * n.x);
    b2 = vec3(b, sign + n.y * n.y * a, -n.y);
}

#endif
