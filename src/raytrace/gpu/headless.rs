//! Headless ray tracing: trace a scene into a storage image and read it back.

use anyhow::Result;
use ash::vk;
use gpu_allocator::MemoryLocation;

use crate::error::UserError;
use crate::limits::TextureBudget;
use crate::sampling::{AaMode, Pattern};
use crate::scene::Scene;
use crate::vk::image::{transition, ImageDesc, Transition};
use crate::vk::query::PassTimer;
use crate::vk::readback::{read_pixels, record_readback};
use crate::vk::{commands, Buffer, Device, Image};

use super::abi::Push;
use super::compute::{bind_images, Compute, ACCUM_FORMAT};
use super::pack::SceneData;
use super::scene::{storage_buffer, write_buffers, GpuTraceScene};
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

    let gpu_scene = GpuTraceScene::new(device, scene, &data, width as f64 / height as f64)?;
    let result =
        trace_image(device, &gpu_scene, compute, &push, &poisson, vk::Extent2D { width, height }, timings, frames);
    gpu_scene.destroy(device);
    result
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
    let target = Image::new(device, &ImageDesc::new("ray-trace target", TRACE_FORMAT, extent, usage))?;
    let mut buffers: Vec<Buffer> = Vec::new();
    let mut images: Vec<Image> = Vec::new();
    let result = (|| {
        buffers.push(storage_buffer(device, "poisson patterns", poisson)?);
        let mut stats =
            Buffer::new(device, "ray-trace stats", 16, vk::BufferUsageFlags::STORAGE_BUFFER, MemoryLocation::GpuToCpu)?;
        stats.write(0, &[0u32; 4]);
        buffers.push(stats);
        let size = extent.width as u64 * extent.height as u64 * 4;
        buffers.push(Buffer::new(
            device,
            "ray-trace readback",
            size,
            vk::BufferUsageFlags::TRANSFER_DST,
            MemoryLocation::GpuToCpu,
        )?);
        let (poisson, stats) = (&buffers[0], &buffers[1]);

        // The accumulation image is only read when accumulating (the window); one texel here.
        let accum = Image::new(
            device,
            &ImageDesc::new(
                "ray-trace accumulation (unused)",
                ACCUM_FORMAT,
                vk::Extent2D { width: 1, height: 1 },
                vk::ImageUsageFlags::STORAGE,
            ),
        )?;
        bind_images(device, compute.set1, target.view, accum.view);
        images.push(accum);
        write_buffers(device, compute.set1, 1, vk::DescriptorType::STORAGE_BUFFER, &[poisson, stats]);

        let mut timer = if timings { Some(PassTimer::new(device, "ray-trace timer", 1)?) } else { None };
        let mut all_times = Vec::new();
        let mut outcome = Ok(());
        for _ in 0..frames {
            let start = std::time::Instant::now();
            // The counters count one frame; the previous frame's fence has signalled.
            buffers[1].write(0, &[0u32; 4]);
            let (stats, readback) = (&buffers[1], &buffers[2]);
            let recorded = commands::one_shot(device, |cmd| {
                if let Some(t) = &mut timer {
                    t.reset(device, cmd);
                }
                for image in [&target, &images[0]] {
                    transition(
                        device,
                        cmd,
                        image.raw,
                        image.full_range(),
                        Transition {
                            old: vk::ImageLayout::UNDEFINED,
                            new: vk::ImageLayout::GENERAL,
                            src_stage: vk::PipelineStageFlags::TOP_OF_PIPE,
                            src_access: vk::AccessFlags::empty(),
                            dst_stage: vk::PipelineStageFlags::COMPUTE_SHADER,
                            dst_access: vk::AccessFlags::SHADER_WRITE,
                        },
                    );
                }
                if let Some(t) = &mut timer {
                    t.begin(device, cmd, "trace");
                }
                compute.record(device, cmd, scene.set, push, [extent.width.div_ceil(8), extent.height.div_ceil(8)]);
                if let Some(t) = &mut timer {
                    t.end(device, cmd);
                }
                transition(
                    device,
                    cmd,
                    target.raw,
                    target.full_range(),
                    Transition {
                        old: vk::ImageLayout::GENERAL,
                        new: vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
                        src_stage: vk::PipelineStageFlags::COMPUTE_SHADER,
                        src_access: vk::AccessFlags::SHADER_WRITE,
                        dst_stage: vk::PipelineStageFlags::TRANSFER,
                        dst_access: vk::AccessFlags::TRANSFER_READ,
                    },
                );
                crate::vk::buffer::host_read_barrier(
                    device,
                    cmd,
                    stats,
                    vk::PipelineStageFlags::COMPUTE_SHADER,
                    vk::AccessFlags::SHADER_WRITE,
                );
                record_readback(device, cmd, target.raw, extent, readback);
            });
            let times = match (&recorded, &timer) {
                (Ok(()), Some(t)) => t.read(device),
                _ => Ok(Vec::new()),
            };
            match recorded.and(times) {
                Ok(passes) => all_times
                    .push(crate::vk::query::FrameTiming { passes, wall_ms: start.elapsed().as_secs_f64() * 1e3 }),
                Err(e) => {
                    outcome = Err(e);
                    break;
                }
            }
        }
        if let Some(t) = timer {
            t.destroy(device);
        }
        outcome?;
        let (stats, readback) = (&buffers[1], &buffers[2]);
        let counters: [u32; 4] = *bytemuck::from_bytes(&stats.mapped_ref()[..16]);
        let stats = TraceStats { camera_rays: counters[0] as u64, all_rays: counters[1] as u64 };
        Ok((read_pixels(readback, extent), all_times, stats))
    })();
    for b in buffers.into_iter().rev() {
        b.destroy(device);
    }
    for i in images.into_iter().rev() {
        i.destroy(device);
    }
    target.destroy(device);
    result
}
