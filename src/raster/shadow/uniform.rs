//! What the shaders read about the shadow maps: `ShadowLightUniform` (src/gpu/abi/records.rs)
//! per light and the layers' matrices, the tail of set 0's `FrameUniforms`.

pub use crate::gpu::abi::ShadowLightUniform;
use crate::gpu::abi::MAX_SHADOW_VIEWS;
use crate::scene::MAX_LIGHTS;

/// A light that casts no shadow.
pub const NO_SHADOW: ShadowLightUniform =
    ShadowLightUniform { info: [-1, 0, 0, 0], params: [0.0; 4], cascade_end: [0.0; 4], cascade_texel: [0.0; 4] };

/// One frame's shadow part of `FrameUniforms`.
#[derive(Clone, Copy, Debug)]
pub struct ShadowUniforms {
    pub lights: [ShadowLightUniform; MAX_LIGHTS],
    /// World → light clip space, per layer (also what the depth passes draw with).
    pub matrices: [[[f32; 4]; 4]; MAX_SHADOW_VIEWS as usize],
}

impl Default for ShadowUniforms {
    /// No light casts a shadow.
    fn default() -> Self {
        Self { lights: [NO_SHADOW; MAX_LIGHTS], matrices: [[[0.0; 4]; 4]; MAX_SHADOW_VIEWS as usize] }
    }
}
