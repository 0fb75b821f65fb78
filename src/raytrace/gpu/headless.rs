//! Headless ray tracing: trace a scene into a storage image and read it back.

use anyhow::Result;
use ash::vk;
use gpu_allocator::MemoryLocation;

use crate::error::UserError;
use crate::limits::TextureBudget;
use crate::sampling::{AaMode, Pattern};
use crate::scene::Scene;
use crate::vk::barrier::{self, Use};
use crate::vk::guard::Guard;
use crate::vk::image::ImageDesc;
use crate::vk::query::PassTimer;
use crate::vk::readback::{read_pixels, record_readback};
use crate::vk::{commands, descriptors, Buffer, Device, Image};

use super::abi::Push;
use super::compute::{bind_images, Compute, ACCUM_FORMAT};
use super::pack::SceneData;
use super::scene::{storage_buffer, GpuTraceScene};
use super::{poisson_table, push_constants, TraceOptions, TraceStats, TRACE_FORMAT};

/// Whether the device can write the trace's storage image (checked before any pipeline).
pub(in crate::raytrace) fn check_trace_format(device: &Device) -> Result<()> {
    let props = unsafe { device.instance.raw.get_physical_device_format_properties(device.physical, TRACE_FORMAT) };
    if !props.optimal_tiling_features.contains(vk::FormatFeatureFlags::STORAGE_IMAGE) {
        return Err(UserError::Message(format!(
            "device {:?} cannot write {TRACE_FORMAT:?} storage images (needed for --method raytrace)",
            device.name_string()
        ))
        .into());
    }
    Ok(())
}

/// Traces `scene` with `compute`, a trace pipeline made on a [`scene_layout`].
#[allow(clippy::too_many_arguments)]
pub(in crate::raytrace) fn trace_scene(
    device: &Device,
    compute: &Compute,
    scene: &Scene,
    width: u32,
    height: u32,
    opts: &TraceOptions,
    timings: bool,
    frames: u32,
) -> Result<(image::RgbaImage, Vec<crate::vk::query::FrameTiming>, TraceStats)> {
    let data = SceneData::new(scene, &mut TextureBudget::for_device(device))?;
    let push = push_constants(scene, &data, opts, [width, height])?;
    let poisson =
        if opts.aa == AaMode::Fixed(Pattern::Poisson) { poisson_table(opts.spp.max(1), opts.seed) } else { Vec::new() };

    // trace_image waits for its work, so the guard frees the scene after the GPU is done.
    let gpu_scene = Guard::new(device, GpuTraceScene::new(device, scene, &data, width as f64 / height as f64)?);
    trace_image(device, &gpu_scene, compute, &push, &poisson, vk::Extent2D { width, height }, timings, frames)
}

#[allow(clippy::too_many_arguments)]
pub(in crate::raytrace) fn trace_image(
    device: &Device,
    scene: &GpuTraceScene,
    compute: &Compute,
    push: &Push,
    poisson: &[[f32; 2]],
    extent: vk::Extent2D,
    timings: bool,
    frames: u32,
) -> Result<(image::RgbaImage, Vec<crate::vk::query::FrameTiming>, TraceStats)> {
    let usage = vk::ImageUsageFlags::STORAGE | vk::ImageUsageFlags::TRANSFER_SRC;
    // Every object is guarded: each frame's one_shot waits for its fence, so whenever the
    // guards drop (at the end or on an error) the GPU is done with them.
    let target =
        Guard::new(device, Image::new(device, &ImageDesc::new("ray-trace target", TRACE_FORMAT, extent, usage))?);
    let poisson = Guard::new(device, storage_buffer(device, "poisson patterns", poisson)?);
    let mut stats = Guard::new(
        device,
        Buffer::new(device, "ray-trace stats", 16, vk::BufferUsageFlags::STORAGE_BUFFER, MemoryLocation::GpuToCpu)?,
    );
    let size = extent.width as u64 * extent.height as u64 * 4;
    let readback = Guard::new(
        device,
        Buffer::new(device, "ray-trace readback", size, vk::BufferUsageFlags::TRANSFER_DST, MemoryLocation::GpuToCpu)?,
    );
    // The accumulation image is only read when accumulating (the window); one texel here.
    let accum = Guard::new(
        device,
        Image::new(
            device,
            &ImageDesc::new(
                "ray-trace accumulation (unused)",
                ACCUM_FORMAT,
                vk::Extent2D { width: 1, height: 1 },
                vk::ImageUsageFlags::STORAGE,
            ),
        )?,
    );
    bind_images(device, compute.set1, target.view, accum.view);
    descriptors::Writes::new(compute.set1)
        .buffers(1, vk::DescriptorType::STORAGE_BUFFER, &[&poisson, &stats])
        .submit(device);

    let mut timer = Guard::new(device, timings.then(|| PassTimer::new(device, "ray-trace timer", 1)).transpose()?);
    let mut all_times = Vec::new();
    for _ in 0..frames {
        let start = std::time::Instant::now();
        // The counters count one frame; the previous frame's fence has signalled.
        stats.write(0, &[0u32; 4]);
        commands::one_shot(device, |cmd| {
            if let Some(t) = timer.as_mut() {
                t.reset(device, cmd);
            }
            for image in [&target, &accum] {
                barrier::image(device, cmd, image.raw, image.full_range(), Use::Nothing, Use::ComputeWrite);
            }
            if let Some(t) = timer.as_mut() {
                t.begin(device, cmd, "trace");
            }
            compute.record(device, cmd, scene.set, push, [extent.width.div_ceil(8), extent.height.div_ceil(8)]);
            if let Some(t) = timer.as_mut() {
                t.end(device, cmd);
            }
            barrier::image(device, cmd, target.raw, target.full_range(), Use::ComputeWrite, Use::TransferSrc);
            barrier::buffer(device, cmd, stats.raw, Use::ComputeWrite, Use::HostRead);
            record_readback(device, cmd, target.raw, extent, &readback);
        })?;
        let passes = match timer.as_ref() {
            Some(t) => t.read(device)?,
            None => Vec::new(),
        };
        all_times.push(crate::vk::query::FrameTiming { passes, wall_ms: start.elapsed().as_secs_f64() * 1e3 });
    }
    let counters: [u32; 4] = *bytemuck::from_bytes(&stats.mapped_ref()[..16]);
    let stats = TraceStats { camera_rays: counters[0] as u64, all_rays: counters[1] as u64 };
    Ok((read_pixels(&readback, extent), all_times, stats))
}
