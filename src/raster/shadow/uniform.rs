//! What the shaders read about the shadow maps: `ShadowLight` and the layers' matrices, the
//! tail of set 0's `Frame` (shaders/include/frame.glsl, std140).

use crate::gpu::abi::MAX_SHADOW_VIEWS;
use crate::scene::MAX_LIGHTS;

/// `ShadowLight` in shaders/include/frame.glsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
pub struct ShadowLightUniform {
    /// First layer (< 0: no shadow), layers, filter (SHADOW_*), PCF kernel width.
    pub info: [i32; 4],
    /// Normal offset in texels, light radius (PCSS), a texel's world size at unit distance
    /// (point lights), the faces' near plane (point lights).
    pub params: [f32; 4],
    /// Directional: where each cascade ends (view distance). Point: x is the faces' far plane.
    pub cascade_end: [f32; 4],
    /// Directional: a texel's world size in each cascade.
    pub cascade_texel: [f32; 4],
}

impl ShadowLightUniform {
    /// A light that casts no shadow.
    pub const NONE: Self =
        Self { info: [-1, 0, 0, 0], params: [0.0; 4], cascade_end: [0.0; 4], cascade_texel: [0.0; 4] };
}

/// The shadow part of `Frame`.
#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
pub struct ShadowUniforms {
    pub lights: [ShadowLightUniform; MAX_LIGHTS],
    /// World → light clip space, per layer.
    pub matrices: [[[f32; 4]; 4]; MAX_SHADOW_VIEWS as usize],
}

impl Default for ShadowUniforms {
    /// No light casts a shadow (what the ray tracer's copy of `Frame` carries).
    fn default() -> Self {
        Self { lights: [ShadowLightUniform::NONE; MAX_LIGHTS], matrices: [[[0.0; 4]; 4]; MAX_SHADOW_VIEWS as usize] }
    }
}
