//! The device's samplers: one owner for all of them. A sampler is immutable state that any
//! number of descriptor sets may share, so each distinct description is made once, on first
//! use, and lives until the device is dropped. The key is made of Vulkan values only, so this
//! layer knows nothing of the scene; `crate::gpu::sampler` turns the notes' filters into it.

use std::collections::HashMap;
use std::sync::Mutex;

use anyhow::Result;
use ash::vk;

use super::{inject, Check, Device};

/// What a sampler is: the fields of `VkSamplerCreateInfo` the renderer varies (the rest are
/// Vulkan's defaults: min_lod 0, unnormalized coordinates off).
#[derive(Clone, Copy, Debug)]
pub struct SamplerKey {
    /// Magnification and minification alike.
    pub filter: vk::Filter,
    pub mipmap_mode: vk::SamplerMipmapMode,
    /// u, v and w alike.
    pub address_mode: vk::SamplerAddressMode,
    /// `None`: anisotropic filtering off; `Some(n)`: up to n samples (within the device's limit).
    pub max_anisotropy: Option<f32>,
    /// `vk::LOD_CLAMP_NONE` for the whole mip chain, 0 for level 0 only.
    pub max_lod: f32,
    /// `Some(op)`: a depth-comparison sampler (shadow maps), returning op(reference, texel).
    pub compare: Option<vk::CompareOp>,
    /// What `CLAMP_TO_BORDER` reads outside the image.
    pub border: vk::BorderColor,
}

impl SamplerKey {
    /// A texture sampler: no comparison, Vulkan's default border.
    pub fn texture(
        filter: vk::Filter,
        mipmap_mode: vk::SamplerMipmapMode,
        address_mode: vk::SamplerAddressMode,
        max_anisotropy: Option<f32>,
        max_lod: f32,
    ) -> Self {
        Self { filter, mipmap_mode, address_mode, max_anisotropy, max_lod, compare: None, border: Default::default() }
    }
}

impl SamplerKey {
    /// The key as bits: equal keys make the same sampler, and the f32 fields compare and hash
    /// by their bits (no NaN surprises).
    fn bits(&self) -> (i32, i32, i32, Option<u32>, u32, Option<i32>, i32) {
        (
            self.filter.as_raw(),
            self.mipmap_mode.as_raw(),
            self.address_mode.as_raw(),
            self.max_anisotropy.map(f32::to_bits),
            self.max_lod.to_bits(),
            self.compare.map(|c| c.as_raw()),
            self.border.as_raw(),
        )
    }
}

impl PartialEq for SamplerKey {
    fn eq(&self, other: &Self) -> bool {
        self.bits() == other.bits()
    }
}

impl Eq for SamplerKey {}

impl std::hash::Hash for SamplerKey {
    fn hash<H: std::hash::Hasher>(&self, state: &mut H) {
        self.bits().hash(state);
    }
}

/// The samplers made so far, by key. Held by [`Device`], which frees them before itself.
#[derive(Default)]
pub struct SamplerCache {
    samplers: Mutex<HashMap<SamplerKey, vk::Sampler>>,
}

impl SamplerCache {
    fn lock(&self) -> std::sync::MutexGuard<'_, HashMap<SamplerKey, vk::Sampler>> {
        // A poisoned lock means a panic elsewhere; the map itself is still sound.
        self.samplers.lock().unwrap_or_else(|e| e.into_inner())
    }

    /// Frees every sampler.
    ///
    /// # Safety
    /// `device` made them, the GPU is done with every descriptor set that refers to them, and
    /// nothing uses them afterwards.
    pub(super) unsafe fn destroy(&self, device: &ash::Device) {
        for (_, s) in self.lock().drain() {
            // SAFETY: the caller's contract.
            unsafe { device.destroy_sampler(s, None) };
        }
    }
}

impl Device {
    /// How many distinct samplers the device holds.
    pub fn sampler_count(&self) -> usize {
        self.samplers.lock().len()
    }

    /// The sampler for `key`, made on first use and freed with the device (callers never free it).
    pub fn sampler(&self, key: &SamplerKey) -> Result<vk::Sampler> {
        let mut samplers = self.samplers.lock();
        if let Some(&s) = samplers.get(key) {
            return Ok(s);
        }
        let anisotropy = key.max_anisotropy.map(|a| a.clamp(1.0, self.properties.limits.max_sampler_anisotropy));
        let info = vk::SamplerCreateInfo::default()
            .mag_filter(key.filter)
            .min_filter(key.filter)
            .mipmap_mode(key.mipmap_mode)
            .address_mode_u(key.address_mode)
            .address_mode_v(key.address_mode)
            .address_mode_w(key.address_mode)
            .anisotropy_enable(anisotropy.is_some())
            .max_anisotropy(anisotropy.unwrap_or(1.0))
            .compare_enable(key.compare.is_some())
            .compare_op(key.compare.unwrap_or(vk::CompareOp::NEVER))
            .border_color(key.border)
            .min_lod(0.0)
            .max_lod(key.max_lod);
        // The cache, not the caller, owns it: not counted as an object the caller must free.
        inject::before("vkCreateSampler")?;
        // SAFETY: `self.raw` is a live device and `info` a valid create info (anisotropy only
        // where the caller checked the feature: `crate::gpu::sampler` does).
        let sampler = unsafe { self.raw.create_sampler(&info, None) }.check("vkCreateSampler")?;
        self.name(sampler, &format!("sampler {key:?}"));
        samplers.insert(*key, sampler);
        Ok(sampler)
    }
}
