//! Buffers with memory from gpu-allocator.

use anyhow::{Context as _, Result};
use ash::vk;
use gpu_allocator::vulkan::{Allocation, AllocationCreateDesc, AllocationScheme};
use gpu_allocator::MemoryLocation;

use super::guard::{destroy_in_order, Guard};
use super::{commands, inject, Check, Device};

pub struct Buffer {
    pub raw: vk::Buffer,
    pub size: vk::DeviceSize,
    allocation: Allocation,
}

destroy_in_order!(Buffer { raw, allocation } without { size });

/// Memory for an object with `requirements`, counted as the failure injector's DEVICE_MEMORY
/// (the allocator's blocks are its own; each allocation is freed through `Destroy`).
pub(super) fn allocate(
    device: &Device,
    name: &str,
    requirements: vk::MemoryRequirements,
    location: MemoryLocation,
    linear: bool,
) -> Result<Allocation> {
    inject::before("gpu_allocator::Allocator::allocate")?;
    let allocation = device
        .allocator()
        .allocate(&AllocationCreateDesc {
            name,
            requirements,
            location,
            linear,
            allocation_scheme: AllocationScheme::GpuAllocatorManaged,
        })
        .with_context(|| format!("allocating {} bytes for {name:?}", requirements.size))?;
    inject::made(vk::ObjectType::DEVICE_MEMORY, 1);
    Ok(allocation)
}

impl Buffer {
    pub fn new(
        device: &Device,
        name: &str,
        size: vk::DeviceSize,
        usage: vk::BufferUsageFlags,
        location: MemoryLocation,
    ) -> Result<Self> {
        let info = vk::BufferCreateInfo::default().size(size).usage(usage).sharing_mode(vk::SharingMode::EXCLUSIVE);
        // SAFETY: a valid create info on a live device.
        let raw =
            Guard::new(device, inject::make("vkCreateBuffer", || unsafe { device.raw.create_buffer(&info, None) })?);
        // SAFETY: `raw` is alive.
        let requirements = unsafe { device.raw.get_buffer_memory_requirements(*raw) };
        let allocation = Guard::new(device, allocate(device, name, requirements, location, true)?);
        // SAFETY: the memory was allocated for `raw`'s requirements and is bound once.
        unsafe { device.raw.bind_buffer_memory(*raw, allocation.memory(), allocation.offset()) }
            .check("vkBindBufferMemory")?;
        device.name(*raw, name);
        Ok(Self { raw: raw.disarm(), size, allocation: allocation.disarm() })
    }

    /// The persistently mapped bytes of a host-visible buffer.
    pub fn mapped(&mut self) -> &mut [u8] {
        self.allocation.mapped_slice_mut().expect("buffer is not host-visible")
    }

    pub fn mapped_ref(&self) -> &[u8] {
        self.allocation.mapped_slice().expect("buffer is not host-visible")
    }

    pub fn write<T: bytemuck::Pod>(&mut self, offset: usize, data: &[T]) {
        let bytes = bytemuck::cast_slice::<T, u8>(data);
        self.mapped()[offset..offset + bytes.len()].copy_from_slice(bytes);
    }

    /// A device-local buffer filled through a staging buffer (vertex, index and similar data).
    pub fn device_local_with<T: bytemuck::Pod>(
        device: &Device,
        name: &str,
        usage: vk::BufferUsageFlags,
        data: &[T],
    ) -> Result<Self> {
        let bytes = bytemuck::cast_slice::<T, u8>(data);
        let size = bytes.len().max(4) as vk::DeviceSize;
        let mut staging = Guard::new(
            device,
            Buffer::new(
                device,
                &format!("{name} staging"),
                size,
                vk::BufferUsageFlags::TRANSFER_SRC,
                MemoryLocation::CpuToGpu,
            )?,
        );
        staging.mapped()[..bytes.len()].copy_from_slice(bytes);
        let buffer = Guard::new(
            device,
            Buffer::new(device, name, size, usage | vk::BufferUsageFlags::TRANSFER_DST, MemoryLocation::GpuOnly)?,
        );
        // one_shot waits for the copy, so the staging buffer's guard frees it after the GPU is done.
        commands::one_shot(device, |rec| {
            rec.copy_buffer(&staging, &buffer, &[vk::BufferCopy { src_offset: 0, dst_offset: 0, size }])
        })?;
        Ok(buffer.disarm())
    }
}
