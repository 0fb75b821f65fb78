//! Textures: decoded with `image` (PNG, JPEG), uploaded to an sRGB image through a staging
//! buffer and mipmapped on the GPU with blits; `gpu/sampler.rs` makes the samplers.

use anyhow::Result;
use gpu_allocator::MemoryLocation;

use crate::error::UserError;
use crate::limits::{ImageUse, TextureBudget};
use crate::vk::barrier::Use;
use crate::vk::guard::{destroy_in_order, Guard};
use crate::vk::image::ImageDesc;
use crate::vk::types as vk;
use crate::vk::{commands, Buffer, Device, Image};

/// Colour textures hold sRGB-encoded values; sampling decodes them to linear light, and blits
/// between sRGB mip levels filter in linear space (the Vulkan spec requires blits to convert).
pub const COLOR_TEXTURE_FORMAT: vk::Format = vk::Format::R8G8B8A8_SRGB;
/// Textures of numbers (height maps): sampled as stored.
pub const DATA_TEXTURE_FORMAT: vk::Format = vk::Format::R8G8B8A8_UNORM;

pub struct Texture {
    pub image: Image,
}

destroy_in_order!(Texture { image });

/// Decodes PNG / JPEG (or anything `image` reads) to RGBA8; `name` is for the message. The size
/// in the header is checked against the device's limit for `usage` and charged to `budget`
/// before anything is decoded, and the decoder may allocate no more than that size implies.
pub fn decode(
    bytes: &[u8],
    name: &str,
    budget: &mut TextureBudget,
    usage: ImageUse,
) -> Result<image::RgbaImage, UserError> {
    // One line: some decoders' messages end in, or hold, newlines.
    let cannot = |e: &dyn std::fmt::Display| {
        let e = e.to_string();
        UserError::Message(format!("{name}: cannot decode image: {}", e.trim().replace('\n', "; ")))
    };
    let reader = || image::ImageReader::new(std::io::Cursor::new(bytes)).with_guessed_format().map_err(|e| cannot(&e));
    let (width, height) = reader()?.into_dimensions().map_err(|e| cannot(&e))?;
    budget.charge(name, width, height, usage)?;
    let mut limits = image::Limits::default();
    limits.max_image_width = Some(width);
    limits.max_image_height = Some(height);
    // The decoder's own buffer: at most 8 bytes a texel (16-bit RGBA), before conversion to RGBA8.
    limits.max_alloc = Some((width as u64 * height as u64 * 8).max(1 << 20));
    let mut reader = reader()?;
    reader.limits(limits);
    let img = reader.decode().map_err(|e| cannot(&e))?;
    // A cut-off PNG fails to decode; a cut-off JPEG decodes, its missing part grey.
    if jpeg_is_cut_short(bytes) {
        eprintln!(
            "ashlar: warning: {name}: the JPEG ends before its end-of-image marker (cut short?); what is missing is drawn grey"
        );
    }
    Ok(img.to_rgba8())
}

/// Whether `b` is a JPEG whose data ends before its EOI marker: the segments are walked by
/// their lengths (an embedded thumbnail's markers lie inside one and are skipped), and each
/// scan's entropy-coded data up to the next marker (ITU T.81, B.1.1: `FF 00` is a data byte,
/// `FF D0`–`FF D7` restart markers within the scan). A file that is not a JPEG, or whose
/// structure is broken otherwise, is the decoder's to judge: false.
pub fn jpeg_is_cut_short(b: &[u8]) -> bool {
    if !b.starts_with(&[0xFF, 0xD8]) {
        return false;
    }
    let mut i = 2;
    loop {
        // A marker, after any fill bytes (0xFF).
        if b.get(i) != Some(&0xFF) {
            return i >= b.len();
        }
        while b.get(i) == Some(&0xFF) {
            i += 1;
        }
        let Some(&marker) = b.get(i) else { return true };
        i += 1;
        match marker {
            0xD9 => return false,
            0x01 | 0xD0..=0xD8 => continue,
            _ => {
                let Some(len) = b.get(i..i + 2).map(|l| u16::from_be_bytes([l[0], l[1]]) as usize) else { return true };
                if len < 2 {
                    return false;
                }
                i += len;
                if i > b.len() {
                    return true;
                }
                if marker == 0xDA {
                    // The scan's data runs to the next marker.
                    loop {
                        let Some(k) = memchr::memchr(0xFF, &b[i..]) else { return true };
                        i += k;
                        match b.get(i + 1) {
                            None => return true,
                            Some(0x00 | 0xD0..=0xD7) => i += 2,
                            Some(_) => break,
                        }
                    }
                }
            }
        }
    }
}

/// A texture atlas: equally sized `tiles` in a grid of `columns`, each surrounded by a `gutter`
/// of texels replicated from its edges (its border texels extended outwards, the corners from
/// the corner texels), so that bilinear taps and the first ⌊log2(gutter)⌋ + 1 mip levels do not
/// reach a neighbour. Returns the image and each tile's `uv_rect` [u0, v0, u1, v1].
pub fn atlas(tiles: &[image::RgbaImage], columns: u32, gutter: u32) -> (image::RgbaImage, Vec<[f32; 4]>) {
    let (tw, th) = tiles.first().map_or((1, 1), |t| t.dimensions());
    assert!(tiles.iter().all(|t| t.dimensions() == (tw, th)), "atlas tiles must be one size");
    let columns = columns.max(1);
    let rows = (tiles.len() as u32).div_ceil(columns).max(1);
    let (cw, ch) = (tw + 2 * gutter, th + 2 * gutter);
    let (w, h) = (columns * cw, rows * ch);
    let mut img = image::RgbaImage::new(w, h);
    let mut rects = Vec::new();
    for (i, tile) in tiles.iter().enumerate() {
        let (cx, cy) = (i as u32 % columns * cw, i as u32 / columns * ch);
        for y in 0..ch {
            for x in 0..cw {
                let sx = x.saturating_sub(gutter).min(tw - 1);
                let sy = y.saturating_sub(gutter).min(th - 1);
                img.put_pixel(cx + x, cy + y, *tile.get_pixel(sx, sy));
            }
        }
        let (u0, v0) = ((cx + gutter) as f32 / w as f32, (cy + gutter) as f32 / h as f32);
        rects.push([u0, v0, (cx + gutter + tw) as f32 / w as f32, (cy + gutter + th) as f32 / h as f32]);
    }
    (img, rects)
}

/// ⌊log2(max(w, h))⌋ + 1: the full chain down to 1×1.
pub fn mip_count(width: u32, height: u32) -> u32 {
    32 - width.max(height).max(1).leading_zeros()
}

impl Texture {
    pub fn from_rgba(device: &Device, name: &str, pixels: &image::RgbaImage) -> Result<Self> {
        Self::from_rgba_as(device, name, pixels, COLOR_TEXTURE_FORMAT)
    }

    /// As [`Texture::from_rgba`] in another 8-bit RGBA format: `DATA_TEXTURE_FORMAT` for values
    /// that are not colours (heights), which must not be sRGB-decoded.
    pub fn from_rgba_as(device: &Device, name: &str, pixels: &image::RgbaImage, format: vk::Format) -> Result<Self> {
        Self::upload(device, name, pixels, format, false)
    }

    /// A mipmapped sRGB cube map from its six square faces stacked top to bottom (+X, −X, +Y,
    /// −Y, +Z, −Z), so that one buffer copy and one blit per level serve all six layers.
    pub fn cube_from_faces(device: &Device, name: &str, faces: &image::RgbaImage) -> Result<Self> {
        Self::upload(device, name, faces, COLOR_TEXTURE_FORMAT, true)
    }

    fn upload(device: &Device, name: &str, pixels: &image::RgbaImage, format: vk::Format, cube: bool) -> Result<Self> {
        let layers = if cube { 6 } else { 1 };
        let (width, height) = (pixels.width(), pixels.height() / layers);
        let props = device.format_properties(format);
        let needed = vk::FormatFeatureFlags::SAMPLED_IMAGE
            | vk::FormatFeatureFlags::SAMPLED_IMAGE_FILTER_LINEAR
            | vk::FormatFeatureFlags::BLIT_SRC
            | vk::FormatFeatureFlags::BLIT_DST;
        if !props.optimal_tiling_features.contains(needed) {
            return Err(UserError::Message(format!(
                "device {:?} cannot filter and blit {format:?} images (needed for mipmapped textures)",
                device.name_string()
            ))
            .into());
        }

        let levels = mip_count(width, height);
        let extent = vk::Extent2D { width, height };
        let image = Guard::new(
            device,
            Image::new(
                device,
                &ImageDesc {
                    mip_levels: levels,
                    cube,
                    ..ImageDesc::new(
                        name,
                        format,
                        extent,
                        vk::ImageUsageFlags::SAMPLED
                            | vk::ImageUsageFlags::TRANSFER_SRC
                            | vk::ImageUsageFlags::TRANSFER_DST,
                    )
                },
            )?,
        );
        let texels = pixels.as_raw();
        let mut staging = Guard::new(
            device,
            Buffer::new(
                device,
                &format!("{name} staging"),
                texels.len() as u64,
                vk::BufferUsageFlags::TRANSFER_SRC,
                MemoryLocation::CpuToGpu,
            )?,
        );
        staging.mapped()[..texels.len()].copy_from_slice(texels);

        // one_shot waits: the staging buffer's guard frees it after the GPU has read it.
        commands::one_shot(device, |rec| {
            let level = |base: u32, count: u32| vk::ImageSubresourceRange {
                aspect_mask: vk::ImageAspectFlags::COLOR,
                base_mip_level: base,
                level_count: count,
                base_array_layer: 0,
                layer_count: layers,
            };
            rec.image_barrier(image.raw, level(0, levels), Use::Nothing, Use::TransferDst);
            let copy = vk::BufferImageCopy::default()
                .image_subresource(vk::ImageSubresourceLayers {
                    aspect_mask: vk::ImageAspectFlags::COLOR,
                    mip_level: 0,
                    base_array_layer: 0,
                    layer_count: layers,
                })
                .image_extent(vk::Extent3D { width, height, depth: 1 });
            // Level 0 is in TRANSFER_DST_OPTIMAL (the barrier above).
            rec.copy_buffer_to_image(&staging, image.raw, vk::ImageLayout::TRANSFER_DST_OPTIMAL, &[copy]);

            // Each level is a linear-filtered blit of the one above, which is then read-only.
            let (mut w, mut h) = (width as i32, height as i32);
            for i in 1..levels {
                rec.image_barrier(image.raw, level(i - 1, 1), Use::TransferDst, Use::TransferSrc);
                let (nw, nh) = ((w / 2).max(1), (h / 2).max(1));
                let layers = |mip_level| vk::ImageSubresourceLayers {
                    aspect_mask: vk::ImageAspectFlags::COLOR,
                    mip_level,
                    base_array_layer: 0,
                    layer_count: layers,
                };
                let blit = vk::ImageBlit::default()
                    .src_subresource(layers(i - 1))
                    .src_offsets([vk::Offset3D::default(), vk::Offset3D { x: w, y: h, z: 1 }])
                    .dst_subresource(layers(i))
                    .dst_offsets([vk::Offset3D::default(), vk::Offset3D { x: nw, y: nh, z: 1 }]);
                // Level i − 1 is TRANSFER_SRC_OPTIMAL and level i TRANSFER_DST_OPTIMAL (barriers above).
                let (src, dst) = (vk::ImageLayout::TRANSFER_SRC_OPTIMAL, vk::ImageLayout::TRANSFER_DST_OPTIMAL);
                rec.blit_image(image.raw, src, image.raw, dst, &[blit], vk::Filter::LINEAR);
                rec.image_barrier(image.raw, level(i - 1, 1), Use::TransferSrc, Use::FragmentSampled);
                (w, h) = (nw, nh);
            }
            rec.image_barrier(image.raw, level(levels - 1, 1), Use::TransferDst, Use::FragmentSampled);
        })?;
        Ok(Self { image: image.disarm() })
    }
}
