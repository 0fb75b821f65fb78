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

    /// Under reverse-Z a surface at distance d stores depth near / d, a 32-bit float: past
    /// near / f32::MIN_POSITIVE it is below the smallest normal float, flushes to 0 (the
    /// background's depth) and vanishes. An error naming `[camera] near` when the farthest
    /// corner of the scene's `bounds` lies there.
    pub fn check_near(
        self,
        scene: &crate::scene::Scene,
        bounds: &crate::raster::shadow::fit::Bounds,
    ) -> Result<(), UserError> {
        // In f64: the distances of far-flung scenes overflow f32 when squared.
        let farthest = bounds.corners().iter().map(|c| c.as_dvec3().distance(scene.camera.eye)).fold(0.0, f64::max);
        let near = scene.camera.near;
        if self.reverse_z && !bounds.is_empty() && near < farthest * f32::MIN_POSITIVE as f64 {
            return Err(UserError::Message(format!(
                "{}: [camera] near = {near:e}: the farthest surface, {farthest:.3e} away, would have depth near / distance = {:.3e}, below the smallest normal 32-bit float, and vanish; near must be at least {:.3e} here",
                scene.origin,
                near / farthest,
                farthest * f32::MIN_POSITIVE as f64
            )));
        }
        Ok(())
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
