// The ray tracer's scene and the queries on it, as rays.comp and trace.comp use them: the
// bindings and the kernel's constants, the records, the closest hit and shadow transmittance,
// and the surface at a hit.
#ifndef RAYTRACE_SCENE_GLSL
#define RAYTRACE_SCENE_GLSL

#include "raytrace/bindings.glsl"
#include "raytrace/records.glsl"
#include "raytrace/traversal.glsl"
#include "raytrace/surface.glsl"

#endif
