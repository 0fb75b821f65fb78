#version 450
// The mesh fragment stage of materials that reflect or refract the environment cube map.
#define ENVIRONMENT
#include "mesh_frag.glsl"
