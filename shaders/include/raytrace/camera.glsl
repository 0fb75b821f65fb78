// The camera rays: a pinhole from the raster path's own view and projection (frame.glsl), so
// both methods see one frustum, or a thin lens (Cook et al. 1984), at a shutter time.
#ifndef RAYTRACE_CAMERA_GLSL
#define RAYTRACE_CAMERA_GLSL

#include "math.glsl"
#include "raytrace/sampling.glsl"

// The camera in world space: the view's rows are the right, up and forward axes, and
// proj[0][0] = f/aspect, proj[1][1] = −f with f = cot(fov_y/2).
struct Camera {
    vec3 eye;
    vec3 right;
    vec3 up;
    vec3 forward;
    vec2 focal; // (f/aspect, f)
};

// Read at the top of main, before any branch (the note on read_lights).
Camera read_camera() {
    Camera cam;
    cam.eye = frame.camera_position.xyz;
    cam.right = vec3(frame.view[0][0], frame.view[1][0], frame.view[2][0]);
    cam.up = vec3(frame.view[0][1], frame.view[1][1], frame.view[2][1]);
    cam.forward = vec3(frame.view[0][2], frame.view[1][2], frame.view[2][2]);
    cam.focal = vec2(frame.proj[0][0], -frame.proj[1][1]);
    return cam;
}

// The pinhole ray's direction through sub-pixel position `pixel` of an image of `size` pixels;
// its forward component is 1.
vec3 camera_dir(Camera cam, vec2 pixel, vec2 size) {
    vec2 ndc = vec2(2.0 * pixel.x / size.x - 1.0, 1.0 - 2.0 * pixel.y / size.y);
    return cam.forward + ndc.x / cam.focal.x * cam.right + ndc.y / cam.focal.y * cam.up;
}

// The camera sample's ray o + t·d through `pixel`, and its shutter time (smp.time). For a thin
// lens, a point of the lens disc (uniform: radius R√u, angle 2πv) aimed at where the pinhole ray
// meets the plane of focus, which eye + focus·dir lies on.
void camera_ray(Camera cam, vec2 pixel, vec2 size, inout Sampler smp, out vec3 o, out vec3 d) {
    vec3 eye = cam.eye;
    vec3 dir = camera_dir(cam, pixel, size);
    if (has_feature(VARIANT_MOTION) && pc.shutter_close > pc.shutter_open) {
        smp.time = mix(pc.shutter_open, pc.shutter_close, rnd(smp));
    } else {
        smp.time = pc.shutter_open;
    }
    o = eye;
    d = dir;
    if (has_feature(VARIANT_LENS) && pc.lens_radius > 0.0) {
        vec2 uv = sample_pair(smp, 1u, 0u, 1u);
        float r = pc.lens_radius * sqrt(uv.x);
        float a = TAU * uv.y;
        o = eye + r * cos(a) * cam.right + r * sin(a) * cam.up;
        d = eye + pc.focus_distance * dir - o;
    }
}

#endif
