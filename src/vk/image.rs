//! Images, their views and memory (layout transitions are [`super::barrier`]'s).

use anyhow::Result;
use ash::vk;
use gpu_allocator::vulkan::Allocation;
use gpu_allocator::MemoryLocation;

use super::buffer::allocate;
use super::guard::{destroy_in_order, Guard};
use super::{inject, Check, Device};

pub struct ImageDesc<'a> {
    pub name: &'a str,
    pub format: vk::Format,
    pub extent: vk::Extent2D,
    pub usage: vk::ImageUsageFlags,
    pub aspect: vk::ImageAspectFlags,
    pub mip_levels: u32,
    pub samples: vk::SampleCountFlags,
    /// Six layers viewed as a cube map (environment mapping) instead of one 2D layer.
    pub cube: bool,
    /// Array layers (without `cube`); `view` shows layer 0, other views are the caller's.
    pub layers: u32,
}

impl<'a> ImageDesc<'a> {
    pub fn new(name: &'a str, format: vk::Format, extent: vk::Extent2D, usage: vk::ImageUsageFlags) -> Self {
        Self {
            name,
            format,
            extent,
            usage,
            aspect: vk::ImageAspectFlags::COLOR,
            mip_levels: 1,
            samples: vk::SampleCountFlags::TYPE_1,
            cube: false,
            layers: 1,
        }
    }
}

pub struct Image {
    pub raw: vk::Image,
    pub view: vk::ImageView,
    pub format: vk::Format,
    pub extent: vk::Extent2D,
    pub mip_levels: u32,
    pub aspect: vk::ImageAspectFlags,
    allocation: Allocation,
}

destroy_in_order!(Image { view, raw, allocation } without { format, extent, mip_levels, aspect });

impl Image {
    pub fn new(device: &Device, desc: &ImageDesc) -> Result<Self> {
        let info = vk::ImageCreateInfo::default()
            .image_type(vk::ImageType::TYPE_2D)
            .format(desc.format)
            .extent(vk::Extent3D { width: desc.extent.width, height: desc.extent.height, depth: 1 })
            .mip_levels(desc.mip_levels)
            .array_layers(if desc.cube { 6 } else { desc.layers.max(1) })
            .flags(if desc.cube { vk::ImageCreateFlags::CUBE_COMPATIBLE } else { vk::ImageCreateFlags::empty() })
            .samples(desc.samples)
            .tiling(vk::ImageTiling::OPTIMAL)
            .usage(desc.usage)
            .sharing_mode(vk::SharingMode::EXCLUSIVE)
            .initial_layout(vk::ImageLayout::UNDEFINED);
        // SAFETY: a valid create info on a live device.
        let raw =
            Guard::new(device, inject::make("vkCreateImage", || unsafe { device.raw.create_image(&info, None) })?);
        // SAFETY: `raw` is alive.
        let requirements = unsafe { device.raw.get_image_memory_requirements(*raw) };
        let allocation = Guard::new(device, allocate(device, desc.name, requirements, MemoryLocation::GpuOnly, false)?);
        // SAFETY: the memory was allocated for `raw`'s requirements and is bound once.
        unsafe { device.raw.bind_image_memory(*raw, allocation.memory(), allocation.offset()) }
            .check("vkBindImageMemory")?;
        let (view_type, layers) =
            if desc.cube { (vk::ImageViewType::CUBE, 6) } else { (vk::ImageViewType::TYPE_2D, 1) };
        let range = vk::ImageSubresourceRange {
            aspect_mask: desc.aspect,
            base_mip_level: 0,
            level_count: desc.mip_levels,
            base_array_layer: 0,
            layer_count: layers,
        };
        let view = create_view(device, *raw, view_type, desc.format, range)?;
        device.name(*raw, desc.name);
        device.name(view, &format!("{} view", desc.name));
        // The view is the last object made: nothing can fail after it, so it needs no guard.
        Ok(Self {
            raw: raw.disarm(),
            view,
            format: desc.format,
            extent: desc.extent,
            mip_levels: desc.mip_levels,
            aspect: desc.aspect,
            allocation: allocation.disarm(),
        })
    }

    pub fn full_range(&self) -> vk::ImageSubresourceRange {
        vk::ImageSubresourceRange {
            aspect_mask: self.aspect,
            base_mip_level: 0,
            level_count: self.mip_levels,
            base_array_layer: 0,
            layer_count: 1,
        }
    }
}

/// A view of `range` of `image` (a swapchain image's, a cube's, one layer of an array's).
pub fn create_view(
    device: &Device,
    image: vk::Image,
    view_type: vk::ImageViewType,
    format: vk::Format,
    range: vk::ImageSubresourceRange,
) -> Result<vk::ImageView> {
    let info =
        vk::ImageViewCreateInfo::default().image(image).view_type(view_type).format(format).subresource_range(range);
    // SAFETY: a valid create info on a live device; the image is alive and the range within it.
    Ok(inject::make("vkCreateImageView", || unsafe { device.raw.create_image_view(&info, None) })?)
}

/// The colour aspect of mip level 0, layer 0: the whole of a swapchain or render-target image.
pub const COLOR_RANGE: vk::ImageSubresourceRange = vk::ImageSubresourceRange {
    aspect_mask: vk::ImageAspectFlags::COLOR,
    base_mip_level: 0,
    level_count: 1,
    base_array_layer: 0,
    layer_count: 1,
};

/// The colour aspect of one mip level of layer 0, for copies and blits.
pub fn color_layers(mip_level: u32) -> vk::ImageSubresourceLayers {
    vk::ImageSubresourceLayers {
        aspect_mask: vk::ImageAspectFlags::COLOR,
        mip_level,
        base_array_layer: 0,
        layer_count: 1,
    }
}
