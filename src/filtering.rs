//! Texture filtering, the notes' methods as a material names them: nearest, bilinear, trilinear
//! (mipmapped) and anisotropic, each with or without mipmaps, and the three wrap modes (tiling,
//! mirrored, clamped). No Vulkan here: `gpu::sampler` turns a description into the device's
//! sampler.

use serde::Deserialize;

#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "kebab-case")]
pub enum Filter {
    /// The nearest texel (and the nearest mip level when mipmapped).
    Nearest,
    /// The notes' bilinear interpolation of the four nearest texels; nearest mip level.
    Bilinear,
    /// Bilinear in the two nearest mip levels, then linear between them.
    #[default]
    Trilinear,
    /// Trilinear with up to `anisotropy` samples along the pixel footprint's long axis.
    Anisotropic,
}

#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "kebab-case")]
pub enum Wrap {
    /// Tiling.
    #[default]
    Repeat,
    MirroredRepeat,
    /// Clamp to the edge texel.
    Clamp,
}

/// What a material asks of its sampler.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SamplerDesc {
    pub filter: Filter,
    /// The most samples anisotropic filtering may take (≥ 1); clamped to the device's limit.
    pub anisotropy: f32,
    /// false: sample level 0 only, to show minification aliasing.
    pub mipmaps: bool,
    pub wrap: Wrap,
}

/// The default anisotropy when `filter = "anisotropic"` gives none.
pub const DEFAULT_ANISOTROPY: f32 = 16.0;

impl Default for SamplerDesc {
    fn default() -> Self {
        Self { filter: Filter::default(), anisotropy: DEFAULT_ANISOTROPY, mipmaps: true, wrap: Wrap::default() }
    }
}
