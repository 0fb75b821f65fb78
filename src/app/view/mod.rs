//! `ashlar view`: the scene in a winit window with a real swapchain.
//!
//! Mouse: left-drag orbits the camera about the look point, the wheel zooms. Keys: P cycles the
//! present mode (FIFO → MAILBOX → IMMEDIATE → FIFO_RELAXED), M switches between rasterization
//! and ray tracing (which accumulates samples while the camera is still and restarts when it
//! moves), S cycles the shading model, Esc or Q quits. The title shows the method, the present
//! mode, the swapchain's image count and the frame time.

pub mod overhead;
pub mod swapchain;

use std::mem::ManuallyDrop;
use std::path::PathBuf;
use std::time::Instant;

use anyhow::{Context as _, Result};
use gpu_allocator::MemoryLocation;
use raw_window_handle::{HasDisplayHandle, HasWindowHandle};
use winit::application::ApplicationHandler;
use winit::dpi::PhysicalSize;
use winit::event::{ElementState, MouseButton, MouseScrollDelta, WindowEvent};
use winit::event_loop::{ActiveEventLoop, ControlFlow, EventLoop};
use winit::keyboard::{Key, NamedKey};
use winit::window::{Window, WindowId};

use crate::app::cli::{Method, ViewArgs};
use crate::app::session::{load_scene, Session};
use crate::app::view::overhead::{Clock, Overhead, ACQUIRE, PRESENT, RECORD, SUBMIT};
use crate::app::view::swapchain::{choose_format, choose_present_mode, Swapchain};
use crate::error::UserError;
use crate::geometry::camera::Camera;
use crate::gpu::frame::{Frames, FRAMES_IN_FLIGHT};
use crate::raster::output::Output;
use crate::raster::pass::RasterOptions;
use crate::raster::renderer::Renderer;
use crate::raster::tessellate::ViewBound;
use crate::raytrace::gpu::{Progressive, TraceOptions};
use crate::scene::Scene;
use crate::shading::ShadingModel;
use crate::vk::convert::{is_bgra, present_mode_name, PresentMode};
use crate::vk::guard::{destroy_in_order, Destroy, Guard};
use crate::vk::swapchain::Acquired;
use crate::vk::types as vk;
use crate::vk::{sync, Buffer, Device, DeviceRequest, Instance, Recorder};

pub fn run(args: &ViewArgs, session: &mut Session) -> Result<()> {
    let scene = load_scene(args.scene.as_ref())?;
    let event_loop = EventLoop::new().map_err(|e| {
        // winit's OS errors begin "os error at SOURCE:LINE:", a file of the machine ashlar was
        // built on: only what follows is the user's to read.
        let e = e.to_string();
        let why = e.strip_prefix("os error at ").and_then(|r| r.splitn(3, ':').nth(2)).unwrap_or(&e).trim();
        UserError::Message(format!("cannot open a window ({why}); is there a display? `ashlar render` needs none"))
    })?;
    let mut scene = scene;
    args.raster.apply(&mut scene);
    // The camera moves: each shape gets its chain of levels of detail.
    let options = RasterOptions { levels_of_detail: true, ..args.raster.options(1)? };
    let mut app = App {
        session,
        scene,
        wanted_mode: args.present_mode,
        max_frames: args.frames,
        screenshot: args.screenshot.clone(),
        options,
        method: args.trace.method,
        trace: args.trace.options()?,
        state: None,
        error: None,
    };
    event_loop.run_app(&mut app).context("window event loop")?;
    let result = match app.state.take() {
        Some(state) => state.finish(app.screenshot.as_ref()),
        None => Ok(()),
    };
    match app.error.take() {
        Some(e) => Err(e),
        None => result,
    }
}

struct App<'a> {
    session: &'a mut Session,
    scene: Scene,
    wanted_mode: PresentMode,
    max_frames: Option<u64>,
    screenshot: Option<PathBuf>,
    options: RasterOptions,
    method: Method,
    trace: TraceOptions,
    state: Option<ViewState>,
    error: Option<anyhow::Error>,
}

/// The window's GPU objects, freed in one place whatever path closes the window: when the
/// [`ViewState`] that holds them drops (after a wait for the device), or, while they are being
/// made, by the guards of [`ViewObjects::new`]. Made in this order: the renderer, the frames in
/// flight, the image-available semaphores; then, as they are needed, the ray tracer, the
/// swapchain and the screenshot buffers.
pub struct ViewObjects {
    pub renderer: Renderer,
    /// The frames in flight, shared by both methods: one frame loop (`draw`) records either the
    /// raster frame or the ray tracer's into the same command buffer, fence and timer.
    pub frames: Frames,
    /// Signalled by image acquisition; one per frame in flight, reused only after that frame's
    /// fence (and so the submit that waited on it) completed.
    image_available: Vec<vk::Semaphore>,
    /// The ray tracer, made the first time ray tracing is chosen.
    pub tracer: Option<Progressive>,
    pub swapchain: Option<Swapchain>,
    /// Per frame in flight, when `--screenshot` was given: the frame's image is copied here.
    readbacks: Vec<Buffer>,
}

destroy_in_order!(ViewObjects { readbacks, swapchain, tracer, image_available, frames, renderer });

impl ViewObjects {
    /// The renderer for `scene` drawing `format` images (which end in `output`: presented, in
    /// the window), its frames in flight and their semaphores. Everything made so far is freed
    /// if a step fails.
    pub fn new(
        device: &Device,
        scene: &Scene,
        format: vk::Format,
        output: Output,
        options: &RasterOptions,
    ) -> Result<Self> {
        // Procedural shapes get their chains of levels of detail here, once: each frame picks
        // the level the moved camera and the window's height need (src/raster/lod.rs), so the
        // frame loop allocates nothing.
        let view = ViewBound::new(&scene.camera, scene.height, options.max_error_px);
        let renderer = Guard::new(device, Renderer::new(device, scene, format, output, &view, options)?);
        let frames = Guard::new(device, Frames::new(device, renderer.raster.frame_layout, FRAMES_IN_FLIGHT, true)?);
        renderer.bind_frames(device, &frames);
        let mut image_available = Guard::new(device, Vec::new());
        for i in 0..FRAMES_IN_FLIGHT {
            image_available.push(sync::semaphore(device, &format!("image available {i}"))?);
        }
        Ok(Self {
            image_available: image_available.disarm(),
            frames: frames.disarm(),
            renderer: renderer.disarm(),
            tracer: None,
            swapchain: None,
            readbacks: Vec::new(),
        })
    }

    /// The ray tracer for `scene`, made on its first use (an event, not the frame loop).
    pub fn ray_tracer(&mut self, device: &Device, scene: &Scene, trace: &TraceOptions) -> Result<&mut Progressive> {
        if self.tracer.is_none() {
            self.tracer = Some(Progressive::new(device, scene, trace)?);
        }
        Ok(self.tracer.as_mut().expect("just made"))
    }
}

/// Everything that lives as long as the window. The GPU objects are freed when it drops, after
/// a wait for the device; then the device (and with it the surface, the instance's) and the
/// window last, in the order the fields are declared.
struct ViewState {
    objects: ManuallyDrop<ViewObjects>,
    method: Method,
    trace: TraceOptions,
    options: RasterOptions,
    /// `S` cycles every material through the shading models; None keeps the scene's own.
    shading: Option<ShadingModel>,
    readbacks_wanted: bool,
    surface: vk::SurfaceKHR,
    format: vk::SurfaceFormatKHR,
    present_mode: vk::PresentModeKHR,
    wanted_mode: PresentMode,
    device: Device,
    window: Window,

    camera: Camera,
    scene: Scene,
    needs_recreate: bool,
    presented: u64,
    /// The frame slot of the last presented frame, for the screenshot.
    last_slot: Option<usize>,
    drag: Option<(f64, f64)>,
    cursor: (f64, f64),
    title_clock: Instant,
    title_frames: u32,
    gpu_ms: f64,
    /// For the summary at exit: when the first frame was presented, and the GPU times read.
    first_present: Option<Instant>,
    gpu_samples: Vec<f64>,
    /// The CPU time of each frame's acquire, record, submit and present, per present mode.
    overhead: Overhead,
}

impl Drop for ViewState {
    fn drop(&mut self) {
        // A failed wait means a lost device, whose objects may be freed all the same.
        let _ = self.device.wait_idle();
        // SAFETY: the device is idle (or lost), nothing is used after the window closes, and
        // `objects` is not touched again (the state is being dropped).
        unsafe { ManuallyDrop::take(&mut self.objects).destroy(&self.device) };
    }
}

fn extent_of(size: PhysicalSize<u32>) -> vk::Extent2D {
    vk::Extent2D { width: size.width, height: size.height }
}

impl ViewState {
    fn new(event_loop: &ActiveEventLoop, app: &mut App) -> Result<Self> {
        let attrs = Window::default_attributes()
            .with_title("ashlar")
            .with_inner_size(PhysicalSize::new(app.scene.width, app.scene.height));
        let window = event_loop.create_window(attrs).context("creating the window")?;
        let display = window.display_handle().context("display handle")?.as_raw();
        let handle = window.window_handle().context("window handle")?.as_raw();
        let mut instance = app.session.instance(Instance::surface_extensions(display)?)?;
        // The instance owns the surface; the window outlives both (it is dropped last).
        let surface = instance.create_window_surface(display, handle)?;
        let device =
            Device::new(instance, &DeviceRequest { selector: app.session.device.as_deref(), surface: Some(surface) })?;
        let format = choose_format(&device, surface)?;
        let present_mode = choose_present_mode(&device, surface, app.wanted_mode)?;
        let objects = ViewObjects::new(&device, &app.scene, format.format, Output::Present, &app.options)?;
        // From here the state owns every object: an error below drops it, which frees them.
        let mut state = Self {
            objects: ManuallyDrop::new(objects),
            method: Method::Raster,
            trace: app.trace.clone(),
            options: app.options,
            shading: None,
            readbacks_wanted: false,
            surface,
            format,
            present_mode,
            wanted_mode: app.wanted_mode,
            device,
            window,
            camera: app.scene.camera.clone(),
            scene: app.scene.clone(),
            needs_recreate: true,
            presented: 0,
            last_slot: None,
            drag: None,
            cursor: (0.0, 0.0),
            title_clock: Instant::now(),
            title_frames: 0,
            gpu_ms: 0.0,
            first_present: None,
            // Reserved for a `--frames N` run (up to the overhead rings' size), so that its frames
            // do not grow it.
            gpu_samples: Vec::with_capacity(app.max_frames.map_or(0, |n| n.min(16_384) as usize)),
            overhead: Overhead::new(&PresentMode::ALL.map(PresentMode::to_vk), app.max_frames),
        };
        state.want_screenshots(app.screenshot.is_some());
        if app.method == Method::Raytrace {
            state.set_method(Method::Raytrace)?;
        }
        Ok(state)
    }

    fn want_screenshots(&mut self, on: bool) {
        // Made (or freed) with the swapchain.
        self.needs_recreate |= on;
        self.readbacks_wanted = on;
    }

    /// Re-creates the swapchain (and the screenshot buffers) for the window's size and the
    /// chosen present mode. Waits for the device: recreation is rare and must not race frames.
    fn recreate(&mut self) -> Result<()> {
        self.device.wait_idle()?;
        let objects = &mut *self.objects;
        // SAFETY: the device is idle.
        unsafe { std::mem::take(&mut objects.readbacks).destroy(&self.device) };
        let old = objects.swapchain.take();
        // A new size draws the shadow maps again (a cascade's fit follows the aspect; the
        // matrices would tell, this says it).
        objects.renderer.shadow.invalidate();
        objects.swapchain = Swapchain::new(
            &self.device,
            self.surface,
            self.format,
            self.present_mode,
            extent_of(self.window.inner_size()),
            &objects.renderer,
            old,
        )?;
        if let (Some(sc), true) = (&objects.swapchain, self.readbacks_wanted) {
            if !sc.can_read_back {
                return Err(UserError::Message(
                    "this surface's images cannot be copied (no TRANSFER_SRC usage), so --screenshot cannot work"
                        .into(),
                )
                .into());
            }
            let size = sc.extent.width as u64 * sc.extent.height as u64 * 4;
            for i in 0..FRAMES_IN_FLIGHT {
                objects.readbacks.push(Buffer::new(
                    &self.device,
                    &format!("screenshot readback {i}"),
                    size,
                    vk::BufferUsageFlags::TRANSFER_DST,
                    MemoryLocation::GpuToCpu,
                )?);
            }
        }
        if let (Some(tracer), Some(sc)) = (&mut objects.tracer, &objects.swapchain) {
            tracer.resize(&self.device, sc.extent)?;
        }
        self.needs_recreate = false;
        self.update_title();
        Ok(())
    }

    /// Switches between rasterization and ray tracing. The ray tracer is made on first use (an
    /// event, not the frame loop) and copies into the swapchain images, so they must allow it.
    fn set_method(&mut self, method: Method) -> Result<()> {
        if method == Method::Raytrace && self.objects.tracer.is_none() {
            self.objects.ray_tracer(&self.device, &self.scene, &self.trace)?;
            self.needs_recreate = true; // sizes the tracer's images with the swapchain
        }
        if let (Method::Raytrace, Some(sc)) = (method, &self.objects.swapchain) {
            if !sc.can_write {
                return Err(UserError::Message("this surface's images cannot be copied into (no TRANSFER_DST usage), so the window cannot show the ray tracer".into()).into());
            }
        }
        self.method = method;
        eprintln!("ashlar: method {}", method_name(method));
        Ok(())
    }

    /// Re-creates the renderer with every material shaded by the next model (on a key press:
    /// pipelines are made for the models in use only, so a new model needs new pipelines).
    fn cycle_shading(&mut self) -> Result<()> {
        let next = match self.shading {
            None => ShadingModel::ALL[0],
            Some(m) => {
                ShadingModel::ALL
                    [(ShadingModel::ALL.iter().position(|&x| x == m).unwrap() + 1) % ShadingModel::ALL.len()]
            }
        };
        self.device.wait_idle()?;
        let mut scene = self.scene.clone();
        scene.materials.iter_mut().for_each(|m| m.shading = next);
        let view = ViewBound::new(&scene.camera, scene.height, self.options.max_error_px);
        let renderer = Guard::new(
            &self.device,
            Renderer::new(&self.device, &scene, self.format.format, Output::Present, &view, &self.options)?,
        );
        // The frames' set-0 descriptor sets were allocated with the old renderer's layout.
        let frames = Frames::new(&self.device, renderer.raster.frame_layout, FRAMES_IN_FLIGHT, true)?;
        renderer.bind_frames(&self.device, &frames);
        let objects = &mut *self.objects;
        let old = (
            std::mem::replace(&mut objects.renderer, renderer.disarm()),
            std::mem::replace(&mut objects.frames, frames),
        );
        // SAFETY: the device is idle (waited for above), so no frame uses the old frames or renderer.
        unsafe { old.destroy(&self.device) };
        self.shading = Some(next);
        // The framebuffers belong to the old render pass.
        self.needs_recreate = true;
        eprintln!("ashlar: shading {}", next.name());
        Ok(())
    }

    fn update_title(&mut self) {
        let images = self.objects.swapchain.as_ref().map_or(0, |s| s.images().len());
        let elapsed = self.title_clock.elapsed().as_secs_f64();
        let ms = if self.title_frames > 0 { elapsed * 1e3 / self.title_frames as f64 } else { 0.0 };
        self.window.set_title(&format!(
            "ashlar — {}{}, {}, {} images — {:.2} ms/frame (GPU {:.2} ms)",
            method_name(self.method),
            match (self.method, &self.objects.tracer) {
                (Method::Raytrace, Some(t)) => format!(" ({} frames × {} spp)", t.frames, self.trace.spp.max(1)),
                _ => self.shading.map_or(String::new(), |m| format!(" ({})", m.name())),
            },
            present_mode_name(self.present_mode),
            images,
            ms,
            self.gpu_ms
        ));
        self.title_clock = Instant::now();
        self.title_frames = 0;
    }

    /// Draws and presents one frame. Returns whether a frame was presented.
    fn draw(&mut self) -> Result<bool> {
        if self.needs_recreate || self.objects.swapchain.is_none() {
            self.recreate()?;
        }
        let d = &self.device;
        let objects = &mut *self.objects;
        let Some(sc) = &objects.swapchain else {
            return Ok(false); // zero-size window: paused
        };
        let extent = sc.extent;

        // The one CPU wait of the frame loop: for the frame FRAMES_IN_FLIGHT submissions ago.
        let mut clock = Clock::start();
        let slot = objects.frames.begin(d)?;
        clock.fence();
        if let Some(t) = &objects.frames.frames[slot].timer {
            // Nothing was recorded in this slot before its first use.
            if let Ok(times) = t.read(d) {
                if !times.is_empty() {
                    self.gpu_ms = times.iter().map(|t| t.ms).sum();
                    self.gpu_samples.push(self.gpu_ms);
                }
            }
        }
        // Reading the last frame's timestamps counts as recording this one.
        clock.part(RECORD);
        // The semaphore is unsignalled: its frame slot's previous wait completed (the slot's
        // fence was waited for in `begin`).
        let index = match sc.acquire(d, objects.image_available[slot])? {
            Acquired::Image { index, suboptimal } => {
                // Draw this one (its semaphore is signalled), re-create before the next.
                self.needs_recreate |= suboptimal;
                index as usize
            }
            Acquired::OutOfDate => {
                self.needs_recreate = true;
                return Ok(false);
            }
        };
        clock.part(ACQUIRE);

        let rec = objects.frames.begin_commands(d)?;
        let frame = objects.frames.current();
        let image = sc.images()[index];
        // Where the first use of the acquired image is: the raster pass writes it as a colour
        // attachment, the ray tracer copies into it.
        let first_use = match (self.method, &mut objects.tracer) {
            (Method::Raytrace, Some(tracer)) => {
                let timer = frame.timer.as_mut();
                tracer.record(&rec, &self.scene, &self.camera, image, is_bgra(sc.format), timer);
                vk::PipelineStageFlags::TRANSFER
            }
            _ => {
                let output = sc.outputs.framebuffers[index];
                objects.renderer.record_frame(
                    &rec,
                    frame,
                    &sc.outputs.targets,
                    output,
                    extent,
                    &self.scene,
                    &self.camera,
                );
                vk::PipelineStageFlags::COLOR_ATTACHMENT_OUTPUT
            }
        };
        if let Some(buffer) = objects.readbacks.get(slot) {
            record_copy_out(&rec, image, extent, buffer);
        }
        clock.part(RECORD);
        let wait = (objects.image_available[slot], first_use);
        objects.frames.submit(rec, Some(wait), &[sc.outputs.render_finished[index]])?;
        clock.part(SUBMIT);

        // After the submit that signals the image's render-finished semaphore, on this queue.
        self.needs_recreate |= sc.present(d, index as u32)?;
        clock.part(PRESENT);
        self.overhead.record(self.present_mode, clock.sample);
        self.presented += 1;
        self.first_present.get_or_insert_with(Instant::now);
        self.last_slot = Some(slot);
        self.title_frames += 1;
        if self.title_clock.elapsed().as_secs_f64() > 0.5 {
            self.update_title();
        }
        Ok(true)
    }

    fn cycle_present_mode(&mut self) -> Result<()> {
        self.wanted_mode = PresentMode::from_vk(self.present_mode).unwrap_or(PresentMode::Fifo).next();
        self.present_mode = choose_present_mode(&self.device, self.surface, self.wanted_mode)?;
        eprintln!("ashlar: present mode {}", present_mode_name(self.present_mode));
        self.needs_recreate = true;
        Ok(())
    }

    /// Saves the screenshot (if asked); the state's drop then frees everything.
    fn finish(self, screenshot: Option<&PathBuf>) -> Result<()> {
        let idle = self.device.wait_idle();
        if let (Some(t0), true) = (self.first_present, self.presented > 1) {
            let mut gpu = self.gpu_samples.clone();
            gpu.sort_by(f64::total_cmp);
            crate::verbose!(
                "{} frames presented ({}), {:.2} ms per frame, median GPU time {:.3} ms; the last frame made {} draws ({} shadow-map layers drawn, {} objects outside the view culled)",
                self.presented,
                present_mode_name(self.present_mode),
                t0.elapsed().as_secs_f64() * 1e3 / (self.presented - 1) as f64,
                gpu.get(gpu.len() / 2).copied().unwrap_or(0.0),
                self.objects.renderer.draws_last(),
                self.objects.renderer.shadow.drawn_last(),
                self.objects.renderer.culled_last()
            );
        }
        if self.presented > 0 {
            // Printed, not asserted anywhere: speed is measured (docs/bench.md).
            for line in self.overhead.summary().lines() {
                eprintln!("ashlar: {line}");
            }
        }
        let saved = match (screenshot, self.last_slot, &self.objects.swapchain) {
            (Some(path), Some(slot), Some(sc)) if idle.is_ok() => {
                save_screenshot(&self.objects.readbacks[slot], sc, path)
            }
            (Some(path), _, _) => {
                Err(UserError::file(path, "no frame was presented, so there is no screenshot").into())
            }
            _ => Ok(()),
        };
        drop(self);
        idle?;
        saved
    }
}

/// Copies the frame's swapchain image into `buffer` after the render pass (for `--screenshot`),
/// leaving the image ready to present.
fn record_copy_out(rec: &Recorder, image: vk::Image, extent: vk::Extent2D, buffer: &Buffer) {
    use crate::vk::barrier::Use;
    let range = crate::vk::image::COLOR_RANGE;
    rec.image_barrier(image, range, Use::PresentableColorAttachment, Use::TransferSrc);
    crate::vk::readback::record_readback(rec, image, extent, buffer);
    rec.image_barrier(image, range, Use::TransferSrc, Use::Present);
}

fn save_screenshot(buffer: &Buffer, sc: &Swapchain, path: &std::path::Path) -> Result<()> {
    let n = (sc.extent.width * sc.extent.height * 4) as usize;
    let mut pixels = buffer.mapped_ref()[..n].to_vec();
    if is_bgra(sc.format) {
        for p in pixels.chunks_exact_mut(4) {
            p.swap(0, 2);
        }
    }
    for p in pixels.chunks_exact_mut(4) {
        p[3] = 255;
    }
    let img = image::RgbaImage::from_raw(sc.extent.width, sc.extent.height, pixels).expect("size matches");
    crate::app::output::save_image(&img, path)?;
    Ok(())
}

impl ApplicationHandler for App<'_> {
    fn resumed(&mut self, event_loop: &ActiveEventLoop) {
        if self.state.is_some() {
            return;
        }
        match ViewState::new(event_loop, self) {
            Ok(s) => self.state = Some(s),
            Err(e) => {
                self.error = Some(e);
                event_loop.exit();
            }
        }
    }

    fn window_event(&mut self, event_loop: &ActiveEventLoop, _id: WindowId, event: WindowEvent) {
        let Some(state) = &mut self.state else { return };
        let result: Result<()> = (|| {
            match event {
                WindowEvent::CloseRequested => event_loop.exit(),
                WindowEvent::Resized(_) => state.needs_recreate = true,
                WindowEvent::RedrawRequested => {
                    let presented = state.draw()?;
                    if presented && self.max_frames.is_some_and(|n| state.presented >= n) {
                        event_loop.exit();
                    }
                }
                WindowEvent::KeyboardInput { event, .. } if event.state == ElementState::Pressed && !event.repeat => {
                    match event.logical_key.as_ref() {
                        Key::Named(NamedKey::Escape) => event_loop.exit(),
                        Key::Character(c) if c.eq_ignore_ascii_case("q") => event_loop.exit(),
                        Key::Character(c) if c.eq_ignore_ascii_case("p") => state.cycle_present_mode()?,
                        Key::Character(c) if c.eq_ignore_ascii_case("m") => {
                            let next = if state.method == Method::Raster { Method::Raytrace } else { Method::Raster };
                            state.set_method(next)?;
                        }
                        Key::Character(c) if c.eq_ignore_ascii_case("s") => state.cycle_shading()?,
                        _ => {}
                    }
                }
                WindowEvent::MouseInput { state: s, button: MouseButton::Left, .. } => {
                    state.drag = (s == ElementState::Pressed).then_some(state.cursor);
                }
                WindowEvent::CursorMoved { position, .. } => {
                    state.cursor = (position.x, position.y);
                    if let Some((x, y)) = state.drag {
                        state.camera.orbit((position.x - x) * 0.01, (position.y - y) * 0.01);
                        state.drag = Some(state.cursor);
                    }
                }
                WindowEvent::MouseWheel { delta, .. } => {
                    let lines = match delta {
                        MouseScrollDelta::LineDelta(_, y) => y as f64,
                        MouseScrollDelta::PixelDelta(p) => p.y / 40.0,
                    };
                    state.camera.zoom(0.9f64.powf(lines));
                }
                _ => {}
            }
            Ok(())
        })();
        if let Err(e) = result {
            self.error = Some(e);
            event_loop.exit();
        }
    }

    fn about_to_wait(&mut self, event_loop: &ActiveEventLoop) {
        if let Some(state) = &self.state {
            // Render continuously while there is something to draw; a minimised window waits for
            // events (a resize) instead of spinning.
            let size = state.window.inner_size();
            if size.width > 0 && size.height > 0 {
                event_loop.set_control_flow(ControlFlow::Poll);
                state.window.request_redraw();
            } else {
                event_loop.set_control_flow(ControlFlow::Wait);
            }
        }
    }
}

fn method_name(m: Method) -> &'static str {
    match m {
        Method::Raster => "raster",
        Method::Raytrace => "ray tracing",
    }
}
