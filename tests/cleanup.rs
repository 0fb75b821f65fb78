//! One cleanup idiom, proven: every constructor that makes Vulkan objects is run with each of
//! its creations failing in turn (the test-only failure injector, `ashlar::vk::inject`, which
//! fails the n-th creation, allocation or submission on its thread with
//! VK_ERROR_OUT_OF_DEVICE_MEMORY before Vulkan is called). After every failure nothing may be
//! left: the injector's count of what was made and freed must be even for every kind of object,
//! the error must name the call that failed, and when the device is torn down the validation
//! layer's leak check (its report at vkDestroyDevice and vkDestroyInstance) must report nothing.
//! The swapchain is the one owner not run here: it needs a window (tests/window.rs runs it).

mod common;

use std::time::Instant;

use anyhow::Result;
use ashlar::app::view::ViewObjects;
use ashlar::gpu::frame::Frames;
use ashlar::gpu::texture::Texture;
use ashlar::headless::{self, Request};
use ashlar::raster::offscreen::OFFSCREEN_FORMAT;
use ashlar::raster::output::Output;
use ashlar::raster::pass::RasterOptions;
use ashlar::raster::post::PostOptions;
use ashlar::raster::renderer::Renderer;
use ashlar::raster::shadow::show::ShadowMapView;
use ashlar::raster::targets::Targets;
use ashlar::raster::tessellate::ViewBound;
use ashlar::raytrace::gpu::{self as rt, Control, GpuRay, Progressive, TraceOptions, TraceRequest, Tracer};
use ashlar::sampling::{AaMode, Pattern};
use ashlar::scene::Scene;
use ashlar::vk::guard::{Destroy, Guard};
use ashlar::vk::inject::FailureInjector;
use ashlar::vk::types as vk;
use ashlar::vk::Device;
use glam::Vec3;

/// The rasterizer with every optional part: MSAA, the post chain with bloom, shadows.
fn full_options() -> RasterOptions {
    RasterOptions { msaa: 4, post: Some(PostOptions { bloom: 0.5, ..Default::default() }), ..Default::default() }
}

/// A constructor's result, its objects freed when it succeeded.
fn free(device: &Device, made: Result<impl Destroy>) -> Result<()> {
    // SAFETY: every constructor here waits for the work it submits, and nothing else used them.
    unsafe { made?.destroy(device) };
    Ok(())
}

/// Runs `construct` once counting its creations, then once failing at each of them in turn,
/// and checks each run left nothing behind. `construct` frees what it made when it succeeds
/// (a failure midway may be absorbed: the pipeline cache starts empty when the driver refuses
/// its data). Returns the number of failures injected.
fn fail_at_every_creation(name: &str, mut construct: impl FnMut() -> Result<()>) -> u64 {
    let start = Instant::now();
    // A first run fills the device's sampler cache (and the pipeline cache's file), so that the
    // count below is what every later run attempts.
    construct().unwrap_or_else(|e| panic!("{name} fails without an injected failure: {e:#}"));
    let creations = {
        let probe = FailureInjector::arm(None);
        construct().unwrap_or_else(|e| panic!("{name} fails without an injected failure: {e:#}"));
        assert!(probe.live().is_empty(), "{name} leaves {:?} without any failure", probe.live());
        probe.attempts()
    };
    assert!(creations > 0, "{name} made nothing: is the injector's hook on its path?");
    let mut absorbed = 0;
    for n in 0..creations {
        let probe = FailureInjector::arm(Some(n));
        let result = construct();
        let failed =
            probe.failed().unwrap_or_else(|| panic!("{name}: creation {n} of {creations} was never attempted"));
        match &result {
            Err(e) => {
                let message = format!("{e:#}");
                assert!(message.contains(failed), "{name} failing at {n} ({failed}) reports another error: {message}");
            }
            Ok(()) => absorbed += 1,
        }
        assert!(
            probe.live().is_empty(),
            "{name} failing at creation {n} of {creations} ({failed}) left {:?}",
            probe.live()
        );
    }
    // Only the pipeline cache's fallback absorbs a failure (one creation per renderer).
    assert!(absorbed * 10 <= creations, "{name}: {absorbed} of {creations} injected failures were not reported");
    eprintln!("{name}: {creations} failures injected ({absorbed} absorbed), {:.1} s", start.elapsed().as_secs_f64());
    creations
}

/// tests/scenes/cleanup.toml: every kind of object the rasterizer makes.
fn scene() -> Scene {
    common::scene_file("cleanup.toml")
}

/// cleanup.toml and what the ray tracer adds: a mesh (its BVH) and an area light.
fn traced_scene() -> Scene {
    common::scene(
        &(common::scene_text_with("cleanup.toml", &[]) + &common::scene_text_with("cleanup_traced.toml", &[])),
    )
}

/// A plane displaced by a height map: the tessellation stages and the height map's texture.
fn displaced_scene() -> Scene {
    let keys = "displacement = \"../textures/marble.png\"\ndisplacement_scale = 0.2";
    common::scene_file_with("displaced_plane.toml", &[("displacement", keys)])
}

fn renderer(device: &Device, scene: &Scene, options: &RasterOptions) -> Result<Renderer> {
    let view = ViewBound::new(&scene.camera, 48, options.max_error_px);
    Renderer::new(device, scene, OFFSCREEN_FORMAT, Output::Readback, &view, options)
}

#[test]
fn the_rasterizer_leaves_nothing_on_any_error_path() {
    common::with_device(|d| {
        let s = scene();
        let options = full_options();
        let mut injected = 0;
        // The renderer: pipeline cache, environment, sky, pass and pipelines, the scene's
        // buffers, textures and sets, the shadow maps, the post chain.
        injected += fail_at_every_creation("Renderer::new", || free(d, renderer(d, &s, &options)));
        // Displacement: the tessellation stages and the height map.
        if d.features.tessellation_shader == vk::TRUE {
            let displaced = displaced_scene();
            let plain = RasterOptions::default();
            injected +=
                fail_at_every_creation("Renderer::new (displaced)", || free(d, renderer(d, &displaced, &plain)));
        }
        let r = Guard::new(d, renderer(d, &s, &options).unwrap());
        // `--show shadow-map`'s pipeline, made by Renderer::new from these parts.
        injected += fail_at_every_creation("ShadowMapView::new", || {
            let (raster, cache) = (&r.raster, r.cache.raw);
            free(d, ShadowMapView::new(d, cache, raster.render_pass, raster.frame_layout, raster.samples, &r.shadow))
        });
        // The frames in flight with their timers, and a frame's attachments.
        injected += fail_at_every_creation("Frames::new", || free(d, Frames::new(d, r.raster.frame_layout, 2, true)));
        let extent = vk::Extent2D { width: 64, height: 48 };
        injected += fail_at_every_creation("Targets::new", || {
            free(d, Targets::new(d, "test", &r.raster, r.post.as_ref(), extent))
        });
        drop(r);
        // A whole headless frame: the renderer, its frame, the colour image, the readback and
        // the submission (of a small scene: the renderer's own paths are covered above).
        let small = common::scene_file("small.toml");
        let request = Request::new(&small, 64, 48, headless::Method::Raster(options)).timed(true);
        injected += fail_at_every_creation("headless::render (raster)", || headless::render(d, &request).map(drop));
        eprintln!("rasterizer: {injected} failures injected in all");
    });
}

#[test]
fn texture_uploads_leave_nothing_on_any_error_path() {
    common::with_device(|d| {
        let image = image::RgbaImage::from_fn(64, 32, |x, y| image::Rgba([x as u8 * 4, y as u8 * 8, 128, 255]));
        fail_at_every_creation("Texture::from_rgba", || free(d, Texture::from_rgba(d, "test", &image)));
        let faces = image::RgbaImage::from_pixel(8, 48, image::Rgba([200, 100, 50, 255]));
        fail_at_every_creation("Texture::cube_from_faces", || {
            free(d, Texture::cube_from_faces(d, "test cube", &faces))
        });
    });
}

#[test]
fn the_ray_tracer_leaves_nothing_on_any_error_path() {
    common::with_device(|d| {
        let s = traced_scene();
        let opts = TraceOptions { aa: AaMode::Fixed(Pattern::Poisson), spp: 4, ..TraceOptions::default() };
        // The tracer compiles its kernel on first use, outside the injection (compiling it
        // again at every creation after it would take minutes): the failures fall on the
        // scene's buffers, textures and set, the images, the readback and the submissions.
        let tracer = Guard::new(d, Tracer::new(d).unwrap());
        tracer.render(d, &s, 32, 24, &opts).unwrap();
        fail_at_every_creation("Tracer::trace", || {
            let request = TraceRequest { scene: &s, width: 32, height: 24, opts: &opts, timings: true, frames: 2 };
            tracer.trace(d, &request, &mut Control::default()).map(drop)
        });
        // The ray-query backend's acceleration structures (their buffers, the build's inputs,
        // scratch, queries and timers, the compacted copies), where the device has them.
        if d.ray_query().is_ok() {
            let opts = TraceOptions { backend: rt::RtBackend::RayQuery, ..opts.clone() };
            tracer.render(d, &s, 32, 24, &opts).unwrap();
            fail_at_every_creation("Tracer::trace (ray-query)", || {
                let request = TraceRequest { scene: &s, width: 32, height: 24, opts: &opts, timings: true, frames: 1 };
                tracer.trace(d, &request, &mut Control::default()).map(drop)
            });
        }
        drop(tracer);
        fail_at_every_creation("Tracer::new", || free(d, Tracer::new(d)));
        // The window's ray tracer (its kernel is the last object it makes, so only the clean
        // run compiles it) and its images.
        let extent = vk::Extent2D { width: 32, height: 24 };
        fail_at_every_creation("Progressive::new", || {
            let mut p = Guard::new(d, Progressive::new(d, &s, &opts)?);
            p.resize(d, extent)?;
            Ok(())
        });
        // The intersection tests' kernel (rays.comp) and its buffers.
        let rays =
            [GpuRay { origin: Vec3::new(0.0, 1.5, 3.0), dir: Vec3::new(0.0, -0.4, -1.0), t_min: 0.0, t_max: 1e9 }];
        fail_at_every_creation("trace_rays", || rt::trace_rays(d, &s, &rays, Default::default()).map(drop));
    });
}

#[test]
fn the_windows_objects_leave_nothing_on_any_error_path() {
    common::with_device(|d| {
        // A small scene and the default options: the renderer's and the ray tracer's own paths
        // are covered above.
        let s = common::scene_file("small.toml");
        let options = RasterOptions::default();
        let trace = TraceOptions::default();
        // What the window makes besides its swapchain (which needs a display): the renderer,
        // the frames in flight, their semaphores and the ray tracer. The readback output
        // stands in for the presented one, which needs VK_KHR_swapchain.
        fail_at_every_creation("ViewObjects::new", || {
            let mut objects = Guard::new(d, ViewObjects::new(d, &s, OFFSCREEN_FORMAT, Output::Readback, &options)?);
            objects.ray_tracer(d, &s, &trace)?;
            Ok(())
        });
    });
}
