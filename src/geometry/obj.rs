//! OBJ files: positions, texture coordinates, normals and polygonal faces, grouped by the MTL
//! material they use (`mtl`). Read here rather than by tobj, whose errors carry no line and
//! whose text must be UTF-8: every refusal names the file and its line, the text is bytes
//! (`wavefront`), and polygons are triangulated in their own plane (`triangulate`), so that a
//! concave face comes out as drawn. Two passes over the lines: the vertices first (a face may
//! name one written after it), then the faces.

use std::collections::HashMap;

use glam::{Vec2, Vec3};

use crate::assets::Source;
use crate::error::UserError;
use crate::limits::{FileKind, MAX_POLYGON_VERTICES};

use super::mesh::{MeshData, Vertex};
use super::mtl::{self, MtlMaterial};
use super::triangulate::{self, FaceError};
use super::wavefront::{self, At, Lines};

/// An OBJ's faces grouped by their MTL material (`None`: faces without one), the MTL materials
/// (texture paths relative to the scene, like the OBJ's own), and what was said about them.
pub struct ObjFile {
    pub parts: Vec<(Option<usize>, MeshData)>,
    pub materials: Vec<MtlMaterial>,
    /// Warnings, each `file:line: …` (also printed as they were found).
    pub warnings: Vec<String>,
}

impl ObjFile {
    /// All parts as one mesh.
    pub fn merged(&self) -> MeshData {
        self.merged_parts(0..self.parts.len())
    }

    /// The parts at `indices` as one mesh, in that order.
    pub fn merged_parts(&self, indices: impl IntoIterator<Item = usize>) -> MeshData {
        let mut mesh = MeshData::default();
        for part in indices.into_iter().map(|i| &self.parts[i].1) {
            let base = mesh.vertices.len() as u32;
            mesh.vertices.extend_from_slice(&part.vertices);
            mesh.indices.extend(part.indices.iter().map(|i| i + base));
        }
        mesh
    }
}

/// Loads an OBJ (triangulating polygons) into one mesh, without its materials.
pub fn load_obj(source: &Source, rel: &str) -> Result<MeshData, UserError> {
    Ok(load_obj_parts(source, rel, false)?.merged())
}

/// The numbers of a `v`, `vt` or `vn` line, at most `N` (more is an error), and how many.
fn numbers<const N: usize>(at: At, key: &str, rest: &[u8]) -> Result<([f32; N], usize), UserError> {
    let mut out = [0.0; N];
    let mut n = 0;
    for word in wavefront::words(rest) {
        if n == N {
            return Err(at.error(format!("{key} takes at most {N} numbers")));
        }
        out[n] = wavefront::number(word).map_err(|e| at.error(format!("{key}: {e}")))?;
        n += 1;
    }
    Ok((out, n))
}

/// The vertex elements: positions, texture coordinates, normals.
#[derive(Default)]
struct Elements {
    positions: Vec<Vec3>,
    texcoords: Vec<Vec2>,
    normals: Vec<Vec3>,
}

/// Reads a `v` (x y z, then w or r g b [a]), `vt` (u [v [w]]) or `vn` (x y z) line into `e`.
fn element(at: At, key: &[u8], rest: &[u8], e: &mut Elements) -> Result<(), UserError> {
    let finite = |xs: &[f32], what: &str| {
        if xs.iter().all(|x| x.is_finite()) {
            Ok(())
        } else {
            Err(at.error(format!("{what} is not finite")))
        }
    };
    match key {
        b"v" => {
            let (v, n) = numbers::<7>(at, "v", rest)?;
            let p = match n {
                3 | 6 | 7 => Vec3::new(v[0], v[1], v[2]),
                4 if v[3] == 0.0 => return Err(at.error("v: w = 0 puts the point at infinity")),
                4 => Vec3::new(v[0], v[1], v[2]) / v[3],
                _ => return Err(at.error(format!("v takes x y z, then w or r g b; got {n} numbers"))),
            };
            finite(&p.to_array(), "a vertex position")?;
            e.positions.push(p);
        }
        b"vt" => {
            let (t, n) = numbers::<3>(at, "vt", rest)?;
            if n == 0 {
                return Err(at.error("vt needs u (and v)"));
            }
            finite(&t[..2], "a texture coordinate")?;
            e.texcoords.push(Vec2::new(t[0], t[1]));
        }
        _ => {
            let (n, count) = numbers::<3>(at, "vn", rest)?;
            if count != 3 {
                return Err(at.error(format!("vn takes x y z, got {count} numbers")));
            }
            // A zero or non-finite normal is repaired later, as its face's.
            e.normals.push(Vec3::from(n));
        }
    }
    Ok(())
}

/// "None" in a corner's texture coordinate or normal slot.
const NONE: u32 = u32::MAX;

/// Welds a model's corners into vertices: one vertex per distinct (v, vt, vn) within a model,
/// as a GPU wants them. A chain of (vt, vn) per position, reset for each model by a stamp
/// rather than by clearing, so that a file of many small models takes linear time.
struct Welder {
    stamp: Vec<u32>,
    head: Vec<u32>,
    entries: Vec<[u32; 4]>,
    model: u32,
}

impl Welder {
    fn new(positions: usize) -> Self {
        Self { stamp: vec![NONE; positions], head: vec![NONE; positions], entries: Vec::new(), model: 0 }
    }

    fn vertex(&mut self, [v, vt, vn]: [u32; 3], add: impl FnOnce() -> u32) -> u32 {
        let v = v as usize;
        if self.stamp[v] != self.model {
            self.stamp[v] = self.model;
            self.head[v] = NONE;
        }
        let mut e = self.head[v];
        while e != NONE {
            let [t, n, out, next] = self.entries[e as usize];
            if t == vt && n == vn {
                return out;
            }
            e = next;
        }
        let out = add();
        self.entries.push([vt, vn, out, self.head[v]]);
        self.head[v] = self.entries.len() as u32 - 1;
        out
    }

    fn next_model(&mut self) {
        self.model += 1;
        self.entries.clear();
    }
}

/// The faces read so far: finished parts (one per material) and the model being read (tobj's
/// unit: a run of faces under one `o`/`g` and `usemtl`, whose normals, when the file gives
/// none, are made from its own faces).
struct Builder<'a> {
    elements: &'a Elements,
    file: &'a str,
    parts: Vec<(Option<usize>, MeshData)>,
    part_of: HashMap<Option<usize>, usize>,
    model: MeshData,
    model_name: String,
    model_has_normals: bool,
    material: Option<usize>,
    welder: Welder,
    corners: Vec<[u32; 3]>,
    positions: Vec<Vec3>,
    triangles: Vec<u32>,
    warnings: Vec<String>,
}

impl<'a> Builder<'a> {
    fn new(elements: &'a Elements, file: &'a str) -> Self {
        Self {
            elements,
            file,
            parts: Vec::new(),
            part_of: HashMap::new(),
            model: MeshData::default(),
            model_name: String::new(),
            model_has_normals: false,
            material: None,
            welder: Welder::new(elements.positions.len()),
            corners: Vec::new(),
            positions: Vec::new(),
            triangles: Vec::new(),
            warnings: Vec::new(),
        }
    }

    /// Ends the model: its normals made or repaired, its faces added to its material's part.
    fn end_model(&mut self) {
        let mut model = std::mem::take(&mut self.model);
        self.welder.next_model();
        if model.indices.is_empty() {
            return;
        }
        if !self.model_has_normals {
            model.generate_normals();
        }
        self.model_has_normals = false;
        // Also where generated normals cancel out (two faces back to back).
        let fixed = model.repair_normals();
        if fixed > 0 {
            crate::verbose!(
                "{}: model {:?}: {fixed} corners have a zero or non-finite normal; they use their face's normal",
                self.file,
                self.model_name
            );
        }
        let next = self.parts.len();
        let index = *self.part_of.entry(self.material).or_insert(next);
        if index == next {
            self.parts.push((self.material, model));
        } else {
            let whole = &mut self.parts[index].1;
            let base = whole.vertices.len() as u32;
            whole.vertices.extend(model.vertices);
            whole.indices.extend(model.indices.iter().map(|i| i + base));
        }
    }

    /// A face's corner `v`, `v/vt`, `v//vn` or `v/vt/vn`, resolved against the elements of the
    /// file (`total`) and those before the line (`before`, for negative indices).
    fn corner(at: At, word: &[u8], total: [usize; 3], before: [usize; 3]) -> Result<[u32; 3], UserError> {
        let mut out = [NONE; 3];
        let mut fields = word.split(|&b| b == b'/');
        for (k, slot) in out.iter_mut().enumerate() {
            let Some(field) = fields.next() else { break };
            if field.is_empty() && k > 0 {
                continue;
            }
            let kind = ["vertex", "texture coordinate", "normal"][k];
            let plural = ["vertices", "texture coordinates", "normals"][k];
            let literal = wavefront::show(field);
            let Some(i) = std::str::from_utf8(field).ok().and_then(|f| f.parse::<i64>().ok()) else {
                let number = field.iter().all(|b| b.is_ascii_digit() || *b == b'-') && !field.is_empty();
                return Err(at.error(if number {
                    format!("face {kind} index {literal} is out of range")
                } else {
                    format!("face corner {:?} is not v, v/vt, v//vn or v/vt/vn", wavefront::show(word))
                }));
            };
            let resolved = match i {
                0 => return Err(at.error(format!("face {kind} index 0 (OBJ indices start at 1)"))),
                i if i > 0 && i as u64 > total[k] as u64 => {
                    return Err(
                        at.error(format!("face {kind} index {i} is out of range: the file has {} {plural}", total[k]))
                    )
                }
                i if i < 0 && i.unsigned_abs() > before[k] as u64 => {
                    return Err(at.error(format!(
                        "face {kind} index {i} is out of range: {} {plural} come before it",
                        before[k]
                    )))
                }
                i if i > 0 => i as usize - 1,
                i => before[k] - i.unsigned_abs() as usize,
            };
            *slot = resolved as u32;
        }
        if fields.next().is_some() {
            return Err(at.error(format!("face corner {:?} has more than three indices", wavefront::show(word))));
        }
        Ok(out)
    }

    /// One `f` line: its corners resolved, the polygon triangulated, the triangles added.
    fn face(&mut self, at: At, rest: &[u8], before: [usize; 3]) -> Result<(), UserError> {
        let e = self.elements;
        let total = [e.positions.len(), e.texcoords.len(), e.normals.len()];
        self.corners.clear();
        for word in wavefront::words(rest) {
            self.corners.push(Self::corner(at, word, total, before)?);
        }
        let n = self.corners.len();
        if n < 3 {
            return Err(at.error(format!("a face needs at least 3 corners, this one has {n}")));
        }
        self.triangles.clear();
        if n == 3 {
            self.triangles.extend_from_slice(&[0, 1, 2]);
        } else {
            self.positions.clear();
            self.positions.extend(self.corners.iter().map(|c| e.positions[c[0] as usize]));
            match triangulate::face(&self.positions, MAX_POLYGON_VERTICES, &mut self.triangles) {
                Ok(()) => {}
                Err(FaceError::NoEar) => self.warnings.push(at.say(format!(
                    "a face of {n} corners found no ear to clip (nearly degenerate?); it is drawn as a fan"
                ))),
                Err(FaceError::Crossing(i, j)) => {
                    return Err(at.error(format!(
                    "the face's edges {i} and {j} cross: a polygon that intersects itself has no inside to triangulate"
                )))
                }
                Err(FaceError::TooManyCorners) => {
                    return Err(at.error(format!(
                        "a concave face of {n} corners: at most {MAX_POLYGON_VERTICES} are triangulated"
                    )))
                }
            }
        }
        let (model, welder) = (&mut self.model, &mut self.welder);
        for &t in &self.triangles {
            let c = self.corners[t as usize];
            self.model_has_normals |= c[2] != NONE;
            let index = welder.vertex(c, || {
                let uv = if c[1] == NONE { Vec2::ZERO } else { e.texcoords[c[1] as usize] };
                let normal = if c[2] == NONE { Vec3::ZERO } else { e.normals[c[2] as usize] };
                // OBJ's v runs up, Vulkan's image rows run down.
                model.vertices.push(Vertex {
                    position: e.positions[c[0] as usize].into(),
                    normal: normal.into(),
                    uv: [uv.x, 1.0 - uv.y],
                    tangent: [0.0; 4],
                });
                model.vertices.len() as u32 - 1
            });
            model.indices.push(index);
        }
        Ok(())
    }
}

/// Each material name's index in the OBJ's materials.
type MaterialNames = HashMap<Vec<u8>, usize>;

/// The materials of the OBJ's `mtllib` lines, each file once, and each name's index (a name
/// defined again takes the later definition, as in tobj).
fn materials(
    source: &Source,
    rel: &str,
    file: &str,
    mtllibs: &[(usize, Vec<u8>)],
    warnings: &mut Vec<String>,
) -> Result<(Vec<MtlMaterial>, MaterialNames), UserError> {
    let mut all = Vec::new();
    let mut read = std::collections::HashSet::new();
    for (line, names) in mtllibs {
        let at = At { file, line: *line };
        // Several files may follow one mtllib; a file name may hold blanks (tobj reads the
        // line as one name): the whole line when it names a file, else each word.
        let whole = wavefront::beside(rel, names);
        let files = if source.exists(&whole) || !names.iter().any(u8::is_ascii_whitespace) {
            vec![whole]
        } else {
            wavefront::words(names).map(|w| wavefront::beside(rel, w)).collect()
        };
        for mtl_rel in files {
            if read.insert(mtl_rel.clone()) {
                // The MTL's own errors name it and their line; which OBJ line named it follows.
                let named = |e: UserError| UserError::Message(format!("{e} (the MTL of {})", at.say("mtllib")));
                all.extend(mtl::load(source, &mtl_rel, warnings).map_err(named)?);
            }
        }
    }
    let by_name = all.iter().enumerate().map(|(i, m)| (m.name.clone(), i)).collect();
    Ok((all, by_name))
}

/// Loads an OBJ as [`ObjFile`]. With `with_mtl`, the MTL files it names are read (a missing or
/// malformed one is an error naming it), and each part's texture coordinates follow its
/// colour map's `-s` and `-o`; without, they are ignored.
pub fn load_obj_parts(source: &Source, rel: &str, with_mtl: bool) -> Result<ObjFile, UserError> {
    let file = source.describe(rel);
    let text = wavefront::decode(source.read(rel, FileKind::Mesh)?);
    let mut elements = Elements::default();
    let mut mtllibs = Vec::new();
    for (line, text) in Lines::new(&text) {
        let at = At { file: &file, line };
        match wavefront::keyword(&text) {
            (key @ (b"v" | b"vt" | b"vn"), rest) => element(at, key, rest, &mut elements)?,
            (b"mtllib", rest) if with_mtl => mtllibs.push((line, rest.to_vec())),
            _ => {}
        }
    }
    let mut warnings = Vec::new();
    let (materials, by_name) = materials(source, rel, &file, &mtllibs, &mut warnings)?;

    let mut b = Builder::new(&elements, &file);
    let mut before = [0usize; 3];
    let mut material_name: Option<Vec<u8>> = None;
    let mut undefined = std::collections::HashSet::new();
    for (line, text) in Lines::new(&text) {
        let at = At { file: &file, line };
        let (key, rest) = wavefront::keyword(&text);
        match key {
            b"v" => before[0] += 1,
            b"vt" => before[1] += 1,
            b"vn" => before[2] += 1,
            b"f" | b"fo" => b.face(at, rest, before)?,
            b"o" | b"g" => {
                b.end_model();
                b.model_name = wavefront::show(rest).into_owned();
            }
            // A model per material, with the MTL or without, so that both make the same normals.
            b"usemtl" if material_name.as_deref() != Some(rest) => {
                b.end_model();
                material_name = Some(rest.to_vec());
                b.material = by_name.get(rest).copied();
                if with_mtl && b.material.is_none() && undefined.insert(rest.to_vec()) && undefined.len() <= 5 {
                    warnings.push(at.say(format!(
                        "usemtl {:?}: no MTL file of this OBJ defines it; its faces use the object's material",
                        wavefront::show(rest)
                    )));
                }
            }
            _ => {}
        }
    }
    b.end_model();
    if undefined.len() > 5 {
        warnings.push(format!("{file}: {} more materials that usemtl names are not defined", undefined.len() - 5));
    }
    warnings.append(&mut b.warnings);
    let mut parts = b.parts;
    if parts.iter().all(|(_, p)| p.indices.is_empty()) {
        return Err(UserError::Message(format!("{file}: the OBJ has no faces")));
    }
    for (id, part) in &mut parts {
        let map = id.and_then(|i| materials[i].diffuse_map.as_ref()).filter(|m| m.moves_uvs());
        if let Some(m) = map {
            // uv' = uv·s + o in OBJ's convention (v up), with the flip above undone and redone.
            for v in &mut part.vertices {
                let (u, t) = (v.uv[0], 1.0 - v.uv[1]);
                v.uv = [u * m.scale[0] + m.offset[0], 1.0 - (t * m.scale[1] + m.offset[1])];
            }
        }
    }
    for m in &materials {
        if let (Some(d), Some(b)) = (&m.diffuse_map, &m.bump_map) {
            if (d.scale, d.offset) != (b.scale, b.offset) {
                warnings.push(format!(
                    "{}: material {:?}: its bump map's -s/-o differ from map_Kd's; both follow map_Kd's",
                    m.origin,
                    wavefront::show(&m.name)
                ));
            }
        }
    }
    for w in &warnings {
        eprintln!("ashlar: warning: {w}");
    }
    Ok(ObjFile { parts, materials, warnings })
}
