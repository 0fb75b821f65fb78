//! A batch of given rays against the scene (`shaders/raytrace/rays.comp`): the compute path the
//! intersection tests compare with the f64 reference.

use anyhow::Result;
use glam::Vec3;
use gpu_allocator::MemoryLocation;

use crate::abi::{HitOut, RayIn};
use crate::limits::Budget;
use crate::scene::Scene;
use crate::vk::barrier::Use;
use crate::vk::guard::Guard;
use crate::vk::types as vk;
use crate::vk::{commands, descriptors, Buffer, Device};

use super::abi::{GpuHit, GpuRay, Push};
use super::chunks::Chunks;
use super::compute::Compute;
use super::pack::SceneData;
use super::scene_set::{storage, storage_buffer, GpuTraceScene};
use super::variant::Variant;
use super::{push_constants, TraceFlags, TraceOptions};

/// The GPU's closest hits of `rays` in `scene` (its objects, in order), with the shape variants
/// of `flags` ([`TraceFlags::NAIVE_SPHERE`]): the compute path the intersection tests compare
/// with the f64 reference. A miss has `t = -1` and `object = u32::MAX`.
pub fn trace_rays(device: &Device, scene: &Scene, rays: &[GpuRay], flags: TraceFlags) -> Result<Vec<GpuHit>> {
    let data = SceneData::new(scene, &mut Budget::for_device(device))?;
    let opts = TraceOptions { flags, ..TraceOptions::default() };
    let push = push_constants(scene, &data, &opts, [rays.len() as u32, 1])?;
    // trace_batch waits for its work: the guards free the scene and pipeline after the GPU.
    let chunks = Chunks::new(device, scene, &data)?;
    let gpu_scene = Guard::new(device, GpuTraceScene::new(device, scene, &data, chunks, 1.0, false)?);
    let compute = Guard::new(
        device,
        Compute::new(
            device,
            "raytrace/rays.comp",
            crate::shaders::RAYTRACE_RAYS_COMP,
            gpu_scene.layout,
            &[storage(0), storage(1)],
            // Every shape's intersection, as the generic trace kernel has it.
            &Variant { chunks, ..Variant::GENERIC },
        )?,
    );
    trace_batch(device, &gpu_scene, &compute, &push, rays)
}

pub(in crate::raytrace) fn trace_batch(
    device: &Device,
    scene: &GpuTraceScene,
    compute: &Compute,
    push: &Push,
    rays: &[GpuRay],
) -> Result<Vec<GpuHit>> {
    let packed: Vec<RayIn> = rays
        .iter()
        .map(|r| RayIn { origin: r.origin.extend(r.t_min).into(), dir: r.dir.extend(r.t_max).into() })
        .collect();
    // one_shot waits: the guards free the buffers after the GPU is done with them.
    let input = Guard::new(device, storage_buffer(device, "rays", &packed)?);
    let size = (rays.len().max(1) * std::mem::size_of::<HitOut>()) as u64;
    let output = Guard::new(
        device,
        Buffer::new(device, "hits", size, vk::BufferUsageFlags::STORAGE_BUFFER, MemoryLocation::GpuToCpu)?,
    );
    descriptors::Writes::new(compute.set1)
        .buffers(0, vk::DescriptorType::STORAGE_BUFFER, &[&input, &output])
        .submit(device);
    commands::one_shot(device, |rec| {
        compute.record(rec, scene.set, push, [(rays.len() as u32).div_ceil(64), 1]);
        rec.buffer_barrier(&output, Use::ComputeWrite, Use::HostRead);
    })?;
    let out: &[HitOut] = bytemuck::cast_slice(&output.mapped_ref()[..rays.len() * std::mem::size_of::<HitOut>()]);
    Ok(out
        .iter()
        .map(|h| GpuHit { t: h.normal_t[3], normal: Vec3::from_slice(&h.normal_t[..3]), object: h.id[0] })
        .collect())
}
