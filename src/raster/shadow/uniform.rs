//! What the shaders read about the shadow maps: `ShadowLightUniform` (src/abi/records.rs)
//! per light and the layers' matrices, the tail of set 0's `FrameUniforms`.

use crate::abi::MAX_SHADOW_VIEWS;
pub use crate::abi::{ShadowLightUniform, NO_SHADOW};
use crate::scene::MAX_LIGHTS;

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
