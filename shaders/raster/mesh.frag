#version 450
// The mesh fragment stage without environment mapping (mesh_frag.glsl).
#include "mesh_frag.glsl"
