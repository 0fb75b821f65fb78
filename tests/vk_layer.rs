//! The thin Vulkan layer's shared idioms on lavapipe, validation on: the device's sampler cache.

mod common;

use ashlar::gpu::sampler::{Filter, SamplerDesc, Wrap};
use common::with_device;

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
        let raster =
            || ashlar::raster::offscreen::render_with_options(device, &scene, 64, 48, false, &options).unwrap();
        raster();
        // The scene's trilinear sampler and the post chain's bilinear clamped one.
        let after_raster = device.sampler_count();
        assert_eq!(after_raster, 2);
        // A second frame and the ray tracer (whose texture array uses the default trilinear
        // sampler) reuse them: samplers with one owner per pass would grow the count each time.
        raster();
        let opts = ashlar::raytrace::gpu::TraceOptions::default();
        for _ in 0..2 {
            ashlar::raytrace::gpu::render(device, &scene, 32, 24, &opts, false).unwrap();
        }
        assert_eq!(device.sampler_count(), after_raster);
    });
}
