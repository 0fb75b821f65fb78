//! The notes' filtering methods ([`crate::filtering`]) as keys of the device's sampler cache
//! ([`crate::vk::samplers`]), which makes one sampler per distinct key.

use anyhow::Result;

use crate::filtering::{Filter, SamplerDesc, Wrap};
use crate::vk::samplers::SamplerKey;
use crate::vk::types as vk;
use crate::vk::Device;

impl SamplerDesc {
    /// The device's sampler key for this description. Where the device cannot filter
    /// anisotropically it filters trilinearly: the same mip chain, blurrier at grazing angles, an
    /// honest stand-in for a quality setting (the scene's loader says so once, naming the feature).
    pub fn key(&self, device: &Device) -> Result<SamplerKey> {
        let (filter, mipmap_mode) = match self.filter {
            Filter::Nearest => (vk::Filter::NEAREST, vk::SamplerMipmapMode::NEAREST),
            Filter::Bilinear => (vk::Filter::LINEAR, vk::SamplerMipmapMode::NEAREST),
            Filter::Trilinear | Filter::Anisotropic => (vk::Filter::LINEAR, vk::SamplerMipmapMode::LINEAR),
        };
        let address_mode = match self.wrap {
            Wrap::Repeat => vk::SamplerAddressMode::REPEAT,
            Wrap::MirroredRepeat => vk::SamplerAddressMode::MIRRORED_REPEAT,
            Wrap::Clamp => vk::SamplerAddressMode::CLAMP_TO_EDGE,
        };
        let anisotropic = self.filter == Filter::Anisotropic && device.features.sampler_anisotropy == vk::TRUE;
        // Clamped here, not only at creation, so that two asks above the device's limit share one.
        let max_anisotropy =
            anisotropic.then(|| self.anisotropy.clamp(1.0, device.properties.limits.max_sampler_anisotropy));
        // max_lod = 0 keeps sampling in level 0: the texture still has its mip chain, but the
        // sampler ignores it, which is what "no mipmaps" means for the picture.
        let max_lod = if self.mipmaps { vk::LOD_CLAMP_NONE } else { 0.0 };
        Ok(SamplerKey::texture(filter, mipmap_mode, address_mode, max_anisotropy, max_lod))
    }

    /// The device's sampler for this description (shared, freed with the device).
    pub fn sampler(&self, device: &Device) -> Result<vk::Sampler> {
        device.sampler(&self.key(device)?)
    }
}
