//! Shader modules, render passes, pipeline layouts, pipelines and framebuffers. Each technique
//! fills in its own create infos in full view (see `raster/pass.rs`); these make the objects.

use anyhow::{Context as _, Result};
use ash::vk;

use super::guard::Guard;
use super::{inject, Device, VkError};

/// A shader module from SPIR-V embedded by build.rs (see `crate::shaders`).
pub fn shader_module(device: &Device, name: &str, spirv: &[u8]) -> Result<vk::ShaderModule> {
    let words = ash::util::read_spv(&mut std::io::Cursor::new(spirv)).with_context(|| format!("SPIR-V of {name}"))?;
    let info = vk::ShaderModuleCreateInfo::default().code(&words);
    // SAFETY: `words` is SPIR-V read and aligned by ash::util::read_spv (and validated by build.rs).
    let module = inject::make("vkCreateShaderModule", || unsafe { device.raw.create_shader_module(&info, None) })?;
    device.name(module, name);
    Ok(module)
}

/// A render pass from `info` (its attachments, subpasses and dependencies), named `name`.
pub fn render_pass(device: &Device, info: &vk::RenderPassCreateInfo, name: &str) -> Result<vk::RenderPass> {
    // SAFETY: `info` and the arrays it points at outlive the call.
    let pass = inject::make("vkCreateRenderPass", || unsafe { device.raw.create_render_pass(info, None) })?;
    device.name(pass, name);
    Ok(pass)
}

/// A framebuffer of `views` (in the render pass's attachment order) for one layer.
pub fn framebuffer(
    device: &Device,
    render_pass: vk::RenderPass,
    views: &[vk::ImageView],
    extent: vk::Extent2D,
) -> Result<vk::Framebuffer> {
    let info = vk::FramebufferCreateInfo::default()
        .render_pass(render_pass)
        .attachments(views)
        .width(extent.width)
        .height(extent.height)
        .layers(1);
    // SAFETY: a valid create info on a live device (the pool or layouts it names are alive); what it points at outlives the call.
    Ok(inject::make("vkCreateFramebuffer", || unsafe { device.raw.create_framebuffer(&info, None) })?)
}

/// A pipeline that draws one full-screen triangle from `gl_VertexIndex` (no vertex input, no
/// culling, no blending, dynamic viewport): the post pass and the skybox. `depth`: the depth
/// test, where the pass has a depth attachment.
#[allow(clippy::too_many_arguments)]
pub fn fullscreen(
    device: &Device,
    cache: vk::PipelineCache,
    render_pass: vk::RenderPass,
    layout: vk::PipelineLayout,
    stages: &[vk::PipelineShaderStageCreateInfo],
    samples: vk::SampleCountFlags,
    depth: Option<&vk::PipelineDepthStencilStateCreateInfo>,
    name: &str,
) -> Result<vk::Pipeline> {
    let vertex_input = vk::PipelineVertexInputStateCreateInfo::default();
    let input_assembly =
        vk::PipelineInputAssemblyStateCreateInfo::default().topology(vk::PrimitiveTopology::TRIANGLE_LIST);
    let viewport = vk::PipelineViewportStateCreateInfo::default().viewport_count(1).scissor_count(1);
    let rasterization = vk::PipelineRasterizationStateCreateInfo::default()
        .polygon_mode(vk::PolygonMode::FILL)
        .cull_mode(vk::CullModeFlags::NONE)
        .line_width(1.0);
    let multisample = vk::PipelineMultisampleStateCreateInfo::default().rasterization_samples(samples);
    let blend_attachments =
        [vk::PipelineColorBlendAttachmentState::default().color_write_mask(vk::ColorComponentFlags::RGBA)];
    let blend = vk::PipelineColorBlendStateCreateInfo::default().attachments(&blend_attachments);
    let dynamic_states = [vk::DynamicState::VIEWPORT, vk::DynamicState::SCISSOR];
    let dynamic = vk::PipelineDynamicStateCreateInfo::default().dynamic_states(&dynamic_states);
    let mut info = vk::GraphicsPipelineCreateInfo::default()
        .stages(stages)
        .vertex_input_state(&vertex_input)
        .input_assembly_state(&input_assembly)
        .viewport_state(&viewport)
        .rasterization_state(&rasterization)
        .multisample_state(&multisample)
        .color_blend_state(&blend)
        .dynamic_state(&dynamic)
        .layout(layout)
        .render_pass(render_pass)
        .subpass(0);
    if let Some(d) = depth {
        info = info.depth_stencil_state(d);
    }
    let pipeline = graphics(device, cache, &[info])?[0];
    device.name(pipeline, name);
    Ok(pipeline)
}

/// `vkCreateGraphicsPipelines` for `infos`, in order. On failure the pipelines the call did make
/// are destroyed before the error returns, so nothing leaks.
pub fn graphics(
    device: &Device,
    cache: vk::PipelineCache,
    infos: &[vk::GraphicsPipelineCreateInfo],
) -> Result<Vec<vk::Pipeline>> {
    inject::before("vkCreateGraphicsPipelines")?;
    // SAFETY: the callers' infos and every state struct they point at outlive the call; the
    // layouts, render passes and cache they name are alive.
    let created = unsafe { device.raw.create_graphics_pipelines(cache, infos, None) };
    made_all(device, created, "vkCreateGraphicsPipelines")
}

/// A compute pipeline from `info`, named `name`.
pub fn compute(
    device: &Device,
    cache: vk::PipelineCache,
    info: &vk::ComputePipelineCreateInfo,
    name: &str,
) -> Result<vk::Pipeline> {
    inject::before("vkCreateComputePipelines")?;
    // SAFETY: `info` and what it points at outlive the call; the layout and module are alive.
    let created = unsafe { device.raw.create_compute_pipelines(cache, std::slice::from_ref(info), None) };
    let pipeline = made_all(device, created, "vkCreateComputePipelines")?[0];
    device.name(pipeline, name);
    Ok(pipeline)
}

/// The pipelines of a `vkCreate*Pipelines` call, counted; on failure those the call did make are
/// freed before the error returns, so nothing leaks.
fn made_all(
    device: &Device,
    created: Result<Vec<vk::Pipeline>, (Vec<vk::Pipeline>, vk::Result)>,
    call: &'static str,
) -> Result<Vec<vk::Pipeline>> {
    match created {
        Ok(pipelines) => {
            inject::made(vk::ObjectType::PIPELINE, pipelines.len());
            Ok(pipelines)
        }
        Err((made, result)) => {
            inject::made(vk::ObjectType::PIPELINE, made.iter().filter(|p| **p != vk::Pipeline::null()).count());
            // Pipelines the failed call made; nothing has used them.
            drop(Guard::new(device, made.into_iter().filter(|p| *p != vk::Pipeline::null()).collect::<Vec<_>>()));
            Err(VkError { call, result }.into())
        }
    }
}

pub fn layout(
    device: &Device,
    name: &str,
    sets: &[vk::DescriptorSetLayout],
    push: &[vk::PushConstantRange],
) -> Result<vk::PipelineLayout> {
    let info = vk::PipelineLayoutCreateInfo::default().set_layouts(sets).push_constant_ranges(push);
    // SAFETY: a valid create info on a live device (the pool or layouts it names are alive); what it points at outlives the call.
    let layout = inject::make("vkCreatePipelineLayout", || unsafe { device.raw.create_pipeline_layout(&info, None) })?;
    device.name(layout, name);
    Ok(layout)
}
