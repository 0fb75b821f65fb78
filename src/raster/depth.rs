//! The z-buffer. Default: D32_SFLOAT with reverse-Z (clear to 0, keep the GREATER depth), paired
//! with the infinite-far projection in `geometry/camera.rs`. `--depth-format` and `--reverse-z off` give
//! the fixed-point formats and the standard mapping (clear to 1, keep the LESS depth, finite
//! far plane), so that z-fighting at distance can be shown and measured.

use anyhow::Result;

use crate::error::UserError;
use crate::vk::image::ImageDesc;
use crate::vk::types as vk;
use crate::vk::{Device, Image};

#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, clap::ValueEnum)]
pub enum DepthFormat {
    /// 16-bit fixed point.
    D16,
    /// 24-bit fixed point (X8_D24_UNORM_PACK32).
    D24,
    /// 32-bit float.
    #[default]
    D32f,
}

impl DepthFormat {
    pub fn vk(self) -> vk::Format {
        match self {
            Self::D16 => vk::Format::D16_UNORM,
            Self::D24 => vk::Format::X8_D24_UNORM_PACK32,
            Self::D32f => vk::Format::D32_SFLOAT,
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct DepthMode {
    pub format: DepthFormat,
    pub reverse_z: bool,
}

impl Default for DepthMode {
    fn default() -> Self {
        Self { format: DepthFormat::D32f, reverse_z: true }
    }
}

impl DepthMode {
    /// Reverse-Z: the far plane (at infinity) is 0; standard: the far plane is 1.
    pub fn clear(self) -> f32 {
        if self.reverse_z {
            0.0
        } else {
            1.0
        }
    }

    /// Nearer is larger under reverse-Z, smaller under the standard mapping.
    pub fn compare(self) -> vk::CompareOp {
        if self.reverse_z {
            vk::CompareOp::GREATER
        } else {
            vk::CompareOp::LESS
        }
    }

    /// An error naming the format when the device cannot use it as a depth attachment.
    pub fn check(self, device: &Device) -> Result<(), UserError> {
        let format = self.format.vk();
        let props = device.format_properties(format);
        if !props.optimal_tiling_features.contains(vk::FormatFeatureFlags::DEPTH_STENCIL_ATTACHMENT) {
            return Err(UserError::Message(format!(
                "device {:?} cannot use {format:?} as a depth attachment (--depth-format {:?})",
                device.name_string(),
                self.format
            )));
        }
        Ok(())
    }
}

/// The depth buffer, with as many samples per pixel as the colour target it pairs with.
pub fn depth_image(
    device: &Device,
    name: &str,
    extent: vk::Extent2D,
    mode: DepthMode,
    samples: vk::SampleCountFlags,
) -> Result<Image> {
    mode.check(device)?;
    Image::new(
        device,
        &ImageDesc {
            aspect: vk::ImageAspectFlags::DEPTH,
            samples,
            ..ImageDesc::new(name, mode.format.vk(), extent, vk::ImageUsageFlags::DEPTH_STENCIL_ATTACHMENT)
        },
    )
}
