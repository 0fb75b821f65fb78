//! The presentation engine's side of a window (VK_KHR_swapchain): the swapchain, its images and
//! a view of each, acquiring an image and presenting it. What is drawn into the images (the
//! framebuffers, the attachments, the semaphores per image) is the window's
//! (`app/view/swapchain.rs`).

use anyhow::{bail, Result};
use ash::vk;

use super::guard::{destroy_in_order, Destroy, Guard};
use super::image::{create_view, COLOR_RANGE};
use super::instance::SurfaceSupport;
use super::{inject, Check, Device, VkError};

impl Destroy for vk::SwapchainKHR {
    unsafe fn destroy(self, device: &Device) {
        let loader = device.swapchain_loader.as_ref().expect("a swapchain exists only on a device made with a surface");
        // SAFETY: the caller's contract.
        unsafe { loader.destroy_swapchain(self, None) };
        inject::freed(vk::ObjectType::SWAPCHAIN_KHR);
    }
}

impl Device {
    /// What `surface` offers on this device.
    pub fn surface_support(&self, surface: vk::SurfaceKHR) -> Result<SurfaceSupport> {
        self.instance.surface_support(self.physical, surface)
    }
}

pub struct Swapchain {
    raw: vk::SwapchainKHR,
    /// The presentation engine's images (its own: never freed here).
    pub images: Vec<vk::Image>,
    /// A colour view of each image, in the swapchain's format.
    pub views: Vec<vk::ImageView>,
}

destroy_in_order!(Swapchain { views, raw } without { images });

/// What acquiring an image gave.
pub enum Acquired {
    /// The image's index; `suboptimal`: it may be drawn, but the swapchain should be re-created.
    Image { index: u32, suboptimal: bool },
    /// The surface changed (a resize): re-create the swapchain before drawing.
    OutOfDate,
}

impl Swapchain {
    /// Makes the swapchain `info` describes (its `old_swapchain` is set from `old`), and a view
    /// of each image. `old` is retired by the creation and freed whether it worked or not; the
    /// caller waited for the device, so nothing uses it.
    pub fn new(device: &Device, info: &vk::SwapchainCreateInfoKHR, old: Option<Swapchain>) -> Result<Self> {
        let loader = device.swapchain_loader.as_ref().expect("a device made with a surface");
        let info = info.old_swapchain(old.as_ref().map_or(vk::SwapchainKHR::null(), |o| o.raw));
        // SAFETY: the surface is alive and `info` (with the old swapchain, retired by this call) outlives it.
        let raw = inject::make("vkCreateSwapchainKHR", || unsafe { loader.create_swapchain(&info, None) });
        if let Some(old) = old {
            // SAFETY: the caller's promise (the device is idle); the new swapchain does not refer
            // to the old one's images or views.
            unsafe { old.destroy(device) };
        }
        let raw = Guard::new(device, raw?);
        device.name(*raw, "swapchain");
        // SAFETY: the swapchain was just created.
        let images = unsafe { loader.get_swapchain_images(*raw) }.check("vkGetSwapchainImagesKHR")?;
        if images.is_empty() {
            bail!("the swapchain has no images");
        }
        let mut views = Guard::new(device, Vec::new());
        for (i, &image) in images.iter().enumerate() {
            device.name(image, &format!("swapchain image {i}"));
            views.push(create_view(device, image, vk::ImageViewType::TYPE_2D, info.image_format, COLOR_RANGE)?);
        }
        Ok(Self { views: views.disarm(), raw: raw.disarm(), images })
    }

    /// The next image to draw into; `signal` is signalled when the presentation engine is done
    /// reading it.
    pub fn acquire(&self, device: &Device, signal: vk::Semaphore) -> Result<Acquired> {
        let loader = device.swapchain_loader.as_ref().expect("a device made with a surface");
        // SAFETY: the swapchain and semaphore are alive; the caller waited for the semaphore's
        // previous wait to complete (it is unsignalled).
        match unsafe { loader.acquire_next_image(self.raw, u64::MAX, signal, vk::Fence::null()) } {
            Ok((index, suboptimal)) => Ok(Acquired::Image { index, suboptimal }),
            Err(vk::Result::ERROR_OUT_OF_DATE_KHR) => Ok(Acquired::OutOfDate),
            Err(result) => Err(VkError { call: "vkAcquireNextImageKHR", result }.into()),
        }
    }

    /// Presents image `index` on the graphics queue once `wait` is signalled. Returns whether
    /// the swapchain should be re-created (suboptimal or out of date).
    pub fn present(&self, device: &Device, index: u32, wait: vk::Semaphore) -> Result<bool> {
        let loader = device.swapchain_loader.as_ref().expect("a device made with a surface");
        let (waits, swapchains, indices) = ([wait], [self.raw], [index]);
        let info =
            vk::PresentInfoKHR::default().wait_semaphores(&waits).swapchains(&swapchains).image_indices(&indices);
        // SAFETY: the swapchain and semaphore are alive; the submission that signals `wait` came
        // first on this queue.
        match unsafe { loader.queue_present(device.graphics_queue, &info) } {
            Ok(suboptimal) => Ok(suboptimal),
            Err(vk::Result::ERROR_OUT_OF_DATE_KHR) => Ok(true),
            Err(result) => Err(VkError { call: "vkQueuePresentKHR", result }.into()),
        }
    }
}
