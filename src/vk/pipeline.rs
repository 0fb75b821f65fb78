//! Shader modules, pipeline layouts and framebuffers. Each technique builds its own pipeline in
//! full view (see `raster/pass.rs`); only these steps repeat everywhere.

use anyhow::{Context as _, Result};
use ash::vk;

use super::{Check, Device};

/// A shader module from SPIR-V embedded by build.rs (see `crate::shaders`).
pub fn shader_module(device: &Device, name: &str, spirv: &[u8]) -> Result<vk::ShaderModule> {
    let words = ash::util::read_spv(&mut std::io::Cursor::new(spirv)).with_context(|| format!("SPIR-V of {name}"))?;
    let info = vk::ShaderModuleCreateInfo::default().code(&words);
    let module = unsafe { device.raw.create_shader_module(&info, None) }.check("vkCreateShaderModule")?;
    device.name(module, name);
    Ok(module)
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
    Ok(unsafe { device.raw.create_framebuffer(&info, None) }.check("vkCreateFramebuffer")?)
}

/// Dynamic viewport and scissor covering all of `extent` (depth range 0..1).
pub fn set_full_viewport(device: &Device, cmd: vk::CommandBuffer, extent: vk::Extent2D) {
    let viewport = vk::Viewport {
        x: 0.0,
        y: 0.0,
        width: extent.width as f32,
        height: extent.height as f32,
        min_depth: 0.0,
        max_depth: 1.0,
    };
    let area = vk::Rect2D { offset: vk::Offset2D::default(), extent };
    unsafe {
        device.raw.cmd_set_viewport(cmd, 0, &[viewport]);
        device.raw.cmd_set_scissor(cmd, 0, &[area]);
    }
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
    let created = unsafe { device.raw.create_graphics_pipelines(cache, &[info], None) };
    let pipeline = created.map_err(|(_, r)| super::VkError { call: "vkCreateGraphicsPipelines", result: r })?[0];
    device.name(pipeline, name);
    Ok(pipeline)
}

pub fn layout(
    device: &Device,
    name: &str,
    sets: &[vk::DescriptorSetLayout],
    push: &[vk::PushConstantRange],
) -> Result<vk::PipelineLayout> {
    let info = vk::PipelineLayoutCreateInfo::default().set_layouts(sets).push_constant_ranges(push);
    let layout = unsafe { device.raw.create_pipeline_layout(&info, None) }.check("vkCreatePipelineLayout")?;
    device.name(layout, name);
    Ok(layout)
}
