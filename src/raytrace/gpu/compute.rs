//! The compute pipelines over set 0 (the scene) and a per-use set 1, with the 64-byte push
//! constants; the trace kernel's set 1 (output and accumulation images).

use anyhow::{Context, Result};
use gpu_allocator::MemoryLocation;

use crate::vk::barrier::Use;
use crate::vk::guard::{destroy_in_order, Guard};
use crate::vk::types as vk;
use crate::vk::{descriptors, pipeline, Buffer, Device, Recorder};

use super::abi::Push;
use super::scene_set::storage;
use super::variant::Variant;
use super::TraceStats;

/// A compute pipeline over set 0 (the scene) and `set1`, with the 64-byte push constants.
pub(in crate::raytrace) struct Compute {
    pub(in crate::raytrace) set1_layout: vk::DescriptorSetLayout,
    pub(in crate::raytrace) layout: vk::PipelineLayout,
    pub(in crate::raytrace) pipeline: vk::Pipeline,
    pub(in crate::raytrace) pool: vk::DescriptorPool,
    pub(in crate::raytrace) set1: vk::DescriptorSet,
}

destroy_in_order!(Compute { pipeline, pool, layout, set1_layout } without { set1 });

impl Compute {
    pub(in crate::raytrace) fn new(
        device: &Device,
        name: &str,
        spirv: &[u8],
        scene_layout: vk::DescriptorSetLayout,
        set1: &[vk::DescriptorSetLayoutBinding],
        variant: &Variant,
    ) -> Result<Self> {
        let set1_layout = Guard::new(device, descriptors::layout(device, &format!("{name} set layout (set 1)"), set1)?);
        let push = [vk::PushConstantRange {
            stage_flags: vk::ShaderStageFlags::COMPUTE,
            offset: 0,
            size: std::mem::size_of::<Push>() as u32,
        }];
        let layouts = [scene_layout, *set1_layout];
        let layout = Guard::new(device, pipeline::layout(device, &format!("{name} pipeline layout"), &layouts, &push)?);
        let pool = Guard::new(device, descriptors::pool_for(device, &format!("{name} descriptor pool"), 1, set1)?);
        let set1 = descriptors::allocate(device, *pool, &[*set1_layout])?[0];
        // Scoped: the module is freed once the pipeline exists. The pipeline is made last, as
        // it is the slow part (the driver compiles the kernel).
        let module = Guard::new(device, pipeline::shader_module(device, name, spirv)?);
        let (entries, data) = variant.specialization();
        let spec = vk::SpecializationInfo::default().map_entries(&entries).data(&data);
        let stage = vk::PipelineShaderStageCreateInfo::default()
            .stage(vk::ShaderStageFlags::COMPUTE)
            .module(*module)
            .name(c"main")
            .specialization_info(&spec);
        let info = vk::ComputePipelineCreateInfo::default().stage(stage).layout(*layout);
        let pipeline = pipeline::compute(device, vk::PipelineCache::null(), &info, name)?;
        Ok(Self { set1_layout: set1_layout.disarm(), layout: layout.disarm(), pipeline, pool: pool.disarm(), set1 })
    }

    /// Binds the pipeline, both sets and the push constants, and dispatches `groups`.
    pub(in crate::raytrace) fn record(
        &self,
        rec: &Recorder,
        scene_set: vk::DescriptorSet,
        push: &Push,
        groups: [u32; 2],
    ) {
        let compute = vk::PipelineBindPoint::COMPUTE;
        rec.bind_pipeline(compute, self.pipeline);
        rec.bind_descriptor_sets(compute, self.layout, 0, &[scene_set, self.set1]);
        rec.push_constants(self.layout, vk::ShaderStageFlags::COMPUTE, 0, push);
        rec.dispatch(groups[0], groups[1], 1);
    }
}

/// The trace kernel's ray counters (set 1, binding 2): `STATS_SLOTS` slots of two counts, each
/// slot on its own cache line, so that workgroups on different cores do not add to one line
/// (trace.comp's note on them).
pub(in crate::raytrace) fn stats_buffer(device: &Device, name: &str) -> Result<Buffer> {
    let bytes = (crate::abi::STATS_SLOTS * crate::abi::STATS_SLOT_WORDS * 4) as u64;
    Buffer::new(device, name, bytes, vk::BufferUsageFlags::STORAGE_BUFFER, MemoryLocation::GpuToCpu)
}

/// Zeroes the counters before a submission.
pub(in crate::raytrace) fn reset_stats(stats: &mut Buffer) {
    stats.mapped().fill(0);
}

/// The counters' sums over the slots, after the submission's fence.
pub(in crate::raytrace) fn read_stats(stats: &Buffer) -> TraceStats {
    let words: &[u32] = bytemuck::cast_slice(stats.mapped_ref());
    words.chunks_exact(crate::abi::STATS_SLOT_WORDS as usize).take(crate::abi::STATS_SLOTS as usize).fold(
        TraceStats::default(),
        |t, slot| TraceStats { camera_rays: t.camera_rays + slot[0] as u64, all_rays: t.all_rays + slot[1] as u64 },
    )
}

/// The running sums of progressive accumulation: rgb the sum of the samples, a their count.
pub const ACCUM_FORMAT: vk::Format = vk::Format::R32G32B32A32_SFLOAT;

/// The random state a long headless render carries between submissions, one texel per pixel.
pub(in crate::raytrace) const RNG_FORMAT: vk::Format = vk::Format::R32_UINT;

/// The trace pipeline in `variant`: set 0 the scene, set 1 the output image (0), the Poisson
/// table (1), the ray counters (2), the accumulation image (3) and the random state (4).
pub(in crate::raytrace) fn trace_compute(
    device: &Device,
    scene_layout: vk::DescriptorSetLayout,
    variant: &Variant,
) -> Result<Compute> {
    let image = |i| descriptors::binding(i, vk::DescriptorType::STORAGE_IMAGE, vk::ShaderStageFlags::COMPUTE);
    // ASHLAR_RT_SPIRV=FILE: the kernel's SPIR-V from FILE, for profiling the kernel taken apart
    // one variant per file without a build each (docs/bench.md).
    let custom = match std::env::var_os("ASHLAR_RT_SPIRV") {
        Some(path) => {
            Some(std::fs::read(&path).with_context(|| format!("ASHLAR_RT_SPIRV {}", path.to_string_lossy()))?)
        }
        None => None,
    };
    Compute::new(
        device,
        "raytrace/trace.comp",
        custom.as_deref().unwrap_or(if variant.ray_query {
            crate::shaders::RAYTRACE_TRACE_COMP_RAY_QUERY
        } else if variant.per_invocation_counters || !device.capabilities.subgroup_arithmetic {
            crate::verbose!("trace: ray counters added per invocation (no subgroup arithmetic)");
            crate::shaders::RAYTRACE_TRACE_COMP_NO_SUBGROUP_ARITHMETIC
        } else {
            crate::shaders::RAYTRACE_TRACE_COMP
        }),
        scene_layout,
        &[image(0), storage(1), storage(2), image(3), image(4)],
        variant,
    )
}

/// Points set 1's three storage images (all in GENERAL) at `output`, `accum` and `rng`.
pub(in crate::raytrace) fn bind_images(
    device: &Device,
    set1: vk::DescriptorSet,
    output: vk::ImageView,
    accum: vk::ImageView,
    rng: vk::ImageView,
) {
    descriptors::Writes::new(set1)
        .storage_image(0, output)
        .storage_image(3, accum)
        .storage_image(4, rng)
        .submit(device);
}

/// Zeroes the trace's images (made with TRANSFER_DST) and leaves them in GENERAL for the
/// trace. The zeroes matter less than the writing. WORKAROUND(lavapipe 22.3): llvmpipe's first
/// write to a fresh page of device memory costs a page fault, more than a sample
/// (docs/bench.md#first-touch), so the first batch paid it inside the
/// timed trace. Here it is paid once, with the allocation, as a renderer reusing its memory
/// (the window; Mitsuba's warm render) pays it never.
pub(in crate::raytrace) fn clear_to_general(rec: &Recorder, images: &[vk::Image]) {
    let range = crate::vk::image::COLOR_RANGE;
    for &image in images {
        rec.image_barrier(image, range, Use::Nothing, Use::TransferDst);
        rec.clear_color_image(image, vk::ImageLayout::TRANSFER_DST_OPTIMAL, &vk::ClearColorValue::default(), &[range]);
        rec.image_barrier(image, range, Use::TransferDst, Use::ComputeReadWrite);
    }
}
