//! Tracing a scene headless: into a storage image, in batches of samples, then read back.

use anyhow::Result;
use gpu_allocator::MemoryLocation;

use crate::error::UserError;
use crate::limits::Budget;
use crate::sampling::{AaMode, Pattern};
use crate::scene::Scene;
use crate::vk::barrier::Use;
use crate::vk::guard::Guard;
use crate::vk::image::ImageDesc;
use crate::vk::query::{FrameTiming, PassTimer};
use crate::vk::readback::{read_pixels, record_readback};
use crate::vk::types as vk;
use crate::vk::{commands, descriptors, Buffer, Device, Image, Recorder};
use std::time::Instant;

use super::abi::Push;
use super::batches::{is_set, Control, Planner, Reached, Stop};
use super::chunks::Chunks;
use super::compute::{
    bind_images, clear_to_general, read_stats, reset_stats, stats_buffer, Compute, ACCUM_FORMAT, RNG_FORMAT,
};
use super::pack::SceneData;
use super::scene_set::{storage_buffer, GpuTraceScene};
use super::variant::{Carry, Variant};
use super::{poisson_table, push_constants, RtBackend, TraceOptions, TraceStats, TRACE_FORMAT};

/// Whether the device can write the trace's storage image (checked before any pipeline).
pub(in crate::raytrace) fn check_trace_format(device: &Device) -> Result<()> {
    let props = device.format_properties(TRACE_FORMAT);
    if !props.optimal_tiling_features.contains(vk::FormatFeatureFlags::STORAGE_IMAGE) {
        return Err(UserError::Message(format!(
            "device {:?} cannot write {TRACE_FORMAT:?} storage images (needed for --method raytrace)",
            device.name_string()
        ))
        .into());
    }
    Ok(())
}

/// What a headless trace renders: the scene at a size under its options, `frames` times, with
/// GPU timestamps or without.
#[derive(Clone, Copy)]
pub struct TraceRequest<'a> {
    pub scene: &'a Scene,
    pub width: u32,
    pub height: u32,
    pub opts: &'a TraceOptions,
    pub timings: bool,
    pub frames: u32,
}

/// Traces the request's scene with the trace pipeline `kernel` gives for the scene's variant,
/// made on a [`super::scene_set::scene_layout`].
pub(in crate::raytrace) fn trace_scene<K: std::ops::Deref<Target = Compute>>(
    device: &Device,
    kernel: impl FnOnce(&Variant) -> Result<K>,
    request: &TraceRequest,
    control: &mut Control,
) -> Result<Traced> {
    let TraceRequest { scene, width, height, opts, timings, frames } = *request;
    let data = SceneData::new(scene, &mut Budget::for_device(device))?;
    let push = push_constants(scene, &data, opts, [width, height])?;
    let extent = vk::Extent2D { width, height };
    let chunks = Chunks::new(device, scene, &data)?;
    let ray_query = use_ray_query(device, opts.backend)?;
    crate::verbose!("trace: backend {}", if ray_query { "ray-query" } else { "compute" });
    let compute = kernel(&Variant::choose(&data, chunks, &push, carry(&push, extent), ray_query))?;
    let poisson =
        if opts.aa == AaMode::Fixed(Pattern::Poisson) { poisson_table(opts.spp.max(1), opts.seed) } else { Vec::new() };

    // trace_image waits for its work, so the guard frees the scene after the GPU is done.
    let aspect = width as f64 / height as f64;
    let gpu_scene = Guard::new(device, GpuTraceScene::new(device, scene, &data, chunks, aspect, ray_query)?);
    if let Some(s) = gpu_scene.structures.as_ref().map(|s| s.stats) {
        let ms = |t: Option<f64>, what: &str| t.map_or(format!("{what} none"), |t| format!("{what} {t:.2} ms"));
        crate::verbose!(
            "trace: acceleration structures: {} BLAS ({} bytes, {} as built), 1 TLAS of {} instances ({} bytes), \
             {} bytes of scratch; {}, {} (GPU timestamps)",
            s.bottoms,
            s.bottom_bytes,
            s.bottom_bytes_built,
            s.instances,
            s.top_bytes,
            s.scratch_bytes,
            ms(s.build_ms, "build"),
            ms(s.compact_ms, "compaction")
        );
    }
    let job = Job { scene: &gpu_scene, compute: &compute, push: &push, extent };
    trace_image(device, &job, &poisson, timings, frames, control)
}

/// Whether `backend` traces through the device's acceleration structures: asked for, where the
/// device has them (else an error naming what it lacks). `auto` is the compute path: on the
/// one device measured, Mesa 25's lavapipe, whose ray queries are software too, the ray-query
/// backend took over twice the compute path's time per sample at every scene size and on a mesh
/// (docs/bench.md#ray-query-backend); on a device where it measures faster, `auto` is to choose
/// it there.
pub(in crate::raytrace) fn use_ray_query(device: &Device, backend: RtBackend) -> Result<bool> {
    match backend {
        RtBackend::Compute => Ok(false),
        RtBackend::RayQuery => {
            // Its kernel is built with the ray counters summed per subgroup only.
            let missing = device.ray_query().err().or_else(|| {
                (!device.capabilities.subgroup_arithmetic).then_some(crate::vk::capabilities::SUBGROUP_ARITHMETIC.name)
            });
            match missing {
                None => Ok(true),
                Some(missing) => Err(UserError::Message(format!(
                    "--rt-backend ray-query: device {:?} lacks {missing}",
                    device.name_string()
                ))
                .into()),
            }
        }
        RtBackend::Auto => Ok(false),
    }
}

/// A headless trace's results: the last frame's image, every frame's GPU times (with timings),
/// the last frame's ray counters, and how far its samples got.
pub(in crate::raytrace) type Traced = (image::RgbaImage, Vec<FrameTiming>, TraceStats, Reached);

/// What one trace draws with: the scene's set, the pipeline, the push constants (the whole
/// render's: each batch sets its own range of samples) and the image size.
pub(in crate::raytrace) struct Job<'a> {
    pub(in crate::raytrace) scene: &'a GpuTraceScene,
    pub(in crate::raytrace) compute: &'a Compute,
    pub(in crate::raytrace) push: &'a Push,
    pub(in crate::raytrace) extent: vk::Extent2D,
}

/// The largest image whose samples are carried between submissions (16 bytes of running sum
/// and 4 of random state per pixel: 1.25 GiB here); a larger one is traced in one submission.
const MAX_CARRIED_PIXELS: u64 = 8192 * 8192;

/// The samples per pixel a render traces.
fn samples(push: &Push) -> u32 {
    if push.aa == crate::abi::AA_CENTRE {
        1
    } else {
        push.spp.max(1)
    }
}

/// Whether a render at `extent` is split into batches, carrying each pixel's state between
/// them: not with one sample, nor adaptive sampling (its stopping rule needs every sample of a
/// pixel in one invocation), nor past [`MAX_CARRIED_PIXELS`].
fn carry(push: &Push, extent: vk::Extent2D) -> Carry {
    let pixels = extent.width as u64 * extent.height as u64;
    if push.aa != crate::abi::AA_ADAPTIVE && samples(push) > 1 && pixels <= MAX_CARRIED_PIXELS {
        Carry::Batches
    } else {
        Carry::Nothing
    }
}

/// `frames` traces of the job, each in batches of samples ([`super::batches`]), then the
/// readback of the last.
pub(in crate::raytrace) fn trace_image(
    device: &Device,
    job: &Job,
    poisson: &[[f32; 2]],
    timings: bool,
    frames: u32,
    control: &mut Control,
) -> Result<Traced> {
    let extent = job.extent;
    let pixels = extent.width as u64 * extent.height as u64;
    let spp = samples(job.push);
    let splittable = carry(job.push, extent) == Carry::Batches;
    let cleared = vk::ImageUsageFlags::STORAGE | vk::ImageUsageFlags::TRANSFER_DST;
    let usage = cleared | vk::ImageUsageFlags::TRANSFER_SRC;
    // Every object is guarded: each submission's one_shot waits for its fence, so whenever the
    // guards drop (at the end or on an error) the GPU is done with them.
    let target =
        Guard::new(device, Image::new(device, &ImageDesc::new("ray-trace target", TRACE_FORMAT, extent, usage))?);
    // The running sums and random states are only read when a render is split; one texel else.
    let carried = if splittable { extent } else { vk::Extent2D { width: 1, height: 1 } };
    let accum = Guard::new(
        device,
        Image::new(device, &ImageDesc::new("ray-trace running sums", ACCUM_FORMAT, carried, cleared))?,
    );
    let rng = Guard::new(
        device,
        Image::new(device, &ImageDesc::new("ray-trace random state", RNG_FORMAT, carried, cleared))?,
    );
    let poisson = Guard::new(device, storage_buffer(device, "poisson patterns", poisson)?);
    let mut stats = Guard::new(device, stats_buffer(device, "ray-trace stats")?);
    let readback = Guard::new(
        device,
        Buffer::new(
            device,
            "ray-trace readback",
            pixels * 4,
            vk::BufferUsageFlags::TRANSFER_DST,
            MemoryLocation::GpuToCpu,
        )?,
    );
    bind_images(device, job.compute.set1, target.view, accum.view, rng.view);
    descriptors::Writes::new(job.compute.set1)
        .buffers(1, vk::DescriptorType::STORAGE_BUFFER, &[&poisson, &stats])
        .submit(device);
    let timer = if timings { Some(PassTimer::new(device, "ray-trace timer", 1)?) } else { None };
    let mut timer = timer.map(|t| Guard::new(device, t));

    let groups = [extent.width.div_ceil(8), extent.height.div_ceil(8)];
    let images = [target.raw, accum.raw, rng.raw];
    // A driver may finish compiling the kernel at its first dispatch (lavapipe does:
    // docs/bench.md#first-dispatch): one workgroup tracing no samples pays that before the time
    // limit's clock starts and before the first batch's time becomes the estimate (what it
    // writes, the first batch writes again).
    let mut warm = *job.push;
    (warm.batch_first, warm.batch_count, warm.batch_flags) = (0, 0, 0);
    let warm_start = Instant::now();
    commands::one_shot(device, |rec| {
        clear_to_general(rec, &images);
        job.compute.record(rec, job.scene.set, &warm, [1, 1]);
    })?;
    crate::verbose!("trace: first dispatch (one workgroup, no samples) {:.2} s", warm_start.elapsed().as_secs_f64());

    let mut all_times = Vec::new();
    let mut counters = TraceStats::default();
    let mut reached = Reached {
        spp: 0,
        of: spp,
        stop: Stop::Done,
        elapsed: Default::default(),
        next_sample: Default::default(),
        batches: 0,
    };
    for _ in 0..frames {
        let frame_start = Instant::now();
        let mut planner = Planner::new(spp, pixels, splittable, control.time_limit, control.batch)
            .with_max_batch(super::batches::max_batch(device));
        if let Some(progress) = control.progress.as_deref_mut() {
            progress(0, spp);
        }
        // The time limit's clock: from here, after the compile and the warm-up dispatch.
        let sampling = Instant::now();
        let mut gpu_ms = 0.0;
        counters = TraceStats::default();
        loop {
            let (first, count) = match planner.next(is_set(control.interrupt), sampling.elapsed()) {
                Ok(b) => b,
                Err(stop) => {
                    reached = planner.reached(stop, sampling.elapsed());
                    break;
                }
            };
            let mut push = *job.push;
            let carry_in = if first > 0 { crate::abi::BATCH_CARRY_IN } else { 0 };
            // The last batch leaves nothing for a next one.
            let carry_out = if splittable && first + count < spp { crate::abi::BATCH_CARRY_OUT } else { 0 };
            (push.batch_first, push.batch_count, push.batch_flags) = (first, count, carry_in | carry_out);
            reset_stats(&mut stats);
            let batch_start = Instant::now();
            commands::one_shot(device, |rec| {
                // The last batch's (or the warm-up's) writes of all three images come first.
                compute_to_compute(rec);
                let mut timer = timer.as_deref_mut();
                if let Some(t) = timer.as_deref_mut() {
                    t.reset(rec);
                }
                // Not labelled without timings (one dispatch a submission needs no label).
                let trace = timer.map(|t| rec.timed(Some(t), "trace"));
                job.compute.record(rec, job.scene.set, &push, groups);
                drop(trace);
                rec.buffer_barrier(&stats, Use::ComputeWrite, Use::HostRead);
            })?;
            planner.record(count, batch_start.elapsed());
            if let Some(t) = timer.as_deref() {
                gpu_ms += t.read(device)?.iter().map(|p| p.ms).sum::<f64>();
            }
            let c = read_stats(&stats);
            counters.camera_rays += c.camera_rays;
            counters.all_rays += c.all_rays;
            if let Some(progress) = control.progress.as_deref_mut() {
                progress(planner.done(), spp);
            }
        }
        let passes = if timings { vec![crate::vk::query::PassTime { pass: "trace", ms: gpu_ms }] } else { Vec::new() };
        all_times.push(FrameTiming { passes, wall_ms: frame_start.elapsed().as_secs_f64() * 1e3 });
        if reached.stop != Stop::Done {
            break;
        }
    }
    commands::one_shot(device, |rec| {
        rec.image_barrier(target.raw, target.full_range(), Use::ComputeWrite, Use::TransferSrc);
        record_readback(rec, target.raw, extent, &readback);
    })?;
    Ok((read_pixels(&readback, extent), all_times, counters, reached))
}

/// One batch's writes (images and counters) before the next batch reads or writes them again.
fn compute_to_compute(rec: &Recorder) {
    rec.memory_barrier(&[Use::ComputeWrite], &[Use::ComputeReadWrite]);
}
