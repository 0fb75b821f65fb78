//! `--show shadow-map`: the first shadowed light's depth maps drawn as the picture, so that a
//! user can see what the map holds, its resolution and its fit. One full-screen pipeline inside
//! the scene pass (shaders/raster/shadow_map.frag), reading set 0's depth binding; the tiles are
//! laid out for each frame's extent.

use anyhow::Result;

use super::ShadowPass;
use crate::vk::guard::{destroy_in_order, Guard};
use crate::vk::types as vk;
use crate::vk::{pipeline, Device, RenderPass};

/// `ShadowMapShowPush` in shaders/raster/shadow_map.frag.
#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct Push {
    grid: [i32; 4],
    tile: [f32; 4],
}

/// The largest square tile with which `count` tiles fit `extent`, and the tiles per row.
pub fn tiling(count: u32, extent: vk::Extent2D) -> (u32, f32) {
    (1..=count.max(1))
        .map(|cols| {
            let rows = count.div_ceil(cols);
            (cols, (extent.width as f32 / cols as f32).min(extent.height as f32 / rows as f32).floor())
        })
        .fold((1, 0.0), |best, c| if c.1 > best.1 { c } else { best })
}

pub struct ShadowMapView {
    layout: vk::PipelineLayout,
    pipeline: vk::Pipeline,
    /// The light shown and its layers.
    light: u32,
    layers: u32,
}

destroy_in_order!(ShadowMapView { pipeline, layout } without { light, layers });

impl ShadowMapView {
    /// `None` when no light casts a shadow (the caller says so to the user).
    pub fn new(
        device: &Device,
        cache: vk::PipelineCache,
        render_pass: vk::RenderPass,
        frame_layout: vk::DescriptorSetLayout,
        samples: vk::SampleCountFlags,
        shadow: &ShadowPass,
    ) -> Result<Option<Self>> {
        let Some((light, layers)) = shadow.first_shadowed() else { return Ok(None) };
        let push = [vk::PushConstantRange {
            stage_flags: vk::ShaderStageFlags::FRAGMENT,
            offset: 0,
            size: std::mem::size_of::<Push>() as u32,
        }];
        let layout = Guard::new(device, pipeline::layout(device, "shadow-map view layout", &[frame_layout], &push)?);
        let vert = Guard::new(
            device,
            pipeline::shader_module(device, "post/fullscreen.vert", crate::shaders::POST_FULLSCREEN_VERT)?,
        );
        let frag = Guard::new(
            device,
            pipeline::shader_module(device, "raster/shadow_map.frag", crate::shaders::RASTER_SHADOW_MAP_FRAG)?,
        );
        let stages = [
            vk::PipelineShaderStageCreateInfo::default()
                .stage(vk::ShaderStageFlags::VERTEX)
                .module(*vert)
                .name(c"main"),
            vk::PipelineShaderStageCreateInfo::default()
                .stage(vk::ShaderStageFlags::FRAGMENT)
                .module(*frag)
                .name(c"main"),
        ];
        // The scene pass has a depth attachment; the picture neither tests nor writes it.
        let depth = vk::PipelineDepthStencilStateCreateInfo::default();
        let pipeline = pipeline::fullscreen(
            device,
            cache,
            render_pass,
            *layout,
            &stages,
            samples,
            Some(&depth),
            "shadow-map view pipeline",
        )?;
        Ok(Some(Self { layout: layout.disarm(), pipeline, light: light as u32, layers }))
    }

    /// Inside the scene pass, in place of the scene's draws.
    pub fn record(&self, pass: &RenderPass, frame_set: vk::DescriptorSet, extent: vk::Extent2D) {
        let (cols, tile) = tiling(self.layers, extent);
        let push = Push { grid: [self.light as i32, cols as i32, self.layers as i32, 0], tile: [tile, 0.0, 0.0, 0.0] };
        pass.bind_pipeline(vk::PipelineBindPoint::GRAPHICS, self.pipeline);
        pass.bind_descriptor_sets(vk::PipelineBindPoint::GRAPHICS, self.layout, 0, &[frame_set]);
        pass.push_constants(self.layout, vk::ShaderStageFlags::FRAGMENT, 0, &push);
        pass.draw(3, 1, 0, 0);
    }
}
