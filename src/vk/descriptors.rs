//! Descriptor set layouts and a pool sized for exactly what a scene uses.

use anyhow::Result;
use ash::vk;

use super::{Check, Device};

pub fn layout(
    device: &Device,
    name: &str,
    bindings: &[vk::DescriptorSetLayoutBinding],
) -> Result<vk::DescriptorSetLayout> {
    let info = vk::DescriptorSetLayoutCreateInfo::default().bindings(bindings);
    let layout =
        unsafe { device.raw.create_descriptor_set_layout(&info, None) }.check("vkCreateDescriptorSetLayout")?;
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

/// A pool with room for `sets` sets and the given descriptor counts.
pub fn pool(device: &Device, name: &str, sets: u32, sizes: &[vk::DescriptorPoolSize]) -> Result<vk::DescriptorPool> {
    let info = vk::DescriptorPoolCreateInfo::default().max_sets(sets.max(1)).pool_sizes(sizes);
    let pool = unsafe { device.raw.create_descriptor_pool(&info, None) }.check("vkCreateDescriptorPool")?;
    device.name(pool, name);
    Ok(pool)
}

pub fn allocate(
    device: &Device,
    pool: vk::DescriptorPool,
    layouts: &[vk::DescriptorSetLayout],
) -> Result<Vec<vk::DescriptorSet>> {
    let info = vk::DescriptorSetAllocateInfo::default().descriptor_pool(pool).set_layouts(layouts);
    Ok(unsafe { device.raw.allocate_descriptor_sets(&info) }.check("vkAllocateDescriptorSets")?)
}

/// A set with one combined image sampler at binding 0, seen by `stages`: its layout, a pool
/// for exactly that set, and the set (the post pass and the skybox each read one image).
pub fn single_image_set(
    device: &Device,
    name: &str,
    stages: vk::ShaderStageFlags,
) -> Result<(vk::DescriptorSetLayout, vk::DescriptorPool, vk::DescriptorSet)> {
    let layout = self::layout(
        device,
        &format!("{name} set layout"),
        &[binding(0, vk::DescriptorType::COMBINED_IMAGE_SAMPLER, stages)],
    )?;
    let pool = pool(
        device,
        &format!("{name} descriptor pool"),
        1,
        &[vk::DescriptorPoolSize { ty: vk::DescriptorType::COMBINED_IMAGE_SAMPLER, descriptor_count: 1 }],
    )?;
    let set = allocate(device, pool, &[layout])?[0];
    Ok((layout, pool, set))
}

/// Points `binding` of `set` at `view` (in SHADER_READ_ONLY_OPTIMAL) through `sampler`.
pub fn write_image(device: &Device, set: vk::DescriptorSet, binding: u32, sampler: vk::Sampler, view: vk::ImageView) {
    let info = [vk::DescriptorImageInfo {
        sampler,
        image_view: view,
        image_layout: vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL,
    }];
    let write = vk::WriteDescriptorSet::default()
        .dst_set(set)
        .dst_binding(binding)
        .descriptor_type(vk::DescriptorType::COMBINED_IMAGE_SAMPLER)
        .image_info(&info);
    unsafe { device.raw.update_descriptor_sets(&[write], &[]) };
}
