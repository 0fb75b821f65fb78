//! The rasterizer as one object: pipeline cache, the raster pass, the scene's GPU resources and
//! the frames in flight. The headless path (`offscreen.rs`) and the window (`view.rs`) both drive
//! it; they differ only in where the colour attachment comes from and where it goes.

use anyhow::Result;
use ash::vk;

use crate::camera::Camera;
use crate::frame::{FrameUniforms, Frames};
use crate::gpu_scene::PipelineKey;
use crate::gpu_scene::{GpuScene, SceneData};
use crate::hdr::{PostPass, HDR_FORMAT};
use crate::limits::Budget;
use crate::pass::Output;
use crate::raster::{Raster, RasterOptions};
use crate::scene::Scene;
use crate::sky::{self, Environment, Sky};
use crate::targets::Targets;
use crate::tessellate::ViewBound;
use crate::vk::pipeline_cache::PipelineCache;
use crate::vk::Device;

pub struct Renderer {
    pub cache: PipelineCache,
    pub raster: Raster,
    pub gpu_scene: GpuScene,
    pub frames: Frames,
    /// The post chain, when the scene renders into the HDR image.
    pub post: Option<PostPass>,
    /// The environment cube map, when the skybox or a material samples it.
    pub environment: Option<Environment>,
    /// The skybox, when the scene asks for the sky.
    pub sky: Option<Sky>,
}

/// What `Renderer::new` has made so far, freed in reverse if a later part fails.
#[derive(Default)]
struct Parts {
    cache: Option<PipelineCache>,
    environment: Option<Environment>,
    raster: Option<Raster>,
    gpu_scene: Option<GpuScene>,
    sky: Option<Sky>,
    post: Option<PostPass>,
}

impl Parts {
    fn destroy(self, device: &Device) {
        if let Some(p) = self.post {
            p.destroy(device);
        }
        if let Some(s) = self.sky {
            s.destroy(device);
        }
        if let Some(g) = self.gpu_scene {
            g.destroy(device);
        }
        if let Some(r) = self.raster {
            r.destroy(device);
        }
        if let Some(e) = self.environment {
            e.destroy(device);
        }
        if let Some(c) = self.cache {
            c.destroy(device);
        }
    }
}

impl Renderer {
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        device: &Device,
        scene: &Scene,
        color_format: vk::Format,
        output: Output,
        frames_in_flight: usize,
        timings: bool,
        view: &ViewBound,
        options: &RasterOptions,
    ) -> Result<Self> {
        // The user's files first: an error there leaves no GPU object behind.
        let mut budget = Budget::for_device(device);
        let data = SceneData::load(scene, view, &mut budget)?;
        // The environment cube map only if the skybox or some material samples it.
        let reflecting = data.uses_environment();
        let environment_faces =
            (scene.sky || reflecting).then(|| sky::environment_faces(scene, &mut budget.textures)).transpose()?;
        // Pipelines only for the variants the scene's objects use.
        let keys = data.pipeline_keys();
        // A part that fails (an unsupported option, a bad file) frees the parts made before it,
        // so that a user error leaves no Vulkan object behind.
        let mut parts = Parts::default();
        match Self::build(
            device,
            scene,
            data,
            environment_faces,
            reflecting,
            &keys,
            color_format,
            output,
            frames_in_flight,
            timings,
            options,
            &mut parts,
        ) {
            Ok(r) => Ok(r),
            Err(e) => {
                parts.destroy(device);
                Err(e)
            }
        }
    }

    #[allow(clippy::too_many_arguments)]
    fn build(
        device: &Device,
        scene: &Scene,
        data: SceneData,
        environment_faces: Option<image::RgbaImage>,
        reflecting: bool,
        keys: &[PipelineKey],
        color_format: vk::Format,
        output: Output,
        frames_in_flight: usize,
        timings: bool,
        options: &RasterOptions,
        parts: &mut Parts,
    ) -> Result<Self> {
        let cache = &*parts.cache.insert(PipelineCache::new(device)?);
        let environment = match environment_faces {
            Some(faces) => Some(&*parts.environment.insert(Environment::new(device, &faces)?)),
            None => None,
        };
        // With the post chain the scene pass draws into the HDR image, which the post pass
        // samples and writes, tone mapped, to the real target.
        let (scene_format, scene_output) = match options.post {
            Some(_) => (HDR_FORMAT, Output::Sampled),
            None => (color_format, output),
        };
        let env_layout = environment.filter(|_| reflecting).map(|e| e.set_layout);
        let raster = &*parts.raster.insert(Raster::new(
            device,
            cache.raw,
            scene_format,
            scene_output,
            keys,
            options,
            env_layout,
        )?);
        parts.gpu_scene = Some(GpuScene::new(device, scene, data, raster.material_layout)?);
        if let (true, Some(env)) = (scene.sky, environment) {
            parts.sky = Some(Sky::new(
                device,
                cache.raw,
                raster.render_pass,
                raster.frame_layout,
                env,
                raster.samples,
                raster.depth,
            )?);
        }
        parts.post = options.post.map(|p| PostPass::new(device, cache.raw, color_format, output, &p)).transpose()?;
        let frames = Frames::new(device, raster.frame_layout, frames_in_flight, timings)?;
        let p = std::mem::take(parts);
        Ok(Self {
            cache: p.cache.expect("made above"),
            raster: p.raster.expect("made above"),
            gpu_scene: p.gpu_scene.expect("made above"),
            frames,
            post: p.post,
            environment: p.environment,
            sky: p.sky,
        })
    }

    /// Records one whole raster frame into `output` (an output framebuffer of `targets`): the
    /// scene pass, into the HDR image when there is a post chain, then the post chain. The
    /// frame slot must have been claimed with `frames.begin`.
    #[allow(clippy::too_many_arguments)]
    pub fn record_frame(
        &mut self,
        device: &Device,
        cmd: vk::CommandBuffer,
        targets: &Targets,
        output: vk::Framebuffer,
        extent: vk::Extent2D,
        scene: &Scene,
        camera: &Camera,
    ) {
        self.record_scene(device, cmd, targets.scene_framebuffer(output), extent, scene, camera);
        self.record_post(device, cmd, output, extent);
    }

    /// Writes this frame's camera and lights, and records the scene pass (timed when timings
    /// are on).
    fn record_scene(
        &mut self,
        device: &Device,
        cmd: vk::CommandBuffer,
        framebuffer: vk::Framebuffer,
        extent: vk::Extent2D,
        scene: &Scene,
        camera: &Camera,
    ) {
        let aspect = extent.width as f64 / extent.height.max(1) as f64;
        let slot = self.frames.current_index();
        let frame = &mut self.frames.frames[slot];
        frame.uniforms.write(0, &[FrameUniforms::new(scene, camera, aspect, self.raster.depth.reverse_z)]);
        if let Some(t) = &mut frame.timer {
            t.begin(device, cmd, "raster");
        } else {
            device.begin_label(cmd, "raster");
        }
        self.raster.record(
            device,
            cmd,
            framebuffer,
            extent,
            frame.set,
            &self.gpu_scene,
            self.environment.as_ref(),
            self.sky.as_ref(),
        );
        if let Some(t) = &mut frame.timer {
            t.end(device, cmd);
        } else {
            device.end_label(cmd);
        }
    }

    /// Records the post chain into `framebuffer` (the output framebuffer), after the scene pass
    /// in the same command buffer. Does nothing without a post chain.
    fn record_post(
        &mut self,
        device: &Device,
        cmd: vk::CommandBuffer,
        framebuffer: vk::Framebuffer,
        extent: vk::Extent2D,
    ) {
        let Some(post) = &self.post else { return };
        let slot = self.frames.current_index();
        let frame = &mut self.frames.frames[slot];
        match &mut frame.timer {
            Some(t) => t.begin(device, cmd, "post"),
            None => device.begin_label(cmd, "post"),
        }
        post.record(device, cmd, framebuffer, extent);
        match &mut frame.timer {
            Some(t) => t.end(device, cmd),
            None => device.end_label(cmd),
        }
    }

    pub fn destroy(self, device: &Device) {
        if let Some(p) = self.post {
            p.destroy(device);
        }
        if let Some(s) = self.sky {
            s.destroy(device);
        }
        self.frames.destroy(device);
        self.gpu_scene.destroy(device);
        self.raster.destroy(device);
        if let Some(e) = self.environment {
            e.destroy(device);
        }
        self.cache.destroy(device);
    }
}
