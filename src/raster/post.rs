//! Render to texture (the notes' frame buffer objects): the scene goes into an HDR offscreen image
//! (`R16G16B16A16_SFLOAT`, radiance beyond 1 kept), then a post pass reads it and writes the
//! displayable picture: bloom, exposure, a tone curve (`--tonemap`), sRGB encode.

use anyhow::Result;

use crate::filtering::{Filter, SamplerDesc, Wrap};
use crate::raster::output::Output;
use crate::vk::barrier::{self, Use};
use crate::vk::guard::{destroy_in_order, Guard};
use crate::vk::types as vk;
use crate::vk::{descriptors, pipeline, Device, Recorder};

pub const HDR_FORMAT: vk::Format = vk::Format::R16G16B16A16_SFLOAT;

#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, clap::ValueEnum)]
pub enum Tonemap {
    /// Clip at 1 (what an LDR target does).
    #[default]
    None,
    /// Reinhard's global operator on luminance, L / (1 + L).
    Reinhard,
    /// The ACES filmic curve (Narkowicz's fit).
    Filmic,
}

/// The post chain's settings; rendering goes through the HDR image when these are given.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PostOptions {
    pub tonemap: Tonemap,
    /// In stops: the image is multiplied by 2^exposure before the tone curve.
    pub exposure: f32,
    /// Strength of the glow around radiance above `bloom_threshold`; 0 is off.
    pub bloom: f32,
    pub bloom_threshold: f32,
}

impl Default for PostOptions {
    fn default() -> Self {
        Self { tonemap: Tonemap::None, exposure: 0.0, bloom: 0.0, bloom_threshold: 1.0 }
    }
}

use crate::abi::PostPush;

pub struct PostPass {
    pub render_pass: vk::RenderPass,
    set_layout: vk::DescriptorSetLayout,
    pipeline_layout: vk::PipelineLayout,
    pipeline: vk::Pipeline,
    pool: vk::DescriptorPool,
    set: vk::DescriptorSet,
    /// The device's (not freed here).
    sampler: vk::Sampler,
    push: PostPush,
}

destroy_in_order!(
    PostPass { pool, pipeline, pipeline_layout, set_layout, render_pass }
    // The set goes with its pool; the sampler is the device's.
    without { set, sampler, push }
);

impl PostPass {
    pub fn new(
        device: &Device,
        cache: vk::PipelineCache,
        format: vk::Format,
        output: Output,
        options: &PostOptions,
    ) -> Result<Self> {
        let attachment = [vk::AttachmentDescription::default()
            .format(format)
            .samples(vk::SampleCountFlags::TYPE_1)
            // Every pixel is written by the full-screen triangle.
            .load_op(vk::AttachmentLoadOp::DONT_CARE)
            .store_op(vk::AttachmentStoreOp::STORE)
            .initial_layout(vk::ImageLayout::UNDEFINED)
            .final_layout(output.final_layout())];
        let color_ref = [vk::AttachmentReference { attachment: 0, layout: vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL }];
        let subpass = [vk::SubpassDescription::default()
            .pipeline_bind_point(vk::PipelineBindPoint::GRAPHICS)
            .color_attachments(&color_ref)];
        let dependencies = [
            // The wait on image acquisition (at COLOR_ATTACHMENT_OUTPUT) and earlier use of the
            // target come before the layout transition and the writes. The HDR image's writes
            // were ordered before this pass's reads by the scene pass's outgoing dependency.
            barrier::subpass_dependency(
                vk::SUBPASS_EXTERNAL,
                &[Use::ColorAttachmentWrite],
                0,
                &[Use::ColorAttachmentWrite],
            ),
            output.dependency_out(),
        ];
        let info = vk::RenderPassCreateInfo::default()
            .attachments(&attachment)
            .subpasses(&subpass)
            .dependencies(&dependencies);
        let render_pass = Guard::new(device, pipeline::render_pass(device, &info, "post render pass")?);

        let (set_layout, pool, set) = descriptors::single_image_set(device, "post", vk::ShaderStageFlags::FRAGMENT)?;
        let (set_layout, pool) = (Guard::new(device, set_layout), Guard::new(device, pool));
        let push = [vk::PushConstantRange {
            stage_flags: vk::ShaderStageFlags::FRAGMENT,
            offset: 0,
            size: std::mem::size_of::<PostPush>() as u32,
        }];
        let pipeline_layout =
            Guard::new(device, pipeline::layout(device, "post pipeline layout", &[*set_layout], &push)?);
        let pipeline = Guard::new(device, fullscreen_pipeline(device, cache, *render_pass, *pipeline_layout)?);
        // Clamped so that the bloom's taps past the border repeat the edge, not the far side.
        let sampler = SamplerDesc { filter: Filter::Bilinear, mipmaps: false, wrap: Wrap::Clamp, ..Default::default() }
            .sampler(device)?;
        let push = PostPush {
            exposure: options.exposure.exp2(),
            tonemap: options.tonemap as u32,
            bloom: options.bloom,
            threshold: options.bloom_threshold,
        };
        Ok(Self {
            render_pass: render_pass.disarm(),
            set_layout: set_layout.disarm(),
            pipeline_layout: pipeline_layout.disarm(),
            pipeline: pipeline.disarm(),
            pool: pool.disarm(),
            set,
            sampler,
            push,
        })
    }

    /// Points the pass at the HDR image it reads (at setup or resize, never per frame).
    pub fn bind_input(&self, device: &Device, hdr_view: vk::ImageView) {
        descriptors::Writes::new(self.set).sampled(0, hdr_view, self.sampler).submit(device);
    }

    pub fn framebuffer(&self, device: &Device, view: vk::ImageView, extent: vk::Extent2D) -> Result<vk::Framebuffer> {
        pipeline::framebuffer(device, self.render_pass, &[view], extent)
    }

    pub fn record(&self, rec: &Recorder, framebuffer: vk::Framebuffer, extent: vk::Extent2D) {
        let graphics = vk::PipelineBindPoint::GRAPHICS;
        let pass = rec.render_pass(self.render_pass, framebuffer, extent, &[]);
        pass.bind_pipeline(graphics, self.pipeline);
        pass.set_full_viewport(extent);
        pass.bind_descriptor_sets(graphics, self.pipeline_layout, 0, &[self.set]);
        pass.push_constants(self.pipeline_layout, vk::ShaderStageFlags::FRAGMENT, 0, &self.push);
        pass.draw(3, 1, 0, 0);
    }
}

/// The full-screen-triangle pipeline: no vertex input, no depth, no blending.
fn fullscreen_pipeline(
    device: &Device,
    cache: vk::PipelineCache,
    render_pass: vk::RenderPass,
    layout: vk::PipelineLayout,
) -> Result<vk::Pipeline> {
    // Scoped: the modules are freed once the pipeline exists (or failed).
    let vert = Guard::new(
        device,
        pipeline::shader_module(device, "post/fullscreen.vert", crate::shaders::POST_FULLSCREEN_VERT)?,
    );
    let frag =
        Guard::new(device, pipeline::shader_module(device, "post/tonemap.frag", crate::shaders::POST_TONEMAP_FRAG)?);
    let stages = [
        vk::PipelineShaderStageCreateInfo::default().stage(vk::ShaderStageFlags::VERTEX).module(*vert).name(c"main"),
        vk::PipelineShaderStageCreateInfo::default().stage(vk::ShaderStageFlags::FRAGMENT).module(*frag).name(c"main"),
    ];
    pipeline::fullscreen(
        device,
        cache,
        render_pass,
        layout,
        &stages,
        vk::SampleCountFlags::TYPE_1,
        None,
        "post pipeline",
    )
}
