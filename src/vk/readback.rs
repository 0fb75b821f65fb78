//! The readback both renderers end a headless frame with:
//! the copy of the final colour image into a host-visible buffer, and its pixels after the fence.

use ash::vk;

use super::barrier::Use;
use super::{Buffer, Recorder};

/// Records the copy of a 4-byte-per-texel colour image (in TRANSFER_SRC_OPTIMAL, its writes
/// already ordered before TRANSFER) into a host-visible buffer, and the barrier that makes the
/// copy visible to the host read after the fence. Shared by the rasterizer's and the ray
/// tracer's headless paths, and the window's screenshot.
pub fn record_readback(rec: &Recorder, image: vk::Image, extent: vk::Extent2D, readback: &Buffer) {
    let copy = vk::BufferImageCopy::default()
        .image_subresource(super::image::color_layers(0))
        .image_extent(vk::Extent3D { width: extent.width, height: extent.height, depth: 1 });
    rec.copy_image_to_buffer(image, vk::ImageLayout::TRANSFER_SRC_OPTIMAL, readback, &[copy]);
    rec.buffer_barrier(readback, Use::TransferDst, Use::HostRead);
}

/// The RGBA8 pixels of a readback buffer filled by [`record_readback`] (after its fence).
pub fn read_pixels(readback: &Buffer, extent: vk::Extent2D) -> image::RgbaImage {
    let pixels = readback.mapped_ref()[..(extent.width * extent.height * 4) as usize].to_vec();
    image::RgbaImage::from_raw(extent.width, extent.height, pixels).expect("readback size matches")
}
