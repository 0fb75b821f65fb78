//! Frames in flight: per frame, a command buffer, a fence, the set-0 uniform buffer with camera
//! and lights, and a timestamp pool. Two frames in flight let the CPU record one frame while the
//! GPU draws the other; the fence wait in [`Frames::begin`] is the one place the CPU waits, and
//! it only waits for the frame two submissions back.

use anyhow::Result;
use gpu_allocator::MemoryLocation;

use crate::geometry::camera::Camera;
use crate::scene::{LightType, Scene, MAX_LIGHTS};
use crate::vk::commands::{self, CommandSlot};
use crate::vk::guard::{destroy_in_order, Guard};
use crate::vk::query::PassTimer;
use crate::vk::types as vk;
use crate::vk::{descriptors, Buffer, Device, Recorder};

pub const FRAMES_IN_FLIGHT: usize = 2;

pub use crate::abi::{FrameUniforms, LightUniform};

/// The scene's lights as the shaders see them (`frame.lights`).
fn light_uniforms(scene: &Scene) -> [LightUniform; MAX_LIGHTS] {
    let mut lights = [LightUniform::default(); MAX_LIGHTS];
    for (u, l) in lights.iter_mut().zip(&scene.lights) {
        u.position_or_direction = match l.ty {
            // A unit vector, so that the shaders need not normalise it per fragment (light_at).
            LightType::Directional { direction } => direction.normalize().extend(crate::abi::LIGHT_DIRECTIONAL).into(),
            LightType::Point { position } => position.extend(crate::abi::LIGHT_POINT).into(),
            // The rasterizer has no soft shadows: an area light is a point light at its centre,
            // with the emitter's far-field intensity (I cos θ one-sided, I for a sphere).
            LightType::Area { position, .. } => position.extend(crate::abi::LIGHT_POINT).into(),
        };
        u.radiance = l.radiance.extend(0.0).into();
        u.emitter = crate::scene::area_light::stand_in_lobe(l);
    }
    lights
}

/// What the mesh pipelines are specialised for about the lights (`LIGHT_COUNT`, `LIGHT_POINTS`,
/// `LIGHT_EMITTERS`, `LIGHT_SHADOWED` in shaders/include/mesh_interface.glsl): their number and,
/// bit i, whether light i is a point light and a one-sided emitter, read from the very uniforms
/// each frame writes (the same tests light_at makes), so the two cannot disagree, and whether it
/// has shadow maps (the rasterizer's shadow plan, `raster::shadow::pass::shadowed_lights`). A
/// scene's lights are fixed for the life of its renderer, so their values are compiled in too
/// (`values` and `ambient`, src/raster/specialize.rs).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LightLayout {
    pub count: u32,
    pub points: u32,
    pub emitters: u32,
    pub shadowed: u32,
    /// Per light, scene_constants.glsl's constants in their order: `position_or_direction.xyz`,
    /// `radiance.rgb`, `emitter.xyz` of its uniform.
    pub values: [[f32; 9]; MAX_LIGHTS],
    /// The ambient light I_a.
    pub ambient: [f32; 3],
}

impl LightLayout {
    /// `shadowed`: bit i set when light i has shadow maps.
    pub fn of(scene: &Scene, shadowed: u32) -> Self {
        let lights = light_uniforms(scene);
        let count = scene.lights.len().min(MAX_LIGHTS);
        let mask = |f: &dyn Fn(&LightUniform) -> bool| {
            lights[..count].iter().enumerate().filter(|(_, l)| f(l)).fold(0u32, |m, (i, _)| m | 1 << i)
        };
        Self {
            count: count as u32,
            points: mask(&|l| l.position_or_direction[3] == crate::abi::LIGHT_POINT),
            emitters: mask(&|l| l.emitter[3] > 0.5),
            shadowed: shadowed & ((1u32 << count) - 1),
            values: lights.map(|l| {
                let (p, r, e) = (l.position_or_direction, l.radiance, l.emitter);
                [p[0], p[1], p[2], r[0], r[1], r[2], e[0], e[1], e[2]]
            }),
            ambient: scene.ambient.to_array(),
        }
    }
}

impl FrameUniforms {
    pub fn new(scene: &Scene, camera: &Camera, aspect: f64, reverse_z: bool) -> Self {
        let lights = light_uniforms(scene);
        let eye = camera.eye.as_vec3();
        Self {
            view: camera.view().to_cols_array_2d(),
            proj: camera.projection_for(aspect, reverse_z).to_cols_array_2d(),
            camera_position: eye.extend(1.0).into(),
            ambient: scene.ambient.extend(0.0).into(),
            light_count: [scene.lights.len() as u32, 0, 0, 0],
            lights,
            // No light casts a shadow until the rasterizer's shadow pass says so (src/raster/shadow/).
            shadow_lights: [crate::abi::NO_SHADOW; MAX_LIGHTS],
            shadow_matrices: [[[0.0; 4]; 4]; crate::abi::MAX_SHADOW_VIEWS as usize],
        }
    }
}

pub struct Frame {
    /// The command buffer and the fence its submissions signal.
    pub commands: CommandSlot,
    pub uniforms: Buffer,
    /// Set 0: the uniforms, and the shadow maps (freed with the frames' pool).
    pub set: vk::DescriptorSet,
    pub timer: Option<PassTimer>,
}

destroy_in_order!(Frame { timer, uniforms, commands } without { set });

pub struct Frames {
    pub frames: Vec<Frame>,
    pool: vk::CommandPool,
    descriptor_pool: vk::DescriptorPool,
    current: usize,
}

destroy_in_order!(Frames { frames, descriptor_pool, pool } without { current });

impl Frames {
    pub fn new(device: &Device, frame_layout: vk::DescriptorSetLayout, count: usize, timings: bool) -> Result<Self> {
        let pool = Guard::new(device, commands::frame_pool(device, "frame command pool")?);
        let descriptor_pool = Guard::new(
            device,
            descriptors::pool(
                device,
                "frame descriptor pool",
                count as u32,
                // The uniforms, and the shadow maps compared and read (bindings 1 and 2,
                // src/raster/shadow/pass.rs).
                &[(vk::DescriptorType::UNIFORM_BUFFER, 1), (vk::DescriptorType::COMBINED_IMAGE_SAMPLER, 2)],
            )?,
        );
        // The sets (and the command buffers) are freed with their pools.
        let sets = descriptors::allocate(device, *descriptor_pool, &vec![frame_layout; count])?;
        let mut frames = Guard::new(device, Vec::new());
        for (i, &set) in sets.iter().enumerate() {
            let commands = Guard::new(device, CommandSlot::new(device, *pool, &format!("frame {i}"))?);
            let uniforms = Guard::new(
                device,
                Buffer::new(
                    device,
                    &format!("frame {i} uniforms"),
                    std::mem::size_of::<FrameUniforms>() as u64,
                    vk::BufferUsageFlags::UNIFORM_BUFFER,
                    MemoryLocation::CpuToGpu,
                )?,
            );
            descriptors::Writes::new(set).buffer(0, vk::DescriptorType::UNIFORM_BUFFER, &uniforms).submit(device);
            let timer = timings.then(|| PassTimer::new(device, &format!("frame {i} timestamps"), 5)).transpose()?;
            frames.push(Frame { commands: commands.disarm(), uniforms: uniforms.disarm(), set, timer });
        }
        Ok(Self { frames: frames.disarm(), pool: pool.disarm(), descriptor_pool: descriptor_pool.disarm(), current: 0 })
    }

    pub fn current_index(&self) -> usize {
        self.current
    }

    /// The frame being recorded (after [`Frames::begin`], until [`Frames::submit`]).
    pub fn current(&mut self) -> &mut Frame {
        &mut self.frames[self.current]
    }

    /// Waits until the GPU is done with the next frame slot (submitted FRAMES_IN_FLIGHT frames
    /// ago), so that its command buffer and uniforms can be rewritten. Returns the slot.
    pub fn begin(&mut self, device: &Device) -> Result<usize> {
        self.frames[self.current].commands.wait(device)?;
        Ok(self.current)
    }

    /// Starts recording the current frame's command buffer (its timer reset first).
    pub fn begin_commands<'d>(&mut self, device: &'d Device) -> Result<Recorder<'d>> {
        let frame = &mut self.frames[self.current];
        let rec = frame.commands.begin(device)?;
        if let Some(t) = &mut frame.timer {
            t.reset(&rec);
        }
        Ok(rec)
    }

    /// Ends recording and submits, signalling the frame's fence; then moves to the next slot.
    pub fn submit(
        &mut self,
        rec: Recorder,
        wait: Option<(vk::Semaphore, vk::PipelineStageFlags)>,
        signal: &[vk::Semaphore],
    ) -> Result<()> {
        self.frames[self.current].commands.submit(rec, wait, signal)?;
        self.current = (self.current + 1) % self.frames.len();
        Ok(())
    }
}
