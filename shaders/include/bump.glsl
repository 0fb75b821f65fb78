// Bump mapping as a surface gradient (Mikkelsen 2010, "Bump mapping unparametrized surfaces on
// the GPU"), one implementation for both renderers: for two directions a, b across the surface,
// with ∂P/∂a, ∂P/∂b the position's and ∂h/∂a, ∂h/∂b the height's derivatives along them,
//   N' = normalize(|det| N − sign(det) (∂h/∂a R1 + ∂h/∂b R2)),
//   R1 = ∂P/∂b × N, R2 = N × ∂P/∂a, det = ∂P/∂a · R1.
// The rasterizer takes a, b = the screen's x and y (dFdx, dFdy: no tangent frame needed), the
// ray tracer the texture coordinates u, v (its hits have no neighbours to difference with).
#ifndef BUMP_GLSL
#define BUMP_GLSL

vec3 surface_gradient_bump(vec3 N, vec3 dpda, vec3 dpdb, float dhda, float dhdb) {
    vec3 r1 = cross(dpdb, N), r2 = cross(N, dpda);
    float det = dot(dpda, r1);
    vec3 grad = sign(det) * (dhda * r1 + dhdb * r2);
    return normalize(abs(det) * N - grad);
}

#endif
