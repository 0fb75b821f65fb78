//! Headless rendering: the scene into an offscreen framebuffer, then a copy into a host-visible
//! buffer and a PNG. No window, display or surface is involved.

use anyhow::Result;
use ash::vk;
use gpu_allocator::MemoryLocation;

use crate::error::UserError;
use crate::pass::Output;
use crate::raster::RasterOptions;
use crate::readback::{read_pixels, record_readback, Rendered};
use crate::renderer::Renderer;
use crate::scene::Scene;
use crate::targets::Targets;
use crate::tessellate::ViewBound;
use crate::vk::guard::Guard;
use crate::vk::image::ImageDesc;
use crate::vk::query::FrameTiming;
use crate::vk::{Buffer, Check, Device, Image};

/// The headless colour target: 8-bit sRGB, so lighting stays linear and the hardware encodes.
pub const OFFSCREEN_FORMAT: vk::Format = vk::Format::R8G8B8A8_SRGB;

pub fn render(device: &Device, scene: &Scene, width: u32, height: u32, timings: bool) -> Result<Rendered> {
    render_with_options(device, scene, width, height, timings, &RasterOptions::default())
}

pub fn render_with_options(
    device: &Device,
    scene: &Scene,
    width: u32,
    height: u32,
    timings: bool,
    options: &RasterOptions,
) -> Result<Rendered> {
    render_frames(device, scene, width, height, timings, options, 1).map(|(r, _)| r)
}

/// Renders the same frame `frames` times with one renderer and one target, and returns the last
/// image with the GPU times of every frame (empty without `timings`). The benchmark uses it: the
/// first frames pay one-time costs (on lavapipe the first draw of a pipeline is many times
/// slower than the next), so it reports warm frames only. Only the last frame is read back: the
/// others' pixels would be thrown away, and their copy to the host (8 MB at 1080p) is not part
/// of drawing a frame.
pub fn render_frames(
    device: &Device,
    scene: &Scene,
    width: u32,
    height: u32,
    timings: bool,
    options: &RasterOptions,
    frames: u32,
) -> Result<(Rendered, Vec<FrameTiming>)> {
    let k = options.ssaa.max(1);
    if width.checked_mul(k).is_none_or(|w| w > 16384) || height.checked_mul(k).is_none_or(|h| h > 16384) {
        return Err(UserError::Message(format!(
            "--ssaa {k}: {width}×{height} would render at {}×{}, beyond 16384",
            width as u64 * k as u64,
            height as u64 * k as u64
        ))
        .into());
    }
    let extent = vk::Extent2D { width: width * k, height: height * k };
    // The error bound is in final pixels: tessellate for the final image, not the k× one.
    let view = ViewBound::new(&scene.camera, height, options.max_error_px);
    let mut renderer = Renderer::new(device, scene, OFFSCREEN_FORMAT, Output::Readback, 1, timings, &view, options)?;
    let result = render_with(device, &mut renderer, scene, extent, frames.max(1));
    renderer.destroy(device);
    let (mut rendered, all) = result?;
    if k > 1 {
        rendered.image = crate::post::box_downsample(&rendered.image, k);
    }
    Ok((rendered, all))
}

fn render_with(
    device: &Device,
    renderer: &mut Renderer,
    scene: &Scene,
    extent: vk::Extent2D,
    frames: u32,
) -> Result<(Rendered, Vec<FrameTiming>)> {
    let usage = vk::ImageUsageFlags::COLOR_ATTACHMENT | vk::ImageUsageFlags::TRANSFER_SRC;
    let color =
        Guard::new(device, Image::new(device, &ImageDesc::new("offscreen colour", OFFSCREEN_FORMAT, extent, usage))?);
    let targets =
        Guard::new(device, Targets::new(device, "offscreen", &renderer.raster, renderer.post.as_ref(), extent)?);
    let size = extent.width as u64 * extent.height as u64 * 4;
    let readback = Guard::new(
        device,
        Buffer::new(device, "readback", size, vk::BufferUsageFlags::TRANSFER_DST, MemoryLocation::GpuToCpu)?,
    );
    let fb = Guard::new(
        device,
        targets.output_framebuffer(device, &renderer.raster, renderer.post.as_ref(), color.view, extent)?,
    );
    device.name(*fb, "offscreen framebuffer");
    let mut all = Vec::new();
    let mut last = None;
    for i in 0..frames {
        let start = std::time::Instant::now();
        let read = (i + 1 == frames).then_some((&*color, &*readback));
        let r = draw_and_read(device, renderer, scene, extent, &targets, *fb, read)?;
        all.push(FrameTiming { passes: r.timings.clone(), wall_ms: start.elapsed().as_secs_f64() * 1e3 });
        last = Some(r);
    }
    // Each frame waited for its fence, so the guards free what the GPU is done with.
    Ok((last.expect("at least one frame"), all))
}

#[allow(clippy::too_many_arguments)]
fn draw_and_read(
    device: &Device,
    renderer: &mut Renderer,
    scene: &Scene,
    extent: vk::Extent2D,
    targets: &Targets,
    framebuffer: vk::Framebuffer,
    read: Option<(&Image, &Buffer)>,
) -> Result<Rendered> {
    let slot = renderer.frames.begin(device)?;
    let cmd = renderer.frames.begin_commands(device)?;
    renderer.record_frame(device, cmd, targets, framebuffer, extent, scene, &scene.camera);

    let frame = &mut renderer.frames.frames[slot];
    if let Some((color, readback)) = read {
        if let Some(t) = &mut frame.timer {
            t.begin(device, cmd, "readback");
        }
        // The last pass left the image in TRANSFER_SRC_OPTIMAL, after a dependency that orders
        // its colour writes before this transfer.
        record_readback(device, cmd, color.raw, extent, readback);
        if let Some(t) = &mut frame.timer {
            t.end(device, cmd);
        }
    }
    renderer.frames.submit(device, &[], &[])?;

    // A headless render is one frame: waiting for it here is the point, not a stall.
    let fence = renderer.frames.frames[slot].fence;
    unsafe { device.raw.wait_for_fences(&[fence], true, u64::MAX) }.check("vkWaitForFences")?;

    let timings = match &renderer.frames.frames[slot].timer {
        Some(t) => t.read(device)?,
        None => Vec::new(),
    };
    // A frame that is not read back returns an empty image (render_with keeps the last only).
    let image = read.map_or_else(|| image::RgbaImage::new(0, 0), |(_, readback)| read_pixels(readback, extent));
    Ok(Rendered { image, timings })
}
