//! The packed scene on the GPU: its storage buffers, textures and set 0.

use anyhow::Result;
use ash::vk;
use gpu_allocator::MemoryLocation;

use crate::gpu::frame::FrameUniforms;
use crate::gpu::texture::Texture;
use crate::scene::Scene;
use crate::vk::{descriptors, Buffer, Device};

use super::pack::SceneData;
use super::MAX_TEXTURES;

/// Set 0 of both ray-tracing shaders, and everything it points to.
pub(in crate::raytrace) struct GpuTraceScene {
    pub(in crate::raytrace) layout: vk::DescriptorSetLayout,
    pub(in crate::raytrace) pool: vk::DescriptorPool,
    pub(in crate::raytrace) set: vk::DescriptorSet,
    pub(in crate::raytrace) buffers: Vec<Buffer>,
    pub(in crate::raytrace) textures: Vec<Texture>,
    pub(in crate::raytrace) sampler: vk::Sampler,
}

pub(in crate::raytrace) fn storage(i: u32) -> vk::DescriptorSetLayoutBinding<'static> {
    descriptors::binding(i, vk::DescriptorType::STORAGE_BUFFER, vk::ShaderStageFlags::COMPUTE)
}

/// A device-local storage buffer holding `data` (one zero element when empty: a descriptor needs
/// a buffer even where the shader never reads it).
pub(in crate::raytrace) fn storage_buffer<T: bytemuck::Pod + Default>(
    device: &Device,
    name: &str,
    data: &[T],
) -> Result<Buffer> {
    let fallback = [T::default()];
    let data = if data.is_empty() { &fallback[..] } else { data };
    Buffer::device_local_with(device, name, vk::BufferUsageFlags::STORAGE_BUFFER, data)
}

pub(in crate::raytrace) fn write_buffers(
    device: &Device,
    set: vk::DescriptorSet,
    first: u32,
    ty: vk::DescriptorType,
    buffers: &[&Buffer],
) {
    let infos: Vec<[vk::DescriptorBufferInfo; 1]> = buffers
        .iter()
        .map(|b| [vk::DescriptorBufferInfo { buffer: b.raw, offset: 0, range: vk::WHOLE_SIZE }])
        .collect();
    let writes: Vec<vk::WriteDescriptorSet> = infos
        .iter()
        .enumerate()
        .map(|(i, info)| {
            vk::WriteDescriptorSet::default()
                .dst_set(set)
                .dst_binding(first + i as u32)
                .descriptor_type(ty)
                .buffer_info(info)
        })
        .collect();
    unsafe { device.raw.update_descriptor_sets(&writes, &[]) };
}

/// Set 0's layout. Every scene's is defined the same, so a pipeline made with one takes the sets
/// of any ([`super::Tracer`] keeps one pipeline across scenes).
pub(in crate::raytrace) fn scene_layout(device: &Device) -> Result<vk::DescriptorSetLayout> {
    let bindings = [
        descriptors::binding(0, vk::DescriptorType::UNIFORM_BUFFER, vk::ShaderStageFlags::COMPUTE),
        storage(1),
        storage(2),
        storage(3),
        storage(4),
        storage(5),
        descriptors::binding(6, vk::DescriptorType::COMBINED_IMAGE_SAMPLER, vk::ShaderStageFlags::COMPUTE)
            .descriptor_count(MAX_TEXTURES as u32),
        storage(7),
    ];
    descriptors::layout(device, "ray-trace scene set layout (set 0)", &bindings)
}

impl GpuTraceScene {
    pub(in crate::raytrace) fn new(device: &Device, scene: &Scene, data: &SceneData, aspect: f64) -> Result<Self> {
        let layout = scene_layout(device)?;
        let mut me = Self {
            layout,
            pool: vk::DescriptorPool::null(),
            set: vk::DescriptorSet::null(),
            buffers: Vec::new(),
            textures: Vec::new(),
            sampler: vk::Sampler::null(),
        };
        if let Err(e) = me.fill(device, scene, data, aspect) {
            me.destroy(device);
            return Err(e);
        }
        Ok(me)
    }

    pub(in crate::raytrace) fn fill(
        &mut self,
        device: &Device,
        scene: &Scene,
        data: &SceneData,
        aspect: f64,
    ) -> Result<()> {
        let uniforms = FrameUniforms::new(scene, &scene.camera, aspect, true);
        let mut frame = Buffer::new(
            device,
            "ray-trace frame uniforms",
            std::mem::size_of::<FrameUniforms>() as u64,
            // TRANSFER_DST: the window rewrites the camera in command order (vkCmdUpdateBuffer).
            vk::BufferUsageFlags::UNIFORM_BUFFER | vk::BufferUsageFlags::TRANSFER_DST,
            MemoryLocation::CpuToGpu,
        )?;
        frame.write(0, &[uniforms]);
        self.buffers.push(frame);
        self.buffers.push(storage_buffer(device, "ray-trace objects", &data.objects)?);
        self.buffers.push(storage_buffer(device, "ray-trace materials", &data.materials)?);
        self.buffers.push(storage_buffer(device, "ray-trace polygon vertices", &data.polygon_vertices)?);
        self.buffers.push(storage_buffer(device, "ray-trace BVH nodes", &data.nodes)?);
        self.buffers.push(storage_buffer(device, "ray-trace triangles", &data.triangles)?);
        self.buffers.push(storage_buffer(device, "ray-trace area lights", &data.area_lights)?);
        for (i, img) in data.images.iter().enumerate() {
            self.textures.push(Texture::from_rgba(device, &format!("ray-trace texture {i}"), img)?);
        }
        // Unused slots get a white texel: every element of a bound array must be valid.
        if self.textures.len() < MAX_TEXTURES {
            let white = image::RgbaImage::from_pixel(1, 1, image::Rgba([255; 4]));
            self.textures.push(Texture::from_rgba(device, "ray-trace white 1x1", &white)?);
        }
        // One trilinear repeating sampler for the texture array (per-material samplers are the rasterizer's).
        self.sampler = crate::gpu::sampler::SamplerDesc::default().create(device)?;

        self.pool = descriptors::pool(
            device,
            "ray-trace scene descriptor pool",
            1,
            &[
                vk::DescriptorPoolSize { ty: vk::DescriptorType::UNIFORM_BUFFER, descriptor_count: 1 },
                vk::DescriptorPoolSize { ty: vk::DescriptorType::STORAGE_BUFFER, descriptor_count: 6 },
                vk::DescriptorPoolSize {
                    ty: vk::DescriptorType::COMBINED_IMAGE_SAMPLER,
                    descriptor_count: MAX_TEXTURES as u32,
                },
            ],
        )?;
        self.set = descriptors::allocate(device, self.pool, &[self.layout])?[0];
        let b = &self.buffers;
        write_buffers(device, self.set, 0, vk::DescriptorType::UNIFORM_BUFFER, &[&b[0]]);
        write_buffers(device, self.set, 1, vk::DescriptorType::STORAGE_BUFFER, &[&b[1], &b[2], &b[3], &b[4], &b[5]]);
        write_buffers(device, self.set, 7, vk::DescriptorType::STORAGE_BUFFER, &[&b[6]]);
        let images: Vec<vk::DescriptorImageInfo> = (0..MAX_TEXTURES)
            .map(|i| vk::DescriptorImageInfo {
                sampler: self.sampler,
                image_view: self.textures[i.min(self.textures.len() - 1)].image.view,
                image_layout: vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL,
            })
            .collect();
        let write = vk::WriteDescriptorSet::default()
            .dst_set(self.set)
            .dst_binding(6)
            .descriptor_type(vk::DescriptorType::COMBINED_IMAGE_SAMPLER)
            .image_info(&images);
        unsafe { device.raw.update_descriptor_sets(&[write], &[]) };
        Ok(())
    }

    pub(in crate::raytrace) fn destroy(self, device: &Device) {
        unsafe {
            if self.pool != vk::DescriptorPool::null() {
                device.raw.destroy_descriptor_pool(self.pool, None);
            }
            if self.sampler != vk::Sampler::null() {
                device.raw.destroy_sampler(self.sampler, None);
            }
            device.raw.destroy_descriptor_set_layout(self.layout, None);
        }
        for t in self.textures.into_iter().rev() {
            t.destroy(device);
        }
        for b in self.buffers.into_iter().rev() {
            b.destroy(device);
        }
    }
}
