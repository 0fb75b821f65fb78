//! Texture samplers as the notes' filtering methods: nearest, bilinear, trilinear (mipmapped) and
//! anisotropic, each with or without mipmaps, and the three wrap modes. A scene creates one
//! sampler per distinct description its materials use.

use anyhow::Result;
use ash::vk;
use serde::Deserialize;

use crate::error::UserError;
use crate::vk::{Check, Device};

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

impl SamplerDesc {
    pub fn label(&self) -> String {
        format!("{:?} {:?} mipmaps={} aniso={}", self.filter, self.wrap, self.mipmaps, self.anisotropy)
    }

    pub fn create(&self, device: &Device) -> Result<vk::Sampler> {
        let (texel, mip) = match self.filter {
            Filter::Nearest => (vk::Filter::NEAREST, vk::SamplerMipmapMode::NEAREST),
            Filter::Bilinear => (vk::Filter::LINEAR, vk::SamplerMipmapMode::NEAREST),
            Filter::Trilinear | Filter::Anisotropic => (vk::Filter::LINEAR, vk::SamplerMipmapMode::LINEAR),
        };
        let address = match self.wrap {
            Wrap::Repeat => vk::SamplerAddressMode::REPEAT,
            Wrap::MirroredRepeat => vk::SamplerAddressMode::MIRRORED_REPEAT,
            Wrap::Clamp => vk::SamplerAddressMode::CLAMP_TO_EDGE,
        };
        let anisotropic = self.filter == Filter::Anisotropic;
        if anisotropic && device.features.sampler_anisotropy == vk::FALSE {
            return Err(UserError::Message(format!(
                "device {:?} lacks the samplerAnisotropy feature needed for filter = \"anisotropic\"",
                device.name_string()
            ))
            .into());
        }
        let max_anisotropy = self.anisotropy.clamp(1.0, device.properties.limits.max_sampler_anisotropy);
        // max_lod = 0 keeps sampling in level 0: the texture still has its mip chain, but the
        // sampler ignores it, which is what "no mipmaps" means for the picture.
        let max_lod = if self.mipmaps { vk::LOD_CLAMP_NONE } else { 0.0 };
        let info = vk::SamplerCreateInfo::default()
            .mag_filter(texel)
            .min_filter(texel)
            .mipmap_mode(mip)
            .address_mode_u(address)
            .address_mode_v(address)
            .address_mode_w(address)
            .anisotropy_enable(anisotropic)
            .max_anisotropy(if anisotropic { max_anisotropy } else { 1.0 })
            .min_lod(0.0)
            .max_lod(max_lod);
        let sampler = unsafe { device.raw.create_sampler(&info, None) }.check("vkCreateSampler")?;
        device.name(sampler, &format!("sampler {}", self.label()));
        Ok(sampler)
    }
}
