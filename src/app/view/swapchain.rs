//! The window's swapchain: present modes (FIFO = v-sync, MAILBOX = triple buffering,
//! IMMEDIATE = no v-sync), its images, their output framebuffers over one shared set of
//! attachments ([`Targets`]: depth, MSAA, the HDR image of the post chain), and a
//! render-finished semaphore per image (a semaphore per frame in flight could be reused while
//! the presentation engine still holds it).

use anyhow::{bail, Result};
use ash::vk;

use crate::error::UserError;
use crate::raster::renderer::Renderer;
use crate::raster::targets::Targets;
use crate::vk::convert::{present_mode_name, PresentMode};
use crate::vk::guard::Guard;
use crate::vk::{image::create_view, Check, Device};

pub struct Swapchain {
    pub raw: vk::SwapchainKHR,
    pub images: Vec<vk::Image>,
    views: Vec<vk::ImageView>,
    /// Per image, its output framebuffer (the post pass's with the post chain, else the scene
    /// pass's).
    pub framebuffers: Vec<vk::Framebuffer>,
    pub targets: Targets,
    /// Signalled by the frame's submission, waited on by the present of that image.
    pub render_finished: Vec<vk::Semaphore>,
    pub format: vk::Format,
    pub extent: vk::Extent2D,
    pub present_mode: vk::PresentModeKHR,
    /// Whether images can be copied out (for `--screenshot`).
    pub can_read_back: bool,
    /// Whether images can be copied into (the ray tracer's output).
    pub can_write: bool,
}

/// The sRGB surface format the renderer writes linear light into; the hardware encodes.
pub fn choose_format(device: &Device, surface: vk::SurfaceKHR) -> Result<vk::SurfaceFormatKHR> {
    let loader = device.instance.surface.as_ref().expect("instance made for a window");
    let formats = unsafe { loader.get_physical_device_surface_formats(device.physical, surface) }
        .check("vkGetPhysicalDeviceSurfaceFormatsKHR")?;
    let preferred = [vk::Format::B8G8R8A8_SRGB, vk::Format::R8G8B8A8_SRGB];
    preferred
        .iter()
        .find_map(|&f| {
            formats.iter().copied().find(|s| s.format == f && s.color_space == vk::ColorSpaceKHR::SRGB_NONLINEAR)
        })
        .ok_or_else(|| {
            UserError::Message(format!("the window surface offers no 8-bit sRGB format (offered: {formats:?})")).into()
        })
}

/// The present mode to use for `wanted`: itself if the surface offers it, else FIFO (which
/// every surface must offer), with a message saying so.
pub fn choose_present_mode(
    device: &Device,
    surface: vk::SurfaceKHR,
    wanted: PresentMode,
) -> Result<vk::PresentModeKHR> {
    let loader = device.instance.surface.as_ref().expect("instance made for a window");
    let modes = unsafe { loader.get_physical_device_surface_present_modes(device.physical, surface) }
        .check("vkGetPhysicalDeviceSurfacePresentModesKHR")?;
    if modes.contains(&wanted.to_vk()) {
        Ok(wanted.to_vk())
    } else {
        let offered: Vec<String> = modes.iter().map(|&m| present_mode_name(m)).collect();
        eprintln!(
            "ashlar: the surface does not offer present mode {} (offered: {}); using fifo",
            wanted.name(),
            offered.join(", ")
        );
        Ok(vk::PresentModeKHR::FIFO)
    }
}

impl Swapchain {
    /// Creates (or re-creates, passing the old one) the swapchain for the window's current size.
    /// Returns `None` while the surface has zero area (a minimised window).
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        device: &Device,
        surface: vk::SurfaceKHR,
        format: vk::SurfaceFormatKHR,
        present_mode: vk::PresentModeKHR,
        window_size: vk::Extent2D,
        renderer: &Renderer,
        old: Option<Swapchain>,
    ) -> Result<Option<Self>> {
        let surface_loader = device.instance.surface.as_ref().expect("instance made for a window");
        let loader = device.swapchain_loader.as_ref().expect("device made with a surface");
        let caps = unsafe { surface_loader.get_physical_device_surface_capabilities(device.physical, surface) }
            .check("vkGetPhysicalDeviceSurfaceCapabilitiesKHR")?;
        // u32::MAX means "the surface follows the swapchain": then the window's size decides.
        let extent = if caps.current_extent.width != u32::MAX {
            caps.current_extent
        } else {
            vk::Extent2D {
                width: window_size.width.clamp(caps.min_image_extent.width, caps.max_image_extent.width),
                height: window_size.height.clamp(caps.min_image_extent.height, caps.max_image_extent.height),
            }
        };
        if extent.width == 0 || extent.height == 0 {
            if let Some(old) = old {
                // SAFETY: the caller waited for the device before re-creating (see `recreate`).
                unsafe { old.destroy(device) };
            }
            return Ok(None);
        }

        // One more image than the minimum so the CPU never waits on the presentation engine for
        // one; MAILBOX needs at least three (one shown, one queued, one being drawn).
        let mut count = caps.min_image_count + 1;
        if present_mode == vk::PresentModeKHR::MAILBOX {
            count = count.max(3);
        }
        if caps.max_image_count > 0 {
            count = count.min(caps.max_image_count);
        }
        let can_read_back = caps.supported_usage_flags.contains(vk::ImageUsageFlags::TRANSFER_SRC);
        let can_write = caps.supported_usage_flags.contains(vk::ImageUsageFlags::TRANSFER_DST);
        let mut usage = vk::ImageUsageFlags::COLOR_ATTACHMENT;
        if can_read_back {
            usage |= vk::ImageUsageFlags::TRANSFER_SRC;
        }
        if can_write {
            usage |= vk::ImageUsageFlags::TRANSFER_DST;
        }
        let composite = if caps.supported_composite_alpha.contains(vk::CompositeAlphaFlagsKHR::OPAQUE) {
            vk::CompositeAlphaFlagsKHR::OPAQUE
        } else {
            vk::CompositeAlphaFlagsKHR::INHERIT
        };
        let info = vk::SwapchainCreateInfoKHR::default()
            .surface(surface)
            .min_image_count(count)
            .image_format(format.format)
            .image_color_space(format.color_space)
            .image_extent(extent)
            .image_array_layers(1)
            .image_usage(usage)
            .image_sharing_mode(vk::SharingMode::EXCLUSIVE)
            .pre_transform(caps.current_transform)
            .composite_alpha(composite)
            .present_mode(present_mode)
            .clipped(true)
            .old_swapchain(old.as_ref().map_or(vk::SwapchainKHR::null(), |o| o.raw));
        let raw = unsafe { loader.create_swapchain(&info, None) }.check("vkCreateSwapchainKHR");
        // The old swapchain is retired by the create call; free it whether or not that worked.
        if let Some(old) = old {
            // SAFETY: the device is idle (the caller waited), and the new swapchain does not
            // refer to the old one's images, views or framebuffers.
            unsafe { old.destroy(device) };
        }
        let raw = Guard::new(device, raw?);
        device.name(*raw, "swapchain");
        let images = unsafe { loader.get_swapchain_images(*raw) }.check("vkGetSwapchainImagesKHR")?;
        if images.is_empty() {
            bail!("the swapchain has no images");
        }
        let (raster, post) = (&renderer.raster, renderer.post.as_ref());
        let targets = Guard::new(device, Targets::new(device, "swapchain", raster, post, extent)?);
        let mut views = Guard::new(device, Vec::new());
        let mut framebuffers = Guard::new(device, Vec::new());
        let mut render_finished = Guard::new(device, Vec::new());
        for (i, &image) in images.iter().enumerate() {
            device.name(image, &format!("swapchain image {i}"));
            views.push(create_view(device, image, format.format, vk::ImageAspectFlags::COLOR, 1)?);
            let fb = targets.output_framebuffer(device, raster, post, views[i], extent)?;
            framebuffers.push(fb);
            device.name(fb, &format!("swapchain framebuffer {i}"));
            let sem = unsafe { device.raw.create_semaphore(&vk::SemaphoreCreateInfo::default(), None) }
                .check("vkCreateSemaphore")?;
            render_finished.push(sem);
            device.name(sem, &format!("render finished {i}"));
        }
        crate::verbose!(
            "swapchain: {}×{}, {} images, {}, {:?}",
            extent.width,
            extent.height,
            images.len(),
            present_mode_name(present_mode),
            format.format
        );
        Ok(Some(Self {
            render_finished: render_finished.disarm(),
            framebuffers: framebuffers.disarm(),
            views: views.disarm(),
            targets: targets.disarm(),
            raw: raw.disarm(),
            images,
            format: format.format,
            extent,
            present_mode,
            can_read_back,
            can_write,
        }))
    }

    /// The caller makes sure the GPU no longer uses any of it (device idle).
    /// Frees its Vulkan objects.
    ///
    /// # Safety
    /// No pending submission uses them, and nothing uses them afterwards.
    pub unsafe fn destroy(self, device: &Device) {
        let loader = device.swapchain_loader.as_ref().expect("device made with a surface");
        unsafe {
            for &s in &self.render_finished {
                device.raw.destroy_semaphore(s, None);
            }
            for &fb in &self.framebuffers {
                device.raw.destroy_framebuffer(fb, None);
            }
            for &v in &self.views {
                device.raw.destroy_image_view(v, None);
            }
        }
        self.targets.destroy(device);
        unsafe { loader.destroy_swapchain(self.raw, None) };
    }
}

crate::vk::guard::impl_destroy!(Swapchain);
