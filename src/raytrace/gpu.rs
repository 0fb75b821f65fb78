//! The Vulkan compute ray tracer: the scene in storage buffers, one dispatch of
//! `shaders/raytrace/trace.comp` (8×8 workgroups, one invocation per pixel) into an
//! `R8G8B8A8_UNORM` storage image that the shader sRGB-encodes itself, read back like the
//! rasterizer's headless path ([`crate::offscreen::record_readback`]).
//!
//! Analytic shapes stay analytic: each object carries its inverse model matrix, and the shader
//! intersects the ray in object space (a sphere under a similarity transform is intersected in
//! world space instead, which keeps the stable formula's accuracy: see [`ObjectKind`]). Meshes are
//! triangles with a CPU-built SAH BVH ([`crate::raytrace::cpu::bvh`]) traversed on the GPU.
//!
//! [`trace_rays`] runs `shaders/raytrace/rays.comp` on a batch of given rays against the same
//! scene buffers, for the intersection tests.

use std::collections::HashMap;

use anyhow::Result;
use ash::vk;
use glam::{DVec3, Mat4, Vec3};
use gpu_allocator::MemoryLocation;

use crate::error::UserError;
use crate::frame::FrameUniforms;
use crate::limits::{FileKind, ImageUse, TextureBudget};
use crate::offscreen::{read_pixels, record_readback, Rendered};
use crate::raytrace::cpu::bvh::Bvh;
use crate::raytrace::cpu::triangle::Triangle;
use crate::sampling::{poisson_disc, AaMode, Pattern, Rng};
use crate::scene::{polygon_normal, Scene, Shape};
use crate::texture::{self, Texture};
use crate::transform::{model_matrix, normal_matrix};
use crate::vk::image::{transition, ImageDesc, Transition};
use crate::vk::query::PassTimer;
use crate::vk::{commands, descriptors, pipeline, Buffer, Device, Image};

/// The storage image format: lavapipe offers no sRGB storage images, so the shader encodes.
pub const TRACE_FORMAT: vk::Format = vk::Format::R8G8B8A8_UNORM;
/// Distinct albedo textures one scene may use (`MAX_TEXTURES` in rt_scene.glsl).
pub const MAX_TEXTURES: usize = 4;
/// Poisson-disc patterns uploaded per render; each pixel picks one by a hash (trace.comp).
pub const POISSON_PATTERNS: usize = 64;
/// The BVH traversal stack in rt_scene.glsl (`BVH_STACK`).
const BVH_STACK: usize = 32;

/// Variants for the tests: the comparison methods the stability tests show failing.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct TraceFlags(pub u32);

impl TraceFlags {
    /// The notes' textbook sphere quadratic instead of the stable one.
    pub const NAIVE_SPHERE: Self = Self(1);
    /// `p + ε·n` with [`TraceOptions::naive_epsilon`] instead of the offset past the hit point's
    /// error bound.
    pub const NAIVE_OFFSET: Self = Self(2);
    /// Shadow rays ignore the object they leave (a reference without self-intersection, exact
    /// for convex objects; for the acne test only).
    pub const SHADOW_SKIP_SELF: Self = Self(4);

    pub fn contains(self, other: Self) -> bool {
        self.0 & other.0 == other.0
    }
}

impl std::ops::BitOr for TraceFlags {
    type Output = Self;
    fn bitor(self, rhs: Self) -> Self {
        Self(self.0 | rhs.0)
    }
}

/// How to sample and trace.
#[derive(Clone, Debug, PartialEq)]
pub struct TraceOptions {
    pub aa: AaMode,
    /// Samples per pixel (adaptive: the most it may use).
    pub spp: u32,
    pub seed: u32,
    /// Adaptive: stop once the variance of the pixel's mean luminance is at most this.
    pub threshold: f32,
    /// `None`: the scene's `max_depth`.
    pub max_depth: Option<u32>,
    pub flags: TraceFlags,
    /// The ε of [`TraceFlags::NAIVE_OFFSET`], in world units.
    pub naive_epsilon: f32,
}

impl Default for TraceOptions {
    fn default() -> Self {
        Self {
            aa: AaMode::Fixed(Pattern::Centre),
            spp: 1,
            seed: 0,
            threshold: 1e-4,
            max_depth: None,
            flags: TraceFlags::default(),
            naive_epsilon: 1e-4,
        }
    }
}

/// Counters the shader keeps.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct TraceStats {
    /// Camera rays shot (adaptive: what it chose to use).
    pub camera_rays: u64,
    /// Every ray traced: camera, shadow, reflected and refracted.
    pub all_rays: u64,
}

// ---- The GPU records (std430), mirrored in shaders/include/rt_scene.glsl ----

/// `OBJ_*` in rt_scene.glsl.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u32)]
pub enum ObjectKind {
    /// The unit sphere in object space: for non-uniform scale (an ellipsoid).
    Sphere = 0,
    /// A sphere under a similarity transform, intersected in world space with its centre and
    /// radius: transforming the ray to the unit sphere would round the origin by ε relative to the
    /// radius, e.g. 1e-3 of the height of an origin 1 unit above a sphere of radius 10⁴, more
    /// than the whole error budget of the stable formula.
    SphereWorld = 1,
    Plane = 2,
    Disc = 3,
    Cylinder = 4,
    Cone = 5,
    Torus = 6,
    Polygon = 7,
    Mesh = 8,
    Cube = 9,
}

#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
struct RtObject {
    world_to_object: [[f32; 4]; 4],
    object_to_world: [[f32; 4]; 4],
    normal_cols: [[f32; 4]; 3],
    info: [u32; 4],
    params: [f32; 4],
    velocity: [f32; 4],
}

#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
struct RtMaterial {
    ka: [f32; 4],
    kd: [f32; 4],
    ks_n: [f32; 4],
    rti: [f32; 4],
    uv_scale_flags: [f32; 4],
    /// The atlas sub-rectangle (u0, v0, u1, v1).
    uv_rect: [f32; 4],
}

/// [`crate::raytrace::cpu::bvh::BvhNode`] as plain data for the upload.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, bytemuck::Pod, bytemuck::Zeroable)]
struct GpuNode {
    min: [f32; 3],
    left_or_first: u32,
    max: [f32; 3],
    count: u32,
}

#[repr(C)]
#[derive(Clone, Copy, Debug, Default, bytemuck::Pod, bytemuck::Zeroable)]
struct RtTriangle {
    p: [[f32; 4]; 3],
    n: [[f32; 4]; 3],
}

#[repr(C)]
#[derive(Clone, Copy, Debug, Default, bytemuck::Pod, bytemuck::Zeroable)]
struct Push {
    size_spp_seed: [u32; 4],
    mode: [u32; 4],
    background_threshold: [f32; 4],
    misc: [f32; 4],
    lens: [f32; 4],
}

/// A ray for [`trace_rays`]: `origin + t·dir`, `t` in `(t_min, t_max)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GpuRay {
    pub origin: Vec3,
    pub dir: Vec3,
    pub t_min: f32,
    pub t_max: f32,
}

/// The closest hit of a [`GpuRay`]: distance in units of `dir`, unit outward world geometric
/// normal, and the index of the object in the scene.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GpuHit {
    pub t: f32,
    pub normal: Vec3,
    pub object: u32,
}

// ---- The scene on the CPU, checked before any GPU object exists ----

struct SceneData {
    /// Per light of the frame uniforms: `[kind, radius, 0, 0], u, v` (`AREA_*` in rt_scene.glsl).
    area_lights: Vec<[[f32; 4]; 3]>,
    objects: Vec<RtObject>,
    materials: Vec<RtMaterial>,
    polygon_vertices: Vec<[f32; 4]>,
    nodes: Vec<GpuNode>,
    triangles: Vec<RtTriangle>,
    images: Vec<image::RgbaImage>,
}

fn cols(m: Mat4) -> [[f32; 4]; 4] {
    m.to_cols_array_2d()
}

/// Depth of the tree below `node` (a leaf is 1).
fn bvh_depth(bvh: &Bvh, node: usize) -> usize {
    let n = &bvh.nodes[node];
    if n.count > 0 {
        return 1;
    }
    let l = n.left_or_first as usize;
    1 + bvh_depth(bvh, l).max(bvh_depth(bvh, l + 1))
}

/// A mesh's triangles in object space, permuted into BVH leaf order, and its nodes.
fn mesh_data(scene: &Scene, path: &str) -> Result<(Vec<GpuNode>, Vec<RtTriangle>), UserError> {
    let mesh = crate::mesh::load_obj(&scene.source, path)?;
    let v = |i: u32| mesh.vertices[i as usize];
    let tris: Vec<Triangle> = mesh
        .indices
        .chunks_exact(3)
        .enumerate()
        .map(|(k, t)| {
            let p = |i: u32| DVec3::from(Vec3::from(v(i).position));
            Triangle::new(p(t[0]), p(t[1]), p(t[2]), k as u32)
        })
        .collect();
    let bvh = Bvh::build(&tris);
    // A depth-first walk that pushes both children holds at most depth + 1 entries.
    let depth = bvh_depth(&bvh, 0);
    if depth + 1 > BVH_STACK {
        return Err(UserError::Message(format!(
            "{}: its BVH is {depth} levels deep, more than the GPU traversal's stack of {BVH_STACK}",
            scene.source.describe(path)
        )));
    }
    let nodes = bvh
        .nodes
        .iter()
        .map(|n| GpuNode {
            min: n.min,
            left_or_first: n.left_or_first,
            max: n.max,
            count: n.count,
        })
        .collect();
    let triangles = bvh
        .indices
        .iter()
        .map(|&k| {
            let t = &mesh.indices[3 * k as usize..3 * k as usize + 3];
            let (a, b, c) = (v(t[0]), v(t[1]), v(t[2]));
            let p = |x: crate::mesh::Vertex| [x.position[0], x.position[1], x.position[2], x.uv[0]];
            let n = |x: crate::mesh::Vertex| [x.normal[0], x.normal[1], x.normal[2], x.uv[1]];
            RtTriangle {
                p: [p(a), p(b), p(c)],
                n: [n(a), n(b), n(c)],
            }
        })
        .collect();
    Ok((nodes, triangles))
}

impl SceneData {
    fn new(scene: &Scene, budget: &mut TextureBudget) -> Result<Self, UserError> {
        let mut texture_paths: Vec<&str> = Vec::new();
        let mut images = Vec::new();
        let mut materials = Vec::new();
        for m in &scene.materials {
            let texture = match &m.texture {
                None => -1.0,
                Some(path) => {
                    let index = match texture_paths.iter().position(|p| p == path) {
                        Some(i) => i,
                        None => {
                            if texture_paths.len() == MAX_TEXTURES {
                                return Err(UserError::Message(format!(
                                    "{}: the ray tracer takes at most {MAX_TEXTURES} distinct textures (material {:?})",
                                    scene.origin, m.name
                                )));
                            }
                            let name = scene.source.describe(path);
                            images.push(texture::decode(&scene.source.read(path, FileKind::Image)?, &name, budget, ImageUse::Texture)?);
                            texture_paths.push(path);
                            texture_paths.len() - 1
                        }
                    };
                    index as f32
                }
            };
            materials.push(RtMaterial {
                ka: m.ka.extend(0.0).into(),
                kd: m.kd.extend(0.0).into(),
                ks_n: m.ks.extend(m.shininess).into(),
                rti: [m.reflectivity, m.transparency, m.ior, texture],
                uv_scale_flags: [m.uv_scale[0], m.uv_scale[1], m.two_sided as u32 as f32, 0.0],
                uv_rect: m.uv_rect,
            });
        }

        let mut objects = Vec::new();
        let mut polygon_vertices = Vec::new();
        let mut nodes = Vec::new();
        let mut triangles = Vec::new();
        // Meshes by path: each file is loaded and its BVH built once, however many objects use it.
        let mut meshes: HashMap<&str, (u32, u32)> = HashMap::new();
        for o in &scene.objects {
            let model = model_matrix(o.translate, o.rotate, o.scale);
            let n = normal_matrix(&model);
            let mut info = [0u32, o.material as u32, 0, 0];
            let mut params = [0.0f32; 4];
            let uniform = (o.scale.abs() - Vec3::splat(o.scale.x.abs()))
                .abs()
                .max_element()
                <= 1e-6 * o.scale.x.abs();
            let kind = match &o.shape {
                Shape::Sphere if uniform => {
                    params = [o.translate.x, o.translate.y, o.translate.z, o.scale.x.abs()];
                    ObjectKind::SphereWorld
                }
                Shape::Sphere => ObjectKind::Sphere,
                Shape::Plane => ObjectKind::Plane,
                Shape::Cube => ObjectKind::Cube,
                Shape::Disc => ObjectKind::Disc,
                Shape::Cylinder { caps } => {
                    params[0] = *caps as u32 as f32;
                    ObjectKind::Cylinder
                }
                Shape::Cone { caps } => {
                    params[0] = *caps as u32 as f32;
                    ObjectKind::Cone
                }
                Shape::Torus { major, minor } => {
                    params = [*major, *minor, 0.0, 0.0];
                    ObjectKind::Torus
                }
                Shape::Polygon { vertices } => {
                    // The notes' plane N·P + d = 0 through the centroid, N by Newell's method.
                    let normal = polygon_normal(vertices).normalize();
                    let centroid = vertices.iter().copied().sum::<Vec3>() / vertices.len() as f32;
                    params = [normal.x, normal.y, normal.z, -normal.dot(centroid)];
                    info[2] = polygon_vertices.len() as u32;
                    info[3] = vertices.len() as u32;
                    polygon_vertices.extend(vertices.iter().map(|v| v.extend(0.0).to_array()));
                    ObjectKind::Polygon
                }
                Shape::Mesh { path } => {
                    let (node_base, tri_base) = match meshes.get(path.as_str()) {
                        Some(&bases) => bases,
                        None => {
                            let (n, t) = mesh_data(scene, path)?;
                            let bases = (nodes.len() as u32, triangles.len() as u32);
                            nodes.extend(n);
                            triangles.extend(t);
                            meshes.insert(path, bases);
                            bases
                        }
                    };
                    info[2] = node_base;
                    info[3] = tri_base;
                    ObjectKind::Mesh
                }
            };
            info[0] = kind as u32;
            // The largest |coordinate| of the object in its own space: the shader's bound on a
            // hit point's error grows with it (rt_scene.glsl, object_point_error).
            let extent = match &o.shape {
                Shape::Torus { major, minor } => major + minor,
                Shape::Polygon { vertices } => vertices.iter().map(|v| v.abs().max_element()).fold(0.0, f32::max),
                Shape::Mesh { .. } => {
                    let root = &nodes[info[2] as usize];
                    Vec3::from(root.min).abs().max(Vec3::from(root.max).abs()).max_element()
                }
                _ => 1.0,
            };
            let col = |v: Vec3| [v.x, v.y, v.z, 0.0];
            objects.push(RtObject {
                // Inverted in f64 and rounded once, so that it undoes `model` to within an ulp
                // per entry (glam's f32 inverse loses more, far from the origin).
                world_to_object: cols(model.as_dmat4().inverse().as_mat4()),
                object_to_world: cols(model),
                normal_cols: [col(n.x_axis), col(n.y_axis), col(n.z_axis)],
                info,
                params,
                velocity: o.velocity.extend(extent).into(),
            });
        }
        Ok(Self {
            area_lights: scene.lights.iter().map(crate::area_light::sampling_record).collect(),
            objects,
            materials,
            polygon_vertices,
            nodes,
            triangles,
            images,
        })
    }
}

// ---- The scene on the GPU: set 0 ----

/// Set 0 of both ray-tracing shaders, and everything it points to.
struct GpuTraceScene {
    layout: vk::DescriptorSetLayout,
    pool: vk::DescriptorPool,
    set: vk::DescriptorSet,
    buffers: Vec<Buffer>,
    textures: Vec<Texture>,
    sampler: vk::Sampler,
}

fn storage(i: u32) -> vk::DescriptorSetLayoutBinding<'static> {
    descriptors::binding(
        i,
        vk::DescriptorType::STORAGE_BUFFER,
        vk::ShaderStageFlags::COMPUTE,
    )
}

/// A device-local storage buffer holding `data` (one zero element when empty: a descriptor needs
/// a buffer even where the shader never reads it).
fn storage_buffer<T: bytemuck::Pod + Default>(
    device: &Device,
    name: &str,
    data: &[T],
) -> Result<Buffer> {
    let fallback = [T::default()];
    let data = if data.is_empty() { &fallback[..] } else { data };
    Buffer::device_local_with(device, name, vk::BufferUsageFlags::STORAGE_BUFFER, data)
}

fn write_buffers(
    device: &Device,
    set: vk::DescriptorSet,
    first: u32,
    ty: vk::DescriptorType,
    buffers: &[&Buffer],
) {
    let infos: Vec<[vk::DescriptorBufferInfo; 1]> = buffers
        .iter()
        .map(|b| {
            [vk::DescriptorBufferInfo {
                buffer: b.raw,
                offset: 0,
                range: vk::WHOLE_SIZE,
            }]
        })
        .collect();
    let writes: Vec<vk::WriteDescriptorSet> = infos
        .iter()
        .enumerate()
        .map(|(i, info)| {
            vk::WriteDescriptorSet::default()
                .dst_set(set)
                .dst_binding(first + i as u32)
                .descriptor_type(ty)
                .buffer_info(info)
        })
        .collect();
    unsafe { device.raw.update_descriptor_sets(&writes, &[]) };
}

/// Set 0's layout. Every scene's is defined the same, so a pipeline made with one takes the sets
/// of any ([`crate::raytrace::tracer::Tracer`] keeps one pipeline across scenes).
pub(super) fn scene_layout(device: &Device) -> Result<vk::DescriptorSetLayout> {
    let bindings = [
        descriptors::binding(0, vk::DescriptorType::UNIFORM_BUFFER, vk::ShaderStageFlags::COMPUTE),
        storage(1),
        storage(2),
        storage(3),
        storage(4),
        storage(5),
        descriptors::binding(6, vk::DescriptorType::COMBINED_IMAGE_SAMPLER, vk::ShaderStageFlags::COMPUTE)
            .descriptor_count(MAX_TEXTURES as u32),
        storage(7),
    ];
    descriptors::layout(device, "ray-trace scene set layout (set 0)", &bindings)
}

impl GpuTraceScene {
    fn new(device: &Device, scene: &Scene, data: &SceneData, aspect: f64) -> Result<Self> {
        let layout = scene_layout(device)?;
        let mut me = Self {
            layout,
            pool: vk::DescriptorPool::null(),
            set: vk::DescriptorSet::null(),
            buffers: Vec::new(),
            textures: Vec::new(),
            sampler: vk::Sampler::null(),
        };
        if let Err(e) = me.fill(device, scene, data, aspect) {
            me.destroy(device);
            return Err(e);
        }
        Ok(me)
    }

    fn fill(
        &mut self,
        device: &Device,
        scene: &Scene,
        data: &SceneData,
        aspect: f64,
    ) -> Result<()> {
        let uniforms = FrameUniforms::new(scene, &scene.camera, aspect, true);
        let mut frame = Buffer::new(
            device,
            "ray-trace frame uniforms",
            std::mem::size_of::<FrameUniforms>() as u64,
            // TRANSFER_DST: the window rewrites the camera in command order (vkCmdUpdateBuffer).
            vk::BufferUsageFlags::UNIFORM_BUFFER | vk::BufferUsageFlags::TRANSFER_DST,
            MemoryLocation::CpuToGpu,
        )?;
        frame.write(0, &[uniforms]);
        self.buffers.push(frame);
        self.buffers
            .push(storage_buffer(device, "ray-trace objects", &data.objects)?);
        self.buffers.push(storage_buffer(
            device,
            "ray-trace materials",
            &data.materials,
        )?);
        self.buffers.push(storage_buffer(
            device,
            "ray-trace polygon vertices",
            &data.polygon_vertices,
        )?);
        self.buffers
            .push(storage_buffer(device, "ray-trace BVH nodes", &data.nodes)?);
        self.buffers.push(storage_buffer(
            device,
            "ray-trace triangles",
            &data.triangles,
        )?);
        self.buffers.push(storage_buffer(
            device,
            "ray-trace area lights",
            &data.area_lights,
        )?);
        for (i, img) in data.images.iter().enumerate() {
            self.textures.push(Texture::from_rgba(
                device,
                &format!("ray-trace texture {i}"),
                img,
            )?);
        }
        // Unused slots get a white texel: every element of a bound array must be valid.
        if self.textures.len() < MAX_TEXTURES {
            let white = image::RgbaImage::from_pixel(1, 1, image::Rgba([255; 4]));
            self.textures
                .push(Texture::from_rgba(device, "ray-trace white 1x1", &white)?);
        }
        // One trilinear repeating sampler for the texture array (per-material samplers are the rasterizer's).
        self.sampler = crate::sampler::SamplerDesc::default().create(device)?;

        self.pool = descriptors::pool(
            device,
            "ray-trace scene descriptor pool",
            1,
            &[
                vk::DescriptorPoolSize {
                    ty: vk::DescriptorType::UNIFORM_BUFFER,
                    descriptor_count: 1,
                },
                vk::DescriptorPoolSize {
                    ty: vk::DescriptorType::STORAGE_BUFFER,
                    descriptor_count: 6,
                },
                vk::DescriptorPoolSize {
                    ty: vk::DescriptorType::COMBINED_IMAGE_SAMPLER,
                    descriptor_count: MAX_TEXTURES as u32,
                },
            ],
        )?;
        self.set = descriptors::allocate(device, self.pool, &[self.layout])?[0];
        let b = &self.buffers;
        write_buffers(
            device,
            self.set,
            0,
            vk::DescriptorType::UNIFORM_BUFFER,
            &[&b[0]],
        );
        write_buffers(
            device,
            self.set,
            1,
            vk::DescriptorType::STORAGE_BUFFER,
            &[&b[1], &b[2], &b[3], &b[4], &b[5]],
        );
        write_buffers(
            device,
            self.set,
            7,
            vk::DescriptorType::STORAGE_BUFFER,
            &[&b[6]],
        );
        let images: Vec<vk::DescriptorImageInfo> = (0..MAX_TEXTURES)
            .map(|i| vk::DescriptorImageInfo {
                sampler: self.sampler,
                image_view: self.textures[i.min(self.textures.len() - 1)].image.view,
                image_layout: vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL,
            })
            .collect();
        let write = vk::WriteDescriptorSet::default()
            .dst_set(self.set)
            .dst_binding(6)
            .descriptor_type(vk::DescriptorType::COMBINED_IMAGE_SAMPLER)
            .image_info(&images);
        unsafe { device.raw.update_descriptor_sets(&[write], &[]) };
        Ok(())
    }

    fn destroy(self, device: &Device) {
        unsafe {
            if self.pool != vk::DescriptorPool::null() {
                device.raw.destroy_descriptor_pool(self.pool, None);
            }
            if self.sampler != vk::Sampler::null() {
                device.raw.destroy_sampler(self.sampler, None);
            }
            device.raw.destroy_descriptor_set_layout(self.layout, None);
        }
        for t in self.textures.into_iter().rev() {
            t.destroy(device);
        }
        for b in self.buffers.into_iter().rev() {
            b.destroy(device);
        }
    }
}

// Zeroed records fill an empty list's one placeholder element (see `storage_buffer`).
impl Default for RtObject {
    fn default() -> Self {
        bytemuck::Zeroable::zeroed()
    }
}

impl Default for RtMaterial {
    fn default() -> Self {
        bytemuck::Zeroable::zeroed()
    }
}

/// A compute pipeline over set 0 (the scene) and `set1`, with the 64-byte push constants.
pub(super) struct Compute {
    set1_layout: vk::DescriptorSetLayout,
    layout: vk::PipelineLayout,
    pipeline: vk::Pipeline,
    pool: vk::DescriptorPool,
    set1: vk::DescriptorSet,
}

impl Compute {
    fn new(
        device: &Device,
        name: &str,
        spirv: &[u8],
        scene_layout: vk::DescriptorSetLayout,
        set1: &[vk::DescriptorSetLayoutBinding],
        pool_sizes: &[vk::DescriptorPoolSize],
    ) -> Result<Self> {
        let set1_layout = descriptors::layout(device, &format!("{name} set layout (set 1)"), set1)?;
        let push = [vk::PushConstantRange {
            stage_flags: vk::ShaderStageFlags::COMPUTE,
            offset: 0,
            size: std::mem::size_of::<Push>() as u32,
        }];
        let layout = match pipeline::layout(
            device,
            &format!("{name} pipeline layout"),
            &[scene_layout, set1_layout],
            &push,
        ) {
            Ok(l) => l,
            Err(e) => {
                unsafe { device.raw.destroy_descriptor_set_layout(set1_layout, None) };
                return Err(e);
            }
        };
        let mut me = Self {
            set1_layout,
            layout,
            pipeline: vk::Pipeline::null(),
            pool: vk::DescriptorPool::null(),
            set1: vk::DescriptorSet::null(),
        };
        let made = (|| -> Result<()> {
            let module = pipeline::shader_module(device, name, spirv)?;
            let stage = vk::PipelineShaderStageCreateInfo::default()
                .stage(vk::ShaderStageFlags::COMPUTE)
                .module(module)
                .name(c"main");
            let info = vk::ComputePipelineCreateInfo::default()
                .stage(stage)
                .layout(me.layout);
            let created = unsafe {
                device
                    .raw
                    .create_compute_pipelines(vk::PipelineCache::null(), &[info], None)
            };
            unsafe { device.raw.destroy_shader_module(module, None) };
            me.pipeline = created.map_err(|(_, r)| crate::vk::VkError {
                call: "vkCreateComputePipelines",
                result: r,
            })?[0];
            device.name(me.pipeline, name);
            me.pool = descriptors::pool(device, &format!("{name} descriptor pool"), 1, pool_sizes)?;
            me.set1 = descriptors::allocate(device, me.pool, &[me.set1_layout])?[0];
            Ok(())
        })();
        if let Err(e) = made {
            me.destroy(device);
            return Err(e);
        }
        Ok(me)
    }

    /// Binds the pipeline, both sets and the push constants, and dispatches `groups`.
    fn record(
        &self,
        device: &Device,
        cmd: vk::CommandBuffer,
        scene_set: vk::DescriptorSet,
        push: &Push,
        groups: [u32; 2],
    ) {
        unsafe {
            device
                .raw
                .cmd_bind_pipeline(cmd, vk::PipelineBindPoint::COMPUTE, self.pipeline);
            device.raw.cmd_bind_descriptor_sets(
                cmd,
                vk::PipelineBindPoint::COMPUTE,
                self.layout,
                0,
                &[scene_set, self.set1],
                &[],
            );
            device.raw.cmd_push_constants(
                cmd,
                self.layout,
                vk::ShaderStageFlags::COMPUTE,
                0,
                bytemuck::bytes_of(push),
            );
            device.raw.cmd_dispatch(cmd, groups[0], groups[1], 1);
        }
    }

    pub(super) fn destroy(self, device: &Device) {
        unsafe {
            if self.pool != vk::DescriptorPool::null() {
                device.raw.destroy_descriptor_pool(self.pool, None);
            }
            if self.pipeline != vk::Pipeline::null() {
                device.raw.destroy_pipeline(self.pipeline, None);
            }
            device.raw.destroy_pipeline_layout(self.layout, None);
            device
                .raw
                .destroy_descriptor_set_layout(self.set1_layout, None);
        }
    }
}

/// The `AA_*` code of trace.comp.
fn aa_code(aa: AaMode) -> u32 {
    match aa {
        AaMode::Fixed(Pattern::Centre) => 0,
        AaMode::Fixed(Pattern::Grid) => 1,
        AaMode::Fixed(Pattern::Random) => 2,
        AaMode::Fixed(Pattern::Poisson) => 3,
        AaMode::Fixed(Pattern::Jittered) => 4,
        AaMode::Adaptive => 5,
    }
}

fn push_constants(
    scene: &Scene,
    data: &SceneData,
    opts: &TraceOptions,
    size: [u32; 2],
) -> Result<Push, UserError> {
    let depth = opts.max_depth.unwrap_or(scene.max_depth);
    if depth == 0 || depth > crate::scene::MAX_TRACE_DEPTH {
        return Err(UserError::Message(format!(
            "max depth must be 1..={}",
            crate::scene::MAX_TRACE_DEPTH
        )));
    }
    Ok(Push {
        size_spp_seed: [size[0], size[1], opts.spp.max(1), opts.seed],
        mode: [
            aa_code(opts.aa),
            depth,
            opts.flags.0,
            data.objects.len() as u32,
        ],
        background_threshold: scene.background.extend(opts.threshold).into(),
        misc: [opts.naive_epsilon, 0.0, 0.0, 0.0],
        lens: [
            0.5 * scene.lens.aperture,
            scene.lens.focus_distance,
            scene.lens.shutter[0],
            scene.lens.shutter[1],
        ],
    })
}

/// The Poisson-disc table: [`POISSON_PATTERNS`] patterns of `spp` points by
/// [`crate::sampling::poisson_disc`] (dart throwing, exactly `spp` points, the minimum distance
/// relaxed from 0.8/√spp only when darts run out), seeded from `seed`.
fn poisson_table(spp: u32, seed: u32) -> Vec<[f32; 2]> {
    let mut rng = Rng::new(seed as u64, 0x9015_5011);
    (0..POISSON_PATTERNS)
        .flat_map(|_| poisson_disc(spp, &mut rng).points)
        .collect()
}

/// Ray-traces `scene` at `width`×`height`; with `timings`, the GPU time of the "trace" pass.
pub fn render(
    device: &Device,
    scene: &Scene,
    width: u32,
    height: u32,
    opts: &TraceOptions,
    timings: bool,
) -> Result<Rendered> {
    render_with_stats(device, scene, width, height, opts, timings).map(|(r, _)| r)
}

/// [`render`], and the shader's ray counters.
pub fn render_with_stats(
    device: &Device,
    scene: &Scene,
    width: u32,
    height: u32,
    opts: &TraceOptions,
    timings: bool,
) -> Result<(Rendered, TraceStats)> {
    trace_with(device, scene, width, height, opts, timings, 1).map(|(r, _, stats)| (r, stats))
}

/// Traces the same frame `frames` times with one setup, for the benchmark: the GPU times of
/// every frame, and the ray counters of the last.
pub fn trace_frames(
    device: &Device,
    scene: &Scene,
    width: u32,
    height: u32,
    opts: &TraceOptions,
    frames: u32,
) -> Result<(Vec<crate::vk::query::FrameTiming>, TraceStats)> {
    trace_with(device, scene, width, height, opts, true, frames.max(1)).map(|(_, all, stats)| (all, stats))
}

fn trace_with(
    device: &Device,
    scene: &Scene,
    width: u32,
    height: u32,
    opts: &TraceOptions,
    timings: bool,
    frames: u32,
) -> Result<(Rendered, Vec<crate::vk::query::FrameTiming>, TraceStats)> {
    let tracer = crate::raytrace::tracer::Tracer::new(device)?;
    let result = tracer.trace(device, scene, width, height, opts, timings, frames);
    tracer.destroy(device);
    result
}

/// Whether the device can write the trace's storage image (checked before any pipeline).
pub(super) fn check_trace_format(device: &Device) -> Result<()> {
    let props = unsafe {
        device
            .instance
            .raw
            .get_physical_device_format_properties(device.physical, TRACE_FORMAT)
    };
    if !props
        .optimal_tiling_features
        .contains(vk::FormatFeatureFlags::STORAGE_IMAGE)
    {
        return Err(UserError::Message(format!(
            "device {:?} cannot write {TRACE_FORMAT:?} storage images (needed for --method raytrace)",
            device.name_string()
        ))
        .into());
    }
    Ok(())
}

/// Traces `scene` with `compute`, a trace pipeline made on a [`scene_layout`].
#[allow(clippy::too_many_arguments)]
pub(super) fn trace_scene(
    device: &Device,
    compute: &Compute,
    scene: &Scene,
    width: u32,
    height: u32,
    opts: &TraceOptions,
    timings: bool,
    frames: u32,
) -> Result<(Rendered, Vec<crate::vk::query::FrameTiming>, TraceStats)> {
    let data = SceneData::new(scene, &mut TextureBudget::for_device(device))?;
    let push = push_constants(scene, &data, opts, [width, height])?;
    let poisson = if opts.aa == AaMode::Fixed(Pattern::Poisson) {
        poisson_table(opts.spp.max(1), opts.seed)
    } else {
        Vec::new()
    };

    let gpu_scene = GpuTraceScene::new(device, scene, &data, width as f64 / height as f64)?;
    let result = trace_image(
        device,
        &gpu_scene,
        compute,
        &push,
        &poisson,
        vk::Extent2D { width, height },
        timings,
        frames,
    );
    gpu_scene.destroy(device);
    result
}

fn trace_image(
    device: &Device,
    scene: &GpuTraceScene,
    compute: &Compute,
    push: &Push,
    poisson: &[[f32; 2]],
    extent: vk::Extent2D,
    timings: bool,
    frames: u32,
) -> Result<(Rendered, Vec<crate::vk::query::FrameTiming>, TraceStats)> {
    let usage = vk::ImageUsageFlags::STORAGE | vk::ImageUsageFlags::TRANSFER_SRC;
    let target = Image::new(
        device,
        &ImageDesc::new("ray-trace target", TRACE_FORMAT, extent, usage),
    )?;
    let mut buffers: Vec<Buffer> = Vec::new();
    let mut images: Vec<Image> = Vec::new();
    let result = (|| {
        buffers.push(storage_buffer(device, "poisson patterns", poisson)?);
        let mut stats = Buffer::new(
            device,
            "ray-trace stats",
            16,
            vk::BufferUsageFlags::STORAGE_BUFFER,
            MemoryLocation::GpuToCpu,
        )?;
        stats.write(0, &[0u32; 4]);
        buffers.push(stats);
        let size = extent.width as u64 * extent.height as u64 * 4;
        buffers.push(Buffer::new(
            device,
            "ray-trace readback",
            size,
            vk::BufferUsageFlags::TRANSFER_DST,
            MemoryLocation::GpuToCpu,
        )?);
        let (poisson, stats) = (&buffers[0], &buffers[1]);

        // The accumulation image is only read when accumulating (the window); one texel here.
        let accum = Image::new(
            device,
            &ImageDesc::new("ray-trace accumulation (unused)", ACCUM_FORMAT, vk::Extent2D { width: 1, height: 1 }, vk::ImageUsageFlags::STORAGE),
        )?;
        bind_images(device, compute.set1, target.view, accum.view);
        images.push(accum);
        write_buffers(
            device,
            compute.set1,
            1,
            vk::DescriptorType::STORAGE_BUFFER,
            &[poisson, stats],
        );

        let mut timer = if timings {
            Some(PassTimer::new(device, "ray-trace timer", 1)?)
        } else {
            None
        };
        let mut all_times = Vec::new();
        let mut outcome = Ok(());
        for _ in 0..frames {
            let start = std::time::Instant::now();
            // The counters count one frame; the previous frame's fence has signalled.
            buffers[1].write(0, &[0u32; 4]);
            let (stats, readback) = (&buffers[1], &buffers[2]);
            let recorded = commands::one_shot(device, |cmd| {
                if let Some(t) = &mut timer {
                    t.reset(device, cmd);
                }
                for image in [&target, &images[0]] {
                    transition(
                        device,
                        cmd,
                        image.raw,
                        image.full_range(),
                        Transition {
                            old: vk::ImageLayout::UNDEFINED,
                            new: vk::ImageLayout::GENERAL,
                            src_stage: vk::PipelineStageFlags::TOP_OF_PIPE,
                            src_access: vk::AccessFlags::empty(),
                            dst_stage: vk::PipelineStageFlags::COMPUTE_SHADER,
                            dst_access: vk::AccessFlags::SHADER_WRITE,
                        },
                    );
                }
                if let Some(t) = &mut timer {
                    t.begin(device, cmd, "trace");
                }
                compute.record(
                    device,
                    cmd,
                    scene.set,
                    push,
                    [extent.width.div_ceil(8), extent.height.div_ceil(8)],
                );
                if let Some(t) = &mut timer {
                    t.end(device, cmd);
                }
                transition(
                    device,
                    cmd,
                    target.raw,
                    target.full_range(),
                    Transition {
                        old: vk::ImageLayout::GENERAL,
                        new: vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
                        src_stage: vk::PipelineStageFlags::COMPUTE_SHADER,
                        src_access: vk::AccessFlags::SHADER_WRITE,
                        dst_stage: vk::PipelineStageFlags::TRANSFER,
                        dst_access: vk::AccessFlags::TRANSFER_READ,
                    },
                );
                crate::vk::buffer::host_read_barrier(device, cmd, stats, vk::PipelineStageFlags::COMPUTE_SHADER, vk::AccessFlags::SHADER_WRITE);
                record_readback(device, cmd, target.raw, extent, readback);
            });
            let times = match (&recorded, &timer) {
                (Ok(()), Some(t)) => t.read(device),
                _ => Ok(Vec::new()),
            };
            match recorded.and_then(|()| times) {
                Ok(passes) => all_times.push(crate::vk::query::FrameTiming {
                    passes,
                    wall_ms: start.elapsed().as_secs_f64() * 1e3,
                }),
                Err(e) => {
                    outcome = Err(e);
                    break;
                }
            }
        }
        if let Some(t) = timer {
            t.destroy(device);
        }
        outcome?;
        let (stats, readback) = (&buffers[1], &buffers[2]);
        let counters: [u32; 4] = *bytemuck::from_bytes(&stats.mapped_ref()[..16]);
        let stats = TraceStats {
            camera_rays: counters[0] as u64,
            all_rays: counters[1] as u64,
        };
        Ok((
            Rendered {
                image: read_pixels(readback, extent),
                timings: all_times.last().map(|f| f.passes.clone()).unwrap_or_default(),
            },
            all_times,
            stats,
        ))
    })();
    for b in buffers.into_iter().rev() {
        b.destroy(device);
    }
    for i in images.into_iter().rev() {
        i.destroy(device);
    }
    target.destroy(device);
    result
}

/// The running sums of progressive accumulation: rgb the sum of the samples, a their count.
pub const ACCUM_FORMAT: vk::Format = vk::Format::R32G32B32A32_SFLOAT;

/// The trace pipeline: set 0 the scene, set 1 the output image (0), the Poisson table (1), the
/// ray counters (2) and the accumulation image (3).
pub(super) fn trace_compute(device: &Device, scene_layout: vk::DescriptorSetLayout) -> Result<Compute> {
    let image = |i| descriptors::binding(i, vk::DescriptorType::STORAGE_IMAGE, vk::ShaderStageFlags::COMPUTE);
    Compute::new(
        device,
        "raytrace/trace.comp",
        crate::shaders::RAYTRACE_TRACE_COMP,
        scene_layout,
        &[image(0), storage(1), storage(2), image(3)],
        &[
            vk::DescriptorPoolSize { ty: vk::DescriptorType::STORAGE_IMAGE, descriptor_count: 2 },
            vk::DescriptorPoolSize { ty: vk::DescriptorType::STORAGE_BUFFER, descriptor_count: 2 },
        ],
    )
}

/// Points set 1's two storage images (both in GENERAL) at `output` and `accum`.
fn bind_images(device: &Device, set1: vk::DescriptorSet, output: vk::ImageView, accum: vk::ImageView) {
    let info = |view| [vk::DescriptorImageInfo { sampler: vk::Sampler::null(), image_view: view, image_layout: vk::ImageLayout::GENERAL }];
    let (out_info, accum_info) = (info(output), info(accum));
    let writes = [
        vk::WriteDescriptorSet::default()
            .dst_set(set1)
            .dst_binding(0)
            .descriptor_type(vk::DescriptorType::STORAGE_IMAGE)
            .image_info(&out_info),
        vk::WriteDescriptorSet::default()
            .dst_set(set1)
            .dst_binding(3)
            .descriptor_type(vk::DescriptorType::STORAGE_IMAGE)
            .image_info(&accum_info),
    ];
    unsafe { device.raw.update_descriptor_sets(&writes, &[]) };
}

/// The GPU's closest hits of `rays` in `scene` (its objects, in order), with the shape variants
/// of `flags` ([`TraceFlags::NAIVE_SPHERE`]): the compute path the intersection tests compare
/// with the f64 reference. A miss has `t = -1` and `object = u32::MAX`.
pub fn trace_rays(
    device: &Device,
    scene: &Scene,
    rays: &[GpuRay],
    flags: TraceFlags,
) -> Result<Vec<GpuHit>> {
    let data = SceneData::new(scene, &mut TextureBudget::for_device(device))?;
    let opts = TraceOptions {
        flags,
        ..TraceOptions::default()
    };
    let push = push_constants(scene, &data, &opts, [rays.len() as u32, 1])?;
    let gpu_scene = GpuTraceScene::new(device, scene, &data, 1.0)?;
    let result = (|| {
        let compute = Compute::new(
            device,
            "raytrace/rays.comp",
            crate::shaders::RAYTRACE_RAYS_COMP,
            gpu_scene.layout,
            &[storage(0), storage(1)],
            &[vk::DescriptorPoolSize {
                ty: vk::DescriptorType::STORAGE_BUFFER,
                descriptor_count: 2,
            }],
        )?;
        let r = trace_batch(device, &gpu_scene, &compute, &push, rays);
        compute.destroy(device);
        r
    })();
    gpu_scene.destroy(device);
    result
}

fn trace_batch(
    device: &Device,
    scene: &GpuTraceScene,
    compute: &Compute,
    push: &Push,
    rays: &[GpuRay],
) -> Result<Vec<GpuHit>> {
    let packed: Vec<[f32; 8]> = rays
        .iter()
        .map(|r| {
            [
                r.origin.x, r.origin.y, r.origin.z, r.t_min, r.dir.x, r.dir.y, r.dir.z, r.t_max,
            ]
        })
        .collect();
    let input = storage_buffer(device, "rays", &packed)?;
    let size = (rays.len().max(1) * 32) as u64;
    let output = match Buffer::new(
        device,
        "hits",
        size,
        vk::BufferUsageFlags::STORAGE_BUFFER,
        MemoryLocation::GpuToCpu,
    ) {
        Ok(b) => b,
        Err(e) => {
            input.destroy(device);
            return Err(e);
        }
    };
    write_buffers(
        device,
        compute.set1,
        0,
        vk::DescriptorType::STORAGE_BUFFER,
        &[&input, &output],
    );
    let recorded = commands::one_shot(device, |cmd| {
        compute.record(
            device,
            cmd,
            scene.set,
            push,
            [(rays.len() as u32).div_ceil(64), 1],
        );
        crate::vk::buffer::host_read_barrier(device, cmd, &output, vk::PipelineStageFlags::COMPUTE_SHADER, vk::AccessFlags::SHADER_WRITE);
    });
    let hits = recorded.map(|()| {
        let words: &[[u32; 8]] = bytemuck::cast_slice(&output.mapped_ref()[..rays.len() * 32]);
        words
            .iter()
            .map(|w| GpuHit {
                t: f32::from_bits(w[3]),
                normal: Vec3::new(
                    f32::from_bits(w[0]),
                    f32::from_bits(w[1]),
                    f32::from_bits(w[2]),
                ),
                object: w[4],
            })
            .collect()
    });
    output.destroy(device);
    input.destroy(device);
    Ok(hits?)
}

/// The ray tracer kept alive for the window: its scene and pipeline stay, and each frame traces
/// `spp` more samples per pixel, adds them to an accumulation image, and writes the running mean
/// into the frame's swapchain image. Nothing is allocated per frame: the images are made when the
/// size changes, and the camera is written in command order with vkCmdUpdateBuffer, so frames in
/// flight never race on it.
pub struct Progressive {
    scene: GpuTraceScene,
    compute: Compute,
    buffers: Vec<Buffer>,
    /// (output, accumulation), for the current size.
    images: Option<(Image, Image)>,
    extent: vk::Extent2D,
    push: Push,
    base_seed: u32,
    /// Frames accumulated since the last reset.
    pub frames: u32,
    /// The camera the accumulated frames were traced with.
    camera: Option<crate::camera::Camera>,
}

impl Progressive {
    pub fn new(device: &Device, scene: &Scene, opts: &TraceOptions) -> Result<Self> {
        let data = SceneData::new(scene, &mut TextureBudget::for_device(device))?;
        let push = push_constants(scene, &data, opts, [1, 1])?;
        let poisson = if opts.aa == AaMode::Fixed(Pattern::Poisson) { poisson_table(opts.spp.max(1), opts.seed) } else { Vec::new() };
        let gpu_scene = GpuTraceScene::new(device, scene, &data, scene.width as f64 / scene.height as f64)?;
        let compute = match trace_compute(device, gpu_scene.layout) {
            Ok(c) => c,
            Err(e) => {
                gpu_scene.destroy(device);
                return Err(e);
            }
        };
        let mut me = Self {
            scene: gpu_scene,
            compute,
            buffers: Vec::new(),
            images: None,
            extent: vk::Extent2D::default(),
            push,
            base_seed: opts.seed,
            frames: 0,
            camera: None,
        };
        let made = (|| -> Result<()> {
            me.buffers.push(storage_buffer(device, "progressive poisson patterns", &poisson)?);
            let stats = Buffer::new(device, "progressive ray counters", 16, vk::BufferUsageFlags::STORAGE_BUFFER, MemoryLocation::GpuToCpu)?;
            me.buffers.push(stats);
            write_buffers(device, me.compute.set1, 1, vk::DescriptorType::STORAGE_BUFFER, &[&me.buffers[0], &me.buffers[1]]);
            Ok(())
        })();
        if let Err(e) = made {
            me.destroy(device);
            return Err(e);
        }
        Ok(me)
    }

    /// Makes the images for `extent` (the device must be idle: the old ones may be in use).
    pub fn resize(&mut self, device: &Device, extent: vk::Extent2D) -> Result<()> {
        if let Some((o, a)) = self.images.take() {
            o.destroy(device);
            a.destroy(device);
        }
        let storage = vk::ImageUsageFlags::STORAGE;
        let output = Image::new(device, &ImageDesc::new("progressive output", TRACE_FORMAT, extent, storage | vk::ImageUsageFlags::TRANSFER_SRC))?;
        let accum = match Image::new(device, &ImageDesc::new("progressive accumulation", ACCUM_FORMAT, extent, storage)) {
            Ok(a) => a,
            Err(e) => {
                output.destroy(device);
                return Err(e);
            }
        };
        let layouts = commands::one_shot(device, |cmd| {
            for image in [&output, &accum] {
                transition(device, cmd, image.raw, image.full_range(), Transition {
                    old: vk::ImageLayout::UNDEFINED,
                    new: vk::ImageLayout::GENERAL,
                    src_stage: vk::PipelineStageFlags::TOP_OF_PIPE,
                    src_access: vk::AccessFlags::empty(),
                    dst_stage: vk::PipelineStageFlags::COMPUTE_SHADER,
                    dst_access: vk::AccessFlags::SHADER_READ | vk::AccessFlags::SHADER_WRITE,
                });
            }
        });
        bind_images(device, self.compute.set1, output.view, accum.view);
        self.images = Some((output, accum));
        self.extent = extent;
        self.push.size_spp_seed[0] = extent.width;
        self.push.size_spp_seed[1] = extent.height;
        self.frames = 0;
        layouts
    }

    /// Records one frame: the camera (restarting the accumulation when it moved), the trace,
    /// and the copy of the mean into `target` (a swapchain image just acquired, left in
    /// PRESENT_SRC_KHR). The submission must wait for the acquisition at TRANSFER or earlier.
    #[allow(clippy::too_many_arguments)]
    pub fn record(
        &mut self,
        device: &Device,
        cmd: vk::CommandBuffer,
        scene: &Scene,
        camera: &crate::camera::Camera,
        target: vk::Image,
        target_is_bgra: bool,
        timer: Option<&mut PassTimer>,
    ) {
        let Some((output, _)) = &self.images else { return };
        let d = &device.raw;
        if self.camera.as_ref() != Some(camera) {
            self.frames = 0;
            self.camera = Some(camera.clone());
        }
        let aspect = self.extent.width as f64 / self.extent.height.max(1) as f64;
        let uniforms = FrameUniforms::new(scene, camera, aspect, true);
        let memory = |src_stage, src_access, dst_stage, dst_access| unsafe {
            let barrier = vk::MemoryBarrier::default().src_access_mask(src_access).dst_access_mask(dst_access);
            d.cmd_pipeline_barrier(cmd, src_stage, dst_stage, vk::DependencyFlags::empty(), &[barrier], &[], &[]);
        };
        // The previous frame's trace read the uniforms and wrote the images, and its copy read
        // the output: all of it before this frame writes them again.
        memory(
            vk::PipelineStageFlags::COMPUTE_SHADER | vk::PipelineStageFlags::TRANSFER,
            vk::AccessFlags::SHADER_WRITE,
            vk::PipelineStageFlags::TRANSFER | vk::PipelineStageFlags::COMPUTE_SHADER,
            vk::AccessFlags::TRANSFER_WRITE | vk::AccessFlags::SHADER_READ | vk::AccessFlags::SHADER_WRITE,
        );
        unsafe { d.cmd_update_buffer(cmd, self.scene.buffers[0].raw, 0, bytemuck::bytes_of(&uniforms)) };
        memory(
            vk::PipelineStageFlags::TRANSFER,
            vk::AccessFlags::TRANSFER_WRITE,
            vk::PipelineStageFlags::COMPUTE_SHADER,
            vk::AccessFlags::UNIFORM_READ,
        );

        let mut push = self.push;
        push.size_spp_seed[3] = self.base_seed.wrapping_add(self.frames.wrapping_mul(0x9E37_79B9));
        push.misc[1] = self.frames as f32;
        push.misc[2] = if target_is_bgra { 1.0 } else { 0.0 };
        push.misc[3] = 1.0;
        let groups = [self.extent.width.div_ceil(8), self.extent.height.div_ceil(8)];
        let mut timer = timer;
        if let Some(t) = timer.as_deref_mut() {
            t.begin(device, cmd, "trace");
        }
        self.compute.record(device, cmd, self.scene.set, &push, groups);
        if let Some(t) = timer.as_deref_mut() {
            t.end(device, cmd);
        }
        let range = crate::vk::image::COLOR_RANGE;
        // The trace's writes before the copy reads them, in the layout copies want.
        transition(device, cmd, output.raw, range, Transition {
            old: vk::ImageLayout::GENERAL,
            new: vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
            src_stage: vk::PipelineStageFlags::COMPUTE_SHADER,
            src_access: vk::AccessFlags::SHADER_WRITE,
            dst_stage: vk::PipelineStageFlags::TRANSFER,
            dst_access: vk::AccessFlags::TRANSFER_READ,
        });
        transition(device, cmd, target, range, Transition {
            old: vk::ImageLayout::UNDEFINED,
            new: vk::ImageLayout::TRANSFER_DST_OPTIMAL,
            src_stage: vk::PipelineStageFlags::TRANSFER,
            src_access: vk::AccessFlags::empty(),
            dst_stage: vk::PipelineStageFlags::TRANSFER,
            dst_access: vk::AccessFlags::TRANSFER_WRITE,
        });
        let layers = crate::vk::image::color_layers(0);
        let copy = vk::ImageCopy::default()
            .src_subresource(layers)
            .dst_subresource(layers)
            .extent(vk::Extent3D { width: self.extent.width, height: self.extent.height, depth: 1 });
        // A bit-for-bit copy: the shader already encoded sRGB and ordered the channels.
        unsafe {
            d.cmd_copy_image(cmd, output.raw, vk::ImageLayout::TRANSFER_SRC_OPTIMAL, target, vk::ImageLayout::TRANSFER_DST_OPTIMAL, &[copy])
        };
        // Back to GENERAL for the next frame's trace (its first barrier orders the copy first).
        transition(device, cmd, output.raw, range, Transition {
            old: vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
            new: vk::ImageLayout::GENERAL,
            src_stage: vk::PipelineStageFlags::TRANSFER,
            src_access: vk::AccessFlags::empty(),
            dst_stage: vk::PipelineStageFlags::COMPUTE_SHADER,
            dst_access: vk::AccessFlags::SHADER_WRITE,
        });
        transition(device, cmd, target, range, Transition {
            old: vk::ImageLayout::TRANSFER_DST_OPTIMAL,
            new: vk::ImageLayout::PRESENT_SRC_KHR,
            src_stage: vk::PipelineStageFlags::TRANSFER,
            src_access: vk::AccessFlags::TRANSFER_WRITE,
            dst_stage: vk::PipelineStageFlags::BOTTOM_OF_PIPE,
            dst_access: vk::AccessFlags::empty(),
        });
        self.frames += 1;
    }

    pub fn destroy(self, device: &Device) {
        if let Some((o, a)) = self.images {
            o.destroy(device);
            a.destroy(device);
        }
        for b in self.buffers.into_iter().rev() {
            b.destroy(device);
        }
        self.compute.destroy(device);
        self.scene.destroy(device);
    }
}
