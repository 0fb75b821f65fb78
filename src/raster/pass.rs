//! The rasterizer's pass: a classic `VkRenderPass` with a colour and a depth attachment, the
//! mesh pipeline in one variant per shading model the scene uses (a specialization constant),
//! and the recording of a frame's draws.

use anyhow::Result;

use crate::error::UserError;
use crate::geometry::mesh::Vertex;
use crate::gpu::frame::LightLayout;
use crate::raster::cull::{Cull, CullView};
use crate::raster::depth::DepthMode;
use crate::raster::frustum::Frustum;
use crate::raster::instances::{self, Batching, Counts};
use crate::raster::output::Output;
use crate::raster::resources::{DrawPush, GpuScene};
use crate::raster::specialize::{self, PipelineKey, RenderConstants};
use crate::vk::barrier::{self, Use};
use crate::vk::guard::{destroy_in_order, Guard};
use crate::vk::image::ImageDesc;
use crate::vk::types as vk;
use crate::vk::{descriptors, pipeline, Device, Image, Recorder, RenderPass};

/// The rasterizer's switches that are not part of the scene.
#[derive(Clone, Copy, Debug)]
pub struct RasterOptions {
    /// The screen-space bound on tessellation error, in pixels (`--max-error`).
    pub max_error_px: f32,
    /// `--depth-format` and `--reverse-z`.
    pub depth: DepthMode,
    /// Displacement mapping's target length of a tessellated edge on screen (`--tess-edge-px`).
    pub tess_edge_px: f32,
    /// Samples per pixel (`--msaa`); 1 is no MSAA.
    pub msaa: u32,
    /// `--show`.
    pub show: crate::shading::Show,
    /// Supersampling: render at k×k the size and box-filter down (1 = off).
    pub ssaa: u32,
    /// Render through the HDR image and the post chain (`--tonemap`, `--exposure`, `--bloom`).
    pub post: Option<crate::raster::post::PostOptions>,
    /// Shadow maps (`--shadows`, `--shadow-*`).
    pub shadow: crate::raster::shadow::ShadowOptions,
    /// Make each procedural shape's chain of levels of detail (src/raster/lod.rs), for a camera
    /// that moves (the window). Off, a shape holds only the cuts its objects need for the first
    /// camera: a headless render draws one camera and needs no other level.
    pub levels_of_detail: bool,
    /// Objects that draw the same thing as one instanced draw (src/raster/instances.rs); off,
    /// one draw per object (the same records, one instance each).
    pub instancing: bool,
    /// Leave out the objects outside the view frustum (src/raster/frustum.rs).
    pub view_culling: bool,
}

impl Default for RasterOptions {
    fn default() -> Self {
        Self {
            max_error_px: crate::raster::tessellate::DEFAULT_MAX_ERROR_PX,
            depth: DepthMode::default(),
            tess_edge_px: 8.0,
            msaa: 1,
            ssaa: 1,
            show: Default::default(),
            post: None,
            shadow: Default::default(),
            levels_of_detail: false,
            instancing: true,
            view_culling: true,
        }
    }
}

pub struct Raster {
    pub render_pass: vk::RenderPass,
    pub frame_layout: vk::DescriptorSetLayout,
    pub material_layout: vk::DescriptorSetLayout,
    pub pipeline_layout: vk::PipelineLayout,
    /// The stages that see the push constants.
    push_stages: vk::ShaderStageFlags,
    /// The variants in use, and one pipeline for each (same order), made once at load (never in
    /// the frame path).
    pub keys: Vec<PipelineKey>,
    pipelines: Vec<vk::Pipeline>,
    pub color_format: vk::Format,
    pub depth: DepthMode,
    pub samples: vk::SampleCountFlags,
}

destroy_in_order!(
    Raster { pipelines, pipeline_layout, material_layout, frame_layout, render_pass }
    without { push_stages, keys, color_format, depth, samples }
);

/// `--msaa n` as a sample count, if the device offers it for both colour and depth attachments.
pub fn sample_count(device: &Device, n: u32) -> Result<vk::SampleCountFlags, UserError> {
    let limits = &device.properties.limits;
    let offered = limits.framebuffer_color_sample_counts & limits.framebuffer_depth_sample_counts;
    let flag = vk::SampleCountFlags::from_raw(n);
    if !n.is_power_of_two() || n > 64 || !offered.contains(flag) {
        let counts: Vec<String> = (0..7)
            .map(|i| 1u32 << i)
            .filter(|c| offered.contains(vk::SampleCountFlags::from_raw(*c)))
            .map(|c| c.to_string())
            .collect();
        return Err(UserError::Message(format!(
            "--msaa {n}: device {:?} offers {} sample(s) per pixel",
            device.name_string(),
            counts.join(", ")
        )));
    }
    Ok(flag)
}

/// With MSAA (`samples` > 1) the pass draws into a multisampled colour and depth attachment and
/// resolves the colour (the average of each pixel's samples) into the single-sample image that is
/// read back or presented; the samples themselves are never stored.
fn render_pass(
    device: &Device,
    color_format: vk::Format,
    depth: DepthMode,
    samples: vk::SampleCountFlags,
    output: Output,
) -> Result<vk::RenderPass> {
    let final_layout = output.final_layout();
    let multisampled = samples != vk::SampleCountFlags::TYPE_1;
    let output_attachment = vk::AttachmentDescription::default()
        .format(color_format)
        .samples(vk::SampleCountFlags::TYPE_1)
        .load_op(if multisampled { vk::AttachmentLoadOp::DONT_CARE } else { vk::AttachmentLoadOp::CLEAR })
        .store_op(vk::AttachmentStoreOp::STORE)
        .initial_layout(vk::ImageLayout::UNDEFINED)
        .final_layout(final_layout);
    let mut attachments = vec![
        if multisampled {
            vk::AttachmentDescription::default()
                .format(color_format)
                .samples(samples)
                .load_op(vk::AttachmentLoadOp::CLEAR)
                .store_op(vk::AttachmentStoreOp::DONT_CARE)
                .initial_layout(vk::ImageLayout::UNDEFINED)
                .final_layout(vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL)
        } else {
            output_attachment
        },
        vk::AttachmentDescription::default()
            .format(depth.format.vk())
            .samples(samples)
            .load_op(vk::AttachmentLoadOp::CLEAR)
            .store_op(vk::AttachmentStoreOp::DONT_CARE)
            .stencil_load_op(vk::AttachmentLoadOp::DONT_CARE)
            .stencil_store_op(vk::AttachmentStoreOp::DONT_CARE)
            .initial_layout(vk::ImageLayout::UNDEFINED)
            .final_layout(vk::ImageLayout::DEPTH_STENCIL_ATTACHMENT_OPTIMAL),
    ];
    if multisampled {
        attachments.push(output_attachment);
    }
    let resolve_ref = [vk::AttachmentReference { attachment: 2, layout: vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL }];
    let color_ref = [vk::AttachmentReference { attachment: 0, layout: vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL }];
    let depth_ref =
        vk::AttachmentReference { attachment: 1, layout: vk::ImageLayout::DEPTH_STENCIL_ATTACHMENT_OPTIMAL };
    let mut subpass = vk::SubpassDescription::default()
        .pipeline_bind_point(vk::PipelineBindPoint::GRAPHICS)
        .color_attachments(&color_ref)
        .depth_stencil_attachment(&depth_ref);
    if multisampled {
        subpass = subpass.resolve_attachments(&resolve_ref);
    }
    let subpass = [subpass];
    let attachments_use = [Use::ColorAttachmentWrite, Use::DepthAttachment];
    let dependencies = [
        // The previous frame's use of the shared depth buffer, and the wait on image acquisition
        // (which the submit places at COLOR_ATTACHMENT_OUTPUT), come before this pass writes.
        // Colour too: the window's one MSAA colour image is shared by the frames in flight.
        barrier::subpass_dependency(vk::SUBPASS_EXTERNAL, &attachments_use, 0, &attachments_use),
        // The pass's colour writes come before the readback copy (headless), presentation, or
        // the post chain's reads.
        output.dependency_out(),
    ];
    let info =
        vk::RenderPassCreateInfo::default().attachments(&attachments).subpasses(&subpass).dependencies(&dependencies);
    pipeline::render_pass(device, &info, "raster render pass")
}

/// The tessellation stages where the device has them (displacement mapping), else none.
fn tessellation_stages(device: &Device) -> vk::ShaderStageFlags {
    if device.features.tessellation_shader == vk::TRUE {
        vk::ShaderStageFlags::TESSELLATION_CONTROL | vk::ShaderStageFlags::TESSELLATION_EVALUATION
    } else {
        vk::ShaderStageFlags::empty()
    }
}

/// Set 0, per frame: the camera and lights, and the shadow maps (compared, and read).
fn frame_set_layout(device: &Device, tess_stages: vk::ShaderStageFlags) -> Result<vk::DescriptorSetLayout> {
    let shadow_stages = crate::raster::shadow::pass::reading_stages(device);
    descriptors::layout(
        device,
        "frame set layout (set 0)",
        &[
            descriptors::binding(
                0,
                vk::DescriptorType::UNIFORM_BUFFER,
                vk::ShaderStageFlags::VERTEX | vk::ShaderStageFlags::FRAGMENT | tess_stages,
            ),
            descriptors::binding(1, vk::DescriptorType::COMBINED_IMAGE_SAMPLER, shadow_stages),
            descriptors::binding(2, vk::DescriptorType::COMBINED_IMAGE_SAMPLER, shadow_stages),
        ],
    )
}

/// Set 1, per material: its constants, albedo texture and height map, and the object records
/// (the same buffer in every material's set: src/raster/instances.rs).
fn material_set_layout(device: &Device, tess_stages: vk::ShaderStageFlags) -> Result<vk::DescriptorSetLayout> {
    descriptors::layout(
        device,
        "material set layout (set 1)",
        &[
            // The vertex stage reads the material too: Gouraud shading lights there (or, when
            // displaced, the evaluation stage).
            descriptors::binding(
                0,
                vk::DescriptorType::UNIFORM_BUFFER,
                vk::ShaderStageFlags::VERTEX | vk::ShaderStageFlags::FRAGMENT | tess_stages,
            ),
            descriptors::binding(1, vk::DescriptorType::COMBINED_IMAGE_SAMPLER, vk::ShaderStageFlags::FRAGMENT),
            // The height map: displaced in the evaluation stage, bumped in the fragment stage.
            descriptors::binding(
                2,
                vk::DescriptorType::COMBINED_IMAGE_SAMPLER,
                vk::ShaderStageFlags::FRAGMENT | (tess_stages & vk::ShaderStageFlags::TESSELLATION_EVALUATION),
            ),
            descriptors::binding(3, vk::DescriptorType::STORAGE_BUFFER, vk::ShaderStageFlags::VERTEX),
        ],
    )
}

/// What the mesh pipelines are made against.
struct PipelineTarget {
    cache: vk::PipelineCache,
    render_pass: vk::RenderPass,
    layout: vk::PipelineLayout,
    samples: vk::SampleCountFlags,
    depth: DepthMode,
    lights: LightLayout,
}

/// One mesh pipeline per key: the variant's shading model, SHOW and tessellation settings as
/// specialization constants, its fragment shader (with or without the environment), and the
/// tessellation stages for displaced meshes. The shader modules are freed when it returns.
fn mesh_pipelines(
    device: &Device,
    target: &PipelineTarget,
    keys: &[PipelineKey],
    options: &RasterOptions,
) -> Result<Vec<vk::Pipeline>> {
    if keys.is_empty() {
        return Ok(Vec::new());
    }
    let module = |name: &str, code: &[u8]| pipeline::shader_module(device, name, code).map(|m| Guard::new(device, m));
    let vert = module("raster/mesh.vert", crate::shaders::RASTER_MESH_VERT)?;
    let frag = module("raster/mesh.frag", crate::shaders::RASTER_MESH_FRAG)?;
    let env_frag = keys
        .iter()
        .any(|k| k.environment)
        .then(|| module("raster/mesh_env.frag", crate::shaders::RASTER_MESH_ENV_FRAG))
        .transpose()?;
    let displacing = keys.iter().any(|k| k.displaced);
    let tesc = displacing.then(|| module("raster/mesh.tesc", crate::shaders::RASTER_MESH_TESC)).transpose()?;
    let tese = displacing.then(|| module("raster/mesh.tese", crate::shaders::RASTER_MESH_TESE)).transpose()?;

    let bindings = [vk::VertexInputBindingDescription {
        binding: 0,
        stride: std::mem::size_of::<Vertex>() as u32,
        input_rate: vk::VertexInputRate::VERTEX,
    }];
    let attributes = [
        vk::VertexInputAttributeDescription {
            location: 0,
            binding: 0,
            format: vk::Format::R32G32B32_SFLOAT,
            offset: 0,
        },
        vk::VertexInputAttributeDescription {
            location: 1,
            binding: 0,
            format: vk::Format::R32G32B32_SFLOAT,
            offset: 12,
        },
        vk::VertexInputAttributeDescription { location: 2, binding: 0, format: vk::Format::R32G32_SFLOAT, offset: 24 },
        vk::VertexInputAttributeDescription {
            location: 3,
            binding: 0,
            format: vk::Format::R32G32B32A32_SFLOAT,
            offset: 32,
        },
    ];
    let vertex_input = vk::PipelineVertexInputStateCreateInfo::default()
        .vertex_binding_descriptions(&bindings)
        .vertex_attribute_descriptions(&attributes);
    let input_assembly =
        vk::PipelineInputAssemblyStateCreateInfo::default().topology(vk::PrimitiveTopology::TRIANGLE_LIST);
    // Displaced meshes go to the tessellator as triangle patches.
    let patch_assembly =
        vk::PipelineInputAssemblyStateCreateInfo::default().topology(vk::PrimitiveTopology::PATCH_LIST);
    let patches = vk::PipelineTessellationStateCreateInfo::default().patch_control_points(3);
    let viewport = vk::PipelineViewportStateCreateInfo::default().viewport_count(1).scissor_count(1);
    // No culling but of a closed mesh's hidden inside (src/raster/cull.rs): a one-sided surface seen
    // from behind is drawn dark, as the notes define it, rather than disappearing. Front faces
    // are counter-clockwise in world space.
    let rasterizations: Vec<_> = keys
        .iter()
        .map(|k| {
            vk::PipelineRasterizationStateCreateInfo::default()
                .polygon_mode(vk::PolygonMode::FILL)
                .cull_mode(k.cull.flags())
                .front_face(vk::FrontFace::COUNTER_CLOCKWISE)
                .line_width(1.0)
        })
        .collect();
    let multisample = vk::PipelineMultisampleStateCreateInfo::default().rasterization_samples(target.samples);
    let depth = vk::PipelineDepthStencilStateCreateInfo::default()
        .depth_test_enable(true)
        .depth_write_enable(true)
        .depth_compare_op(target.depth.compare());
    let blend_attachments =
        [vk::PipelineColorBlendAttachmentState::default().color_write_mask(vk::ColorComponentFlags::RGBA)];
    let blend = vk::PipelineColorBlendStateCreateInfo::default().attachments(&blend_attachments);
    let dynamic_states = [vk::DynamicState::VIEWPORT, vk::DynamicState::SCISSOR];
    let dynamic = vk::PipelineDynamicStateCreateInfo::default().dynamic_states(&dynamic_states);
    // The specialization constants (src/raster/specialize.rs), one set per key.
    let render = RenderConstants {
        show: options.show.spec_constant(),
        tess_edge_px: options.tess_edge_px,
        max_level: device.properties.limits.max_tessellation_generation_level.max(1) as f32,
        shadow_filter: options.shadow.filter.abi() as u32,
        shadow_kernel: options.shadow.kernel,
        shadow_pairs: crate::raster::shadow::pass::pcf_in_pairs(device, &options.shadow),
        shadow_early: options.shadow.pcss_early,
    };
    let spec_values: Vec<Vec<u32>> = keys.iter().map(|k| specialize::data(k, &target.lights, &render)).collect();
    let spec_entries = specialize::entries(spec_values.first().map_or(0, Vec::len));
    let spec_infos: Vec<vk::SpecializationInfo> = spec_values
        .iter()
        .map(|v| vk::SpecializationInfo::default().map_entries(&spec_entries).data(bytemuck::cast_slice(v)))
        .collect();
    let stages: Vec<Vec<vk::PipelineShaderStageCreateInfo>> = keys
        .iter()
        .zip(&spec_infos)
        .map(|(key, spec)| {
            let fragment = match (&env_frag, key.environment) {
                (Some(env), true) => **env,
                _ => *frag,
            };
            let mut list = vec![(vk::ShaderStageFlags::VERTEX, *vert), (vk::ShaderStageFlags::FRAGMENT, fragment)];
            if let (true, Some(tesc), Some(tese)) = (key.displaced, &tesc, &tese) {
                list.push((vk::ShaderStageFlags::TESSELLATION_CONTROL, **tesc));
                list.push((vk::ShaderStageFlags::TESSELLATION_EVALUATION, **tese));
            }
            list.into_iter()
                .map(|(stage, module)| {
                    vk::PipelineShaderStageCreateInfo::default()
                        .stage(stage)
                        .module(module)
                        .name(c"main")
                        .specialization_info(spec)
                })
                .collect()
        })
        .collect();
    let base = vk::GraphicsPipelineCreateInfo::default()
        .vertex_input_state(&vertex_input)
        .input_assembly_state(&input_assembly)
        .viewport_state(&viewport)
        .multisample_state(&multisample)
        .depth_stencil_state(&depth)
        .color_blend_state(&blend)
        .dynamic_state(&dynamic)
        .layout(target.layout)
        .render_pass(target.render_pass)
        .subpass(0);
    let infos: Vec<_> = keys
        .iter()
        .zip(&stages)
        .zip(&rasterizations)
        .map(|((key, st), rasterization)| {
            let info = base.stages(st).rasterization_state(rasterization);
            if key.displaced {
                info.input_assembly_state(&patch_assembly).tessellation_state(&patches)
            } else {
                info
            }
        })
        .collect();
    let pipelines = pipeline::graphics(device, target.cache, &infos)?;
    for (key, p) in keys.iter().zip(&pipelines) {
        let displaced = if key.displaced { ", displaced" } else { "" };
        let environment = if key.environment { ", environment" } else { "" };
        let textured = if key.textured { ", textured" } else { "" };
        let culled = if key.cull != Cull::None { ", culled" } else { "" };
        device.name(
            *p,
            &format!(
                "mesh pipeline ({}{displaced}{environment}{textured}, {:?}{culled})",
                key.shading.name(),
                key.surface
            ),
        );
    }
    Ok(pipelines)
}

impl Raster {
    /// `keys`: the pipeline variants the scene's draws use; a pipeline is made for each.
    /// `environment_layout`: the environment cube map's set layout (set 2), which must be given
    /// when a key samples the environment. `lights`: the scene's, which every pipeline is
    /// specialised for.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        device: &Device,
        cache: vk::PipelineCache,
        color_format: vk::Format,
        output: Output,
        keys: &[PipelineKey],
        lights: LightLayout,
        options: &RasterOptions,
        environment_layout: Option<vk::DescriptorSetLayout>,
    ) -> Result<Self> {
        assert!(
            environment_layout.is_some() || !keys.iter().any(|k| k.environment),
            "a pipeline that samples the environment needs its set layout"
        );
        let tess_stages = tessellation_stages(device);
        if keys.iter().any(|k| k.displaced) && tess_stages.is_empty() {
            return Err(UserError::Message(format!(
                "device {:?} lacks the tessellationShader feature that displacement mapping needs",
                device.name_string()
            ))
            .into());
        }
        let depth = options.depth;
        depth.check(device)?;
        let samples = sample_count(device, options.msaa)?;
        let render_pass = Guard::new(device, render_pass(device, color_format, depth, samples, output)?);
        let frame_layout = Guard::new(device, frame_set_layout(device, tess_stages)?);
        let material_layout = Guard::new(device, material_set_layout(device, tess_stages)?);
        let push_stages = vk::ShaderStageFlags::VERTEX | vk::ShaderStageFlags::FRAGMENT | tess_stages;
        let push = [vk::PushConstantRange {
            stage_flags: push_stages,
            offset: 0,
            size: std::mem::size_of::<DrawPush>() as u32,
        }];
        let mut set_layouts = vec![*frame_layout, *material_layout];
        set_layouts.extend(environment_layout);
        let pipeline_layout =
            Guard::new(device, pipeline::layout(device, "mesh pipeline layout", &set_layouts, &push)?);
        let target =
            PipelineTarget { cache, render_pass: *render_pass, layout: *pipeline_layout, samples, depth, lights };
        let pipelines = mesh_pipelines(device, &target, keys, options)?;
        Ok(Self {
            render_pass: render_pass.disarm(),
            frame_layout: frame_layout.disarm(),
            material_layout: material_layout.disarm(),
            pipeline_layout: pipeline_layout.disarm(),
            push_stages,
            keys: keys.to_vec(),
            pipelines,
            color_format,
            depth,
            samples,
        })
    }

    fn pipeline(&self, key: PipelineKey) -> vk::Pipeline {
        // Renderer::new made a pipeline for every key the scene's draws use.
        let i = self.keys.iter().position(|k| *k == key).expect("a pipeline for every key in use");
        self.pipelines[i]
    }

    /// Records the scene pass into `framebuffer`: clear, then the objects' instanced draws,
    /// back faces culled as `view` (this frame's camera) allows and, with `frustum`, the objects
    /// outside it left out; returns how many draws that made and how many objects it left out.
    #[allow(clippy::too_many_arguments)]
    pub fn record(
        &self,
        rec: &Recorder,
        framebuffer: vk::Framebuffer,
        extent: vk::Extent2D,
        frame_set: vk::DescriptorSet,
        view: &CullView,
        frustum: Option<&Frustum>,
        scene: &GpuScene,
        environment: Option<&crate::raster::sky::Environment>,
        sky: Option<&crate::raster::sky::Sky>,
        instancing: bool,
    ) -> Counts {
        let graphics = vk::PipelineBindPoint::GRAPHICS;
        let pass = self.begin(rec, framebuffer, extent, scene.background);
        pass.bind_descriptor_sets(graphics, self.pipeline_layout, 0, &[frame_set]);
        // The environment (set 2) once, when some draw reflects it; binding set 1 per draw
        // leaves it bound (the sets' layouts are the pipeline layout's).
        if let Some(env) = environment.filter(|_| scene.draws.iter().any(|d| d.pipeline.environment)) {
            pass.bind_descriptor_sets(graphics, self.pipeline_layout, 2, &[env.set]);
        }
        // The viewport size (for the tessellation level), once.
        let push = DrawPush { viewport_width: extent.width, viewport_height: extent.height };
        pass.push_constants(self.pipeline_layout, self.push_stages, 0, &push);
        let (mut bound, mut bound_material, mut bound_block) = (None, None, None);
        let batching = Batching { cull: view, frustum, instancing };
        let counts = instances::batches(&scene.draws, &batching, |batch| {
            let draw = &scene.draws[batch.first];
            if bound != Some(batch.key) {
                pass.bind_pipeline(graphics, self.pipeline(batch.key));
                bound = Some(batch.key);
            }
            // Set 1 only when the material changes: Mesa 22.3's lavapipe compiled the fragment
            // shader again at every bind of it (docs/bench.md#many-objects-many-materials-issue-24).
            if bound_material != Some(draw.material) {
                pass.bind_descriptor_sets(graphics, self.pipeline_layout, 1, &[scene.material_sets[draw.material]]);
                bound_material = Some(draw.material);
            }
            scene.bind_mesh(&pass, draw, &mut bound_block);
            // This frame's level of detail: a range of the mesh's buffers (src/raster/lod.rs);
            // the batch's objects are the records from its first draw's on.
            let level = scene.level(draw);
            pass.draw_indexed(
                level.index_count,
                batch.count,
                level.first_index,
                level.vertex_offset,
                batch.first as u32,
            );
        });
        // Last, so that the depth test leaves it only where no surface is.
        if let (Some(sky), Some(env)) = (sky, environment) {
            sky.record(&pass, frame_set, env);
        }
        counts
    }

    /// Begins the scene pass on `framebuffer` (colour cleared to `background`, depth to the far
    /// value) with a full viewport; the caller records its draws, and the pass ends when the
    /// returned scope drops.
    pub fn begin<'r, 'd>(
        &self,
        rec: &'r Recorder<'d>,
        framebuffer: vk::Framebuffer,
        extent: vk::Extent2D,
        bg: glam::Vec3,
    ) -> RenderPass<'r, 'd> {
        let clears = [
            vk::ClearValue { color: vk::ClearColorValue { float32: [bg.x, bg.y, bg.z, 1.0] } },
            vk::ClearValue { depth_stencil: vk::ClearDepthStencilValue { depth: self.depth.clear(), stencil: 0 } },
            // The resolve target (MSAA only) is not cleared; its value here is unused.
            vk::ClearValue::default(),
        ];
        let pass = rec.render_pass(self.render_pass, framebuffer, extent, &clears);
        pass.set_full_viewport(extent);
        pass
    }

    /// `color` is the single-sample output; `msaa_color` the multisampled target, when
    /// `samples` > 1 (made by [`Raster::msaa_color_image`]).
    pub fn framebuffer(
        &self,
        device: &Device,
        color: vk::ImageView,
        depth: vk::ImageView,
        msaa_color: Option<vk::ImageView>,
        extent: vk::Extent2D,
    ) -> Result<vk::Framebuffer> {
        let views = match msaa_color {
            Some(ms) => vec![ms, depth, color],
            None => vec![color, depth],
        };
        pipeline::framebuffer(device, self.render_pass, &views, extent)
    }

    /// The multisampled colour target, or None without MSAA. Transient: its samples live only
    /// within the pass (resolved, never stored).
    pub fn msaa_color_image(&self, device: &Device, extent: vk::Extent2D) -> Result<Option<Image>> {
        if self.samples == vk::SampleCountFlags::TYPE_1 {
            return Ok(None);
        }
        let usage = vk::ImageUsageFlags::COLOR_ATTACHMENT | vk::ImageUsageFlags::TRANSIENT_ATTACHMENT;
        let desc =
            ImageDesc { samples: self.samples, ..ImageDesc::new("MSAA colour", self.color_format, extent, usage) };
        Ok(Some(Image::new(device, &desc)?))
    }
}
