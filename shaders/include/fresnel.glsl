// The Fresnel reflectance of a dielectric interface, shared by the ray tracer
// (raytrace/ray_tree.glsl) and the rasterizer's environment mapping (mesh_frag.glsl), so that
// both weigh reflection and refraction alike.
#ifndef FRESNEL_GLSL
#define FRESNEL_GLSL

// Fresnel: the exact dielectric equations (unpolarised: the mean of the s and p
// reflectances), so that an interface of equal indices reflects exactly nothing, which Schlick's
// approximation does not ((1 − cos θ)⁵ stays). cos_i ≥ 0 on the incident side, eta = n_i / n_t.
// Returns 1 for total internal reflection.
float fresnel_dielectric(float cos_i, float eta, out float cos_t) {
    float sin2_t = eta * eta * max(0.0, 1.0 - cos_i * cos_i);
    if (sin2_t >= 1.0) {
        cos_t = 0.0;
        return 1.0;
    }
    cos_t = sqrt(1.0 - sin2_t);
    // With n_i = eta·n_t: r_s = (eta cos_i − cos_t)/(eta cos_i + cos_t), r_p = (cos_i − eta cos_t)/(cos_i + eta cos_t).
    float rs = (eta * cos_i - cos_t) / (eta * cos_i + cos_t);
    float rp = (cos_i - eta * cos_t) / (cos_i + eta * cos_t);
    return 0.5 * (rs * rs + rp * rp);
}

#endif
