//! Triangle meshes on the CPU: OBJ files through tobj, and the built-in shapes.

use glam::{Vec2, Vec3};

use crate::assets::Source;
use crate::error::UserError;
use crate::limits::FileKind;

/// The vertex layout of every rasterized mesh (`shaders/raster/mesh.vert` inputs 0..3).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct Vertex {
    pub position: [f32; 3],
    pub normal: [f32; 3],
    pub uv: [f32; 2],
    /// The MikkTSpace tangent (xyz) and bitangent sign (w), for normal mapping; zero in meshes
    /// that no normal-mapped material draws ([`MeshData::generate_tangents`]).
    pub tangent: [f32; 4],
}

#[derive(Clone, Debug, Default)]
pub struct MeshData {
    pub vertices: Vec<Vertex>,
    pub indices: Vec<u32>,
}

impl MeshData {
    pub(crate) fn push(&mut self, p: Vec3, n: Vec3, uv: Vec2) -> u32 {
        self.vertices.push(Vertex { position: p.into(), normal: n.into(), uv: uv.into(), tangent: [0.0; 4] });
        self.vertices.len() as u32 - 1
    }

    pub fn triangle_count(&self) -> usize {
        self.indices.len() / 3
    }

    /// Per-vertex tangent frames by MikkTSpace (Mikkelsen 2008, the `mikktspace` crate), the
    /// convention normal-map bakers use: tangent along increasing u, w the sign of the bitangent
    /// (along increasing v) relative to N × T. The algorithm works per face corner; a vertex
    /// shared by several faces takes the last corner's tangent, which MikkTSpace makes equal for
    /// corners that share position, normal and UV (vertices on UV seams are already split).
    /// False if the mesh has no faces of three distinct corners, or no usable UVs.
    pub fn generate_tangents(&mut self) -> bool {
        struct Faces<'a>(&'a mut MeshData);
        impl mikktspace::Geometry for Faces<'_> {
            fn num_faces(&self) -> usize {
                self.0.indices.len() / 3
            }
            fn num_vertices_of_face(&self, _face: usize) -> usize {
                3
            }
            fn position(&self, face: usize, vert: usize) -> [f32; 3] {
                self.0.vertices[self.0.indices[3 * face + vert] as usize].position
            }
            fn normal(&self, face: usize, vert: usize) -> [f32; 3] {
                self.0.vertices[self.0.indices[3 * face + vert] as usize].normal
            }
            fn tex_coord(&self, face: usize, vert: usize) -> [f32; 2] {
                self.0.vertices[self.0.indices[3 * face + vert] as usize].uv
            }
            fn set_tangent_encoded(&mut self, tangent: [f32; 4], face: usize, vert: usize) {
                let i = self.0.indices[3 * face + vert] as usize;
                self.0.vertices[i].tangent = tangent;
            }
        }
        // mikktspace 0.3 drops triangles with two equal corners and then underflows (a panic,
        // or indices far out of range in release builds) when none is left.
        let p = |i: u32| self.vertices[i as usize].position;
        let has_area = |t: &[u32]| p(t[0]) != p(t[1]) && p(t[0]) != p(t[2]) && p(t[1]) != p(t[2]);
        self.indices.chunks_exact(3).any(has_area) && mikktspace::generate_tangents(&mut Faces(self))
    }

    /// Gives every corner whose normal is zero or not finite (an OBJ's `vn 0 0 0`) its face's
    /// normal, in a vertex of its own where the bad vertex is shared, so that the rasterizer and
    /// the ray tracer, which both draw from this data, shade it alike. Returns the corners fixed.
    pub fn repair_normals(&mut self) -> usize {
        // `repaired[i]`: vertex i had a bad normal and now holds the face normal of the first
        // triangle that uses it; later triangles that use it get a copy with their own.
        let mut repaired = vec![false; self.vertices.len()];
        let needs = |v: &Vertex, repaired: bool| repaired || Vec3::from(v.normal).try_normalize().is_none();
        let mut fixed = 0;
        for t in 0..self.indices.len() / 3 {
            let corners = [self.indices[3 * t], self.indices[3 * t + 1], self.indices[3 * t + 2]].map(|i| i as usize);
            if !corners.iter().any(|&i| needs(&self.vertices[i], repaired[i])) {
                continue;
            }
            let p = |i: usize| Vec3::from(self.vertices[i].position);
            let face = (p(corners[1]) - p(corners[0])).cross(p(corners[2]) - p(corners[0])).normalize_or_zero();
            for (k, &i) in corners.iter().enumerate() {
                if !needs(&self.vertices[i], repaired[i]) {
                    continue;
                }
                let vertex = Vertex { normal: face.into(), ..self.vertices[i] };
                if repaired[i] {
                    self.vertices.push(vertex);
                    self.indices[3 * t + k] = self.vertices.len() as u32 - 1;
                } else {
                    self.vertices[i] = vertex;
                    repaired[i] = true;
                }
                fixed += 1;
            }
        }
        fixed
    }

    /// Area-weighted vertex normals: each face adds its unnormalised cross product (whose length
    /// is twice its area) to its three vertices.
    pub fn generate_normals(&mut self) {
        let mut acc = vec![Vec3::ZERO; self.vertices.len()];
        for t in self.indices.chunks_exact(3) {
            let p = |i: u32| Vec3::from(self.vertices[i as usize].position);
            let n = (p(t[1]) - p(t[0])).cross(p(t[2]) - p(t[0]));
            for &i in t {
                acc[i as usize] += n;
            }
        }
        for (v, n) in self.vertices.iter_mut().zip(acc) {
            v.normal = n.normalize_or_zero().into();
        }
    }
}

/// Refuses, with its line, what tobj would take wrongly: a face (`f`) of fewer than three
/// corners (tobj makes a triangle of it), and a face index of 0 or past the elements it names
/// (tobj's arithmetic on a huge index overflows). Blanks out polylines (`l`), which tobj would
/// triangulate too but are not surfaces.
fn check_elements(text: &mut [u8], name: &str) -> Result<(), UserError> {
    // Lines and words as tobj splits them (a line that is not UTF-8 makes tobj refuse the file).
    let first_word =
        |line: &[u8]| std::str::from_utf8(line).ok().and_then(|l| l.split_whitespace().next().map(str::to_owned));
    // v, vt, vn in the whole file (an index may name a later element) and so far (a negative
    // index counts back from the elements before it).
    let mut total = [0i64; 3];
    for line in text.split(|&b| b == b'\n') {
        if let Some(k) = first_word(line).and_then(|w| ["v", "vt", "vn"].iter().position(|e| *e == w)) {
            total[k] += 1;
        }
    }
    let mut so_far = [0i64; 3];
    for (number, line) in text.split_mut(|&b| b == b'\n').enumerate() {
        let at = |msg: String| UserError::Message(format!("{name}:{}: {msg}", number + 1));
        match first_word(line).as_deref() {
            Some("v") => so_far[0] += 1,
            Some("vt") => so_far[1] += 1,
            Some("vn") => so_far[2] += 1,
            Some("l") => {
                let start = line.iter().position(|&b| b == b'l').expect("the keyword");
                line[start] = b'#';
            }
            Some("f") => {
                let corners: Vec<&str> =
                    std::str::from_utf8(line).expect("checked above").split_whitespace().skip(1).collect();
                if corners.len() < 3 {
                    return Err(at(format!("a face needs at least 3 corners, this one has {}", corners.len())));
                }
                for corner in corners {
                    for (k, index) in corner.split('/').enumerate().take(3) {
                        // What does not parse is left to tobj, which refuses it.
                        let Ok(i) = index.parse::<i64>() else { continue };
                        let kind = ["vertex", "texture coordinate", "normal"][k];
                        let plural = ["vertices", "texture coordinates", "normals"][k];
                        if i == 0 {
                            return Err(at(format!("face {kind} index 0 (OBJ indices start at 1)")));
                        }
                        if i > total[k] {
                            return Err(at(format!(
                                "face {kind} index {i} is out of range: the file has {} {plural}",
                                total[k]
                            )));
                        }
                        if i < 0 && i.unsigned_abs() > so_far[k] as u64 {
                            return Err(at(format!(
                                "face {kind} index {i} is out of range: {} {plural} come before it",
                                so_far[k]
                            )));
                        }
                    }
                }
            }
            _ => {}
        }
    }
    Ok(())
}

/// Refuses, with its line, a colour (`Ka`, `Kd`, `Ks`, `Ke`) of fewer than three numbers, on
/// which tobj 4.0 panics.
fn check_mtl(text: &[u8], name: &str) -> Result<(), String> {
    for (number, line) in text.split(|&b| b == b'\n').enumerate() {
        let line = String::from_utf8_lossy(line);
        let mut words = line.split_whitespace();
        if let Some(key @ ("Ka" | "Kd" | "Ks" | "Ke")) = words.next() {
            let n = words.count();
            if n < 3 {
                return Err(format!("{name}:{}: {key} needs three numbers (r g b), got {n}", number + 1));
            }
        }
    }
    Ok(())
}

/// An OBJ's faces grouped by their MTL material (`None`: faces without one), and the MTL
/// materials, with texture paths made relative to the scene like the OBJ's own.
pub struct ObjFile {
    pub parts: Vec<(Option<usize>, MeshData)>,
    pub materials: Vec<tobj::Material>,
}

/// Loads an OBJ (triangulating polygons) into one mesh. Out-of-range indices, non-finite numbers
/// and empty files are errors naming the file.
pub fn load_obj(source: &Source, rel: &str) -> Result<MeshData, UserError> {
    Ok(load_obj_parts(source, rel, false)?.merged())
}

impl ObjFile {
    /// All parts as one mesh.
    pub fn merged(&self) -> MeshData {
        let mut mesh = MeshData::default();
        for (_, part) in &self.parts {
            let base = mesh.vertices.len() as u32;
            mesh.vertices.extend_from_slice(&part.vertices);
            mesh.indices.extend(part.indices.iter().map(|i| i + base));
        }
        mesh
    }
}

/// `rel` resolved from the directory of the OBJ at `obj_rel` (MTL files and their textures are
/// named relative to the file that names them).
fn beside(obj_rel: &str, rel: &str) -> String {
    let dir = std::path::Path::new(obj_rel).parent().unwrap_or(std::path::Path::new(""));
    dir.join(rel).to_string_lossy().into_owned()
}

/// Loads an OBJ as [`ObjFile`]. With `with_mtl`, the MTL files it names are read (a missing or
/// malformed one is an error naming it); without, they are ignored.
pub fn load_obj_parts(source: &Source, rel: &str, with_mtl: bool) -> Result<ObjFile, UserError> {
    let name = source.describe(rel);
    let mut bytes = source.read(rel, FileKind::Mesh)?;
    check_elements(&mut bytes, &name)?;
    let options = tobj::LoadOptions { triangulate: true, single_index: true, ..Default::default() };
    let mtl_error = std::cell::RefCell::new(None);
    let (models, materials) = tobj::load_obj_buf(&mut std::io::Cursor::new(bytes), &options, |p| {
        if !with_mtl {
            return Err(tobj::LoadError::OpenFileFailed);
        }
        let mtl_rel = beside(rel, &p.to_string_lossy());
        let read = source.read(&mtl_rel, FileKind::Material).map_err(|e| e.to_string()).and_then(|b| {
            check_mtl(&b, &source.describe(&mtl_rel))?;
            tobj::load_mtl_buf(&mut std::io::Cursor::new(b))
                .map_err(|e| format!("{}: invalid MTL: {e}", source.describe(&mtl_rel)))
        });
        read.map_err(|e| {
            *mtl_error.borrow_mut() = Some(e);
            tobj::LoadError::OpenFileFailed
        })
    })
    .map_err(|e| UserError::Message(format!("{name}: invalid OBJ: {e}")))?;
    if let Some(e) = mtl_error.into_inner() {
        return Err(UserError::Message(format!("{name}: {e}")));
    }
    let mut materials = if with_mtl { materials.unwrap_or_default() } else { Vec::new() };
    for m in &mut materials {
        m.diffuse_texture = m.diffuse_texture.as_ref().map(|t| beside(rel, t));
    }

    let mut parts: Vec<(Option<usize>, MeshData)> = Vec::new();
    for model in &models {
        let m = &model.mesh;
        let count = m.positions.len() / 3;
        let mut part = MeshData::default();
        for i in 0..count {
            let p = &m.positions[3 * i..3 * i + 3];
            let n = m.normals.get(3 * i..3 * i + 3).unwrap_or(&[0.0; 3]);
            let uv = m.texcoords.get(2 * i..2 * i + 2).unwrap_or(&[0.0; 2]);
            // A non-finite normal is repaired below, like a zero one.
            if p.iter().chain(uv).any(|x| !x.is_finite()) {
                return Err(UserError::Message(format!("{name}: model {:?} has a non-finite coordinate", model.name)));
            }
            // OBJ's v runs up, Vulkan's image rows run down.
            part.vertices.push(Vertex {
                position: [p[0], p[1], p[2]],
                normal: [n[0], n[1], n[2]],
                uv: [uv[0], 1.0 - uv[1]],
                tangent: [0.0; 4],
            });
        }
        for &i in &m.indices {
            if i as usize >= count {
                return Err(UserError::Message(format!(
                    "{name}: model {:?} has vertex index {} but only {count} vertices",
                    model.name,
                    i + 1
                )));
            }
            part.indices.push(i);
        }
        if m.normals.is_empty() {
            part.generate_normals();
        }
        // Also where generated normals cancel out (two faces back to back).
        let fixed = part.repair_normals();
        if fixed > 0 {
            crate::verbose!(
                "{name}: model {:?}: {fixed} corners have a zero or non-finite normal; they use their face's normal",
                model.name
            );
        }
        let material = m.material_id.filter(|&id| id < materials.len());
        // Faces that share a material become one part (one draw).
        match parts.iter_mut().find(|(id, _)| *id == material) {
            Some((_, whole)) => {
                let base = whole.vertices.len() as u32;
                whole.vertices.extend(part.vertices);
                whole.indices.extend(part.indices.iter().map(|i| i + base));
            }
            None => parts.push((material, part)),
        }
    }
    if parts.iter().all(|(_, p)| p.indices.is_empty()) {
        return Err(UserError::Message(format!("{name}: the OBJ has no faces")));
    }
    Ok(ObjFile { parts, materials })
}

/// The unit sphere at the origin, as a UV sphere of `segments` around and `rings` from pole to pole.
pub fn sphere(segments: u32, rings: u32) -> MeshData {
    let mut m = MeshData::default();
    for r in 0..=rings {
        let v = r as f32 / rings as f32;
        let theta = v * std::f32::consts::PI;
        for s in 0..=segments {
            let u = s as f32 / segments as f32;
            let phi = u * std::f32::consts::TAU;
            let n = Vec3::new(theta.sin() * phi.cos(), theta.cos(), -theta.sin() * phi.sin());
            m.push(n, n, Vec2::new(u, v));
        }
    }
    let row = segments + 1;
    for r in 0..rings {
        for s in 0..segments {
            let a = r * row + s;
            let b = a + row;
            // Counter-clockwise seen from outside.
            m.indices.extend_from_slice(&[a, b, a + 1, a + 1, b, b + 1]);
        }
    }
    m
}

/// One quad of a box or plane: `centre`, and the two half-edge vectors `u` and `v` (normal u × v).
fn quad(m: &mut MeshData, centre: Vec3, u: Vec3, v: Vec3) {
    let n = u.cross(v).normalize();
    let a = m.push(centre - u - v, n, Vec2::new(0.0, 1.0));
    let b = m.push(centre + u - v, n, Vec2::new(1.0, 1.0));
    let c = m.push(centre + u + v, n, Vec2::new(1.0, 0.0));
    let d = m.push(centre - u + v, n, Vec2::new(0.0, 0.0));
    m.indices.extend_from_slice(&[a, b, c, a, c, d]);
}

/// The square [−1, 1]² in the xz-plane, normal +y.
pub fn plane() -> MeshData {
    let mut m = MeshData::default();
    quad(&mut m, Vec3::ZERO, Vec3::X, Vec3::NEG_Z);
    m
}

/// The cube [−1, 1]³ with a normal per face.
pub fn cube() -> MeshData {
    let mut m = MeshData::default();
    for axis in [Vec3::X, Vec3::Y, Vec3::Z] {
        for sign in [1.0, -1.0] {
            let n = axis * sign;
            // Two half-edges spanning the face, ordered so that u × v = n.
            let u = if axis == Vec3::Y { Vec3::X } else { Vec3::Y.cross(n) };
            let v = n.cross(u);
            quad(&mut m, n, u, v);
        }
    }
    m
}
