//! Descriptor set layouts, a pool sized for exactly what a scene uses, and the one way to write
//! descriptors ([`Writes`]).

use anyhow::Result;
use ash::vk;

use super::guard::Guard;
use super::{inject, Buffer, Check, Device};

pub fn layout(
    device: &Device,
    name: &str,
    bindings: &[vk::DescriptorSetLayoutBinding],
) -> Result<vk::DescriptorSetLayout> {
    let info = vk::DescriptorSetLayoutCreateInfo::default().bindings(bindings);
    // SAFETY: a valid create info on a live device; what it points at outlives the call.
    let layout = inject::make("vkCreateDescriptorSetLayout", || unsafe {
        device.raw.create_descriptor_set_layout(&info, None)
    })?;
    device.name(layout, name);
    Ok(layout)
}

pub fn binding(
    index: u32,
    ty: vk::DescriptorType,
    stages: vk::ShaderStageFlags,
) -> vk::DescriptorSetLayoutBinding<'static> {
    vk::DescriptorSetLayoutBinding::default().binding(index).descriptor_type(ty).descriptor_count(1).stage_flags(stages)
}

/// A pool with room for `sets` sets of `per_set` descriptors each (type, count).
pub fn pool(
    device: &Device,
    name: &str,
    sets: u32,
    per_set: &[(vk::DescriptorType, u32)],
) -> Result<vk::DescriptorPool> {
    let sizes: Vec<vk::DescriptorPoolSize> = per_set
        .iter()
        .map(|&(ty, count)| vk::DescriptorPoolSize { ty, descriptor_count: count * sets.max(1) })
        .collect();
    let info = vk::DescriptorPoolCreateInfo::default().max_sets(sets.max(1)).pool_sizes(&sizes);
    // SAFETY: a valid create info on a live device; what it points at outlives the call.
    let pool = inject::make("vkCreateDescriptorPool", || unsafe { device.raw.create_descriptor_pool(&info, None) })?;
    device.name(pool, name);
    Ok(pool)
}

/// A pool with room for `sets` sets of the layout made from `bindings`.
pub fn pool_for(
    device: &Device,
    name: &str,
    sets: u32,
    bindings: &[vk::DescriptorSetLayoutBinding],
) -> Result<vk::DescriptorPool> {
    let per_set: Vec<(vk::DescriptorType, u32)> =
        bindings.iter().map(|b| (b.descriptor_type, b.descriptor_count)).collect();
    pool(device, name, sets, &per_set)
}

pub fn allocate(
    device: &Device,
    pool: vk::DescriptorPool,
    layouts: &[vk::DescriptorSetLayout],
) -> Result<Vec<vk::DescriptorSet>> {
    let info = vk::DescriptorSetAllocateInfo::default().descriptor_pool(pool).set_layouts(layouts);
    // The sets go with their pool: not counted as objects of their own.
    inject::before("vkAllocateDescriptorSets")?;
    // SAFETY: a valid create info on a live device (the pool or layouts it names are alive); what it points at outlives the call.
    Ok(unsafe { device.raw.allocate_descriptor_sets(&info) }.check("vkAllocateDescriptorSets")?)
}

/// A set with one combined image sampler at binding 0, seen by `stages`: its layout, a pool
/// for exactly that set, and the set (the post pass and the skybox each read one image).
pub fn single_image_set(
    device: &Device,
    name: &str,
    stages: vk::ShaderStageFlags,
) -> Result<(vk::DescriptorSetLayout, vk::DescriptorPool, vk::DescriptorSet)> {
    let layout = Guard::new(
        device,
        self::layout(
            device,
            &format!("{name} set layout"),
            &[binding(0, vk::DescriptorType::COMBINED_IMAGE_SAMPLER, stages)],
        )?,
    );
    let pool = Guard::new(
        device,
        pool(device, &format!("{name} descriptor pool"), 1, &[(vk::DescriptorType::COMBINED_IMAGE_SAMPLER, 1)])?,
    );
    let set = allocate(device, *pool, &[*layout])?[0];
    Ok((layout.disarm(), pool.disarm(), set))
}

/// One descriptor set's writes, gathered and then made by one vkUpdateDescriptorSets:
/// `Writes::new(set).buffer(0, ty, &buf).sampled(1, view, sampler).submit(device)`. The
/// builder owns the buffer and image infos, so the writes' pointers stay valid until submit.
pub struct Writes {
    set: vk::DescriptorSet,
    entries: Vec<(u32, vk::DescriptorType, Infos)>,
}

enum Infos {
    Buffers(Vec<vk::DescriptorBufferInfo>),
    Images(Vec<vk::DescriptorImageInfo>),
    AccelerationStructures(Vec<vk::AccelerationStructureKHR>),
}

impl Writes {
    pub fn new(set: vk::DescriptorSet) -> Self {
        Self { set, entries: Vec::new() }
    }

    /// The whole of `buffer` at `binding`.
    pub fn buffer(self, binding: u32, ty: vk::DescriptorType, buffer: &Buffer) -> Self {
        self.buffer_range(binding, ty, buffer, 0, vk::WHOLE_SIZE)
    }

    /// `range` bytes of `buffer` from `offset` at `binding`.
    pub fn buffer_range(
        mut self,
        binding: u32,
        ty: vk::DescriptorType,
        buffer: &Buffer,
        offset: vk::DeviceSize,
        range: vk::DeviceSize,
    ) -> Self {
        let info = vk::DescriptorBufferInfo { buffer: buffer.raw, offset, range };
        self.entries.push((binding, ty, Infos::Buffers(vec![info])));
        self
    }

    /// The whole of each buffer at consecutive bindings from `first`.
    pub fn buffers(self, first: u32, ty: vk::DescriptorType, buffers: &[&Buffer]) -> Self {
        buffers.iter().zip(first..).fold(self, |w, (b, binding)| w.buffer(binding, ty, b))
    }

    /// `view`, in `layout`, at `binding` (`sampler` null unless `ty` samples).
    pub fn image(
        self,
        binding: u32,
        ty: vk::DescriptorType,
        view: vk::ImageView,
        layout: vk::ImageLayout,
        sampler: vk::Sampler,
    ) -> Self {
        self.images(binding, ty, &[view], layout, sampler)
    }

    /// The array binding `binding`, element i being `views[i]`, all in `layout` through `sampler`.
    pub fn images(
        mut self,
        binding: u32,
        ty: vk::DescriptorType,
        views: &[vk::ImageView],
        layout: vk::ImageLayout,
        sampler: vk::Sampler,
    ) -> Self {
        let infos =
            views.iter().map(|&image_view| vk::DescriptorImageInfo { sampler, image_view, image_layout: layout });
        self.entries.push((binding, ty, Infos::Images(infos.collect())));
        self
    }

    /// A combined image sampler reading `view` in SHADER_READ_ONLY_OPTIMAL (a texture).
    pub fn sampled(self, binding: u32, view: vk::ImageView, sampler: vk::Sampler) -> Self {
        let layout = vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL;
        self.image(binding, vk::DescriptorType::COMBINED_IMAGE_SAMPLER, view, layout, sampler)
    }

    /// A storage image in GENERAL (what compute shaders write).
    pub fn storage_image(self, binding: u32, view: vk::ImageView) -> Self {
        let (ty, layout) = (vk::DescriptorType::STORAGE_IMAGE, vk::ImageLayout::GENERAL);
        self.image(binding, ty, view, layout, vk::Sampler::null())
    }

    /// An acceleration structure (VK_KHR_acceleration_structure) at `binding`.
    pub fn acceleration_structure(
        mut self,
        binding: u32,
        structure: &super::acceleration::AccelerationStructure,
    ) -> Self {
        let ty = vk::DescriptorType::ACCELERATION_STRUCTURE_KHR;
        self.entries.push((binding, ty, Infos::AccelerationStructures(vec![structure.raw])));
        self
    }

    /// Makes the writes. Nothing may be using the set (it is not bound in a pending submission).
    pub fn submit(self, device: &Device) {
        // An acceleration structure's write carries its handles in a structure of its own.
        let mut structures: Vec<vk::WriteDescriptorSetAccelerationStructureKHR> = self
            .entries
            .iter()
            .map(|(_, _, infos)| match infos {
                Infos::AccelerationStructures(a) => {
                    vk::WriteDescriptorSetAccelerationStructureKHR::default().acceleration_structures(a)
                }
                _ => vk::WriteDescriptorSetAccelerationStructureKHR::default(),
            })
            .collect();
        let writes: Vec<vk::WriteDescriptorSet> = self
            .entries
            .iter()
            .zip(structures.iter_mut())
            .map(|((binding, ty, infos), structure)| {
                let write =
                    vk::WriteDescriptorSet::default().dst_set(self.set).dst_binding(*binding).descriptor_type(*ty);
                match infos {
                    Infos::Buffers(b) => write.buffer_info(b),
                    Infos::Images(i) => write.image_info(i),
                    Infos::AccelerationStructures(a) => write.descriptor_count(a.len() as u32).push_next(structure),
                }
            })
            .collect();
        // SAFETY: every handle in the infos is alive (the caller's), the infos outlive the call,
        // and no pending submission uses the set (the contract above).
        unsafe { device.raw.update_descriptor_sets(&writes, &[]) };
    }
}
