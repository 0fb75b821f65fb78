//! A scene's resources on the GPU, made only for what the scene uses: each distinct mesh once, in
//! a few shared vertex / index buffers (src/raster/mesh_buffers.rs), one texture per distinct image file, one uniform slice and descriptor
//! set per material, and a 1×1 white texture only if some material has none.

use std::cell::Cell;
use std::collections::{HashMap, HashSet};

use anyhow::Result;
use glam::{Mat4, Vec3};
use gpu_allocator::MemoryLocation;

use crate::error::UserError;
use crate::filtering::SamplerDesc;
use crate::geometry::mesh::MeshData;
use crate::geometry::obj::{self, ObjFile};
use crate::geometry::transform::{model_matrix, normal_matrix};
use crate::geometry::wavefront;
use crate::gpu::texture::{self, Texture};
use crate::limits::{Budget, FileKind, ImageUse};
use crate::raster::cull::{closed_outward, object_box, Bounds, Cull, CullView};
use crate::raster::lod::{self, Chain, Level};
pub use crate::raster::mesh_buffers::GpuMesh;
use crate::raster::mesh_buffers::{self, MeshBlock};
use crate::raster::specialize::{MaterialConstants, PipelineKey};
use crate::raster::tessellate::{self, Plan, ViewBound};
use crate::scene::mtl::MtlMaterials;
use crate::scene::{Material, Object, Scene, Shape};
use crate::shading::Surface;
use crate::vk::guard::{destroy_in_order, Guard};
use crate::vk::record::RenderPass;
use crate::vk::types as vk;
use crate::vk::{descriptors, Buffer, Device};

use crate::abi::MaterialUniform;
pub use crate::abi::{DrawPush, ObjectPush};

impl ObjectPush {
    pub fn new(model: Mat4) -> Self {
        let n = normal_matrix(&model);
        let col = |v: Vec3| [v.x, v.y, v.z, 0.0];
        let mirrored = model.determinant() < 0.0;
        Self {
            model: model.to_cols_array_2d(),
            normal_cols: [col(n.x_axis), col(n.y_axis), col(n.z_axis)],
            mirrored: mirrored as u32,
            pad: [0; 3],
        }
    }
}

pub struct Draw {
    pub mesh: usize,
    pub material: usize,
    /// Its pipeline variant unculled (`cull` is `Cull::None`; [`Draw::key`] chooses it per frame).
    pub pipeline: PipelineKey,
    /// The world box of a closed, outward-wound mesh that is not displaced: where the eye is
    /// outside it, its inside faces are culled (src/raster/cull.rs). None for every other draw.
    pub closed_bounds: Option<Bounds>,
    /// The world box of every level of its mesh, for view-frustum culling
    /// (src/raster/frustum.rs); None for a displaced draw (the tessellator moves its surface
    /// beyond the mesh) or an empty mesh: never culled.
    pub bounds: Option<Bounds>,
    /// Its record in the instance buffer (src/raster/instances.rs); the shadow pass pushes its
    /// model matrix.
    pub push: ObjectPush,
    /// The procedural shape whose level of detail is chosen per frame; None for a mesh of one level.
    pub lod: Option<Shape>,
    /// The index into its mesh's `levels` this frame draws ([`GpuScene::select_levels`]).
    pub level: Cell<usize>,
}

impl Draw {
    /// The pipeline variant for this frame's `view` (which decides the culling).
    pub fn key(&self, view: &CullView) -> PipelineKey {
        PipelineKey { cull: view.cull(self.closed_bounds.as_ref(), self.push.mirrored != 0), ..self.pipeline }
    }

    /// Every variant a frame may use: unculled, and for a closed mesh its culled one too.
    fn keys(&self) -> impl Iterator<Item = PipelineKey> {
        let culled = self.closed_bounds.map(|_| PipelineKey {
            cull: if self.push.mirrored != 0 { Cull::Front } else { Cull::Back },
            ..self.pipeline
        });
        std::iter::once(self.pipeline).chain(culled)
    }
}

pub struct GpuScene {
    /// The buffers the meshes share (src/raster/mesh_buffers.rs).
    pub blocks: Vec<MeshBlock>,
    pub meshes: Vec<GpuMesh>,
    pub draws: Vec<Draw>,
    /// The error bound, in pixels, the draws' levels are chosen by each frame.
    pub max_error_px: f32,
    pub material_sets: Vec<vk::DescriptorSet>,
    pub background: Vec3,
    /// Every draw's object record, read at the instance's index (src/raster/instances.rs).
    pub instances: Buffer,
    material_buffer: Buffer,
    pool: vk::DescriptorPool,
    textures: Vec<Texture>,
}

destroy_in_order!(
    GpuScene { pool, material_buffer, textures, instances, blocks }
    // The sets go with their pool.
    without { meshes, draws, max_error_px, material_sets, background }
);

/// Where `m`'s shading normal comes from, as the shader decided it from the material block
/// before it was a constant: a bump map of scale 0 bends nothing, and bump mapping wins over a
/// normal map.
fn surface_of(m: &Material) -> Surface {
    match (&m.bump, &m.normal_map) {
        (Some((_, scale)), _) if *scale != 0.0 => Surface::Bump,
        (_, Some(_)) => Surface::NormalMap,
        _ => Surface::Interpolated,
    }
}

/// The meshes an object draws, each with its label (objects with equal labels share the mesh)
/// and its material: a procedural shape tessellated for `view` (src/raster/tessellate.rs), an OBJ, or,
/// for a mesh object without `material`, one part per MTL material of its OBJ (the MTL
/// materials are appended to `materials`, once per file). `objs`: the scene's OBJ files, loaded.
#[allow(clippy::too_many_arguments)]
fn object_meshes(
    scene: &Scene,
    index: usize,
    object: &Object,
    model: &Mat4,
    view: &ViewBound,
    objs: &HashMap<(&str, bool), ObjFile>,
    mtl: &mut MtlMaterials,
) -> Result<Vec<(String, MeshData, usize)>, UserError> {
    let Shape::Mesh { path } = &object.shape else {
        let (label, data) = tessellate::shape_mesh(&object.shape, model, view)
            .map_err(|e| UserError::Message(format!("{}: object {}: {e}", scene.origin, index + 1)))?
            .expect("every shape but Mesh is procedural");
        return Ok(vec![(label, data, object.material)]);
    };
    let name = scene.source.describe(path);
    let file = &objs[&(path.as_str(), object.use_mtl)];
    if !object.use_mtl {
        return Ok(vec![(name, file.merged(), object.material)]);
    }
    let materials = mtl.of_parts(scene, path, file, object.material);
    Ok(file
        .parts
        .iter()
        .zip(materials)
        .map(|((id, data), material)| match *id {
            Some(i) => (format!("{name} [{}]", wavefront::show(&file.materials[i].name)), data.clone(), material),
            None => (name.clone(), data.clone(), material),
        })
        .collect())
}

/// A mesh on the CPU: its label, its vertices and indices, and the levels a draw chooses from.
struct CpuMesh {
    label: String,
    data: MeshData,
    levels: Vec<Level>,
}

impl CpuMesh {
    /// A mesh drawn whole, as its one level.
    fn whole(label: String, data: MeshData) -> Self {
        let level = Level {
            plan: Plan::Fixed,
            first_index: 0,
            index_count: data.indices.len() as u32,
            vertex_offset: 0,
            vertex_count: data.vertices.len() as u32,
        };
        Self { label, data, levels: vec![level] }
    }
}

/// For each draw with a level of detail, the coarsest of its mesh's levels that keeps the
/// shape within `view`'s bound (one `plan` per draw: no allocation, called per frame).
/// Returns whether some draw's level changed (the shadow maps drawn with the old ones are stale).
fn select<'a>(draws: &[Draw], levels_of: impl Fn(usize) -> &'a [Level], view: &ViewBound) -> bool {
    let mut changed = false;
    for d in draws {
        if let Some(shape) = &d.lod {
            let model = Mat4::from_cols_array_2d(&d.push.model);
            let level = lod::level_for(levels_of(d.mesh), shape, &model, view);
            changed |= d.level.replace(level) != level;
        }
    }
    changed
}

/// MikkTSpace tangents for each level on its own: over the whole chain it would weld the
/// levels' shared corners and average their tangents, so a level's would differ from the same
/// cut made alone. False when some level cannot have them.
fn level_tangents(mesh: &mut MeshData, levels: &[Level]) -> bool {
    if levels.len() == 1 && levels[0].vertex_count as usize == mesh.vertices.len() {
        return mesh.generate_tangents();
    }
    levels.iter().all(|l| {
        let mut part = level_part(mesh, l);
        let ok = part.generate_tangents();
        let v0 = l.vertex_offset as usize;
        mesh.vertices[v0..v0 + l.vertex_count as usize].copy_from_slice(&part.vertices);
        ok
    })
}

/// One level of `mesh` as a mesh of its own.
fn level_part(mesh: &MeshData, l: &Level) -> MeshData {
    let (v0, i0) = (l.vertex_offset as usize, l.first_index as usize);
    MeshData {
        vertices: mesh.vertices[v0..v0 + l.vertex_count as usize].to_vec(),
        indices: mesh.indices[i0..i0 + l.index_count as usize].to_vec(),
    }
}

/// Whether every level of `mesh` is closed and outward ([`closed_outward`] level by level:
/// welding across levels would join corners that are close but not equal inconsistently).
fn levels_closed(mesh: &MeshData, levels: &[Level]) -> bool {
    if levels.len() == 1 && levels[0].vertex_count as usize == mesh.vertices.len() {
        return closed_outward(mesh);
    }
    levels.iter().all(|l| closed_outward(&level_part(mesh, l)))
}

/// Sorts `draws` so that the objects an instanced draw (src/raster/instances.rs) may join are
/// neighbours: by what they draw (variant, material, mesh), the groups in the order of their
/// first object (two coplanar quads keep their order: tests/raster_depth.rs), then by level and
/// scene order.
fn order(draws: &mut Vec<Draw>) {
    let group = |d: &Draw| (d.pipeline, d.material, d.mesh);
    // The rank of each group: its first draw's index (a sort, not a map: the keys are Ord).
    let mut by_group: Vec<usize> = (0..draws.len()).collect();
    by_group.sort_by_key(|&i| (group(&draws[i]), i));
    let mut first = vec![0; draws.len()];
    for (n, &i) in by_group.iter().enumerate() {
        first[i] = match n.checked_sub(1).map(|p| by_group[p]) {
            Some(p) if group(&draws[p]) == group(&draws[i]) => first[p],
            _ => i,
        };
    }
    let mut keyed: Vec<(usize, usize, usize, Draw)> =
        std::mem::take(draws).into_iter().enumerate().map(|(i, d)| (first[i], d.level.get(), i, d)).collect();
    keyed.sort_by_key(|(group, level, i, _)| (*group, *level, *i));
    draws.extend(keyed.into_iter().map(|(.., d)| d));
}

/// The object records mesh.vert reads: every draw's, in the draws' order (record i for draw i).
fn object_records(device: &Device, draws: &[Draw]) -> Result<Buffer> {
    let records: Vec<ObjectPush> = draws.iter().map(|d| d.push).collect();
    Buffer::device_local_with(device, "object records", vk::BufferUsageFlags::STORAGE_BUFFER, &records)
}

/// Everything a scene needs from its files, read and checked on the CPU before any GPU object
/// exists, so that bad input leaves nothing to clean up.
pub struct SceneData {
    meshes: Vec<CpuMesh>,
    draws: Vec<Draw>,
    /// The scene's materials, then those of the MTL files its meshes use.
    materials: Vec<Material>,
    /// One texture per (file, format): colour textures are sRGB, height maps data.
    texture_keys: Vec<(String, vk::Format)>,
    images: Vec<image::RgbaImage>,
    needs_white: bool,
    /// The error bound the levels are chosen by: `--max-error`, or the coarser one the
    /// triangle budget forced at load.
    max_error_px: f32,
}

impl SceneData {
    /// `view`: the camera and image the procedural shapes are tessellated for, within
    /// `budget.triangles` (a finer bound is coarsened to fit, with a warning); the textures are
    /// charged to `budget.textures`.
    /// `levels_of_detail`: make each procedural shape's chain of levels (the window); without,
    /// only the cuts the first camera needs.
    pub fn load(
        scene: &Scene,
        view: &ViewBound,
        levels_of_detail: bool,
        budget: &mut Budget,
    ) -> Result<Self, UserError> {
        // Each OBJ file once (with or without its MTL materials), however many objects draw it.
        let mut objs: HashMap<(&str, bool), ObjFile> = HashMap::new();
        let mut mesh_triangles = 0u64;
        let mut shapes = Vec::new();
        for object in &scene.objects {
            let model = model_matrix(object.translate, object.rotate, object.scale);
            let Shape::Mesh { path } = &object.shape else {
                shapes.push((&object.shape, model));
                continue;
            };
            let file = match objs.entry((path.as_str(), object.use_mtl)) {
                std::collections::hash_map::Entry::Occupied(e) => e.into_mut(),
                std::collections::hash_map::Entry::Vacant(e) => {
                    e.insert(obj::load_obj_parts(&scene.source, path, object.use_mtl)?)
                }
            };
            mesh_triangles += file.parts.iter().map(|(_, p)| p.triangle_count() as u64).sum::<u64>();
        }
        // The whole frame's triangles are counted before any shape is tessellated.
        let view = &tessellate::fit_budget(&shapes, mesh_triangles, view, budget.triangles)
            .map_err(|e| UserError::Message(format!("{}: {e}", scene.origin)))?;
        // The levels of detail are memory made here, so they too stay within the budget.
        let chained: Vec<&Shape> = shapes.iter().map(|(s, _)| *s).collect();
        let finest = lod::finest_within(&chained, budget.triangles);

        let mut mesh_index: HashMap<String, usize> = HashMap::new();
        let mut cpu_meshes: Vec<CpuMesh> = Vec::new();
        let mut chains: HashMap<usize, Chain> = HashMap::new();
        let mut draws = Vec::new();
        let mut mtl = MtlMaterials::new(scene);
        for (index, object) in scene.objects.iter().enumerate() {
            let model = model_matrix(object.translate, object.rotate, object.scale);
            let parts = match lod::chain_label(&object.shape) {
                // A chained shape adds the first camera's exact cut to its shape's chain; its
                // vertices go to the mesh once every object has added its own.
                Some(label) => {
                    let mesh = *mesh_index.entry(label.clone()).or_insert_with(|| {
                        cpu_meshes.push(CpuMesh { label, data: MeshData::default(), levels: Vec::new() });
                        cpu_meshes.len() - 1
                    });
                    let chain = chains.entry(mesh).or_insert_with(|| {
                        if levels_of_detail {
                            Chain::new(&object.shape, finest)
                        } else {
                            Chain::default()
                        }
                    });
                    let plan = tessellate::plan(&object.shape, &model, view);
                    chain.add(&object.shape, plan);
                    crate::verbose!(
                        "object {}: {} {:?}: {} triangles (of {} levels)",
                        index + 1,
                        cpu_meshes[mesh].label,
                        plan,
                        plan.triangles(&object.shape),
                        chain.levels.len()
                    );
                    vec![(mesh, object.material)]
                }
                None => {
                    let mut parts = Vec::new();
                    for (label, data, material) in object_meshes(scene, index, object, &model, view, &objs, &mut mtl)? {
                        let mesh = match mesh_index.get(&label) {
                            Some(&i) => i,
                            None => {
                                cpu_meshes.push(CpuMesh::whole(label.clone(), data));
                                mesh_index.insert(label, cpu_meshes.len() - 1);
                                cpu_meshes.len() - 1
                            }
                        };
                        crate::verbose!(
                            "object {}: {}: {} triangles",
                            index + 1,
                            cpu_meshes[mesh].label,
                            cpu_meshes[mesh].data.triangle_count()
                        );
                        parts.push((mesh, material));
                    }
                    parts
                }
            };
            for (mesh, material) in parts {
                let m = &mtl.materials[material];
                let push = ObjectPush::new(model);
                let pipeline = PipelineKey {
                    shading: m.shading,
                    displaced: m.displacement.is_some(),
                    environment: m.uses_environment(),
                    textured: m.texture.is_some(),
                    surface: surface_of(m),
                    power: crate::shading::integer_power(m.shininess),
                    cull: Cull::None,
                    mirrored: push.mirrored != 0,
                    material: MaterialConstants::new(m),
                };
                draws.push(Draw {
                    mesh,
                    material,
                    pipeline,
                    closed_bounds: None,
                    bounds: None,
                    push,
                    lod: lod::chain_label(&object.shape).map(|_| object.shape.clone()),
                    level: Cell::new(0),
                });
            }
        }
        for (mesh, chain) in chains {
            cpu_meshes[mesh].data = chain.mesh;
            cpu_meshes[mesh].levels = chain.levels;
        }
        // Only the materials some draw uses get textures, a uniform slice and a set: an MTL
        // may define materials (and name textures) that no face uses.
        let mut slot = vec![None; mtl.materials.len()];
        let mut used = Vec::new();
        for d in &mut draws {
            d.material = *slot[d.material].get_or_insert_with(|| {
                used.push(mtl.materials[d.material].clone());
                used.len() - 1
            });
        }
        let materials = used;
        // Each draw starts at the level the first camera needs: for a chained shape its exact cut.
        select(&draws, |m| &cpu_meshes[m].levels, view);
        let mut constants: Vec<_> = draws.iter().map(|d| d.pipeline.material).collect();
        MaterialConstants::limit(&mut constants);
        draws.iter_mut().zip(constants).for_each(|(d, c)| d.pipeline.material = c);
        // Displacement moves the surface in the tessellator, where a closed mesh with split
        // normals can open: those are never culled. A chain is closed when each of its levels is, and
        // its box holds them all.
        // The same boxes, closed or not, bound what view culling may leave out.
        let mut closed: HashMap<usize, (Option<(Vec3, Vec3)>, bool)> = HashMap::new();
        for d in draws.iter_mut().filter(|d| !d.pipeline.displaced) {
            let CpuMesh { data: mesh, levels, .. } = &cpu_meshes[d.mesh];
            let (object, is_closed) =
                *closed.entry(d.mesh).or_insert_with(|| (object_box(mesh), levels_closed(mesh, levels)));
            let model = Mat4::from_cols_array_2d(&d.push.model);
            d.bounds = object.map(|(lo, hi)| Bounds::of_box(lo, hi, &model));
            d.closed_bounds = d.bounds.filter(|_| is_closed);
        }
        // MikkTSpace tangents only for the meshes a normal-mapped material draws.
        for d in &draws {
            if materials[d.material].normal_map.is_some() {
                let CpuMesh { label, data: mesh, levels } = &mut cpu_meshes[d.mesh];
                if mesh.vertices.iter().all(|v| v.tangent == [0.0; 4]) && !level_tangents(mesh, levels) {
                    return Err(UserError::Message(format!(
                        "{label}: cannot generate tangents for material {:?}'s normal map (no faces of three distinct corners, or no texture coordinates)",
                        materials[d.material].name
                    )));
                }
            }
        }
        for m in materials.iter().filter(|m| m.shininess < 1.0 && m.ks != Vec3::ZERO) {
            crate::verbose!(
                "material {:?}: shininess {} is below 1, so (R·V)^n stays near 1 over the whole lit side: its specular light is as wide as its diffuse",
                m.name,
                m.shininess
            );
        }
        // One texture per (file, format): colour textures are sRGB, height maps data.
        let mut texture_keys: Vec<(String, vk::Format)> = Vec::new();
        let mut loaded: HashSet<(&str, vk::Format)> = HashSet::new();
        let mut images = Vec::new();
        for m in &materials {
            let colour = m.texture.as_deref().map(|p| (p, texture::COLOR_TEXTURE_FORMAT));
            let height = m.height_map().map(|p| (p, texture::DATA_TEXTURE_FORMAT));
            for (path, format) in colour.into_iter().chain(height) {
                if loaded.insert((path, format)) {
                    let name = scene.source.describe(path);
                    let bytes = scene.source.read(path, FileKind::Image)?;
                    images.push(texture::decode(&bytes, &name, &mut budget.textures, ImageUse::Texture)?);
                    texture_keys.push((path.to_string(), format));
                }
            }
        }
        let needs_white = materials.iter().any(|m| m.texture.is_none() || m.height_map().is_none());
        // Last: the draws in the order their instance records are laid out.
        order(&mut draws);
        Ok(Self {
            meshes: cpu_meshes,
            draws,
            materials,
            texture_keys,
            images,
            needs_white,
            max_error_px: view.max_error_px,
        })
    }

    /// The pipeline variants the draws use, each once.
    pub fn pipeline_keys(&self) -> Vec<PipelineKey> {
        let mut keys: Vec<_> = self.draws.iter().flat_map(Draw::keys).collect();
        keys.sort();
        keys.dedup();
        keys
    }

    /// The world-space box of every draw's vertices at its first level (what a shadow map
    /// must see).
    pub fn world_bounds(&self) -> crate::raster::shadow::fit::Bounds {
        let mut b = crate::raster::shadow::fit::Bounds::EMPTY;
        for d in self.draw_bounds().iter().filter(|d| !d.is_empty()) {
            b.add(d.min);
            b.add(d.max);
        }
        b
    }

    /// Each draw's world-space box at its first level (the receivers an `auto` shadow
    /// resolution is chosen for).
    pub fn draw_bounds(&self) -> Vec<crate::raster::shadow::fit::Bounds> {
        let draw = |d: &Draw| {
            let mut b = crate::raster::shadow::fit::Bounds::EMPTY;
            let model = Mat4::from_cols_array_2d(&d.push.model);
            let mesh = &self.meshes[d.mesh];
            let level = &mesh.levels[d.level.get()];
            let start = level.vertex_offset as usize;
            let vertices = &mesh.data.vertices[start..start + level.vertex_count as usize];
            b.add_transformed(&model, vertices.iter().map(|v| Vec3::from(v.position)));
            b
        };
        self.draws.iter().map(draw).collect()
    }

    /// Some draw reflects or refracts the environment cube map.
    pub fn uses_environment(&self) -> bool {
        self.draws.iter().any(|d| d.pipeline.environment)
    }
}

impl GpuScene {
    /// Uploads `data`. On failure, whatever was created is freed before the error returns.
    pub fn new(
        device: &Device,
        scene: &Scene,
        data: SceneData,
        material_layout: vk::DescriptorSetLayout,
    ) -> Result<Self> {
        let SceneData { meshes: cpu_meshes, draws, materials, texture_keys, images, needs_white, max_error_px } = data;
        if let Some(m) = materials.iter().find(|m| m.sampler.filter == crate::filtering::Filter::Anisotropic) {
            if device.features.sampler_anisotropy == vk::FALSE {
                eprintln!(
                    "ashlar: warning: {}: material {:?} asks for filter = \"anisotropic\", but device {:?} lacks \
                     samplerAnisotropy; filtering trilinearly instead",
                    scene.origin,
                    m.name,
                    device.name_string()
                );
            }
        }

        // Each object goes into a guard as it is made: an error midway frees what exists.
        let (blocks, meshes) =
            mesh_buffers::upload(device, cpu_meshes.into_iter().map(|m| (m.label, m.data, m.levels)))?;
        let blocks = Guard::new(device, blocks);
        let instances = Guard::new(device, object_records(device, &draws)?);
        let mut textures = Guard::new(device, Vec::new());
        for ((path, format), img) in texture_keys.iter().zip(&images) {
            textures.push(Texture::from_rgba_as(device, path, img, *format)?);
        }
        let white = if needs_white {
            textures.push(Texture::from_rgba(
                device,
                "white 1x1",
                &image::RgbaImage::from_pixel(1, 1, image::Rgba([255; 4])),
            )?);
            Some(textures.len() - 1)
        } else {
            None
        };

        let align = device.properties.limits.min_uniform_buffer_offset_alignment.max(1) as usize;
        let stride = std::mem::size_of::<MaterialUniform>().div_ceil(align) * align;
        let count = materials.len().max(1);
        let mut material_buffer = Guard::new(
            device,
            Buffer::new(
                device,
                "material uniforms",
                (stride * count) as u64,
                vk::BufferUsageFlags::UNIFORM_BUFFER,
                MemoryLocation::CpuToGpu,
            )?,
        );
        let pool = Guard::new(
            device,
            descriptors::pool(
                device,
                "material descriptor pool",
                count as u32,
                // Constants, albedo and height map, object records (set 1, src/raster/pass.rs).
                &[
                    (vk::DescriptorType::UNIFORM_BUFFER, 1),
                    (vk::DescriptorType::COMBINED_IMAGE_SAMPLER, 2),
                    (vk::DescriptorType::STORAGE_BUFFER, 1),
                ],
            )?,
        );
        // An empty scene has no materials, and zero sets may not be allocated.
        let material_sets = if materials.is_empty() {
            Vec::new()
        } else {
            descriptors::allocate(device, *pool, &vec![material_layout; materials.len()])?
        };
        let by_key: HashMap<(&str, vk::Format), usize> =
            texture_keys.iter().enumerate().map(|(i, (p, f))| ((p.as_str(), *f), i)).collect();
        for (i, (m, &set)) in materials.iter().zip(&material_sets).enumerate() {
            // Every key was loaded above, and white exists when some material lacks one.
            let index = |key: Option<(&str, vk::Format)>| {
                key.map_or(white, |k| by_key.get(&k).copied()).expect("texture loaded")
            };
            let texture = index(m.texture.as_deref().map(|p| (p, texture::COLOR_TEXTURE_FORMAT)));
            let height = index(m.height_map().map(|p| (p, texture::DATA_TEXTURE_FORMAT)));
            let uniform = MaterialUniform {
                ka: m.ka.extend(0.0).into(),
                kd: m.kd.extend(0.0).into(),
                ks_shininess: m.ks.extend(m.shininess).into(),
                uv_scale: [m.uv_scale[0], m.uv_scale[1], 0.0, 0.0],
                displacement: [
                    m.displacement.as_ref().map_or(0.0, |d| d.1),
                    m.bump.as_ref().map_or(0.0, |b| b.1),
                    m.normal_map.is_some() as u32 as f32,
                    0.0,
                ],
                environment: [m.reflectivity, m.transparency, m.ior, 0.0],
                uv_rect: m.uv_rect,
            };
            material_buffer.write(i * stride, &[uniform]);
            // Untextured materials sample the white texel: any sampler does, so the default one.
            let textured = m.texture.is_some() || m.height_map().is_some();
            let sampler = if textured { m.sampler } else { SamplerDesc::default() }.sampler(device)?;
            let size = std::mem::size_of::<MaterialUniform>() as u64;
            descriptors::Writes::new(set)
                .buffer_range(0, vk::DescriptorType::UNIFORM_BUFFER, &material_buffer, (i * stride) as u64, size)
                .sampled(1, textures[texture].image.view, sampler)
                .sampled(2, textures[height].image.view, sampler)
                .buffer(3, vk::DescriptorType::STORAGE_BUFFER, &instances)
                .submit(device);
            device.name(set, &format!("material {:?}", m.name));
        }

        Ok(Self {
            blocks: blocks.disarm(),
            instances: instances.disarm(),
            meshes,
            draws,
            max_error_px,
            material_sets,
            background: scene.background,
            material_buffer: material_buffer.disarm(),
            pool: pool.disarm(),
            textures: textures.disarm(),
        })
    }

    /// The triangles this frame's levels draw.
    pub fn triangle_count(&self) -> u64 {
        self.draws.iter().map(|d| self.level(d).index_count as u64 / 3).sum()
    }

    /// Binds the buffers that hold `draw`'s mesh, unless `bound` (the block bound last) says
    /// they are bound already.
    pub fn bind_mesh(&self, pass: &RenderPass, draw: &Draw, bound: &mut Option<usize>) {
        mesh_buffers::bind(pass, &self.blocks, self.meshes[draw.mesh].block, bound);
    }

    /// The level `draw` draws this frame: its index range and vertex offset in its mesh's block.
    pub fn level(&self, draw: &Draw) -> &Level {
        &self.meshes[draw.mesh].levels[draw.level.get()]
    }

    /// Chooses each procedural draw's level for `view` (this frame's camera and image height):
    /// the coarsest within the bound. Called per frame; allocates nothing. True when some
    /// draw's level changed.
    pub fn select_levels(&self, view: &ViewBound) -> bool {
        select(&self.draws, |m| &self.meshes[m].levels, view)
    }
}
