//! The progressive ray tracer of the window: samples accumulate while the camera is still.

use anyhow::Result;

use crate::gpu::frame::FrameUniforms;
use crate::limits::Budget;
use crate::sampling::{AaMode, Pattern};
use crate::scene::Scene;
use crate::vk::barrier::Use;
use crate::vk::guard::{destroy_in_order, Destroy, Guard};
use crate::vk::image::ImageDesc;
use crate::vk::query::PassTimer;
use crate::vk::types as vk;
use crate::vk::{commands, descriptors, Buffer, Device, Image, Recorder};

use super::abi::Push;
use super::chunks::Chunks;
use super::compute::{bind_images, clear_to_general, stats_buffer, trace_compute, Compute, ACCUM_FORMAT, RNG_FORMAT};
use super::pack::SceneData;
use super::scene_set::{storage_buffer, GpuTraceScene};
use super::variant::{Carry, Variant};
use super::{poisson_table, push_constants, TraceOptions, TRACE_FORMAT};

/// The ray tracer kept alive for the window: its scene and pipeline stay, and each frame traces
/// `spp` more samples per pixel, adds them to an accumulation image, and writes the running mean
/// into the frame's swapchain image. Nothing is allocated per frame: the images are made when the
/// size changes, and the camera is written in command order with vkCmdUpdateBuffer, so frames in
/// flight never race on it.
pub struct Progressive {
    scene: GpuTraceScene,
    compute: Compute,
    buffers: Vec<Buffer>,
    /// (output, accumulation, the batches' random state: one texel, unused here), for the
    /// current size.
    images: Option<(Image, Image, Image)>,
    extent: vk::Extent2D,
    push: Push,
    base_seed: u32,
    /// Frames accumulated since the last reset.
    pub frames: u32,
    /// The camera the accumulated frames were traced with.
    camera: Option<crate::geometry::camera::Camera>,
}

destroy_in_order!(
    Progressive { images, compute, buffers, scene } without { extent, push, base_seed, frames, camera }
);

impl Progressive {
    pub fn new(device: &Device, scene: &Scene, opts: &TraceOptions) -> Result<Self> {
        // The window's tracer is the compute path's (auto is that on every device measured).
        if opts.backend == super::RtBackend::RayQuery {
            return Err(crate::error::UserError::Message(
                "--rt-backend ray-query: the window traces with the compute path only (render and bench take ray-query)"
                    .into(),
            )
            .into());
        }
        let data = SceneData::new(scene, &mut Budget::for_device(device))?;
        let push = push_constants(scene, &data, opts, [1, 1])?;
        let poisson = if opts.aa == AaMode::Fixed(Pattern::Poisson) {
            poisson_table(opts.spp.max(1), opts.seed)
        } else {
            Vec::new()
        };
        let chunks = Chunks::new(device, scene, &data)?;
        let aspect = scene.width as f64 / scene.height as f64;
        let gpu_scene = Guard::new(device, GpuTraceScene::new(device, scene, &data, chunks, aspect, false)?);
        let poisson = Guard::new(device, storage_buffer(device, "progressive poisson patterns", &poisson)?);
        let stats = Guard::new(device, stats_buffer(device, "progressive ray counters")?);
        // Last: compiling the kernel is the slow part.
        let compute = Guard::new(
            device,
            trace_compute(device, gpu_scene.layout, &Variant::choose(&data, chunks, &push, Carry::Progressive, false))?,
        );
        descriptors::Writes::new(compute.set1)
            .buffers(1, vk::DescriptorType::STORAGE_BUFFER, &[&poisson, &stats])
            .submit(device);
        Ok(Self {
            buffers: vec![poisson.disarm(), stats.disarm()],
            compute: compute.disarm(),
            scene: gpu_scene.disarm(),
            images: None,
            extent: vk::Extent2D::default(),
            push,
            base_seed: opts.seed,
            frames: 0,
            camera: None,
        })
    }

    /// Makes the images for `extent` (the device must be idle: the old ones may be in use).
    pub fn resize(&mut self, device: &Device, extent: vk::Extent2D) -> Result<()> {
        if let Some(images) = self.images.take() {
            // SAFETY: the caller's promise: the device is idle.
            unsafe { images.destroy(device) };
        }
        let storage = vk::ImageUsageFlags::STORAGE | vk::ImageUsageFlags::TRANSFER_DST;
        let output = Guard::new(
            device,
            Image::new(
                device,
                &ImageDesc::new(
                    "progressive output",
                    TRACE_FORMAT,
                    extent,
                    storage | vk::ImageUsageFlags::TRANSFER_SRC,
                ),
            )?,
        );
        let accum = Guard::new(
            device,
            Image::new(device, &ImageDesc::new("progressive accumulation", ACCUM_FORMAT, extent, storage))?,
        );
        // The random state is carried only between a headless render's batches; one texel here.
        let one = vk::Extent2D { width: 1, height: 1 };
        let rng = Guard::new(
            device,
            Image::new(device, &ImageDesc::new("progressive random state (unused)", RNG_FORMAT, one, storage))?,
        );
        // one_shot waits, so on an error the guards free images the GPU is done with.
        commands::one_shot(device, |rec| clear_to_general(rec, &[output.raw, accum.raw, rng.raw]))?;
        bind_images(device, self.compute.set1, output.view, accum.view, rng.view);
        self.images = Some((output.disarm(), accum.disarm(), rng.disarm()));
        self.extent = extent;
        self.push.width = extent.width;
        self.push.height = extent.height;
        self.frames = 0;
        Ok(())
    }

    /// Records one frame: the camera (restarting the accumulation when it moved), the trace,
    /// and the copy of the mean into `target` (a swapchain image just acquired, left in
    /// PRESENT_SRC_KHR). The submission must wait for the acquisition at TRANSFER or earlier.
    #[allow(clippy::too_many_arguments)]
    pub fn record(
        &mut self,
        rec: &Recorder,
        scene: &Scene,
        camera: &crate::geometry::camera::Camera,
        target: vk::Image,
        target_is_bgra: bool,
        timer: Option<&mut PassTimer>,
    ) {
        let Some((output, _, _)) = &self.images else { return };
        if self.camera.as_ref() != Some(camera) {
            self.frames = 0;
            self.camera = Some(camera.clone());
        }
        let aspect = self.extent.width as f64 / self.extent.height.max(1) as f64;
        let uniforms = FrameUniforms::new(scene, camera, aspect, true);
        // The previous frame's trace read the uniforms and wrote the images, and its copy read
        // the output: all of it before this frame writes them again.
        rec.memory_barrier(
            &[Use::ComputeUniformRead, Use::ComputeReadWrite, Use::TransferSrc],
            &[Use::TransferDst, Use::ComputeReadWrite],
        );
        rec.update_buffer(&self.scene.buffers[0], 0, &uniforms);
        rec.memory_barrier(&[Use::TransferDst], &[Use::ComputeUniformRead]);

        let mut push = self.push;
        push.seed = self.base_seed.wrapping_add(self.frames.wrapping_mul(0x9E37_79B9));
        push.accumulated = self.frames;
        push.blue_first = target_is_bgra as u32;
        push.accumulate = 1;
        let groups = [self.extent.width.div_ceil(8), self.extent.height.div_ceil(8)];
        {
            let _trace = rec.timed(timer, "trace");
            self.compute.record(rec, self.scene.set, &push, groups);
        }
        let range = crate::vk::image::COLOR_RANGE;
        // The trace's writes before the copy reads them, in the layout copies want.
        rec.image_barrier(output.raw, range, Use::ComputeReadWrite, Use::TransferSrc);
        rec.image_barrier(target, range, Use::AcquiredForTransfer, Use::TransferDst);
        let layers = crate::vk::image::color_layers(0);
        let copy = vk::ImageCopy::default().src_subresource(layers).dst_subresource(layers).extent(vk::Extent3D {
            width: self.extent.width,
            height: self.extent.height,
            depth: 1,
        });
        // A bit-for-bit copy: the shader already encoded sRGB and ordered the channels.
        let (src, dst) = (vk::ImageLayout::TRANSFER_SRC_OPTIMAL, vk::ImageLayout::TRANSFER_DST_OPTIMAL);
        rec.copy_image(output.raw, src, target, dst, &[copy]);
        // Back to GENERAL for the next frame's trace (its first barrier orders the copy first).
        rec.image_barrier(output.raw, range, Use::TransferSrc, Use::ComputeReadWrite);
        rec.image_barrier(target, range, Use::TransferDst, Use::Present);
        self.frames += 1;
    }
}
