//! Frames in flight: per frame, a command buffer, a fence, the set-0 uniform buffer with camera
//! and lights, and a timestamp pool. Two frames in flight let the CPU record one frame while the
//! GPU draws the other; the fence wait in [`Frames::begin`] is the one place the CPU waits, and
//! it only waits for the frame two submissions back.

use anyhow::Result;
use ash::vk;
use gpu_allocator::MemoryLocation;

use crate::geometry::camera::Camera;
use crate::scene::{LightType, Scene, MAX_LIGHTS};
use crate::vk::guard::{Destroy, Guard};
use crate::vk::query::PassTimer;
use crate::vk::{descriptors, Buffer, Check, Device};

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
        u.emitter = crate::area_light::stand_in_lobe(l);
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
    pub cmd: vk::CommandBuffer,
    /// Signalled when the GPU has finished this frame's last submission.
    pub fence: vk::Fence,
    pub uniforms: Buffer,
    pub set: vk::DescriptorSet,
    pub timer: Option<PassTimer>,
}

pub struct Frames {
    pub frames: Vec<Frame>,
    pool: vk::CommandPool,
    descriptor_pool: vk::DescriptorPool,
    current: usize,
}

impl Frames {
    pub fn new(device: &Device, frame_layout: vk::DescriptorSetLayout, count: usize, timings: bool) -> Result<Self> {
        // SAFETY: a valid create info on a live device (the pool or layouts it names are alive); what it points at outlives the call.
        let pool = unsafe {
            device.raw.create_command_pool(
                &vk::CommandPoolCreateInfo::default()
                    .queue_family_index(device.graphics_family)
                    .flags(vk::CommandPoolCreateFlags::RESET_COMMAND_BUFFER),
                None,
            )
        }
        .check("vkCreateCommandPool")?;
        let pool = Guard::new(device, pool);
        device.name(*pool, "frame command pool");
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
        // Command buffers and sets are freed with their pools.
        // SAFETY: a valid create info on a live device (the pool or layouts it names are alive); what it points at outlives the call.
        let cmds = unsafe {
            device.raw.allocate_command_buffers(
                &vk::CommandBufferAllocateInfo::default()
                    .command_pool(*pool)
                    .level(vk::CommandBufferLevel::PRIMARY)
                    .command_buffer_count(count as u32),
            )
        }
        .check("vkAllocateCommandBuffers")?;
        let sets = descriptors::allocate(device, *descriptor_pool, &vec![frame_layout; count])?;
        let mut frames = Guard::new(device, Vec::new());
        for (i, (&cmd, &set)) in cmds.iter().zip(&sets).enumerate() {
            device.name(cmd, &format!("frame {i} commands"));
            // Created signalled, so that the first wait on each frame returns at once.
            // SAFETY: a valid create info on a live device (the pool or layouts it names are alive); what it points at outlives the call.
            let fence = unsafe {
                device.raw.create_fence(&vk::FenceCreateInfo::default().flags(vk::FenceCreateFlags::SIGNALED), None)
            }
            .check("vkCreateFence")?;
            let fence = Guard::new(device, fence);
            device.name(*fence, &format!("frame {i} fence"));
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
            frames.push(Frame { cmd, fence: fence.disarm(), uniforms: uniforms.disarm(), set, timer });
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
    /// ago), so that its command buffer and uniforms can be rewritten. Returns the slot; the
    /// fence stays signalled until [`Frames::submitted`] is about to reuse it.
    pub fn begin(&mut self, device: &Device) -> Result<usize> {
        let frame = &self.frames[self.current];
        // SAFETY: the fence is this frame slot's own and alive.
        unsafe { device.raw.wait_for_fences(&[frame.fence], true, u64::MAX) }.check("vkWaitForFences")?;
        Ok(self.current)
    }

    /// Starts recording the current frame's command buffer.
    pub fn begin_commands(&mut self, device: &Device) -> Result<vk::CommandBuffer> {
        let frame = &mut self.frames[self.current];
        // SAFETY: the slot's fence was waited in `begin`, so the GPU is done with the command buffer (its pool allows reset).
        unsafe {
            device
                .raw
                .reset_command_buffer(frame.cmd, vk::CommandBufferResetFlags::empty())
                .check("vkResetCommandBuffer")?;
            device
                .raw
                .begin_command_buffer(
                    frame.cmd,
                    &vk::CommandBufferBeginInfo::default().flags(vk::CommandBufferUsageFlags::ONE_TIME_SUBMIT),
                )
                .check("vkBeginCommandBuffer")?;
        }
        if let Some(t) = &mut frame.timer {
            t.reset(device, frame.cmd);
        }
        Ok(frame.cmd)
    }

    /// Ends recording and submits, signalling the frame's fence; then moves to the next slot.
    pub fn submit(
        &mut self,
        device: &Device,
        wait: Option<(vk::Semaphore, vk::PipelineStageFlags)>,
        signal: &[vk::Semaphore],
    ) -> Result<()> {
        let frame = &self.frames[self.current];
        // SAFETY: `frame.cmd` is recording (begun in `begin_commands`).
        unsafe { device.raw.end_command_buffer(frame.cmd) }.check("vkEndCommandBuffer")?;
        // At most one wait (the window's acquired image): slices of an Option, nothing allocated.
        let (wait_sem, wait_stage) = (wait.map(|w| w.0), wait.map(|w| w.1));
        let (wait_sems, wait_stages) = (wait_sem.as_slice(), wait_stage.as_slice());
        let cmds = [frame.cmd];
        let submit = vk::SubmitInfo::default()
            .wait_semaphores(wait_sems)
            .wait_dst_stage_mask(wait_stages)
            .command_buffers(&cmds)
            .signal_semaphores(signal);
        // SAFETY: the fence was waited in `begin` (so reset is allowed); the submit's arrays outlive the call, the command buffer is executable.
        unsafe {
            device.raw.reset_fences(&[frame.fence]).check("vkResetFences")?;
            device.raw.queue_submit(device.graphics_queue, &[submit], frame.fence).check("vkQueueSubmit")?;
        }
        self.current = (self.current + 1) % self.frames.len();
        Ok(())
    }

    /// Frees its Vulkan objects.
    ///
    /// # Safety
    /// No pending submission uses them, and nothing uses them afterwards.
    pub unsafe fn destroy(self, device: &Device) {
        // SAFETY: the caller waited for the device (see the Renderer's destroy).
        unsafe { self.frames.destroy(device) };
        // SAFETY: the caller's contract (see # Safety); each object is this one's own, freed once.
        unsafe {
            device.raw.destroy_descriptor_pool(self.descriptor_pool, None);
            device.raw.destroy_command_pool(self.pool, None);
        }
    }
}

impl Destroy for Frame {
    unsafe fn destroy(self, device: &Device) {
        // SAFETY: the caller's contract (the frame's fence has signalled).
        unsafe {
            self.timer.destroy(device);
            self.uniforms.destroy(device);
            device.raw.destroy_fence(self.fence, None);
        }
    }
}
