//! Triangle meshes on the CPU, and the built-in shapes (OBJ files are read by `obj`).

use glam::{Vec2, Vec3};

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
