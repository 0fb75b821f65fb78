//! Headless rendering: the scene into an offscreen framebuffer, then a copy into a host-visible
//! buffer and a PNG. No window, display or surface is involved.

use anyhow::Result;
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
use crate::vk::query::PassTime;
use crate::vk::readback::{read_pixels, record_readback};
use crate::vk::types as vk;
use crate::vk::{Buffer, Device, Image};

/// The headless colour target: 8-bit sRGB, so lighting stays linear and the hardware encodes.
pub const OFFSCREEN_FORMAT: vk::Format = vk::Format::R8G8B8A8_SRGB;

/// One headless frame: its image (empty when it was not read back), its GPU times (empty
/// without timings), its wall time in ms, the triangles its levels of detail drew, the draw
/// calls it made (scene pass and shadow maps), the objects it left out as outside the view, and
/// the shadow-map layers it drew (0 where it reused the last frame's).
pub struct Drawn {
    pub image: image::RgbaImage,
    pub passes: Vec<PassTime>,
    pub wall_ms: f64,
    pub triangles: u64,
    pub draws: u64,
    pub culled: u64,
    pub shadow_layers: u32,
    /// The shadow maps' resolution and cascades (None: no light casts a shadow).
    pub shadow: Option<crate::raster::shadow::resolution::Choice>,
}

/// The one headless raster frame loop: a renderer loaded for the scene's camera, its frame and
/// its target made once, then a frame per shot (its camera, and whether to read it back), each
/// waited for. Callers go through [`crate::headless`]: `render` draws the scene's camera again
/// and again and reads back the last frame only (the benchmark: the first frames pay one-time
/// costs, on lavapipe the first draw of a pipeline is many times slower than the next, and the
/// others' copy to the host, 8 MB at 1080p, is not part of drawing a frame); `render_cameras`
/// draws other cameras as the window does (each frame's levels of detail chosen for its
/// camera) and reads every frame back.
pub fn render_frames<'c>(
    device: &Device,
    scene: &Scene,
    width: u32,
    height: u32,
    timings: bool,
    options: &RasterOptions,
    shots: impl Iterator<Item = (&'c Camera, bool)>,
) -> Result<Vec<Drawn>> {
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
    let view = ViewBound::new(&scene.camera, height, options.max_error_px).with_width(width);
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
        all.push(Drawn {
            image,
            passes,
            wall_ms,
            triangles: renderer.gpu_scene.triangle_count(),
            draws: renderer.draws_last(),
            culled: renderer.culled_last(),
            shadow_layers: renderer.shadow.drawn_last(),
            shadow: renderer.shadow.choice().cloned(),
        });
    }
    // `-v`: the first frame draws the shadow maps, the later ones reuse them.
    for (which, d) in [("first", all.first()), ("last", all.last().filter(|_| all.len() > 1))] {
        if let Some(d) = d {
            crate::verbose!(
                "{which} frame: {} draws ({} shadow-map layers drawn), {} objects outside the view culled, {} triangles",
                d.draws,
                d.shadow_layers,
                d.culled,
                d.triangles
            );
        }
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
    let rec = in_flight.begin_commands(device)?;
    let frame = in_flight.current();
    renderer.record_frame(&rec, frame, targets, framebuffer, extent, scene, camera);
    if let Some((color, readback)) = read {
        // Timed (and labelled) with timings on only.
        let _readback = frame.timer.as_mut().map(|t| rec.timed(Some(t), "readback"));
        // The last pass left the image in TRANSFER_SRC_OPTIMAL, after a dependency that orders
        // its colour writes before this transfer.
        record_readback(&rec, color.raw, extent, readback);
    }
    in_flight.submit(rec, None, &[])?;

    // A headless render is one frame: waiting for it here is the point, not a stall.
    in_flight.frames[slot].commands.wait(device)?;

    let timings = match &in_flight.frames[slot].timer {
        Some(t) => t.read(device)?,
        None => Vec::new(),
    };
    // A frame that is not read back returns an empty image.
    let image = read.map_or_else(|| image::RgbaImage::new(0, 0), |(_, readback)| read_pixels(readback, extent));
    Ok((image, timings))
}
