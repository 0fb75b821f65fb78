//! Headless rendering: the scene into an offscreen framebuffer, then a copy into a host-visible
//! buffer and a PNG. No window, display or surface is involved.

use anyhow::Result;
use ash::vk;
use gpu_allocator::MemoryLocation;

use crate::error::UserError;
use crate::geometry::camera::Camera;
use crate::gpu::frame::Frames;
use crate::raster::output::Output;
use crate::raster::pass::RasterOptions;
use crate::raster::renderer::Renderer;
use crate::raster::targets::Targets;
use crate::raster::tessellate::ViewBound;
use crate::scene::Scene;
use crate::vk::guard::Guard;
use crate::vk::image::ImageDesc;
use crate::vk::query::{FrameTiming, PassTime};
use crate::vk::readback::{read_pixels, record_readback};
use crate::vk::{Buffer, Check, Device, Image};

/// The headless colour target: 8-bit sRGB, so lighting stays linear and the hardware encodes.
pub const OFFSCREEN_FORMAT: vk::Format = vk::Format::R8G8B8A8_SRGB;

/// One headless frame: its image (empty when it was not read back), its GPU times (empty
/// without timings), and the triangles its levels of detail drew.
pub struct Drawn {
    pub image: image::RgbaImage,
    pub passes: Vec<PassTime>,
    pub triangles: u64,
}

/// Renders the same frame `frames` times with one renderer and one target, and returns the last
/// image with the GPU times of every frame (passes empty without `timings`). Callers go through
/// [`crate::headless::render`]. The benchmark uses it: the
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
) -> Result<(image::RgbaImage, Vec<FrameTiming>)> {
    let frames = frames.max(1);
    let shots = (0..frames).map(|i| (&scene.camera, i + 1 == frames));
    let drawn = render_shots(device, scene, width, height, timings, options, shots)?;
    let mut all = Vec::new();
    let mut last = None;
    for (d, wall_ms) in drawn {
        all.push(FrameTiming { passes: d.passes, wall_ms });
        last = Some(d.image);
    }
    Ok((last.expect("at least one frame"), all))
}

/// Loads `scene` once, for its own camera, then draws one frame at each of `cameras` with the
/// same renderer, frame and target, as the window's frame loop does (each frame's levels of
/// detail chosen for its camera), and reads every frame back. Callers go through
/// [`crate::headless::render_cameras`].
pub fn render_cameras(
    device: &Device,
    scene: &Scene,
    width: u32,
    height: u32,
    options: &RasterOptions,
    cameras: &[Camera],
) -> Result<Vec<Drawn>> {
    let shots = cameras.iter().map(|c| (c, true));
    Ok(render_shots(device, scene, width, height, false, options, shots)?.into_iter().map(|(d, _)| d).collect())
}

/// The one headless frame loop: a renderer, its frame and its target made once, then a frame per
/// shot (the camera, and whether to read the image back), each with its wall time in ms.
fn render_shots<'c>(
    device: &Device,
    scene: &Scene,
    width: u32,
    height: u32,
    timings: bool,
    options: &RasterOptions,
    shots: impl Iterator<Item = (&'c Camera, bool)>,
) -> Result<Vec<(Drawn, f64)>> {
    let k = options.ssaa.max(1);
    let max = device.properties.limits.max_image_dimension2_d;
    if width.checked_mul(k).is_none_or(|w| w > max) || height.checked_mul(k).is_none_or(|h| h > max) {
        return Err(UserError::Message(format!(
            "--ssaa {k}: {width}×{height} would render at {}×{}, beyond this device's {max}",
            width as u64 * k as u64,
            height as u64 * k as u64
        ))
        .into());
    }
    let extent = vk::Extent2D { width: width * k, height: height * k };
    // The error bound is in final pixels: tessellate for the final image, not the k× one.
    let view = ViewBound::new(&scene.camera, height, options.max_error_px);
    // Every frame is waited for, so the guards free the renderer and the frames after the GPU is
    // done. One frame in flight: each headless frame is waited for before the next.
    let renderer =
        Guard::new(device, Renderer::new(device, scene, OFFSCREEN_FORMAT, Output::Readback, &view, options)?);
    let mut in_flight = Guard::new(device, Frames::new(device, renderer.raster.frame_layout, 1, timings)?);
    renderer.bind_frames(device, &in_flight);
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
    for (camera, read) in shots {
        let start = std::time::Instant::now();
        let read = read.then_some((&*color, &*readback));
        let (image, passes) =
            draw_and_read(device, &renderer, &mut in_flight, scene, camera, extent, &targets, *fb, read)?;
        let wall_ms = start.elapsed().as_secs_f64() * 1e3;
        let image = if k > 1 && read.is_some() { crate::colour::image::box_downsample(&image, k) } else { image };
        all.push((Drawn { image, passes, triangles: renderer.gpu_scene.triangle_count() }, wall_ms));
    }
    // Each frame waited for its fence, so the guards free what the GPU is done with.
    Ok(all)
}

#[allow(clippy::too_many_arguments)]
fn draw_and_read(
    device: &Device,
    renderer: &Renderer,
    in_flight: &mut Frames,
    scene: &Scene,
    camera: &Camera,
    extent: vk::Extent2D,
    targets: &Targets,
    framebuffer: vk::Framebuffer,
    read: Option<(&Image, &Buffer)>,
) -> Result<(image::RgbaImage, Vec<PassTime>)> {
    let slot = in_flight.begin(device)?;
    let cmd = in_flight.begin_commands(device)?;
    let frame = in_flight.current();
    renderer.record_frame(device, frame, targets, framebuffer, extent, scene, camera);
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
    in_flight.submit(device, None, &[])?;

    // A headless render is one frame: waiting for it here is the point, not a stall.
    let fence = in_flight.frames[slot].fence;
    // SAFETY: the fence is the frame slot's own and was just submitted with.
    unsafe { device.raw.wait_for_fences(&[fence], true, u64::MAX) }.check("vkWaitForFences")?;

    let timings = match &in_flight.frames[slot].timer {
        Some(t) => t.read(device)?,
        None => Vec::new(),
    };
    // A frame that is not read back returns an empty image (render_frames keeps the last only).
    let image = read.map_or_else(|| image::RgbaImage::new(0, 0), |(_, readback)| read_pixels(readback, extent));
    Ok((image, timings))
}
