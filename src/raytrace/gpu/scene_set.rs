//! The packed scene on the GPU as set 0 of the ray-tracing shaders: its storage buffers, the
//! uniform buffer of the records every ray reads, and its textures.

use anyhow::Result;
use gpu_allocator::MemoryLocation;

use crate::gpu::frame::FrameUniforms;
use crate::gpu::texture::Texture;
use crate::scene::Scene;
use crate::vk::guard::{destroy_in_order, Guard};
use crate::vk::types as vk;
use crate::vk::{descriptors, Buffer, Device};

use super::pack::SceneData;
use super::MAX_TEXTURES;
use crate::abi::{AreaLightRecord, RtMaterial, RtObject};

/// Set 0 of both ray-tracing shaders, and everything it points to.
pub(in crate::raytrace) struct GpuTraceScene {
    pub(in crate::raytrace) layout: vk::DescriptorSetLayout,
    pub(in crate::raytrace) pool: vk::DescriptorPool,
    pub(in crate::raytrace) set: vk::DescriptorSet,
    pub(in crate::raytrace) buffers: Vec<Buffer>,
    pub(in crate::raytrace) textures: Vec<Texture>,
}

// The set goes with its pool.
destroy_in_order!(GpuTraceScene { pool, textures, buffers, layout } without { set });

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

/// Binding 7, raytrace/bindings.glsl's `SceneRecords` (std140, which for these records of vec4s and
/// matrices is their std430 layout): the first KNOWN_KINDS objects, every light's area-sampling
/// record and the first KNOWN_MATERIALS materials. WORKAROUND(lavapipe 22.3): a uniform buffer is
/// cheaper to read than a storage buffer, which llvmpipe loads lane by lane
/// (docs/bench.md#records-in-a-uniform-buffer).
#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct SceneRecords {
    known_objects: [RtObject; crate::abi::KNOWN_KINDS as usize],
    area_lights: [AreaLightRecord; crate::abi::MAX_LIGHTS as usize],
    known_materials: [RtMaterial; crate::abi::KNOWN_MATERIALS as usize],
}

// Within the 16 KiB of uniform buffer every Vulkan device offers (maxUniformBufferRange).
const _: () = assert!(std::mem::size_of::<SceneRecords>() <= 16384);

impl SceneRecords {
    fn new(data: &SceneData) -> Self {
        let mut r: Self = bytemuck::Zeroable::zeroed();
        for (slot, o) in r.known_objects.iter_mut().zip(&data.objects) {
            *slot = *o;
        }
        // The frame carries at most MAX_LIGHTS lights (scene files are refused past it).
        for (slot, a) in r.area_lights.iter_mut().zip(&data.area_lights) {
            *slot = *a;
        }
        for (slot, m) in r.known_materials.iter_mut().zip(&data.materials) {
            *slot = *m;
        }
        r
    }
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
        descriptors::binding(7, vk::DescriptorType::UNIFORM_BUFFER, vk::ShaderStageFlags::COMPUTE),
    ];
    descriptors::layout(device, "ray-trace scene set layout (set 0)", &bindings)
}

impl GpuTraceScene {
    pub(in crate::raytrace) fn new(device: &Device, scene: &Scene, data: &SceneData, aspect: f64) -> Result<Self> {
        let layout = Guard::new(device, scene_layout(device)?);
        let mut buffers = Guard::new(device, Vec::new());
        let mut textures = Guard::new(device, Vec::new());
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
        buffers.push(frame);
        buffers.push(storage_buffer(device, "ray-trace objects", &data.objects)?);
        buffers.push(storage_buffer(device, "ray-trace materials", &data.materials)?);
        buffers.push(storage_buffer(device, "ray-trace polygon vertices", &data.polygon_vertices)?);
        buffers.push(storage_buffer(device, "ray-trace BVH nodes", &data.nodes)?);
        buffers.push(storage_buffer(device, "ray-trace triangles", &data.triangles)?);
        buffers.push(Buffer::device_local_with(
            device,
            "ray-trace scene records",
            vk::BufferUsageFlags::UNIFORM_BUFFER,
            &[SceneRecords::new(data)],
        )?);
        for (i, img) in data.images.iter().enumerate() {
            textures.push(Texture::from_rgba(device, &format!("ray-trace texture {i}"), img)?);
        }
        // Unused slots get a white texel: every element of a bound array must be valid.
        if textures.len() < MAX_TEXTURES {
            let white = image::RgbaImage::from_pixel(1, 1, image::Rgba([255; 4]));
            textures.push(Texture::from_rgba(device, "ray-trace white 1x1", &white)?);
        }
        // One trilinear repeating sampler for the texture array (per-material samplers are the rasterizer's).
        let sampler = crate::filtering::SamplerDesc::default().sampler(device)?;

        let pool = Guard::new(
            device,
            descriptors::pool(
                device,
                "ray-trace scene descriptor pool",
                1,
                &[
                    (vk::DescriptorType::UNIFORM_BUFFER, 2),
                    (vk::DescriptorType::STORAGE_BUFFER, 5),
                    (vk::DescriptorType::COMBINED_IMAGE_SAMPLER, MAX_TEXTURES as u32),
                ],
            )?,
        );
        let set = descriptors::allocate(device, *pool, &[*layout])?[0];
        let b = &buffers;
        let views: Vec<vk::ImageView> =
            (0..MAX_TEXTURES).map(|i| textures[i.min(textures.len() - 1)].image.view).collect();
        let (storage, sampled) = (vk::DescriptorType::STORAGE_BUFFER, vk::DescriptorType::COMBINED_IMAGE_SAMPLER);
        descriptors::Writes::new(set)
            .buffer(0, vk::DescriptorType::UNIFORM_BUFFER, &b[0])
            .buffers(1, storage, &[&b[1], &b[2], &b[3], &b[4], &b[5]])
            .images(6, sampled, &views, vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL, sampler)
            .buffer(7, vk::DescriptorType::UNIFORM_BUFFER, &b[6])
            .submit(device);
        Ok(Self {
            layout: layout.disarm(),
            pool: pool.disarm(),
            set,
            buffers: buffers.disarm(),
            textures: textures.disarm(),
        })
    }
}
