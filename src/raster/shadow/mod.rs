//! Shadow maps for the rasterizer: a depth-only pass from each light that has `shadows` on,
//! into the layers of one depth array, sampled by the mesh fragment stage through a comparison
//! sampler (shaders/include/shadow.glsl).
//!
//! - `fit`: where each map looks from (directional: orthographic, fitted to the scene inside the
//!   camera's view, split into cascades; point and area lights: six perspective cube faces).
//! - `uniform`: what the shaders read about each light's maps (part of set 0's `Frame`).
//! - `resolution`: how many texels and cascades the maps get (`auto`: a texel per pixel).
//! - `pass`: the GPU side (render pass, pipeline, image, samplers) and the recording.
//! - `show`: `--show shadow-map`, the maps drawn as the picture.
//! - `measure`: acne and light leaks against the ray tracer's shadows (tests and the study).

pub mod fit;
pub mod measure;
pub mod pass;
pub mod resolution;
pub mod show;
pub mod uniform;

pub use pass::ShadowPass;

/// `--shadow-filter`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, clap::ValueEnum)]
pub enum ShadowFilter {
    /// One comparison per pixel, nearest texel: the map's texels show as stairs.
    Hard,
    /// Percentage-closer filtering: n×n bilinear comparisons (`--shadow-kernel`).
    #[default]
    Pcf,
    /// Percentage-closer soft shadows: a penumbra as wide as an area light makes it (other
    /// lights have no width, and get PCF).
    Pcss,
}

impl ShadowFilter {
    pub fn abi(self) -> i32 {
        match self {
            ShadowFilter::Hard => crate::abi::SHADOW_HARD,
            ShadowFilter::Pcf => crate::abi::SHADOW_PCF,
            ShadowFilter::Pcss => crate::abi::SHADOW_PCSS,
        }
    }
}

/// The shadow switches (`--shadows`, `--shadow-*`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShadowOptions {
    /// `--shadows off` turns every light's `shadows` off.
    pub enabled: bool,
    pub filter: ShadowFilter,
    /// Texels along each side of every map (None: `auto`, from the screen: src/raster/shadow/resolution.rs).
    pub resolution: Option<u32>,
    /// PCF's n (n×n taps), odd.
    pub kernel: u32,
    /// A directional light's cascades (1..=4; None: `auto`, chosen with an `auto` resolution,
    /// one with a forced one).
    pub cascades: Option<u32>,
    /// vkCmdSetDepthBias's constant factor (in units of the depth format's resolution).
    pub constant_bias: f32,
    /// vkCmdSetDepthBias's slope factor (× the triangle's depth slope in the map).
    pub slope_bias: f32,
    /// The normal offset, in texels of the map at the receiver (× sin θ).
    pub normal_offset: f32,
    /// PCSS's blocker search stops early where a sparse subset of it agrees (shadow.glsl's
    /// `SHADOW_EARLY`).
    pub pcss_early: bool,
}

impl Default for ShadowOptions {
    fn default() -> Self {
        Self {
            enabled: true,
            filter: ShadowFilter::Pcf,
            resolution: None,
            kernel: 3,
            cascades: None,
            constant_bias: 2.0,
            slope_bias: 1.5,
            normal_offset: 1.0,
            pcss_early: true,
        }
    }
}

impl ShadowOptions {
    /// No light casts a shadow.
    pub fn off() -> Self {
        Self { enabled: false, ..Self::default() }
    }
}
