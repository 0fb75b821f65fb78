//! The thin Vulkan layer's shared idioms on lavapipe, validation on: the device's sampler cache
//! and the descriptor-writing helper.

mod common;

use ashlar::filtering::{Filter, SamplerDesc, Wrap};
use ashlar::vk::descriptors::{self, Writes};
use ashlar::vk::guard::Destroy;
use ashlar::vk::image::{Image, ImageDesc};
use ashlar::vk::types as vk;
use ashlar::vk::Buffer;
use common::with_device;
use gpu_allocator::MemoryLocation;

#[test]
fn equal_sampler_descriptions_share_one_sampler_freed_with_the_device() {
    with_device(|device| {
        let trilinear = SamplerDesc::default().sampler(device).unwrap();
        assert_eq!(SamplerDesc::default().sampler(device).unwrap(), trilinear);
        let nearest = SamplerDesc { filter: Filter::Nearest, ..Default::default() }.sampler(device).unwrap();
        let clamped = SamplerDesc { wrap: Wrap::Clamp, ..Default::default() }.sampler(device).unwrap();
        assert!(nearest != trilinear && clamped != trilinear && clamped != nearest);
        // Two asks past the device's anisotropy limit are the same sampler once clamped.
        let max = device.properties.limits.max_sampler_anisotropy;
        let aniso = |a: f32| SamplerDesc { filter: Filter::Anisotropic, anisotropy: a, ..Default::default() };
        assert_eq!(aniso(max * 2.0).sampler(device).unwrap(), aniso(max * 4.0).sampler(device).unwrap());
        assert_eq!(device.sampler_count(), 4);
        // Nothing frees them here: with_device fails if the device's drop leaves one alive.
    });
}

#[test]
fn frames_of_both_techniques_make_no_sampler_of_their_own() {
    with_device(|device| {
        let scene = ashlar::scene::Scene::builtin();
        let post = ashlar::raster::post::PostOptions::default();
        let options = ashlar::raster::pass::RasterOptions { post: Some(post), ..Default::default() };
        let raster = || common::raster(device, &scene, 64, 48, &options).unwrap();
        raster();
        // The textured materials' anisotropic sampler, the default trilinear one (the untextured
        // sphere's white texel), the post chain's bilinear clamped one, and the shadow maps'
        // comparison and plain depth samplers (the built-in scene's lights cast shadows).
        let after_raster = device.sampler_count();
        assert_eq!(after_raster, 5);
        // A second frame and the ray tracer (whose texture array uses the default trilinear
        // sampler) reuse them: samplers with one owner per pass would grow the count each time.
        raster();
        let opts = ashlar::raytrace::gpu::TraceOptions::default();
        for _ in 0..2 {
            common::trace(device, &scene, 32, 24, &opts).unwrap();
        }
        assert_eq!(device.sampler_count(), after_raster);
    });
}

#[test]
fn writes_fill_buffers_arrays_and_images_of_one_set() {
    with_device(|device| {
        let (c, s) = (vk::ShaderStageFlags::COMPUTE, vk::DescriptorType::STORAGE_BUFFER);
        let bindings = [
            descriptors::binding(0, vk::DescriptorType::UNIFORM_BUFFER, c),
            descriptors::binding(1, s, c),
            descriptors::binding(2, s, c),
            descriptors::binding(3, vk::DescriptorType::COMBINED_IMAGE_SAMPLER, c).descriptor_count(2),
            descriptors::binding(4, vk::DescriptorType::STORAGE_IMAGE, c),
        ];
        let layout = descriptors::layout(device, "test layout", &bindings).unwrap();
        let pool = descriptors::pool_for(device, "test pool", 1, &bindings).unwrap();
        let set = descriptors::allocate(device, pool, &[layout]).unwrap()[0];
        let buffer = |usage| Buffer::new(device, "test buffer", 256, usage, MemoryLocation::CpuToGpu).unwrap();
        let uniform = buffer(vk::BufferUsageFlags::UNIFORM_BUFFER);
        let (a, b) = (buffer(vk::BufferUsageFlags::STORAGE_BUFFER), buffer(vk::BufferUsageFlags::STORAGE_BUFFER));
        let extent = vk::Extent2D { width: 4, height: 4 };
        let usage = vk::ImageUsageFlags::SAMPLED | vk::ImageUsageFlags::STORAGE;
        let image =
            Image::new(device, &ImageDesc::new("test image", vk::Format::R8G8B8A8_UNORM, extent, usage)).unwrap();
        let sampler = SamplerDesc::default().sampler(device).unwrap();
        // The validation layer checks each write against the layout: type, count, buffer and
        // image usage, and the range within the buffer.
        Writes::new(set)
            .buffer_range(0, vk::DescriptorType::UNIFORM_BUFFER, &uniform, 64, 128)
            .buffers(1, s, &[&a, &b])
            .images(
                3,
                vk::DescriptorType::COMBINED_IMAGE_SAMPLER,
                &[image.view, image.view],
                vk::ImageLayout::GENERAL,
                sampler,
            )
            .storage_image(4, image.view)
            .submit(device);
        // SAFETY: nothing was submitted with the set, its layout or what it points at.
        unsafe { (layout, pool, (image, vec![uniform, a, b])).destroy(device) };
    });
}
