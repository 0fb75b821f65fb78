//! The window's swapchain: present modes (FIFO = v-sync, MAILBOX = triple buffering,
//! IMMEDIATE = no v-sync), its images, their output framebuffers over one shared set of
//! attachments ([`Targets`]: depth, MSAA, the HDR image of the post chain), and a
//! render-finished semaphore per image (a semaphore per frame in flight could be reused while
//! the presentation engine still holds it).

use anyhow::Result;

use crate::error::UserError;
use crate::raster::renderer::Renderer;
use crate::raster::targets::Targets;
use crate::vk::convert::{present_mode_name, PresentMode};
use crate::vk::guard::{destroy_in_order, Destroy, Guard};
use crate::vk::swapchain::{self, Acquired};
use crate::vk::types as vk;
use crate::vk::{sync, Device};

pub struct Swapchain {
    /// The swapchain itself, its images and a view of each.
    chain: swapchain::Swapchain,
    /// What is drawn into the images.
    pub outputs: Outputs,
    pub format: vk::Format,
    pub extent: vk::Extent2D,
    pub present_mode: vk::PresentModeKHR,
    /// Whether images can be copied out (for `--screenshot`).
    pub can_read_back: bool,
    /// Whether images can be copied into (the ray tracer's output).
    pub can_write: bool,
}

destroy_in_order!(Swapchain { outputs, chain } without { format, extent, present_mode, can_read_back, can_write });

/// What the frames draw into the swapchain's images: per image, its output framebuffer and
/// render-finished semaphore, over one shared set of attachments.
pub struct Outputs {
    /// The post pass's framebuffers with the post chain, else the scene pass's.
    pub framebuffers: Vec<vk::Framebuffer>,
    pub targets: Targets,
    /// Signalled by the frame's submission, waited on by the present of that image.
    pub render_finished: Vec<vk::Semaphore>,
}

destroy_in_order!(Outputs { render_finished, framebuffers, targets });

/// The sRGB surface format the renderer writes linear light into; the hardware encodes.
pub fn choose_format(device: &Device, surface: vk::SurfaceKHR) -> Result<vk::SurfaceFormatKHR> {
    let formats = device.surface_support(surface)?.formats;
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
    let modes = device.surface_support(surface)?.present_modes;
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
    /// Returns `None` while the surface has zero area (a minimised window). The caller waited
    /// for the device: the old swapchain and what was drawn with it are freed here.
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
        // What was drawn into the old images goes now; the old swapchain itself is retired by
        // the new one's creation.
        let old = old.map(|old| {
            // SAFETY: the caller waited for the device.
            unsafe { old.outputs.destroy(device) };
            old.chain
        });
        // Freed if anything fails before the new swapchain retires it.
        let old = Guard::new(device, old);
        let caps = device.surface_support(surface)?.capabilities;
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
            // The guard frees the old swapchain (the caller waited for the device).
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
            .clipped(true);
        let chain = Guard::new(device, swapchain::Swapchain::new(device, &info, old.disarm())?);
        let (raster, post) = (&renderer.raster, renderer.post.as_ref());
        let targets = Guard::new(device, Targets::new(device, "swapchain", raster, post, extent)?);
        let mut framebuffers = Guard::new(device, Vec::new());
        let mut render_finished = Guard::new(device, Vec::new());
        for (i, &view) in chain.views.iter().enumerate() {
            let fb = targets.output_framebuffer(device, raster, post, view, extent)?;
            framebuffers.push(fb);
            device.name(fb, &format!("swapchain framebuffer {i}"));
            render_finished.push(sync::semaphore(device, &format!("render finished {i}"))?);
        }
        crate::verbose!(
            "swapchain: {}×{}, {} images, {}, {:?}",
            extent.width,
            extent.height,
            chain.images.len(),
            present_mode_name(present_mode),
            format.format
        );
        let outputs = Outputs {
            render_finished: render_finished.disarm(),
            framebuffers: framebuffers.disarm(),
            targets: targets.disarm(),
        };
        Ok(Some(Self {
            outputs,
            chain: chain.disarm(),
            format: format.format,
            extent,
            present_mode,
            can_read_back,
            can_write,
        }))
    }

    /// The presentation engine's images.
    pub fn images(&self) -> &[vk::Image] {
        &self.chain.images
    }

    /// The next image to draw into; `signal` is signalled when it may be written.
    pub fn acquire(&self, device: &Device, signal: vk::Semaphore) -> Result<Acquired> {
        self.chain.acquire(device, signal)
    }

    /// Presents image `index` after its frame's `render_finished`; whether to re-create.
    pub fn present(&self, device: &Device, index: u32) -> Result<bool> {
        self.chain.present(device, index, self.outputs.render_finished[index as usize])
    }
}
