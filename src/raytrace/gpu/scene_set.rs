//! The packed scene on the GPU as set 0 of the ray-tracing shaders: its storage buffers, the
//! uniform buffer of the records every ray reads, and its textures.

use anyhow::Result;
use gpu_allocator::MemoryLocation;

use crate::gpu::frame::FrameUniforms;
use crate::gpu::texture::Texture;
use crate::scene::Scene;
use crate::vk::acceleration::SceneStructures;
use crate::vk::guard::{destroy_in_order, Guard};
use crate::vk::types as vk;
use crate::vk::{descriptors, Buffer, Device};

use super::abi::GpuNode;
use super::chunks::Chunks;
use super::pack::SceneData;
use super::MAX_TEXTURES;
use crate::abi::{AreaLightRecord, RtMaterial, RtObject, STORAGE_CHUNKS};

/// The bindings of the nodes' and the triangles' buffers after the first (at 4 and 5):
/// raytrace/bindings.glsl's `Nodes1` … and `Triangles1` … (src/raytrace/gpu/chunks.rs).
const MORE_NODES: u32 = 8;
const MORE_TRIANGLES: u32 = MORE_NODES + STORAGE_CHUNKS - 1;
/// The uniform buffer of top-level nodes (raytrace/bindings.glsl's `TopNodes`), after the triangles'.
const TOP_NODES: u32 = MORE_TRIANGLES + STORAGE_CHUNKS - 1;

/// Set 0 of both ray-tracing shaders, and everything it points to.
pub(in crate::raytrace) struct GpuTraceScene {
    pub(in crate::raytrace) layout: vk::DescriptorSetLayout,
    pub(in crate::raytrace) pool: vk::DescriptorPool,
    pub(in crate::raytrace) set: vk::DescriptorSet,
    pub(in crate::raytrace) buffers: Vec<Buffer>,
    pub(in crate::raytrace) textures: Vec<Texture>,
    /// The acceleration structures of the ray-query backend (binding 23), or none.
    pub(in crate::raytrace) structures: Option<SceneStructures>,
}

// The set goes with its pool.
destroy_in_order!(GpuTraceScene { pool, structures, textures, buffers, layout } without { set });

/// The ray-query backend's acceleration structure (raytrace/ray_query.glsl's `scene_structure`),
/// in the layout only on a device that makes them.
const STRUCTURE: u32 = TOP_NODES + 1;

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
    let more = (MORE_NODES..TOP_NODES).map(storage);
    let top = descriptors::binding(TOP_NODES, vk::DescriptorType::UNIFORM_BUFFER, vk::ShaderStageFlags::COMPUTE);
    let structure = device.ray_query().is_ok().then(|| {
        descriptors::binding(STRUCTURE, vk::DescriptorType::ACCELERATION_STRUCTURE_KHR, vk::ShaderStageFlags::COMPUTE)
    });
    let bindings: Vec<_> = bindings.into_iter().chain(more).chain([top]).chain(structure).collect();
    descriptors::layout(device, "ray-trace scene set layout (set 0)", &bindings)
}

impl GpuTraceScene {
    /// `chunks`: how `data`'s nodes and triangles are split over buffers (the variant's);
    /// `ray_query`: with the scene's acceleration structures too.
    pub(in crate::raytrace) fn new(
        device: &Device,
        scene: &Scene,
        data: &SceneData,
        chunks: Chunks,
        aspect: f64,
        ray_query: bool,
    ) -> Result<Self> {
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
        buffers.push(Buffer::device_local_with(
            device,
            "ray-trace scene records",
            vk::BufferUsageFlags::UNIFORM_BUFFER,
            &[SceneRecords::new(data)],
        )?);
        if chunks != Chunks::WHOLE {
            crate::verbose!(
                "trace: storage buffers: {} of BVH nodes, {} of triangles (maxStorageBufferRange {} bytes)",
                chunks.nodes.chunks,
                chunks.triangles.chunks,
                device.properties.limits.max_storage_buffer_range
            );
        }
        // Then the nodes' buffers, then the triangles': the first of each always (an empty array
        // gets its one element).
        for k in 0..chunks.nodes.chunks as usize {
            buffers.push(storage_buffer(
                device,
                &format!("ray-trace BVH nodes {k}"),
                chunks.nodes.chunk(&data.nodes, k),
            )?);
        }
        for k in 0..chunks.triangles.chunks as usize {
            let part = chunks.triangles.chunk(&data.triangles, k);
            buffers.push(storage_buffer(device, &format!("ray-trace triangles {k}"), part)?);
        }
        for (i, (img, format)) in data.images.iter().enumerate() {
            textures.push(Texture::from_rgba_as(device, &format!("ray-trace texture {i}"), img, *format)?);
        }
        // Unused slots get a white texel: every element of a bound array must be valid.
        if textures.len() < MAX_TEXTURES {
            let white = image::RgbaImage::from_pixel(1, 1, image::Rgba([255; 4]));
            textures.push(Texture::from_rgba(device, "ray-trace white 1x1", &white)?);
        }
        // The top-level nodes, in a buffer of the kernel's capacity (chunks.top_uniform), or one
        // node where the kernel reads them from the node buffer (every binding needs a buffer).
        let mut top = vec![<GpuNode as bytemuck::Zeroable>::zeroed(); (chunks.top_uniform as usize).max(1)];
        if chunks.top_uniform > 0 {
            top[..data.top_nodes].copy_from_slice(&data.nodes[..data.top_nodes]);
        }
        buffers.push(Buffer::device_local_with(
            device,
            "ray-trace top-level BVH",
            vk::BufferUsageFlags::UNIFORM_BUFFER,
            &top,
        )?);
        // One trilinear repeating sampler for the texture array (per-material samplers are the rasterizer's).
        let sampler = crate::filtering::SamplerDesc::default().sampler(device)?;
        let structures =
            Guard::new(device, if ray_query { Some(super::accel::scene_structures(device, data)?) } else { None });

        let pool = Guard::new(
            device,
            descriptors::pool(
                device,
                "ray-trace scene descriptor pool",
                1,
                &[
                    (vk::DescriptorType::UNIFORM_BUFFER, 3),
                    (vk::DescriptorType::STORAGE_BUFFER, 3 + 2 * STORAGE_CHUNKS),
                    (vk::DescriptorType::COMBINED_IMAGE_SAMPLER, MAX_TEXTURES as u32),
                ]
                .into_iter()
                .chain(device.ray_query().is_ok().then_some((vk::DescriptorType::ACCELERATION_STRUCTURE_KHR, 1)))
                .collect::<Vec<_>>(),
            )?,
        );
        let set = descriptors::allocate(device, *pool, &[*layout])?[0];
        let b = &buffers;
        // Chunk k of the nodes and of the triangles; past their last, the first again (every
        // binding needs a buffer; the kernel reads only the chunks it has).
        let (nc, tc) = (chunks.nodes.chunks as usize, chunks.triangles.chunks as usize);
        let (nodes, triangles) = (&b[5..5 + nc], &b[5 + nc..5 + nc + tc]);
        fn chunk(all: &[Buffer], k: u32) -> &Buffer {
            all.get(k as usize).unwrap_or(&all[0])
        }
        let views: Vec<vk::ImageView> =
            (0..MAX_TEXTURES).map(|i| textures[i.min(textures.len() - 1)].image.view).collect();
        let (storage, sampled) = (vk::DescriptorType::STORAGE_BUFFER, vk::DescriptorType::COMBINED_IMAGE_SAMPLER);
        let writes = descriptors::Writes::new(set)
            .buffer(0, vk::DescriptorType::UNIFORM_BUFFER, &b[0])
            .buffers(1, storage, &[&b[1], &b[2], &b[3], chunk(nodes, 0), chunk(triangles, 0)])
            .images(6, sampled, &views, vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL, sampler)
            .buffer(7, vk::DescriptorType::UNIFORM_BUFFER, &b[4])
            .buffers(MORE_NODES, storage, &(1..STORAGE_CHUNKS).map(|k| chunk(nodes, k)).collect::<Vec<_>>())
            .buffers(MORE_TRIANGLES, storage, &(1..STORAGE_CHUNKS).map(|k| chunk(triangles, k)).collect::<Vec<_>>())
            .buffer(TOP_NODES, vk::DescriptorType::UNIFORM_BUFFER, &b[5 + nc + tc]);
        let writes = match structures.as_ref() {
            Some(s) => writes.acceleration_structure(STRUCTURE, &s.top),
            None => writes,
        };
        writes.submit(device);
        Ok(Self {
            layout: layout.disarm(),
            pool: pool.disarm(),
            set,
            buffers: buffers.disarm(),
            textures: textures.disarm(),
            structures: structures.disarm(),
        })
    }
}
