//! Buffers with memory from gpu-allocator.

use anyhow::{Context as _, Result};
use ash::vk;
use gpu_allocator::vulkan::{Allocation, AllocationCreateDesc, AllocationScheme};
use gpu_allocator::MemoryLocation;

use super::{commands, Check, Device};

pub struct Buffer {
    pub raw: vk::Buffer,
    pub size: vk::DeviceSize,
    allocation: Option<Allocation>,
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
        let raw = unsafe { device.raw.create_buffer(&info, None) }.check("vkCreateBuffer")?;
        let requirements = unsafe { device.raw.get_buffer_memory_requirements(raw) };
        let allocation = device
            .allocator()
            .allocate(&AllocationCreateDesc {
                name,
                requirements,
                location,
                linear: true,
                allocation_scheme: AllocationScheme::GpuAllocatorManaged,
            })
            .with_context(|| format!("allocating {size} bytes for buffer {name:?}"))?;
        unsafe { device.raw.bind_buffer_memory(raw, allocation.memory(), allocation.offset()) }
            .check("vkBindBufferMemory")?;
        device.name(raw, name);
        Ok(Self { raw, size, allocation: Some(allocation) })
    }

    /// The persistently mapped bytes of a host-visible buffer.
    pub fn mapped(&mut self) -> &mut [u8] {
        self.allocation.as_mut().and_then(|a| a.mapped_slice_mut()).expect("buffer is not host-visible")
    }

    pub fn mapped_ref(&self) -> &[u8] {
        self.allocation.as_ref().and_then(|a| a.mapped_slice()).expect("buffer is not host-visible")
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
        let mut staging = Buffer::new(
            device,
            &format!("{name} staging"),
            size,
            vk::BufferUsageFlags::TRANSFER_SRC,
            MemoryLocation::CpuToGpu,
        )?;
        staging.mapped()[..bytes.len()].copy_from_slice(bytes);
        let buffer =
            Buffer::new(device, name, size, usage | vk::BufferUsageFlags::TRANSFER_DST, MemoryLocation::GpuOnly)?;
        let result = commands::one_shot(device, |cmd| unsafe {
            let region = vk::BufferCopy { src_offset: 0, dst_offset: 0, size };
            device.raw.cmd_copy_buffer(cmd, staging.raw, buffer.raw, &[region]);
        });
        staging.destroy(device);
        result?;
        Ok(buffer)
    }

    pub fn destroy(mut self, device: &Device) {
        unsafe { device.raw.destroy_buffer(self.raw, None) };
        if let Some(a) = self.allocation.take() {
            // Freeing only fails for a foreign allocation, which this one never is.
            let _ = device.allocator().free(a);
        }
    }
}
