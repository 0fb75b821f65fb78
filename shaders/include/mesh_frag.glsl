// The fragment stage of every shading model, in linear light (the sRGB colour attachment
// encodes on write): I = texel·(I_a k_a + Σ diffuse) + Σ specular, the texture standing in for
// k_a and k_d. Compiled twice: mesh.frag, and mesh_env.frag with ENVIRONMENT defined for the
// materials that reflect or refract the environment cube map (set 2), so that only their
// pipelines need it bound.
#include "mesh_interface.glsl"
#include "bump.glsl"
#ifdef ENVIRONMENT
#include "fresnel.glsl"
layout(set = 2, binding = 0) uniform samplerCube environment;
#endif

layout(set = 1, binding = 1) uniform sampler2D albedo;

layout(location = 0) in vec3 in_world;
layout(location = 1) in vec3 in_normal;
// In the material's texture already (material_uv in mesh.vert).
layout(location = 2) in vec2 in_uv;
layout(location = 3) in vec3 in_front_diffuse;
layout(location = 4) in vec3 in_front_specular;
layout(location = 5) in vec3 in_back_diffuse;
layout(location = 6) in vec3 in_back_specular;
layout(location = 7) in vec4 in_tangent;

layout(location = 0) out vec4 out_color;

// Bump mapping without tangents (bump.glsl): the surface gradient from screen-space derivatives
// of the position and of the height h, so it works on any mesh with texture coordinates.
vec3 bump(vec3 N) {
    float h = material.displacement.y * texture(height_map, in_uv).r;
    return surface_gradient_bump(N, dFdx(in_world), dFdy(in_world), dFdx(h), dFdy(h));
}

#ifdef ENVIRONMENT
// Environment mapping with the ray tracer's mix (radiance, raytrace/ray_tree.glsl):
//   I = (1 − k_t)·local + (k_r + k_t F)·env(R) + k_t (1 − F)·env(T)
// R = reflect(−V, N), T = refract(−V, N, η) with η = 1/ior entering (front) and ior leaving, F
// the exact dielectric Fresnel reflectance (fresnel.glsl; 1 under total internal reflection, so
// the refracted term vanishes there). The cube map stands in for everything the ray would hit:
// one lookup per direction, no second interface (a refracting sphere shows the environment
// bent once, not through both of its surfaces as the ray tracer does).
vec3 environment_mix(vec3 local, vec3 N, vec3 V, bool front) {
    float kr = material.environment.x;
    float kt = material.environment.y;
    float eta = front ? 1.0 / material.environment.z : material.environment.z;
    vec3 n = dot(N, V) < 0.0 ? -N : N;
    vec3 R = reflect(-V, n);
    vec3 reflected = texture(environment, R).rgb;
    float F = 0.0;
    vec3 refracted = vec3(0.0);
    // kt is the material's, the same over the draw: uniform control flow for the lookup.
    if (kt > 0.0) {
        float cos_t;
        F = fresnel_dielectric(max(dot(n, V), 0.0), eta, cos_t);
        // Under total internal reflection refract() gives 0 (and F = 1): look along R instead.
        refracted = texture(environment, F < 1.0 ? refract(-V, n, eta) : R).rgb;
    }
    return (1.0 - kt) * local + (kr + kt * F) * reflected + kt * (1.0 - F) * refracted;
}
#endif

// Tangent-space normal mapping: the texel's RGB in [0, 1] as a normal in [−1, 1]³ in the frame
// (T, B, N) of the MikkTSpace tangent, B = w (N × T) along increasing v. Green points up in the
// image (the OpenGL convention most bakers use), and v grows downwards here, so it weighs −B.
// T is re-orthogonalised against the interpolated N (Gram-Schmidt) as MikkTSpace expects.
vec3 normal_mapped(vec3 N) {
    vec3 t = texture(height_map, in_uv).rgb * 2.0 - 1.0;
    vec3 T = in_tangent.xyz - N * dot(N, in_tangent.xyz);
    if (dot(T, T) < 1e-12) {
        return N;
    }
    T = normalize(T);
    vec3 B = in_tangent.w * cross(N, T);
    return normalize(t.x * T - t.y * B + t.z * N);
}

void main() {
    vec3 texel = TEXTURED ? texture(albedo, in_uv).rgb : vec3(1.0);
    PhongMaterial m = draw_material();
    bool front = gl_FrontFacing != MIRRORED;

    vec3 diffuse, specular;
    // The shading normal, before it is turned to the viewer (Gouraud: the interpolated one).
    vec3 N = normalize(in_normal);
    vec3 V = normalize(frame.camera_position.xyz - in_world);
    if (SHADING == SHADING_GOURAUD) {
        // Interpolated colours (the notes' Gouraud shading): nothing is lit here.
        diffuse = front ? in_front_diffuse : in_back_diffuse;
        specular = front ? in_front_specular : in_back_specular;
    } else {
        if (SHADING == SHADING_FLAT) {
            // One normal per face: dFdx and dFdy of the world position are two tangents of the
            // triangle's plane (exact, since the position is affine on it), so their cross
            // product is the face normal. Its sign depends on the screen orientation; turn it to
            // the side the mesh's normals point to.
            N = normalize(cross(dFdx(in_world), dFdy(in_world)));
            N = dot(N, in_normal) < 0.0 ? -N : N;
        }
        if (SURFACE == SURFACE_BUMP) {
            N = bump(N);
        } else if (SURFACE == SURFACE_NORMAL_MAP) {
            N = normal_mapped(N);
        }
        vec3 Nlit = N;
        bool lit = phong_orient(Nlit, front, MATERIAL_TWO_SIDED);
        light_sum(m, in_world, Nlit, V, lit, diffuse, specular);
    }
    vec3 local = texel * (phong_ambient(m, SCENE_AMBIENT) + diffuse) + specular;
#ifdef ENVIRONMENT
    local = environment_mix(local, N, V, front);
#endif
    out_color = vec4(local, 1.0);
    if (SHOW == SHOW_NORMALS) {
        // The interpolated normal, x y z in [−1, 1] as r g b in [0, 1] (the colour attachment
        // is sRGB, so decode first to store these values themselves).
        vec3 n = normalize(in_normal) * 0.5 + 0.5;
        out_color = vec4(pow(n, vec3(2.2)), 1.0);
    } else if (SHOW == SHOW_DEPTH) {
        // Both projections store d = P[2][2] + P[3][2] / z, so z = P[3][2] / (d − P[2][2]).
        // Shown on a log scale, white at the near plane to black at 1000× its distance.
        float z = frame.proj[3][2] / (gl_FragCoord.z - frame.proj[2][2]);
        float near = frame.proj[2][2] == 0.0 ? frame.proj[3][2] : -frame.proj[3][2] / frame.proj[2][2];
        float g = 1.0 - clamp(log(z / near) / log(1000.0), 0.0, 1.0);
        out_color = vec4(vec3(pow(g, 2.2)), 1.0);
    }
}
