//! The rasterizer as one object: pipeline cache, the raster pass, the scene's GPU resources, sky
//! and post chain. The frames in flight are not its own: the front end (the headless path,
//! `raster/offscreen.rs`, or the window, `app/view/`) owns them and hands each frame in, so that
//! the window's raster and ray-tracing modes share one frame loop.

use std::cell::Cell;

use anyhow::Result;

use crate::error::UserError;
use crate::geometry::camera::Camera;
use crate::gpu::frame::{Frame, FrameUniforms, Frames, LightLayout};
use crate::limits::Budget;
use crate::raster::cull::CullView;
use crate::raster::frustum::Frustum;
use crate::raster::instances::Counts;
use crate::raster::output::Output;
use crate::raster::pass::{Raster, RasterOptions};
use crate::raster::post::{PostPass, HDR_FORMAT};
use crate::raster::resources::{GpuScene, SceneData};
use crate::raster::shadow::pass::shadowed_lights;
use crate::raster::shadow::resolution::Screen;
use crate::raster::shadow::show::ShadowMapView;
use crate::raster::shadow::ShadowPass;
use crate::raster::sky::{self, Environment, Sky};
use crate::raster::targets::Targets;
use crate::raster::tessellate::ViewBound;
use crate::scene::Scene;
use crate::vk::guard::{destroy_in_order, Guard};
use crate::vk::pipeline_cache::PipelineCache;
use crate::vk::types as vk;
use crate::vk::{Device, Recorder};

pub struct Renderer {
    pub cache: PipelineCache,
    pub raster: Raster,
    pub gpu_scene: GpuScene,
    /// The post chain, when the scene renders into the HDR image.
    pub post: Option<PostPass>,
    /// The environment cube map, when the skybox or a material samples it.
    pub environment: Option<Environment>,
    /// The skybox, when the scene asks for the sky.
    pub sky: Option<Sky>,
    /// The shadow maps of the lights that cast shadows (a 1×1 stand-in when none does).
    pub shadow: ShadowPass,
    /// `--show shadow-map`: the picture is the first shadowed light's maps.
    pub shadow_view: Option<ShadowMapView>,
    /// The supersampling factor the frame's extent carries: the error bound is in final pixels.
    ssaa: u32,
    /// `RasterOptions::instancing` and `view_culling`.
    instancing: bool,
    view_culling: bool,
    /// The last recorded scene pass's draws and the objects it left out.
    last: Cell<Counts>,
}

impl Renderer {
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        device: &Device,
        scene: &Scene,
        color_format: vk::Format,
        output: Output,
        view: &ViewBound,
        options: &RasterOptions,
    ) -> Result<Self> {
        // The user's files first: an error there leaves no GPU object behind.
        let mut budget = Budget::for_device(device);
        let data = SceneData::load(scene, view, options.levels_of_detail, &mut budget)?;
        // The environment cube map only if the skybox or some material samples it.
        let reflecting = data.uses_environment();
        let environment_faces =
            (scene.sky || reflecting).then(|| sky::environment_faces(scene, &mut budget.textures)).transpose()?;
        // Pipelines only for the variants the scene's objects use.
        let keys = data.pipeline_keys();
        let bounds = data.world_bounds();
        let receivers = data.draw_bounds();
        options.depth.check_near(scene, &bounds)?;
        // Each part goes into a guard as it is made: a part that fails (an unsupported option,
        // a device limit) frees the parts made before it, so that no Vulkan object is left.
        let cache = Guard::new(device, PipelineCache::new(device)?);
        let environment = Guard::new(device, environment_faces.map(|f| Environment::new(device, &f)).transpose()?);
        // With the post chain the scene pass draws into the HDR image, which the post pass
        // samples and writes, tone mapped, to the real target.
        let (scene_format, scene_output) = match options.post {
            Some(_) => (HDR_FORMAT, Output::Sampled),
            None => (color_format, output),
        };
        let env_layout = environment.as_ref().filter(|_| reflecting).map(|e| e.set_layout);
        // Only the lights with shadow maps get the shadow lookup compiled in.
        let lights = LightLayout::of(scene, shadowed_lights(scene, &bounds, &options.shadow));
        let raster = Guard::new(
            device,
            Raster::new(device, cache.raw, scene_format, scene_output, &keys, lights, options, env_layout)?,
        );
        let gpu_scene = Guard::new(device, GpuScene::new(device, scene, data, raster.material_layout)?);
        let sky = match (scene.sky, environment.as_ref()) {
            (true, Some(env)) => Some(Sky::new(
                device,
                cache.raw,
                raster.render_pass,
                raster.frame_layout,
                env,
                raster.samples,
                raster.depth,
            )?),
            _ => None,
        };
        let sky = Guard::new(device, sky);
        let post = Guard::new(
            device,
            options.post.map(|p| PostPass::new(device, cache.raw, color_format, output, &p)).transpose()?,
        );
        let width = view.image_width.unwrap_or(view.image_height * scene.width / scene.height.max(1));
        let screen = Screen { camera: &scene.camera, width, height: view.image_height };
        let shadow = Guard::new(
            device,
            ShadowPass::new(device, cache.raw, scene, bounds, &receivers, &screen, &options.shadow)?,
        );
        let shadow_view = match options.show {
            crate::shading::Show::ShadowMap => {
                let view = ShadowMapView::new(
                    device,
                    cache.raw,
                    raster.render_pass,
                    raster.frame_layout,
                    raster.samples,
                    &shadow,
                )?;
                Some(view.ok_or_else(|| {
                    UserError::Message(format!(
                        "--show shadow-map: no light of {} casts a shadow (`shadows` is off on every light, `--shadows off` was given, or the scene has one object)",
                        scene.origin
                    ))
                })?)
            }
            _ => None,
        };
        let shadow_view = Guard::new(device, shadow_view);
        Ok(Self {
            shadow_view: shadow_view.disarm(),
            shadow: shadow.disarm(),
            post: post.disarm(),
            sky: sky.disarm(),
            gpu_scene: gpu_scene.disarm(),
            raster: raster.disarm(),
            environment: environment.disarm(),
            cache: cache.disarm(),
            ssaa: options.ssaa.max(1),
            instancing: options.instancing,
            view_culling: options.view_culling,
            last: Cell::new(Counts::default()),
        })
    }

    /// Points the set 0 of each of the front end's frames at this renderer's shadow maps: once,
    /// after the frames are made (they are made for a renderer, with its set-0 layout), not per
    /// frame.
    pub fn bind_frames(&self, device: &Device, frames: &Frames) {
        self.shadow.bind(device, frames.frames.iter().map(|f| f.set));
    }

    /// Records one whole raster frame into `output` (an output framebuffer of `targets`): the
    /// scene pass, into the HDR image when there is a post chain, then the post chain, into
    /// `frame`'s command buffer (claimed and begun by the front end's `Frames`: `rec`), its set-0
    /// uniforms written and its timer used.
    #[allow(clippy::too_many_arguments)]
    pub fn record_frame(
        &self,
        rec: &Recorder,
        frame: &mut Frame,
        targets: &Targets,
        output: vk::Framebuffer,
        extent: vk::Extent2D,
        scene: &Scene,
        camera: &Camera,
    ) {
        self.record_scene(rec, frame, targets.scene_framebuffer(output), extent, scene, camera);
        self.record_post(rec, frame, output, extent);
    }

    /// Writes this frame's camera and lights, and records the scene pass (timed when timings
    /// are on).
    fn record_scene(
        &self,
        rec: &Recorder,
        frame: &mut Frame,
        framebuffer: vk::Framebuffer,
        extent: vk::Extent2D,
        scene: &Scene,
        camera: &Camera,
    ) {
        let aspect = extent.width as f64 / extent.height.max(1) as f64;
        // Each procedural shape at the coarsest level of detail this camera allows (for the
        // first camera, the cut it was tessellated with at load).
        let height = extent.height / self.ssaa;
        let levels_changed = self.gpu_scene.select_levels(&ViewBound::new(camera, height, self.gpu_scene.max_error_px));
        let mut uniforms = FrameUniforms::new(scene, camera, aspect, self.raster.depth.reverse_z);
        let shadows = self.shadow.prepare(scene, camera, aspect);
        uniforms.shadow_lights = shadows.lights;
        uniforms.shadow_matrices = shadows.matrices;
        frame.uniforms.write(0, &[uniforms]);
        // The shadow maps first, outside the scene pass (their own render pass), only the layers
        // whose view changed; timed only when some light casts a shadow and some layer is drawn,
        // so that a frame that reuses the maps has no "shadow" time.
        let stale = self.shadow.stale(&shadows.matrices, levels_changed);
        {
            let timed = self.shadow.active() && stale != 0;
            let _shadow = rec.timed(frame.timer.as_mut().filter(|_| timed), "shadow");
            self.shadow.record(rec, &self.gpu_scene, &shadows.matrices, stale);
        }
        let _raster = rec.timed(frame.timer.as_mut(), "raster");
        if let Some(shown) = &self.shadow_view {
            // `--show shadow-map`: the maps in place of the scene's draws.
            let pass = self.raster.begin(rec, framebuffer, extent, self.gpu_scene.background);
            shown.record(&pass, frame.set, extent);
        } else {
            let reverse_z = self.raster.depth.reverse_z;
            let view = CullView::new(camera, aspect, reverse_z);
            let frustum = self.view_culling.then(|| Frustum::new(camera, aspect, reverse_z));
            let counts = self.raster.record(
                rec,
                framebuffer,
                extent,
                frame.set,
                &view,
                frustum.as_ref(),
                &self.gpu_scene,
                self.environment.as_ref(),
                self.sky.as_ref(),
                self.instancing,
            );
            self.last.set(counts);
        }
    }

    /// The draw calls the last recorded frame made: the scene pass's (one per batch of its
    /// objects in view, src/raster/instances.rs, and the sky's) and the shadow maps' (one per
    /// object in each layer drawn).
    pub fn draws_last(&self) -> u64 {
        let objects = self.gpu_scene.draws.len() as u64;
        let shadow = if self.shadow.active() { self.shadow.drawn_last() as u64 * objects } else { 0 };
        let scene = if self.shadow_view.is_some() { 0 } else { self.last.get().draws as u64 };
        scene + self.sky.is_some() as u64 + shadow
    }

    /// The objects the last recorded scene pass left out, outside the view.
    pub fn culled_last(&self) -> u64 {
        self.last.get().culled as u64
    }

    /// Records the post chain into `framebuffer` (the output framebuffer), after the scene pass
    /// in the same command buffer. Does nothing without a post chain.
    fn record_post(&self, rec: &Recorder, frame: &mut Frame, framebuffer: vk::Framebuffer, extent: vk::Extent2D) {
        let Some(post) = &self.post else { return };
        let _post = rec.timed(frame.timer.as_mut(), "post");
        post.record(rec, framebuffer, extent);
    }
}

destroy_in_order!(
    Renderer { post, sky, shadow_view, shadow, gpu_scene, raster, environment, cache } without { ssaa, instancing, view_culling, last }
);
