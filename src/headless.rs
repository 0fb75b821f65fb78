//! The one headless entry point: a [`Request`] (scene, size, method and its options, how many
//! frames) in, the image and its GPU times out. `ashlar render`, `ashlar bench` and the tests all
//! call [`render`]; each technique keeps its own frame code (`raster::offscreen`,
//! `raytrace::gpu`) below it.

use anyhow::Result;

use crate::error::UserError;
use crate::geometry::camera::Camera;
use crate::raster::offscreen::{self, Drawn};
use crate::raster::pass::RasterOptions;
use crate::raytrace::gpu::{Control, Reached, TraceOptions, TraceStats};
use crate::scene::Scene;
use crate::vk::query::{FrameTiming, PassTime};
use crate::vk::Device;

/// Which technique renders, with its options.
#[derive(Clone, Debug)]
pub enum Method {
    Raster(RasterOptions),
    Raytrace(TraceOptions),
}

impl Method {
    pub fn name(&self) -> &'static str {
        match self {
            Method::Raster(_) => "raster",
            Method::Raytrace(_) => "raytrace",
        }
    }
}

/// One headless render: `frames` renders of the same frame with one setup (the benchmark asks for
/// several, since the first frames pay one-time costs), GPU-timed when `timings` is set.
#[derive(Clone, Debug)]
pub struct Request<'a> {
    pub scene: &'a Scene,
    pub width: u32,
    pub height: u32,
    pub method: Method,
    pub timings: bool,
    pub frames: u32,
}

impl<'a> Request<'a> {
    /// The rasterizer at the default options, one untimed frame.
    pub fn raster(scene: &'a Scene, width: u32, height: u32) -> Self {
        Self::new(scene, width, height, Method::Raster(RasterOptions::default()))
    }

    /// The ray tracer with `opts`, one untimed frame.
    pub fn raytrace(scene: &'a Scene, width: u32, height: u32, opts: &TraceOptions) -> Self {
        Self::new(scene, width, height, Method::Raytrace(opts.clone()))
    }

    pub fn new(scene: &'a Scene, width: u32, height: u32, method: Method) -> Self {
        Self { scene, width, height, method, timings: false, frames: 1 }
    }

    pub fn timed(mut self, timings: bool) -> Self {
        self.timings = timings;
        self
    }

    pub fn frames(mut self, frames: u32) -> Self {
        self.frames = frames.max(1);
        self
    }
}

/// What [`render`] returns: the last frame's image, every frame's GPU times (empty without
/// `timings`) and, for the ray tracer, the last frame's ray counters and how far its samples got.
pub struct Rendered {
    pub image: image::RgbaImage,
    pub frames: Vec<FrameTiming>,
    pub rays: Option<TraceStats>,
    pub reached: Option<Reached>,
    /// The rasterizer's shadow maps: their resolution and cascades, chosen or forced (None:
    /// ray tracing, or no light casts a shadow).
    pub shadow: Option<crate::raster::shadow::resolution::Choice>,
}

impl Rendered {
    /// The last frame's GPU time per pass.
    pub fn timings(&self) -> &[PassTime] {
        self.frames.last().map_or(&[], |f| &f.passes)
    }
}

/// Renders `req` on `device`. The image size is checked here, once, against the device's
/// `maxImageDimension2D` (16384 on lavapipe, the guaranteed minimum is 4096).
pub fn render(device: &Device, req: &Request) -> Result<Rendered> {
    render_with(device, req, &mut Control::default())
}

/// [`render`] under `control`: a ray-traced render may stop early (time limit, interrupt) and
/// report its progress (`crate::raytrace::gpu::batches`); the rasterizer ignores it.
pub fn render_with(device: &Device, req: &Request, control: &mut Control) -> Result<Rendered> {
    check_size(device, req.width, req.height)?;
    let frames = req.frames.max(1);
    match &req.method {
        Method::Raster(options) => {
            // Only the last frame is read back.
            let shots = (0..frames).map(|i| (&req.scene.camera, i + 1 == frames));
            let drawn =
                offscreen::render_frames(device, req.scene, req.width, req.height, req.timings, options, shots)?;
            let mut all = Vec::new();
            let mut last = None;
            let shadow = drawn.first().and_then(|d| d.shadow.clone());
            for d in drawn {
                all.push(FrameTiming { passes: d.passes, wall_ms: d.wall_ms });
                last = Some(d.image);
            }
            Ok(Rendered { image: last.expect("at least one frame"), frames: all, rays: None, reached: None, shadow })
        }
        Method::Raytrace(opts) => {
            let request = crate::raytrace::gpu::TraceRequest {
                scene: req.scene,
                width: req.width,
                height: req.height,
                opts,
                timings: req.timings,
                frames,
            };
            let (image, all, stats, reached) = crate::raytrace::gpu::render_frames(device, &request, control)?;
            Ok(Rendered { image, frames: all, rays: Some(stats), reached: Some(reached), shadow: None })
        }
    }
}

/// The window's raster path, headless: `scene` loaded once for its own camera (with `options`;
/// `levels_of_detail` makes the chains the window makes), then one frame at each of `cameras`
/// with the same renderer, each read back with the triangles its levels drew. For tests that
/// drive the camera as the window does (tests/raster_lod_gpu.rs).
pub fn render_cameras(
    device: &Device,
    scene: &Scene,
    width: u32,
    height: u32,
    options: &RasterOptions,
    cameras: &[Camera],
) -> Result<Vec<Drawn>> {
    check_size(device, width, height)?;
    offscreen::render_frames(device, scene, width, height, false, options, cameras.iter().map(|c| (c, true)))
}

/// The bound every image ashlar renders must meet on `device`.
pub fn check_size(device: &Device, width: u32, height: u32) -> Result<(), UserError> {
    let max = device.properties.limits.max_image_dimension2_d;
    if width == 0 || height == 0 || width > max || height > max {
        return Err(UserError::Message(format!(
            "the image size must be 1..={max} on this device in each direction (got {width}×{height})"
        )));
    }
    Ok(())
}
