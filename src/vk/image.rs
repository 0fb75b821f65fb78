//! Images, their views and memory (layout transitions are [`super::barrier`]'s).

use anyhow::{Context as _, Result};
use ash::vk;
use gpu_allocator::vulkan::{Allocation, AllocationCreateDesc, AllocationScheme};
use gpu_allocator::MemoryLocation;

use super::guard::{Destroy, Guard};
use super::{Check, Device};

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
    allocation: Option<Allocation>,
}

impl Image {
    pub fn new(device: &Device, desc: &ImageDesc) -> Result<Self> {
        let info = vk::ImageCreateInfo::default()
            .image_type(vk::ImageType::TYPE_2D)
            .format(desc.format)
            .extent(vk::Extent3D { width: desc.extent.width, height: desc.extent.height, depth: 1 })
            .mip_levels(desc.mip_levels)
            .array_layers(if desc.cube { 6 } else { 1 })
            .flags(if desc.cube { vk::ImageCreateFlags::CUBE_COMPATIBLE } else { vk::ImageCreateFlags::empty() })
            .samples(desc.samples)
            .tiling(vk::ImageTiling::OPTIMAL)
            .usage(desc.usage)
            .sharing_mode(vk::SharingMode::EXCLUSIVE)
            .initial_layout(vk::ImageLayout::UNDEFINED);
        // SAFETY: a valid create info on a live device.
        let raw = Guard::new(device, unsafe { device.raw.create_image(&info, None) }.check("vkCreateImage")?);
        // SAFETY: `raw` is alive.
        let requirements = unsafe { device.raw.get_image_memory_requirements(*raw) };
        let allocation = device
            .allocator()
            .allocate(&AllocationCreateDesc {
                name: desc.name,
                requirements,
                location: MemoryLocation::GpuOnly,
                linear: false,
                allocation_scheme: AllocationScheme::GpuAllocatorManaged,
            })
            .with_context(|| format!("allocating image {:?}", desc.name))?;
        let allocation = Guard::new(device, allocation);
        // SAFETY: the memory was allocated for `raw`'s requirements and is bound once.
        unsafe { device.raw.bind_image_memory(*raw, allocation.memory(), allocation.offset()) }
            .check("vkBindImageMemory")?;
        let view = if desc.cube {
            create_cube_view(device, *raw, desc.format, desc.mip_levels)?
        } else {
            create_view(device, *raw, desc.format, desc.aspect, desc.mip_levels)?
        };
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
            allocation: Some(allocation.disarm()),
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

    /// Frees the view, the image and its memory.
    ///
    /// # Safety
    /// No pending submission uses the image, and nothing uses it afterwards.
    pub unsafe fn destroy(mut self, device: &Device) {
        // SAFETY: the caller's contract; the view and image are this object's own.
        unsafe {
            device.raw.destroy_image_view(self.view, None);
            device.raw.destroy_image(self.raw, None);
        }
        if let Some(a) = self.allocation.take() {
            // SAFETY: the image that used the memory is gone.
            unsafe { a.destroy(device) };
        }
    }
}

pub fn create_view(
    device: &Device,
    image: vk::Image,
    format: vk::Format,
    aspect: vk::ImageAspectFlags,
    mip_levels: u32,
) -> Result<vk::ImageView> {
    let info = vk::ImageViewCreateInfo::default()
        .image(image)
        .view_type(vk::ImageViewType::TYPE_2D)
        .format(format)
        .subresource_range(vk::ImageSubresourceRange {
            aspect_mask: aspect,
            base_mip_level: 0,
            level_count: mip_levels,
            base_array_layer: 0,
            layer_count: 1,
        });
    Ok(unsafe { device.raw.create_image_view(&info, None) }.check("vkCreateImageView")?)
}

/// A cube view of the six layers of a CUBE_COMPATIBLE colour image.
pub fn create_cube_view(
    device: &Device,
    image: vk::Image,
    format: vk::Format,
    mip_levels: u32,
) -> Result<vk::ImageView> {
    let info = vk::ImageViewCreateInfo::default()
        .image(image)
        .view_type(vk::ImageViewType::CUBE)
        .format(format)
        .subresource_range(vk::ImageSubresourceRange {
            aspect_mask: vk::ImageAspectFlags::COLOR,
            base_mip_level: 0,
            level_count: mip_levels,
            base_array_layer: 0,
            layer_count: 6,
        });
    Ok(unsafe { device.raw.create_image_view(&info, None) }.check("vkCreateImageView")?)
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
