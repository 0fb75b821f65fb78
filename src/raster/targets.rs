//! The attachments a raster frame draws into besides its final colour image, for one extent:
//! the z-buffer, the MSAA colour target and, with the post chain, the HDR image that the scene
//! pass writes and the post pass samples (the notes' frame buffer object). The headless path
//! (`raster/offscreen.rs`) makes one set for its one image; the swapchain makes one set shared by all
//! of its images (the frames in flight are ordered by the passes' external dependencies).
//!
//! Per output image there is one *output framebuffer*: the post pass's over that image when the
//! post chain is on (the scene pass then has its own framebuffer over the HDR image), else the
//! scene pass's over that image.

use anyhow::Result;

use crate::raster::depth::depth_image;
use crate::raster::pass::Raster;
use crate::raster::post::{PostPass, HDR_FORMAT};
use crate::vk::guard::{destroy_in_order, Guard};
use crate::vk::image::ImageDesc;
use crate::vk::types as vk;
use crate::vk::{Device, Image};

pub struct Targets {
    depth: Image,
    msaa: Option<Image>,
    /// The HDR image and the scene pass's framebuffer over it, with the post chain.
    hdr: Option<(Image, vk::Framebuffer)>,
}

// Each framebuffer before its images (a pair frees its second first).
destroy_in_order!(Targets { hdr, msaa, depth });

impl Targets {
    /// Makes the attachments for `extent` and, with a post chain, points it at the HDR image
    /// (so this is made at setup or resize, never per frame).
    pub fn new(
        device: &Device,
        name: &str,
        raster: &Raster,
        post: Option<&PostPass>,
        extent: vk::Extent2D,
    ) -> Result<Self> {
        let depth =
            Guard::new(device, depth_image(device, &format!("{name} depth"), extent, raster.depth, raster.samples)?);
        let msaa = Guard::new(device, raster.msaa_color_image(device, extent)?);
        let hdr = match post {
            Some(post) => {
                let usage = vk::ImageUsageFlags::COLOR_ATTACHMENT | vk::ImageUsageFlags::SAMPLED;
                let image = Guard::new(
                    device,
                    Image::new(device, &ImageDesc::new(&format!("{name} HDR colour"), HDR_FORMAT, extent, usage))?,
                );
                let fb = raster.framebuffer(device, image.view, depth.view, msaa.as_ref().map(|m| m.view), extent)?;
                device.name(fb, &format!("{name} HDR framebuffer"));
                post.bind_input(device, image.view);
                // The last object made: nothing fails after it, so it needs no guard.
                Some((image.disarm(), fb))
            }
            None => None,
        };
        Ok(Self { depth: depth.disarm(), msaa: msaa.disarm(), hdr })
    }

    /// The output framebuffer for the final colour image `view` (see the module's comment).
    pub fn output_framebuffer(
        &self,
        device: &Device,
        raster: &Raster,
        post: Option<&PostPass>,
        view: vk::ImageView,
        extent: vk::Extent2D,
    ) -> Result<vk::Framebuffer> {
        match post {
            Some(post) => post.framebuffer(device, view, extent),
            None => raster.framebuffer(device, view, self.depth.view, self.msaa.as_ref().map(|m| m.view), extent),
        }
    }

    /// The framebuffer the scene pass draws into, given the frame's output framebuffer.
    pub fn scene_framebuffer(&self, output: vk::Framebuffer) -> vk::Framebuffer {
        self.hdr.as_ref().map_or(output, |(_, fb)| *fb)
    }
}
