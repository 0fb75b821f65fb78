//! Vulkan's acceleration structures (VK_KHR_acceleration_structure), for the ray tracer's
//! ray-query backend: an [`AccelerationStructure`] owns its handle and the buffer it lives in,
//! and [`build`] makes a scene's bottom-level structures (triangles, or boxes a shader
//! intersects) and one top-level structure of their instances, built on the device in one
//! command buffer, timed with GPU timestamps, then compacted.
//!
//! The inputs are plain data (positions, boxes, transforms): the layers above never see a
//! device address.

use anyhow::Result;
use ash::vk;
use gpu_allocator::MemoryLocation;

use super::barrier::Use;
use super::guard::{destroy_in_order, Destroy, Guard};
use super::query::PassTimer;
use super::{commands, inject, Buffer, Check, Device, Recorder};
use crate::error::UserError;

impl Destroy for vk::AccelerationStructureKHR {
    unsafe fn destroy(self, device: &Device) {
        let loader =
            device.acceleration.as_ref().expect("an acceleration structure comes from a device that makes them");
        // SAFETY: the caller's contract (see the trait).
        unsafe { loader.destroy_acceleration_structure(self, None) };
        inject::freed(vk::ObjectType::ACCELERATION_STRUCTURE_KHR);
    }
}

/// One acceleration structure and the buffer that holds it.
pub struct AccelerationStructure {
    pub raw: vk::AccelerationStructureKHR,
    buffer: Buffer,
    /// Its device address (what an instance refers to it by).
    address: vk::DeviceAddress,
    /// The bytes it takes.
    pub size: u64,
}

// The structure lives in the buffer: it goes first.
destroy_in_order!(AccelerationStructure { raw, buffer } without { address, size });

/// The geometry of one bottom-level structure.
pub enum BottomGeometry<'a> {
    /// Opaque triangles, three positions each, not indexed: primitive i is `positions[3i..3i+3]`.
    Triangles(&'a [[f32; 3]]),
    /// Boxes (min xyz, max xyz) whose hits a shader decides.
    Boxes(&'a [[f32; 6]]),
}

/// One instance of the top-level structure.
#[derive(Clone, Copy, Debug)]
pub struct InstanceDesc {
    /// Object to world, the first three rows of the matrix.
    pub transform: [[f32; 4]; 3],
    /// What the shader reads back as the instance's custom index (24 bits).
    pub custom_index: u32,
    /// Which bottom-level structure (an index into [`build`]'s `bottoms`).
    pub bottom: usize,
}

/// What [`build`] made and how long the device took.
#[derive(Clone, Copy, Debug, Default)]
pub struct BuildStats {
    pub bottoms: usize,
    pub instances: usize,
    /// The bottom-level structures' bytes after compaction, and before.
    pub bottom_bytes: u64,
    pub bottom_bytes_built: u64,
    pub top_bytes: u64,
    pub scratch_bytes: u64,
    /// The build (all bottom levels, then the top level) and the compacting copies (with the
    /// top level's second build), from GPU timestamps; `None` on a device without them, and
    /// `compact_ms` where compaction would save nothing.
    pub build_ms: Option<f64>,
    pub compact_ms: Option<f64>,
}

/// A scene's structures: the top level over the bottom ones.
pub struct SceneStructures {
    pub top: AccelerationStructure,
    bottoms: Vec<AccelerationStructure>,
    pub stats: BuildStats,
}

// The top level refers to the bottom ones: it goes first.
destroy_in_order!(SceneStructures { top, bottoms } without { stats });

fn loader(device: &Device) -> Result<&ash::khr::acceleration_structure::Device> {
    device.acceleration.as_ref().ok_or_else(|| {
        let missing = device.ray_query().err().unwrap_or("VK_KHR_acceleration_structure");
        UserError::Message(format!(
            "device {:?} lacks {missing}, needed for acceleration structures",
            device.name_string()
        ))
        .into()
    })
}

impl Buffer {
    /// The buffer's device address (it was made with SHADER_DEVICE_ADDRESS usage).
    fn device_address(&self, device: &Device) -> vk::DeviceAddress {
        // SAFETY: a live buffer made with SHADER_DEVICE_ADDRESS usage, on a device with bufferDeviceAddress.
        unsafe { device.raw.get_buffer_device_address(&vk::BufferDeviceAddressInfo::default().buffer(self.raw)) }
    }
}

impl AccelerationStructure {
    /// An empty structure of `ty` taking `size` bytes.
    fn new(device: &Device, name: &str, ty: vk::AccelerationStructureTypeKHR, size: u64) -> Result<Self> {
        let loader = loader(device)?;
        let usage =
            vk::BufferUsageFlags::ACCELERATION_STRUCTURE_STORAGE_KHR | vk::BufferUsageFlags::SHADER_DEVICE_ADDRESS;
        let buffer = Guard::new(device, Buffer::new(device, name, size, usage, MemoryLocation::GpuOnly)?);
        let info = vk::AccelerationStructureCreateInfoKHR::default().buffer(buffer.raw).size(size).ty(ty);
        // SAFETY: a valid create info on a live device; the buffer is alive and large enough.
        let raw = inject::make("vkCreateAccelerationStructureKHR", || unsafe {
            loader.create_acceleration_structure(&info, None)
        })?;
        let raw = Guard::new(device, raw);
        device.name(*raw, name);
        let info = vk::AccelerationStructureDeviceAddressInfoKHR::default().acceleration_structure(*raw);
        // SAFETY: a live structure of this device.
        let address = unsafe { loader.get_acceleration_structure_device_address(&info) };
        Ok(Self { raw: raw.disarm(), buffer: buffer.disarm(), address, size })
    }
}

impl Recorder<'_> {
    /// vkCmdBuildAccelerationStructuresKHR: each of `infos` built from its `ranges`.
    pub fn build_acceleration_structures(
        &self,
        infos: &[vk::AccelerationStructureBuildGeometryInfoKHR],
        ranges: &[&[vk::AccelerationStructureBuildRangeInfoKHR]],
    ) {
        let loader = self.device().acceleration.as_ref().expect("checked by build");
        // SAFETY: recording; the structures, their inputs and scratch are alive until the
        // submission completes, and no two builds share scratch or a destination.
        unsafe { loader.cmd_build_acceleration_structures(self.raw(), infos, ranges) };
    }

    /// vkCmdWriteAccelerationStructuresPropertiesKHR: each structure's compacted size into
    /// queries `first..` of `pool`.
    fn write_compacted_sizes(&self, structures: &[vk::AccelerationStructureKHR], pool: vk::QueryPool, first: u32) {
        let loader = self.device().acceleration.as_ref().expect("checked by build");
        let ty = vk::QueryType::ACCELERATION_STRUCTURE_COMPACTED_SIZE_KHR;
        // SAFETY: recording; the structures were built (with ALLOW_COMPACTION) before, behind a barrier.
        unsafe { loader.cmd_write_acceleration_structures_properties(self.raw(), structures, ty, pool, first) };
    }

    /// vkCmdCopyAccelerationStructureKHR in COMPACT mode.
    fn compact(&self, from: vk::AccelerationStructureKHR, to: vk::AccelerationStructureKHR) {
        let loader = self.device().acceleration.as_ref().expect("checked by build");
        let info = vk::CopyAccelerationStructureInfoKHR::default()
            .src(from)
            .dst(to)
            .mode(vk::CopyAccelerationStructureModeKHR::COMPACT);
        // SAFETY: recording; both are alive, `to` at least the compacted size of `from`.
        unsafe { loader.cmd_copy_acceleration_structure(self.raw(), &info) };
    }
}

/// `minAccelerationStructureScratchOffsetAlignment`.
fn scratch_alignment(device: &Device) -> u64 {
    let mut props = vk::PhysicalDeviceAccelerationStructurePropertiesKHR::default();
    let mut props2 = vk::PhysicalDeviceProperties2::default().push_next(&mut props);
    // SAFETY: a query on the live physical device into structures that outlive the call.
    unsafe { device.instance.raw.get_physical_device_properties2(device.physical, &mut props2) };
    u64::from(props.min_acceleration_structure_scratch_offset_alignment.max(1))
}

/// A device-local buffer of `data` that a build reads.
fn build_input<T: bytemuck::Pod>(device: &Device, name: &str, data: &[T]) -> Result<Buffer> {
    let usage = vk::BufferUsageFlags::ACCELERATION_STRUCTURE_BUILD_INPUT_READ_ONLY_KHR
        | vk::BufferUsageFlags::SHADER_DEVICE_ADDRESS;
    Buffer::device_local_with(device, name, usage, data)
}

fn timer(device: &Device, name: &str) -> Result<Option<PassTimer>> {
    let timestamps = device.properties.limits.timestamp_compute_and_graphics == vk::TRUE;
    Ok(if timestamps { Some(PassTimer::new(device, name, 1)?) } else { None })
}

/// Builds `bottoms` and a top level of `instances` over them on the device, then compacts the
/// bottom levels (they hold nearly all the bytes) where that makes them smaller. Every object is guarded: each submission
/// waits for its fence, so an error midway frees what was made after the GPU is done with it.
pub fn build(device: &Device, bottoms: &[BottomGeometry], instances: &[InstanceDesc]) -> Result<SceneStructures> {
    let loader = loader(device)?;
    let align = scratch_alignment(device);
    let sizes = |info: &vk::AccelerationStructureBuildGeometryInfoKHR, count: u32| {
        let mut size = vk::AccelerationStructureBuildSizesInfoKHR::default();
        // SAFETY: a query on a live device with the extension; `info` names one geometry.
        unsafe {
            loader.get_acceleration_structure_build_sizes(
                vk::AccelerationStructureBuildTypeKHR::DEVICE,
                info,
                &[count],
                &mut size,
            )
        };
        (size.acceleration_structure_size, size.build_scratch_size.next_multiple_of(align))
    };

    // The inputs, on the device before the build's submission.
    let mut inputs = Guard::new(device, Vec::new());
    for (i, b) in bottoms.iter().enumerate() {
        inputs.push(match b {
            BottomGeometry::Triangles(p) => build_input(device, &format!("BLAS {i} vertices"), p)?,
            BottomGeometry::Boxes(b) => build_input(device, &format!("BLAS {i} boxes"), b)?,
        });
    }
    let geometries: Vec<(vk::AccelerationStructureGeometryKHR, u32)> = bottoms
        .iter()
        .zip(inputs.iter())
        .map(|(b, input)| {
            let address = vk::DeviceOrHostAddressConstKHR { device_address: input.device_address(device) };
            match b {
                BottomGeometry::Triangles(p) => {
                    let triangles = vk::AccelerationStructureGeometryTrianglesDataKHR::default()
                        .vertex_format(vk::Format::R32G32B32_SFLOAT)
                        .vertex_data(address)
                        .vertex_stride(12)
                        .max_vertex(p.len().saturating_sub(1) as u32)
                        .index_type(vk::IndexType::NONE_KHR);
                    let g = vk::AccelerationStructureGeometryKHR::default()
                        .geometry_type(vk::GeometryTypeKHR::TRIANGLES)
                        .geometry(vk::AccelerationStructureGeometryDataKHR { triangles })
                        .flags(vk::GeometryFlagsKHR::OPAQUE);
                    (g, (p.len() / 3) as u32)
                }
                BottomGeometry::Boxes(b) => {
                    let aabbs = vk::AccelerationStructureGeometryAabbsDataKHR::default().data(address).stride(24);
                    // Each box's test runs once per ray (the shadow rays' transparency counts
                    // each object once).
                    let g = vk::AccelerationStructureGeometryKHR::default()
                        .geometry_type(vk::GeometryTypeKHR::AABBS)
                        .geometry(vk::AccelerationStructureGeometryDataKHR { aabbs })
                        .flags(vk::GeometryFlagsKHR::NO_DUPLICATE_ANY_HIT_INVOCATION);
                    (g, b.len() as u32)
                }
            }
        })
        .collect();

    fn bottom_info<'a>(
        g: &'a [vk::AccelerationStructureGeometryKHR<'a>],
    ) -> vk::AccelerationStructureBuildGeometryInfoKHR<'a> {
        vk::AccelerationStructureBuildGeometryInfoKHR::default()
            .ty(vk::AccelerationStructureTypeKHR::BOTTOM_LEVEL)
            .flags(
                vk::BuildAccelerationStructureFlagsKHR::PREFER_FAST_TRACE
                    | vk::BuildAccelerationStructureFlagsKHR::ALLOW_COMPACTION,
            )
            .mode(vk::BuildAccelerationStructureModeKHR::BUILD)
            .geometries(g)
    }
    let mut built = Guard::new(device, Vec::new());
    let mut scratch_at = Vec::new();
    let mut scratch_total = 0u64;
    for (i, (g, count)) in geometries.iter().enumerate() {
        let (size, scratch) = sizes(&bottom_info(std::slice::from_ref(g)), *count);
        built.push(AccelerationStructure::new(
            device,
            &format!("BLAS {i}"),
            vk::AccelerationStructureTypeKHR::BOTTOM_LEVEL,
            size,
        )?);
        scratch_at.push(scratch_total);
        scratch_total += scratch;
    }

    // The instances, in host-visible memory the build reads.
    let records: Vec<vk::AccelerationStructureInstanceKHR> = instances
        .iter()
        .map(|inst| vk::AccelerationStructureInstanceKHR {
            transform: vk::TransformMatrixKHR { matrix: bytemuck::cast(inst.transform) },
            instance_custom_index_and_mask: vk::Packed24_8::new(inst.custom_index, 0xff),
            instance_shader_binding_table_record_offset_and_flags: vk::Packed24_8::new(0, 0),
            acceleration_structure_reference: vk::AccelerationStructureReferenceKHR {
                device_handle: built[inst.bottom].address,
            },
        })
        .collect();
    let record_bytes = std::mem::size_of::<vk::AccelerationStructureInstanceKHR>() * records.len().max(1);
    let mut instance_buffer = Guard::new(
        device,
        Buffer::new(
            device,
            "TLAS instances",
            record_bytes as u64,
            vk::BufferUsageFlags::ACCELERATION_STRUCTURE_BUILD_INPUT_READ_ONLY_KHR
                | vk::BufferUsageFlags::SHADER_DEVICE_ADDRESS,
            MemoryLocation::CpuToGpu,
        )?,
    );
    // SAFETY: the records are plain data of the layout Vulkan reads (VkAccelerationStructureInstanceKHR).
    let bytes =
        unsafe { std::slice::from_raw_parts(records.as_ptr().cast::<u8>(), std::mem::size_of_val(&records[..])) };
    instance_buffer.mapped()[..bytes.len()].copy_from_slice(bytes);
    let instances_data = vk::AccelerationStructureGeometryInstancesDataKHR::default()
        .data(vk::DeviceOrHostAddressConstKHR { device_address: instance_buffer.device_address(device) });
    let top_geometry = [vk::AccelerationStructureGeometryKHR::default()
        .geometry_type(vk::GeometryTypeKHR::INSTANCES)
        .geometry(vk::AccelerationStructureGeometryDataKHR { instances: instances_data })];
    let top_info = vk::AccelerationStructureBuildGeometryInfoKHR::default()
        .ty(vk::AccelerationStructureTypeKHR::TOP_LEVEL)
        .flags(vk::BuildAccelerationStructureFlagsKHR::PREFER_FAST_TRACE)
        .mode(vk::BuildAccelerationStructureModeKHR::BUILD)
        .geometries(&top_geometry);
    let (top_size, top_scratch) = sizes(&top_info, records.len() as u32);
    let top = Guard::new(
        device,
        AccelerationStructure::new(device, "TLAS", vk::AccelerationStructureTypeKHR::TOP_LEVEL, top_size)?,
    );

    // One scratch buffer: a region per bottom level (they build at once), reused by the top
    // level after the barrier between them. Its base rounded up to the alignment.
    let scratch_bytes = scratch_total.max(top_scratch).max(align);
    let scratch = Guard::new(
        device,
        Buffer::new(
            device,
            "acceleration-structure scratch",
            scratch_bytes + align,
            vk::BufferUsageFlags::STORAGE_BUFFER | vk::BufferUsageFlags::SHADER_DEVICE_ADDRESS,
            MemoryLocation::GpuOnly,
        )?,
    );
    let scratch_base = scratch.device_address(device).next_multiple_of(align);

    let infos: Vec<_> = geometries
        .iter()
        .zip(built.iter())
        .zip(&scratch_at)
        .map(|(((g, _), dst), &at)| {
            bottom_info(std::slice::from_ref(g))
                .dst_acceleration_structure(dst.raw)
                .scratch_data(vk::DeviceOrHostAddressKHR { device_address: scratch_base + at })
        })
        .collect();
    let ranges: Vec<[vk::AccelerationStructureBuildRangeInfoKHR; 1]> = geometries
        .iter()
        .map(|(_, count)| [vk::AccelerationStructureBuildRangeInfoKHR::default().primitive_count(*count)])
        .collect();
    let range_refs: Vec<&[vk::AccelerationStructureBuildRangeInfoKHR]> = ranges.iter().map(|r| &r[..]).collect();
    let top_info = top_info
        .dst_acceleration_structure(top.raw)
        .scratch_data(vk::DeviceOrHostAddressKHR { device_address: scratch_base });
    let top_range = [vk::AccelerationStructureBuildRangeInfoKHR::default().primitive_count(records.len() as u32)];

    // The compacted sizes, read back after the build.
    let query_info = vk::QueryPoolCreateInfo::default()
        .query_type(vk::QueryType::ACCELERATION_STRUCTURE_COMPACTED_SIZE_KHR)
        .query_count(bottoms.len().max(1) as u32);
    // SAFETY: a valid create info on a live device.
    let queries = Guard::new(
        device,
        inject::make("vkCreateQueryPool", || unsafe { device.raw.create_query_pool(&query_info, None) })?,
    );
    let mut build_timer = timer(device, "acceleration-structure build timer")?.map(|t| Guard::new(device, t));
    let bottom_raw: Vec<_> = built.iter().map(|b| b.raw).collect();
    commands::one_shot(device, |rec| {
        rec.reset_query_pool(*queries, 0, bottoms.len().max(1) as u32);
        let mut timer = build_timer.as_deref_mut();
        if let Some(t) = timer.as_deref_mut() {
            t.reset(rec);
        }
        let timed = rec.timed(timer, "acceleration-structure build");
        if !infos.is_empty() {
            rec.build_acceleration_structures(&infos, &range_refs);
        }
        // The bottom levels (and the scratch they used) before the top level reads them.
        rec.memory_barrier(&[Use::AccelerationBuild], &[Use::AccelerationBuild]);
        rec.build_acceleration_structures(&[top_info], &[&top_range]);
        drop(timed);
        rec.memory_barrier(&[Use::AccelerationBuild], &[Use::AccelerationBuild, Use::ComputeAccelerationRead]);
        if !bottom_raw.is_empty() {
            rec.write_compacted_sizes(&bottom_raw, *queries, 0);
        }
    })?;
    let build_ms = match build_timer.as_deref() {
        Some(t) => Some(t.read(device)?.iter().map(|p| p.ms).sum()),
        None => None,
    };
    let mut compacted_sizes = vec![0u64; bottoms.len()];
    if !compacted_sizes.is_empty() {
        // SAFETY: the submission that wrote these queries has completed (one_shot waited).
        unsafe {
            device.raw.get_query_pool_results(
                *queries,
                0,
                &mut compacted_sizes,
                vk::QueryResultFlags::TYPE_64 | vk::QueryResultFlags::WAIT,
            )
        }
        .check("vkGetQueryPoolResults")?;
    }

    // Compaction, where it saves memory (on lavapipe 25 it does not: each compacted size is the
    // built one, docs/bench.md#ray-query-backend): a copy of each bottom level into a structure
    // of its compacted size, and the instances pointed at the copies (a top level refers to its
    // bottom levels by address, so it is built again: it is small).
    let bottom_bytes_built: u64 = built.iter().map(|b| b.size).sum();
    let saves = compacted_sizes.iter().all(|&s| s > 0) && compacted_sizes.iter().sum::<u64>() < bottom_bytes_built;
    let (kept, compact_ms) = if saves {
        let mut compact = Guard::new(device, Vec::new());
        for (i, &size) in compacted_sizes.iter().enumerate() {
            let size = if size == 0 { built[i].size } else { size };
            compact.push(AccelerationStructure::new(
                device,
                &format!("BLAS {i} compacted"),
                vk::AccelerationStructureTypeKHR::BOTTOM_LEVEL,
                size,
            )?);
        }
        let compacted_records: Vec<vk::AccelerationStructureInstanceKHR> = records
            .iter()
            .zip(instances)
            .map(|(r, inst)| vk::AccelerationStructureInstanceKHR {
                acceleration_structure_reference: vk::AccelerationStructureReferenceKHR {
                    device_handle: compact[inst.bottom].address,
                },
                ..*r
            })
            .collect();
        // SAFETY: as above.
        let bytes = unsafe {
            std::slice::from_raw_parts(
                compacted_records.as_ptr().cast::<u8>(),
                std::mem::size_of_val(&compacted_records[..]),
            )
        };
        // The first build has completed (one_shot waited): its instances may be rewritten.
        instance_buffer.mapped()[..bytes.len()].copy_from_slice(bytes);
        let mut compact_timer =
            timer(device, "acceleration-structure compaction timer")?.map(|t| Guard::new(device, t));
        commands::one_shot(device, |rec| {
            let mut timer = compact_timer.as_deref_mut();
            if let Some(t) = timer.as_deref_mut() {
                t.reset(rec);
            }
            let timed = rec.timed(timer, "acceleration-structure compaction");
            for (from, to) in built.iter().zip(compact.iter()) {
                rec.compact(from.raw, to.raw);
            }
            rec.memory_barrier(&[Use::AccelerationBuild], &[Use::AccelerationBuild]);
            rec.build_acceleration_structures(&[top_info], &[&top_range]);
            drop(timed);
            rec.memory_barrier(&[Use::AccelerationBuild], &[Use::ComputeAccelerationRead]);
        })?;
        let compact_ms = match compact_timer.as_deref() {
            Some(t) => Some(t.read(device)?.iter().map(|p| p.ms).sum()),
            None => None,
        };
        (compact, compact_ms)
    } else {
        (built, None)
    };
    let stats = BuildStats {
        bottoms: bottoms.len(),
        instances: instances.len(),
        bottom_bytes: kept.iter().map(|b| b.size).sum(),
        bottom_bytes_built,
        top_bytes: top.size,
        scratch_bytes,
        build_ms,
        compact_ms,
    };
    // The scratch, the queries, the inputs and (compacted) the bottom levels as built are freed
    // by their guards: the GPU is done with them.
    Ok(SceneStructures { top: top.disarm(), bottoms: kept.disarm(), stats })
}
