//! The shadow pass on the GPU: one depth array (a layer per cascade or cube face of each light
//! that casts shadows), a depth-only render pass and pipeline (shaders/raster/shadow.vert on the
//! mesh vertex layout, depth bias as dynamic state), and the two samplers set 0 reads it through.
//! Everything is made at load; a frame only fits the views and records the draws of the layers
//! whose view changed since they were last drawn (the maps are kept across frames).

use std::cell::{Cell, RefCell};

use anyhow::Result;
use glam::Mat4;

use super::fit::{self, Bounds, LayerView};
use super::resolution::{self, Choice, Limits, Screen};
use super::uniform::{ShadowLightUniform, ShadowUniforms};

use super::{ShadowFilter, ShadowOptions};
use crate::error::UserError;
use crate::geometry::camera::Camera;
use crate::geometry::mesh::Vertex;
use crate::raster::resources::GpuScene;
use crate::scene::{AreaShape, LightType, Scene};
use crate::vk::guard::{destroy_in_order, Guard};
use crate::vk::image::{create_view, ImageDesc};
use crate::vk::samplers::SamplerKey;
use crate::vk::types as vk;
use crate::vk::{pipeline, Device, Image, Recorder};

const MAX_VIEWS: usize = crate::abi::MAX_SHADOW_VIEWS as usize;
const FORMAT: vk::Format = vk::Format::D32_SFLOAT;

/// `ShadowPush` in shaders/raster/shadow.vert.
#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct ShadowPush {
    model: [[f32; 4]; 4],
    light_clip: [[f32; 4]; 4],
}

/// Which layers a light's maps are.
#[derive(Clone, Copy, Debug)]
struct LightMaps {
    first: u32,
    count: u32,
}

pub struct ShadowPass {
    options: ShadowOptions,
    /// The resolution and cascades the maps have (chosen from the screen, or forced).
    choice: Choice,
    /// Per scene light, its layers (None: it casts no shadow).
    plan: Vec<Option<LightMaps>>,
    /// The layers in use (0 when no light casts a shadow: the image is then a 1×1 stand-in that
    /// set 0 can point at, cleared each frame, never read).
    layers: u32,
    bounds: Bounds,
    render_pass: vk::RenderPass,
    layout: vk::PipelineLayout,
    pipeline: vk::Pipeline,
    image: Image,
    array_view: vk::ImageView,
    layer_views: Vec<vk::ImageView>,
    framebuffers: Vec<vk::Framebuffer>,
    /// The device's (its sampler cache owns them).
    compare_sampler: vk::Sampler,
    depth_sampler: vk::Sampler,
    /// Per layer, the matrix it was last drawn with (None: not drawn yet, or stale). A layer is
    /// drawn again only when its matrix changes (the camera moved a cascade's snapped window, a
    /// light moved, a resize) or the casters' levels of detail changed: a point light's cube or
    /// a still camera's cascades cost nothing after the first frame. Set while recording: a
    /// recorded frame is always submitted, in order, and the render pass's dependencies order
    /// its writes before every later frame's reads (submission order) and after every earlier
    /// frame's reads.
    drawn: RefCell<[Option<[[f32; 4]; 4]>; MAX_VIEWS]>,
    /// How many layers the last recorded frame drew (`bench -v`, the tests).
    drawn_last: Cell<u32>,
}

destroy_in_order!(
    ShadowPass { framebuffers, layer_views, array_view, pipeline, layout, render_pass, image }
    without { options, choice, plan, layers, bounds, compare_sampler, depth_sampler, drawn, drawn_last }
);

/// The shader stages that read the maps: lighting happens in the fragment stage, or per vertex
/// (Gouraud) in the vertex or tessellation-evaluation stage.
pub fn reading_stages(device: &Device) -> vk::ShaderStageFlags {
    let tess = if device.features.tessellation_shader == vk::TRUE {
        vk::ShaderStageFlags::TESSELLATION_EVALUATION
    } else {
        vk::ShaderStageFlags::empty()
    };
    vk::ShaderStageFlags::VERTEX | vk::ShaderStageFlags::FRAGMENT | tess
}

fn reading_pipeline_stages(device: &Device) -> vk::PipelineStageFlags {
    let tess = if device.features.tessellation_shader == vk::TRUE {
        vk::PipelineStageFlags::TESSELLATION_EVALUATION_SHADER
    } else {
        vk::PipelineStageFlags::empty()
    };
    vk::PipelineStageFlags::VERTEX_SHADER | vk::PipelineStageFlags::FRAGMENT_SHADER | tess
}

/// A light's radius for PCSS: the radius of a disc of the emitter's face-on area (a sphere's
/// silhouette is its own); 0 for lights without extent.
fn light_radius(ty: &LightType) -> f32 {
    match ty {
        LightType::Area { shape: AreaShape::Disc { radius, .. } | AreaShape::Sphere { radius }, .. } => *radius,
        LightType::Area { shape, .. } => (shape.area() / std::f32::consts::PI).sqrt(),
        _ => 0.0,
    }
}

fn render_pass(device: &Device) -> Result<vk::RenderPass> {
    let attachment = [vk::AttachmentDescription::default()
        .format(FORMAT)
        .samples(vk::SampleCountFlags::TYPE_1)
        .load_op(vk::AttachmentLoadOp::CLEAR)
        .store_op(vk::AttachmentStoreOp::STORE)
        .stencil_load_op(vk::AttachmentLoadOp::DONT_CARE)
        .stencil_store_op(vk::AttachmentStoreOp::DONT_CARE)
        .initial_layout(vk::ImageLayout::UNDEFINED)
        .final_layout(vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL)];
    let depth_ref =
        vk::AttachmentReference { attachment: 0, layout: vk::ImageLayout::DEPTH_STENCIL_ATTACHMENT_OPTIMAL };
    let subpass = [vk::SubpassDescription::default()
        .pipeline_bind_point(vk::PipelineBindPoint::GRAPHICS)
        .depth_stencil_attachment(&depth_ref)];
    let tests = vk::PipelineStageFlags::EARLY_FRAGMENT_TESTS | vk::PipelineStageFlags::LATE_FRAGMENT_TESTS;
    let readers = reading_pipeline_stages(device);
    let dependencies = [
        // The previous frame's lookups (the map is shared by the frames in flight) finish before
        // this pass clears and writes it.
        vk::SubpassDependency::default()
            .src_subpass(vk::SUBPASS_EXTERNAL)
            .dst_subpass(0)
            .src_stage_mask(readers)
            .src_access_mask(vk::AccessFlags::SHADER_READ)
            .dst_stage_mask(tests)
            .dst_access_mask(
                vk::AccessFlags::DEPTH_STENCIL_ATTACHMENT_READ | vk::AccessFlags::DEPTH_STENCIL_ATTACHMENT_WRITE,
            ),
        // Its depth writes come before the scene pass reads them.
        vk::SubpassDependency::default()
            .src_subpass(0)
            .dst_subpass(vk::SUBPASS_EXTERNAL)
            .src_stage_mask(tests)
            .src_access_mask(vk::AccessFlags::DEPTH_STENCIL_ATTACHMENT_WRITE)
            .dst_stage_mask(readers)
            .dst_access_mask(vk::AccessFlags::SHADER_READ),
    ];
    let info =
        vk::RenderPassCreateInfo::default().attachments(&attachment).subpasses(&subpass).dependencies(&dependencies);
    pipeline::render_pass(device, &info, "shadow render pass")
}

/// The depth-only pipeline: positions only (the mesh vertex layout's first attribute), no
/// fragment stage, no culling (the scene's one-sided planes cast shadows from both sides, as
/// in the ray tracer), depth bias and viewport dynamic.
fn depth_pipeline(
    device: &Device,
    cache: vk::PipelineCache,
    render_pass: vk::RenderPass,
    layout: vk::PipelineLayout,
) -> Result<vk::Pipeline> {
    let vert = Guard::new(device, pipeline::shader_module(device, "shadow.vert", crate::shaders::RASTER_SHADOW_VERT)?);
    let stages =
        [vk::PipelineShaderStageCreateInfo::default().stage(vk::ShaderStageFlags::VERTEX).module(*vert).name(c"main")];
    let bindings = [vk::VertexInputBindingDescription {
        binding: 0,
        stride: std::mem::size_of::<Vertex>() as u32,
        input_rate: vk::VertexInputRate::VERTEX,
    }];
    let attributes = [vk::VertexInputAttributeDescription {
        location: 0,
        binding: 0,
        format: vk::Format::R32G32B32_SFLOAT,
        offset: 0,
    }];
    let vertex_input = vk::PipelineVertexInputStateCreateInfo::default()
        .vertex_binding_descriptions(&bindings)
        .vertex_attribute_descriptions(&attributes);
    let input_assembly =
        vk::PipelineInputAssemblyStateCreateInfo::default().topology(vk::PrimitiveTopology::TRIANGLE_LIST);
    let viewport = vk::PipelineViewportStateCreateInfo::default().viewport_count(1).scissor_count(1);
    let rasterization = vk::PipelineRasterizationStateCreateInfo::default()
        .polygon_mode(vk::PolygonMode::FILL)
        .cull_mode(vk::CullModeFlags::NONE)
        .front_face(vk::FrontFace::COUNTER_CLOCKWISE)
        .depth_bias_enable(true)
        .line_width(1.0);
    let multisample =
        vk::PipelineMultisampleStateCreateInfo::default().rasterization_samples(vk::SampleCountFlags::TYPE_1);
    let depth = vk::PipelineDepthStencilStateCreateInfo::default()
        .depth_test_enable(true)
        .depth_write_enable(true)
        .depth_compare_op(vk::CompareOp::LESS_OR_EQUAL);
    let blend = vk::PipelineColorBlendStateCreateInfo::default();
    let dynamic_states = [vk::DynamicState::VIEWPORT, vk::DynamicState::SCISSOR, vk::DynamicState::DEPTH_BIAS];
    let dynamic = vk::PipelineDynamicStateCreateInfo::default().dynamic_states(&dynamic_states);
    let info = vk::GraphicsPipelineCreateInfo::default()
        .stages(&stages)
        .vertex_input_state(&vertex_input)
        .input_assembly_state(&input_assembly)
        .viewport_state(&viewport)
        .rasterization_state(&rasterization)
        .multisample_state(&multisample)
        .depth_stencil_state(&depth)
        .color_blend_state(&blend)
        .dynamic_state(&dynamic)
        .layout(layout)
        .render_pass(render_pass)
        .subpass(0);
    let made = pipeline::graphics(device, cache, &[info])?[0];
    device.name(made, "shadow pipeline");
    Ok(made)
}

/// The comparison sampler's key (1 where the reference depth ≤ the stored one: lit), bilinear
/// for PCF and PCSS, nearest for hard shadows; or, with `compare` false, the depths themselves.
/// Outside the map the border is depth 1: nothing there shadows. The device's cache makes it.
fn sampler_key(filter: vk::Filter, compare: bool) -> SamplerKey {
    SamplerKey {
        compare: compare.then_some(vk::CompareOp::LESS_OR_EQUAL),
        border: vk::BorderColor::FLOAT_OPAQUE_WHITE,
        ..SamplerKey::texture(
            filter,
            vk::SamplerMipmapMode::NEAREST,
            vk::SamplerAddressMode::CLAMP_TO_BORDER,
            None,
            0.0,
        )
    }
}

fn layer_view(
    device: &Device,
    image: vk::Image,
    first: u32,
    count: u32,
    ty: vk::ImageViewType,
) -> Result<vk::ImageView> {
    let range = vk::ImageSubresourceRange {
        aspect_mask: vk::ImageAspectFlags::DEPTH,
        base_mip_level: 0,
        level_count: 1,
        base_array_layer: first,
        layer_count: count,
    };
    create_view(device, image, ty, FORMAT, range)
}

/// Scene light `i` casts a shadow.
fn casts(scene: &Scene, bounds: &Bounds, options: &ShadowOptions, i: usize) -> bool {
    options.enabled && scene.lights[i].shadows && !bounds.is_empty()
}

/// Per scene light, its layers (None: it casts no shadow), and the layers in all, with
/// `cascades` per directional light.
fn plan(scene: &Scene, bounds: &Bounds, options: &ShadowOptions, cascades: u32) -> (Vec<Option<LightMaps>>, u32) {
    let mut plan = Vec::new();
    let mut layers = 0u32;
    for (i, light) in scene.lights.iter().enumerate() {
        let count = match light.ty {
            _ if !casts(scene, bounds, options, i) => 0,
            LightType::Directional { .. } => cascades,
            LightType::Point { .. } | LightType::Area { .. } => 6,
        };
        plan.push((count > 0).then_some(LightMaps { first: layers, count }));
        layers += count;
    }
    (plan, layers)
}

/// The most bytes the maps may take: one allocation's (`maxMemoryAllocationSize`) or half the
/// device's largest device-local heap (the budget textures get too), whichever is less; and
/// which of the two it is.
fn byte_limit(device: &Device) -> (u64, &'static str) {
    let (allocation, heap) = (device.max_allocation(), device.largest_device_local_heap() / 2);
    if allocation <= heap {
        (allocation, "the device's largest allocation (maxMemoryAllocationSize)")
    } else {
        (heap, "half the device's memory")
    }
}

/// Refuses maps of `layers` layers of `size`² depth texels that the device cannot hold: more
/// bytes than [`byte_limit`], or more layers than an image may have. Checked before anything is
/// allocated, with the size, the limit and what would fit.
fn check_size(device: &Device, size: u32, layers: u32) -> Result<(), UserError> {
    let bytes = size as u64 * size as u64 * 4 * layers as u64;
    let (limit, which) = byte_limit(device);
    let max_layers = device.properties.limits.max_image_array_layers;
    if layers > max_layers {
        return Err(UserError::Message(format!(
            "the shadow maps need {layers} layers, more than the device's maxImageArrayLayers of {max_layers}"
        )));
    }
    if bytes > limit {
        // The largest power of two that fits, for the message.
        let fits = (limit / (4 * layers as u64)).isqrt().max(1);
        let fits = 1u64 << (63 - fits.leading_zeros());
        return Err(UserError::Message(format!(
            "--shadow-resolution {size}: the shadow maps ({layers} layers of {size}², 32-bit depth) take {}, more than {which} of {}; at most {fits} fits",
            crate::limits::bytes(bytes),
            crate::limits::bytes(limit)
        )));
    }
    Ok(())
}

/// PCF one bilinear comparison per pair of texels (shadow.glsl's `SHADOW_PAIRS`): where the
/// comparison sampler is linear and weighs bilinearly (the same test as [`ShadowPass::new`]'s).
pub fn pcf_in_pairs(device: &Device, options: &ShadowOptions) -> bool {
    options.filter != ShadowFilter::Hard && device.depth_compare(FORMAT).bilinear
}

/// Bit i set when scene light i will have shadow maps (the mesh pipelines' `LIGHT_SHADOWED`):
/// the same plan [`ShadowPass::new`] makes, so the two cannot disagree. Known before the pass is
/// made, so that the pipelines can be specialised first.
pub fn shadowed_lights(scene: &Scene, bounds: &Bounds, options: &ShadowOptions) -> u32 {
    let (plan, _) = plan(scene, bounds, options, 1);
    plan.iter().enumerate().filter(|(_, m)| m.is_some()).fold(0, |mask, (i, _)| mask | 1 << i)
}

impl ShadowPass {
    /// `bounds`: what the scene's draws cover in world space; `receivers`: each draw's box;
    /// `screen`: the camera and image size an `auto` resolution is chosen for.
    pub fn new(
        device: &Device,
        cache: vk::PipelineCache,
        scene: &Scene,
        bounds: Bounds,
        receivers: &[Bounds],
        screen: &Screen,
        options: &ShadowOptions,
    ) -> Result<Self> {
        let max = device.properties.limits.max_image_dimension2_d;
        if let Some(c) = options.cascades.filter(|c| !(1..=resolution::MAX_CASCADES).contains(c)) {
            return Err(UserError::Message(format!(
                "--shadow-cascades must be 1..={} (got {c})",
                resolution::MAX_CASCADES
            ))
            .into());
        }
        let lights = resolution::shadowed(scene, |i| casts(scene, &bounds, options, i));
        let limits = Limits { max_dimension: max, max_bytes: byte_limit(device).0, max_layers: MAX_VIEWS as u32 };
        let choice =
            resolution::choose(&lights, &bounds, receivers, screen, options.resolution, options.cascades, &limits);
        let (plan, layers) = plan(scene, &bounds, options, choice.cascades);
        if layers as usize > MAX_VIEWS {
            return Err(UserError::Message(format!(
                "{}: the lights with `shadows` on need {layers} shadow maps (a point or area light 6, a directional light one per cascade); at most {MAX_VIEWS} fit: set `shadows = false` on some",
                scene.origin
            ))
            .into());
        }
        if !(16..=max).contains(&choice.resolution) {
            return Err(UserError::Message(format!(
                "--shadow-resolution must be 16..={max} on device {:?} (got {})",
                device.name_string(),
                choice.resolution
            ))
            .into());
        }
        if layers > 0 {
            crate::verbose!("shadow maps: {layers} layers of {choice}");
        }
        let size = if layers == 0 { 1 } else { choice.resolution };
        check_size(device, size, layers.max(1))?;
        let extent = vk::Extent2D { width: size, height: size };
        let image = Guard::new(
            device,
            Image::new(
                device,
                &ImageDesc {
                    aspect: vk::ImageAspectFlags::DEPTH,
                    layers: layers.max(1),
                    ..ImageDesc::new(
                        "shadow maps",
                        FORMAT,
                        extent,
                        vk::ImageUsageFlags::DEPTH_STENCIL_ATTACHMENT | vk::ImageUsageFlags::SAMPLED,
                    )
                },
            )?,
        );
        let render_pass = Guard::new(device, render_pass(device)?);
        let layout = Guard::new(
            device,
            pipeline::layout(
                device,
                "shadow pipeline layout",
                &[],
                &[vk::PushConstantRange {
                    stage_flags: vk::ShaderStageFlags::VERTEX,
                    offset: 0,
                    size: std::mem::size_of::<ShadowPush>() as u32,
                }],
            )?,
        );
        let pipeline = Guard::new(device, depth_pipeline(device, cache, *render_pass, *layout)?);
        let array_view =
            Guard::new(device, layer_view(device, image.raw, 0, layers.max(1), vk::ImageViewType::TYPE_2D_ARRAY)?);
        device.name(*array_view, "shadow maps array view");
        let mut layer_views = Guard::new(device, Vec::new());
        let mut framebuffers = Guard::new(device, Vec::new());
        for i in 0..layers.max(1) {
            let view = layer_view(device, image.raw, i, 1, vk::ImageViewType::TYPE_2D)?;
            layer_views.push(view);
            let fb = pipeline::framebuffer(device, *render_pass, &[view], extent)?;
            device.name(fb, &format!("shadow map {i} framebuffer"));
            framebuffers.push(fb);
        }
        // The comparison sampler filters linearly wherever the format compares (format features
        // 2); only a device without them and without linear filtering compares one texel at a
        // time.
        let support = device.depth_compare(FORMAT);
        if layers > 0 && !support.compare {
            return Err(UserError::Message(format!(
                "device {:?} cannot sample {FORMAT:?} with depth comparison (SAMPLED_IMAGE_DEPTH_COMPARISON), which shadow maps need: give --shadows off",
                device.name_string()
            ))
            .into());
        }
        let filter = if options.filter == ShadowFilter::Hard || !support.compare {
            vk::Filter::NEAREST
        } else {
            vk::Filter::LINEAR
        };
        // Shared with the device (and freed with it): never destroyed here.
        let compare_sampler = device.sampler(&sampler_key(filter, true))?;
        let depth_sampler = device.sampler(&sampler_key(vk::Filter::NEAREST, false))?;
        Ok(Self {
            options: *options,
            choice,
            plan,
            layers,
            bounds,
            depth_sampler,
            compare_sampler,
            drawn: RefCell::new([None; MAX_VIEWS]),
            drawn_last: Cell::new(0),
            framebuffers: framebuffers.disarm(),
            layer_views: layer_views.disarm(),
            array_view: array_view.disarm(),
            pipeline: pipeline.disarm(),
            layout: layout.disarm(),
            render_pass: render_pass.disarm(),
            image: image.disarm(),
        })
    }

    /// The resolution and cascade count the maps have, and whether they were chosen from the
    /// screen (None when no light casts a shadow).
    pub fn choice(&self) -> Option<&Choice> {
        self.active().then_some(&self.choice)
    }

    /// Some light casts a shadow.
    pub fn active(&self) -> bool {
        self.layers > 0
    }

    /// The first light that casts a shadow (its index in the scene) and its layers.
    pub fn first_shadowed(&self) -> Option<(usize, u32)> {
        self.plan.iter().enumerate().find_map(|(i, m)| m.map(|m| (i, m.count)))
    }

    /// Points bindings 1 (comparison) and 2 (depths) of each frame's set 0 at the maps: once,
    /// when the front end has made its frames (the maps' image and views never change after).
    pub fn bind(&self, device: &Device, frame_sets: impl IntoIterator<Item = vk::DescriptorSet>) {
        for set in frame_sets {
            crate::vk::descriptors::Writes::new(set)
                .sampled(1, self.array_view, self.compare_sampler)
                .sampled(2, self.array_view, self.depth_sampler)
                .submit(device);
        }
    }

    /// Fits this frame's views to the camera and returns what the shaders read about them (the
    /// matrices are also what [`ShadowPass::record`] draws with; fixed arrays: nothing allocated).
    pub fn prepare(&self, scene: &Scene, camera: &Camera, aspect: f64) -> ShadowUniforms {
        let mut views = [LayerView { clip: Mat4::IDENTITY, texel: 0.0 }; MAX_VIEWS];
        let mut u = ShadowUniforms::default();
        let o = self.options;
        for ((light, maps), out) in scene.lights.iter().zip(&self.plan).zip(u.lights.iter_mut()) {
            let Some(maps) = maps else { continue };
            let first = maps.first as usize;
            let info = [maps.first as i32, maps.count as i32, 0, 0];
            match light.ty {
                LightType::Directional { direction } => {
                    let mut end = [0.0; 4];
                    let mut texel = [0.0; 4];
                    for c in 0..maps.count {
                        let slice = fit::cascade_slice(camera, &self.bounds, c, maps.count);
                        let view =
                            fit::directional(direction, &self.bounds, camera, aspect, slice, self.choice.resolution);
                        views[first + c as usize] = view;
                        end[c as usize] = slice.far;
                        texel[c as usize] = view.texel;
                    }
                    *out = ShadowLightUniform {
                        info,
                        params: [o.normal_offset, 0.0, 0.0, 0.0],
                        cascade_end: end,
                        cascade_texel: texel,
                    };
                }
                LightType::Point { position } | LightType::Area { position, .. } => {
                    let (faces, near, far, texel_at_1) =
                        fit::point_faces(position, &self.bounds, self.choice.resolution, self.margin_texels());
                    views[first..first + 6].copy_from_slice(&faces);
                    *out = ShadowLightUniform {
                        info,
                        params: [o.normal_offset, light_radius(&light.ty), texel_at_1, near],
                        cascade_end: [far, 0.0, 0.0, 0.0],
                        cascade_texel: [0.0; 4],
                    };
                }
            }
        }
        for (m, v) in u.matrices.iter_mut().zip(&views[..self.layers as usize]) {
            *m = v.clip.to_cols_array_2d();
        }
        u
    }

    /// How far past a cube face's edge its filter may read, in texels (shadow.glsl's PCF kernel,
    /// or PCSS's widest), plus the normal offset.
    fn margin_texels(&self) -> f32 {
        let filter = match self.options.filter {
            ShadowFilter::Hard => 1.0,
            ShadowFilter::Pcf => 0.5 * self.options.kernel as f32 + 1.0,
            ShadowFilter::Pcss => 25.0,
        };
        filter + self.options.normal_offset
    }

    /// The layers [`ShadowPass::record`] would draw this frame: those whose matrix differs from
    /// the one they were last drawn with, or all of them when `levels_changed` (the casters'
    /// meshes differ). With no light casting a shadow, the stand-in once (its clear).
    pub fn stale(&self, matrices: &[[[f32; 4]; 4]], levels_changed: bool) -> u32 {
        let drawn = self.drawn.borrow();
        (0..self.framebuffers.len())
            .filter(|&l| levels_changed || drawn[l] != Some(if self.active() { matrices[l] } else { [[0.0; 4]; 4] }))
            .fold(0, |mask, l| mask | 1 << l)
    }

    /// Forgets what was drawn: the next frame draws every layer.
    pub fn invalidate(&self) {
        *self.drawn.borrow_mut() = [None; MAX_VIEWS];
    }

    /// How many layers the last recorded frame drew.
    pub fn drawn_last(&self) -> u32 {
        self.drawn_last.get()
    }

    /// Records the depth pass of each layer in `stale` (a mask from [`ShadowPass::stale`], the
    /// views [`ShadowPass::prepare`] fitted); with no light casting a shadow, only the clear of
    /// the stand-in.
    pub fn record(&self, rec: &Recorder, scene: &GpuScene, matrices: &[[[f32; 4]; 4]], stale: u32) {
        let extent = self.image.extent;
        let clear = [vk::ClearValue { depth_stencil: vk::ClearDepthStencilValue { depth: 1.0, stencil: 0 } }];
        let mut drawn = self.drawn.borrow_mut();
        self.drawn_last.set(stale.count_ones());
        for (layer, fb) in self.framebuffers.iter().enumerate().filter(|(l, _)| stale & 1 << l != 0) {
            let pass = rec.render_pass(self.render_pass, *fb, extent, &clear);
            if !self.active() {
                drawn[layer] = Some([[0.0; 4]; 4]);
                continue;
            }
            let clip = matrices[layer];
            drawn[layer] = Some(clip);
            pass.set_full_viewport(extent);
            pass.bind_pipeline(vk::PipelineBindPoint::GRAPHICS, self.pipeline);
            pass.set_depth_bias(self.options.constant_bias, self.options.slope_bias);
            let mut bound = None;
            for draw in &scene.draws {
                let push = ShadowPush { model: draw.push.model, light_clip: clip };
                pass.push_constants(self.layout, vk::ShaderStageFlags::VERTEX, 0, &push);
                scene.bind_mesh(&pass, draw, &mut bound);
                // This frame's level of detail: a range of the mesh's buffers (src/raster/lod.rs).
                let level = scene.level(draw);
                pass.draw_indexed(level.index_count, 1, level.first_index, level.vertex_offset, 0);
            }
        }
    }
}
