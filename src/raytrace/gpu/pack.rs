//! The scene packed for the GPU on the CPU (objects, materials, textures, BVHs), checked before any
//! GPU object exists.

use std::collections::HashMap;

use anyhow::Result;
use glam::{DVec3, Mat4, Vec3};

use crate::error::UserError;
use crate::geometry::mesh::MeshData;
use crate::geometry::obj::{load_obj_parts, ObjFile};
use crate::geometry::transform::{model_matrix, normal_matrix};
use crate::gpu::texture;
use crate::limits::{Budget, FileKind, ImageUse};
use crate::raytrace::cpu::bvh::Bvh;
use crate::scene::mtl::MtlMaterials;
use crate::scene::{polygon_normal, Material, Scene, Shape};
use crate::vk::types as vk;

use super::abi::{GpuNode, ObjectKind, RtMaterial, RtObject, RtTriangle};
use super::{BVH_STACK, MAX_TEXTURES};

/// Up to this many objects a kernel compiles its objects in (variant.rs: one unrolled test of one
/// kind each, as far as `abi::KNOWN_KINDS` lets a kernel know each object's kind); past it, it
/// traverses the top-level BVH (tlas.rs), which measured faster there
/// (docs/bench.md#ray-tracing-at-scale-issue-22).
pub(in crate::raytrace) const SPECIALISED_OBJECTS: usize = crate::abi::KNOWN_KINDS as usize;

/// Which faces of an OBJ file a stored mesh holds: all of them, or those of the file's `g`-th
/// MTL material in the order the faces first use them (the faces without one count as one).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
enum Faces {
    All,
    Of(usize),
}

/// A texture and the format it is sampled in (colour: sRGB; heights: data).
pub(in crate::raytrace) type TextureImage = (image::RgbaImage, vk::Format);

pub(in crate::raytrace) struct SceneData {
    /// Per light of the frame uniforms: `[kind, radius, 0, 0], u, v` (`AREA_*`, read by raytrace/lights.glsl).
    pub(in crate::raytrace) area_lights: Vec<crate::abi::AreaLightRecord>,
    pub(in crate::raytrace) objects: Vec<RtObject>,
    pub(in crate::raytrace) materials: Vec<RtMaterial>,
    pub(in crate::raytrace) polygon_vertices: Vec<[f32; 4]>,
    pub(in crate::raytrace) nodes: Vec<GpuNode>,
    /// How many of `nodes`, at the front, are the top-level BVH's (src/raytrace/gpu/tlas.rs).
    pub(in crate::raytrace) top_nodes: usize,
    pub(in crate::raytrace) triangles: Vec<RtTriangle>,
    pub(in crate::raytrace) images: Vec<TextureImage>,
    /// Each object's world box (tlas.rs's `world_box`), which the ray-query backend's boxes are.
    pub(in crate::raytrace) boxes: Vec<[DVec3; 2]>,
}

pub(in crate::raytrace) fn cols(m: Mat4) -> [[f32; 4]; 4] {
    m.to_cols_array_2d()
}

/// A mesh's triangles in object space, permuted into BVH leaf order, and its nodes. Its
/// triangles are taken from `triangles_left` (the scene's triangle budget: each mesh is stored
/// once, however many objects draw it) before anything is built from them. `name`: its file.
pub(in crate::raytrace) fn mesh_data(
    name: &str,
    mesh: &MeshData,
    triangles_left: &mut u64,
) -> Result<(Vec<GpuNode>, Vec<RtTriangle>), UserError> {
    let count = mesh.triangle_count() as u64;
    if count > *triangles_left {
        let max = crate::limits::MAX_SCENE_TRIANGLES;
        let left = if *triangles_left < max { format!("the {triangles_left} left of ") } else { String::new() };
        return Err(UserError::Message(format!(
            "{name}: {count} triangles, more than {left}the ray tracer's budget of {max} triangles a scene (the rasterizer's too)",
        )));
    }
    *triangles_left -= count;
    let v = |i: u32| mesh.vertices[i as usize];
    let start = std::time::Instant::now();
    let p = |i: u32| Vec3::from(v(i).position);
    let bvh = Bvh::over_f32_triangles(mesh.indices.chunks_exact(3).map(|t| [p(t[0]), p(t[1]), p(t[2])]));
    let s = start.elapsed().as_secs_f64();
    crate::verbose!("trace: {name}: BVH of {} nodes over {count} triangles built in {s:.2} s", bvh.nodes.len());
    // A depth-first walk that pushes both children holds at most depth + 1 entries.
    let depth = bvh.depth(0);
    if depth + 1 > BVH_STACK {
        return Err(UserError::Message(format!(
            "{name}: its BVH is {depth} levels deep, more than the GPU traversal's stack of {BVH_STACK}",
        )));
    }
    let nodes = bvh
        .nodes
        .iter()
        .map(|n| GpuNode { min_corner: n.min, left_or_first: n.left_or_first, max_corner: n.max, count: n.count })
        .collect();
    let triangles = bvh
        .indices
        .iter()
        .map(|&k| {
            let t = &mesh.indices[3 * k as usize..3 * k as usize + 3];
            let (a, b, c) = (v(t[0]), v(t[1]), v(t[2]));
            let p = |x: crate::geometry::mesh::Vertex| [x.position[0], x.position[1], x.position[2], x.uv[0]];
            let n = |x: crate::geometry::mesh::Vertex| [x.normal[0], x.normal[1], x.normal[2], x.uv[1]];
            RtTriangle { p: [p(a), p(b), p(c)], n: [n(a), n(b), n(c)] }
        })
        .collect();
    Ok((nodes, triangles))
}

/// The materials `used` (the scene's, then the MTL materials some face uses) as the kernel's
/// records, and their distinct textures, decoded within `budget`.
fn pack_materials<'a>(
    scene: &'a Scene,
    used: &[&'a Material],
    budget: &mut Budget,
) -> Result<(Vec<RtMaterial>, Vec<TextureImage>), UserError> {
    let mut textures = Textures { keys: Vec::new(), images: Vec::new() };
    let mut materials = Vec::new();
    for m in used {
        let texture = match &m.texture {
            None => -1.0,
            Some(path) => textures.index(scene, path, texture::COLOR_TEXTURE_FORMAT, m, budget)? as f32,
        };
        // A bump map of scale 0 bends nothing (as the rasterizer's surface_of has it).
        let bump = match &m.bump {
            Some((path, scale)) if *scale != 0.0 => {
                let i = textures.index(scene, path, texture::DATA_TEXTURE_FORMAT, m, budget)?;
                let (w, h) = textures.images[i].0.dimensions();
                [i as f32, *scale, 1.0 / w as f32, 1.0 / h as f32]
            }
            _ => [-1.0, 0.0, 0.0, 0.0],
        };
        materials.push(RtMaterial {
            ka: m.ka.extend(0.0).into(),
            kd: m.kd.extend(0.0).into(),
            ks_n: m.ks.extend(m.shininess).into(),
            rti: [m.reflectivity, m.transparency, m.ior, texture],
            uv_scale_flags: [m.uv_scale[0], m.uv_scale[1], m.two_sided as u32 as f32, 0.0],
            uv_rect: m.uv_rect,
            bump,
        });
    }
    Ok((materials, textures.images))
}

/// The distinct textures of the materials: each file decoded once per format it is read in.
struct Textures<'a> {
    keys: Vec<(&'a str, vk::Format)>,
    images: Vec<TextureImage>,
}

impl<'a> Textures<'a> {
    /// The index of the texture at `path` (material `m`'s) read as `format`.
    fn index(
        &mut self,
        scene: &Scene,
        path: &'a str,
        format: vk::Format,
        m: &Material,
        budget: &mut Budget,
    ) -> Result<usize, UserError> {
        if let Some(i) = self.keys.iter().position(|&k| k == (path, format)) {
            return Ok(i);
        }
        if self.keys.len() == MAX_TEXTURES {
            return Err(UserError::Message(format!(
                "{}: the ray tracer takes at most {MAX_TEXTURES} distinct textures, the array every Vulkan device can bind (material {:?})",
                scene.origin, m.name
            )));
        }
        let bytes = scene.source.read(path, FileKind::Image)?;
        let image = texture::decode(&bytes, &scene.source.describe(path), &mut budget.textures, ImageUse::Texture)?;
        self.images.push((image, format));
        self.keys.push((path, format));
        Ok(self.keys.len() - 1)
    }
}

impl SceneData {
    /// `budget`: the textures' memory and the meshes' triangles.
    pub(in crate::raytrace) fn new(scene: &Scene, budget: &mut Budget) -> Result<Self, UserError> {
        let mut objects = Vec::new();
        let mut polygon_vertices = Vec::new();
        let mut nodes = Vec::new();
        let mut triangles = Vec::new();
        let mut mtl = MtlMaterials::new(scene);
        // OBJ files by path and whether their MTL is used: each read once.
        let mut files: HashMap<(&str, bool), ObjFile> = HashMap::new();
        // Meshes by file, and MTL material where an object draws one piece per material (else
        // the whole file): each stored and its BVH built once, however many objects use it.
        let mut meshes: HashMap<(&str, Faces), (u32, u32)> = HashMap::new();
        // Each object's world box, for the top-level BVH.
        let mut boxes = Vec::with_capacity(scene.objects.len());
        let times = [0.0, scene.lens.shutter[0], scene.lens.shutter[1]];
        for o in &scene.objects {
            let model = model_matrix(o.translate, o.rotate, o.scale);
            let n = normal_matrix(&model);
            // An OBJ drawn with its MTL is one traced object per MTL material its faces use (the
            // rasterizer draws one per part): each keeps the one material its records hold.
            let pieces: Vec<(Option<(u32, u32)>, usize)> = match &o.shape {
                Shape::Mesh { path } => {
                    let key = (path.as_str(), o.use_mtl);
                    let file = match files.entry(key) {
                        std::collections::hash_map::Entry::Occupied(e) => e.into_mut(),
                        std::collections::hash_map::Entry::Vacant(e) => {
                            let start = std::time::Instant::now();
                            let file = e.insert(load_obj_parts(&scene.source, path, o.use_mtl)?);
                            let s = start.elapsed().as_secs_f64();
                            crate::verbose!("trace: {}: read in {s:.2} s", scene.source.describe(path));
                            file
                        }
                    };
                    // The MTL materials the faces use, each once in the order they first appear,
                    // with their parts (an OBJ may have a part for every face).
                    let mut groups: Vec<(Option<usize>, Vec<usize>)> = Vec::new();
                    let mut group_of: HashMap<Option<usize>, usize> = HashMap::new();
                    for (k, (id, _)) in file.parts.iter().enumerate() {
                        let g = *group_of.entry(*id).or_insert_with(|| {
                            groups.push((*id, Vec::new()));
                            groups.len() - 1
                        });
                        groups[g].1.push(k);
                    }
                    // An MTL material's index in the scene's list; faces without one, or an object
                    // drawn without its MTL, take the object's.
                    let base = o.use_mtl.then(|| mtl.base(scene, path, file, o.material));
                    let material_of = |id: Option<usize>| match (base, id) {
                        (Some(b), Some(i)) => b + i,
                        _ => o.material,
                    };
                    // One piece per material; a mesh of one (or drawn without its MTL) is its whole file,
                    // stored once whichever way its objects draw it.
                    let whole = !o.use_mtl || groups.len() == 1;
                    let keys: Vec<Faces> =
                        if whole { vec![Faces::All] } else { (0..groups.len()).map(Faces::Of).collect() };
                    let mut pieces = Vec::with_capacity(keys.len());
                    for key in keys {
                        let bases = match meshes.get(&(path.as_str(), key)) {
                            Some(&bases) => bases,
                            None => {
                                let mesh = match key {
                                    Faces::All => file.merged(),
                                    Faces::Of(g) => file.merged_parts(groups[g].1.iter().copied()),
                                };
                                let name = scene.source.describe(path);
                                let (n, t) = mesh_data(&name, &mesh, &mut budget.triangles)?;
                                let bases = (nodes.len() as u32, triangles.len() as u32);
                                nodes.extend(n);
                                triangles.extend(t);
                                meshes.insert((path.as_str(), key), bases);
                                bases
                            }
                        };
                        let g = match key {
                            Faces::All => 0,
                            Faces::Of(g) => g,
                        };
                        pieces.push((Some(bases), material_of(groups[g].0)));
                    }
                    pieces
                }
                _ => vec![(None, o.material)],
            };
            for (bases, material) in pieces {
                let mut info = [0u32, material as u32, 0, 0];
                let mut params = [0.0f32; 4];
                let uniform =
                    (o.scale.abs() - Vec3::splat(o.scale.x.abs())).abs().max_element() <= 1e-6 * o.scale.x.abs();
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
                    Shape::Mesh { .. } => {
                        let (node_base, tri_base) = bases.expect("a mesh's pieces have their mesh");
                        info[2] = node_base;
                        info[3] = tri_base;
                        ObjectKind::Mesh
                    }
                };
                info[0] = kind as u32;
                // The largest |coordinate| of the object in its own space: the shader's bound on a
                // hit point's error grows with it (raytrace/surface.glsl, object_point_error).
                let extent = match &o.shape {
                    Shape::Torus { major, minor } => major + minor,
                    Shape::Polygon { vertices } => vertices.iter().map(|v| v.abs().max_element()).fold(0.0, f32::max),
                    Shape::Mesh { .. } => {
                        let root = &nodes[info[2] as usize];
                        Vec3::from(root.min_corner).abs().max(Vec3::from(root.max_corner).abs()).max_element()
                    }
                    _ => 1.0,
                };
                // The object-space box the kind's test stays in (raytrace/intersect.glsl).
                let (lo, hi) = match &o.shape {
                    Shape::Plane | Shape::Disc => (Vec3::new(-1.0, 0.0, -1.0), Vec3::new(1.0, 0.0, 1.0)),
                    Shape::Torus { major, minor } => {
                        let r = major + minor;
                        (Vec3::new(-r, -minor, -r), Vec3::new(r, *minor, r))
                    }
                    Shape::Polygon { vertices } => (
                        vertices.iter().copied().fold(Vec3::INFINITY, Vec3::min),
                        vertices.iter().copied().fold(Vec3::NEG_INFINITY, Vec3::max),
                    ),
                    Shape::Mesh { .. } => {
                        let root = &nodes[info[2] as usize];
                        (Vec3::from(root.min_corner), Vec3::from(root.max_corner))
                    }
                    _ => (Vec3::splat(-1.0), Vec3::ONE),
                };
                boxes.push(super::tlas::world_box(lo, hi, model, o.velocity, &times));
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
        }
        // The scene's materials keep their indices; of the MTL materials only those some face
        // uses are packed (an MTL may name a texture no face shows).
        let mut slot: Vec<Option<u32>> =
            (0..mtl.materials.len()).map(|i| (i < scene.materials.len()).then_some(i as u32)).collect();
        let mut used: Vec<&Material> = scene.materials.iter().collect();
        for o in &mut objects {
            let m = &mut o.info[1];
            *m = *slot[*m as usize].get_or_insert_with(|| {
                used.push(&mtl.materials[*m as usize]);
                used.len() as u32 - 1
            });
        }
        let (materials, images) = pack_materials(scene, &used, budget)?;
        // The top-level BVH goes first in the node buffer: the meshes' nodes move up behind it.
        let top = super::tlas::build(&boxes);

        for o in objects.iter_mut().filter(|o| o.info[0] == ObjectKind::Mesh as u32) {
            o.info[2] += top.len() as u32;
        }
        let top_nodes = top.len();
        nodes.splice(0..0, top.iter().copied());
        // The lights' power distribution over the scene's bounding sphere (the root box's).
        let radius = top.first().map_or(0.0, |r| 0.5 * (Vec3::from(r.max_corner) - Vec3::from(r.min_corner)).length());
        let powers: Vec<f32> = scene.lights.iter().map(|l| crate::scene::area_light::power(l, radius)).collect();
        let total: f32 = powers.iter().sum();
        let mut below = 0.0;
        let area_lights = scene
            .lights
            .iter()
            .zip(&powers)
            .map(|(l, &p)| {
                let [mut kind_radius, u, v] = crate::scene::area_light::sampling_record(l);
                // Uniform where no light has power (or it is not finite).
                let p = if total > 0.0 && total.is_finite() { p / total } else { 1.0 / powers.len() as f32 };
                below += p;
                kind_radius[2] = below;
                kind_radius[3] = p;
                crate::abi::AreaLightRecord { kind_radius, u, v }
            })
            .collect();
        Ok(Self { area_lights, objects, materials, polygon_vertices, nodes, top_nodes, triangles, images, boxes })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A scene drawing an OBJ of `n` triangles twice (one mesh, stored once), and the budget.
    fn traced(n: usize, triangles: u64) -> Result<SceneData, UserError> {
        let dir = std::env::temp_dir().join(format!("ashlar-rt-budget-{n}-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let faces: String = (0..n).map(|_| "f 1 2 3\n").collect();
        std::fs::write(dir.join("m.obj"), format!("v 0 0 0\nv 1 0 0\nv 0 1 0\n{faces}")).unwrap();
        let object = "[[object]]\nshape = \"mesh\"\npath = \"m.obj\"\n";
        let text = format!("[camera]\neye = [0.0, 0.0, 3.0]\nlook = [0.0, 0.0, 0.0]\n{object}{object}");
        let scene = Scene::parse(&text, "budget", crate::assets::Source::Dir(dir)).unwrap();
        let mut budget = Budget { textures: crate::limits::TextureBudget::new(16, 16, 0), triangles };
        SceneData::new(&scene, &mut budget)
    }

    #[test]
    fn the_ray_tracers_meshes_are_held_to_the_triangle_budget() {
        // 32.7M triangles ended in an allocation failure (exit 2) after 42 s; the budget is the
        // rasterizer's, counted per mesh (an instance stores nothing more).
        assert_eq!(traced(100, 100).unwrap().triangles.len(), 100);
        let e = traced(101, 100).err().expect("over the budget").to_string();
        assert!(
            e.contains("m.obj: 101 triangles, more than the 100 left of the ray tracer's budget of 10000000"),
            "{e}"
        );
    }
}
