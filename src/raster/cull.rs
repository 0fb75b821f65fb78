//! Back-face culling where it cannot change the picture. The mesh pipeline draws both sides of
//! every triangle (a one-sided surface seen from behind is drawn dark, as the notes define it),
//! but the far side of a closed mesh seen from outside is always hidden behind its near side:
//! drawing it costs rasterization and depth tests, and on lavapipe, where a UV sphere's far
//! triangles of a band come before the near ones of the next band, shading that is overwritten
//! (half of the sphere's pixels were shaded twice). So a draw culls its hidden side when
//!
//! - its mesh is closed and consistently wound with the front outwards ([`closed_outward`]:
//!   every directed edge has its reverse, after welding coincident positions, and the signed
//!   volume is positive), and
//! - the eye is outside it and no clipping plane opens it ([`CullView::hides_far_side`]: the
//!   world bounding box is farther from the eye than any point of the near plane's rectangle,
//!   and, with a finite far plane, wholly nearer than it).
//!
//! Then every pixel's nearest surface point is on the outside, the side kept, so the image is
//! the same (tested against the unculled draw in tests/raster_cull.rs).

use std::collections::HashMap;

use glam::{DVec3, Mat4, Vec3};

use crate::geometry::camera::Camera;
use crate::geometry::mesh::MeshData;

/// Which faces a mesh pipeline culls (`PipelineKey::cull`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Cull {
    #[default]
    None,
    /// Clockwise on screen: the inside of a closed mesh.
    Back,
    /// Counter-clockwise on screen: the inside of a closed mesh under a mirroring model matrix,
    /// which reverses the winding.
    Front,
}

impl Cull {
    pub fn flags(self) -> crate::vk::types::CullModeFlags {
        match self {
            Self::None => crate::vk::types::CullModeFlags::NONE,
            Self::Back => crate::vk::types::CullModeFlags::BACK,
            Self::Front => crate::vk::types::CullModeFlags::FRONT,
        }
    }
}

/// An axis-aligned box in world space.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bounds {
    pub min: Vec3,
    pub max: Vec3,
}

impl Bounds {
    /// The world box of `mesh` under `model` (the box of its object box's eight corners).
    pub fn of(mesh: &MeshData, model: &Mat4) -> Option<Self> {
        let (lo, hi) = object_box(mesh)?;
        Some(Self::of_box(lo, hi, model))
    }

    /// The world box of the object box (`lo`, `hi`) under `model`.
    pub fn of_box(lo: Vec3, hi: Vec3, model: &Mat4) -> Self {
        let corner = |i: u32| {
            Vec3::new(
                [lo.x, hi.x][i as usize & 1],
                [lo.y, hi.y][(i >> 1) as usize & 1],
                [lo.z, hi.z][(i >> 2) as usize & 1],
            )
        };
        let world = (0..8).map(|i| model.transform_point3(corner(i)));
        let (min, max) = world.fold((Vec3::INFINITY, Vec3::NEG_INFINITY), |(a, b), p| (a.min(p), b.max(p)));
        Self { min, max }
    }
}

/// The corners (min, max) of `mesh`'s box in its own space; None for no vertices.
pub fn object_box(mesh: &MeshData) -> Option<(Vec3, Vec3)> {
    let first = Vec3::from(mesh.vertices.first()?.position);
    Some(
        mesh.vertices.iter().fold((first, first), |(lo, hi), v| (lo.min(v.position.into()), hi.max(v.position.into()))),
    )
}

/// Whether `mesh` bounds a solid with its front faces (counter-clockwise) outwards: after
/// welding positions closer than a millionth of the box's diagonal (a UV sphere repeats its seam
/// and pole vertices), every directed edge a→b of a non-degenerate triangle is matched by as many
/// b→a, and the signed volume Σ p0·(p1 × p2) / 6 (divergence theorem) is positive.
pub fn closed_outward(mesh: &MeshData) -> bool {
    let ids = weld(mesh);
    let mut edges: HashMap<(u32, u32), i32> = HashMap::with_capacity(mesh.indices.len());
    let mut volume = 0.0f64;
    for t in mesh.indices.chunks_exact(3) {
        let w = [ids[t[0] as usize], ids[t[1] as usize], ids[t[2] as usize]];
        if w[0] == w[1] || w[1] == w[2] || w[2] == w[0] {
            continue;
        }
        for (a, b) in [(w[0], w[1]), (w[1], w[2]), (w[2], w[0])] {
            // +1 for a→b, −1 for b→a, on the unordered pair: a closed, consistently wound
            // surface sums to 0 on every edge.
            *edges.entry((a.min(b), a.max(b))).or_default() += if a < b { 1 } else { -1 };
        }
        let p = |i: u32| DVec3::from(Vec3::from(mesh.vertices[i as usize].position));
        volume += p(t[0]).dot(p(t[1]).cross(p(t[2]))) / 6.0;
    }
    !edges.is_empty() && edges.values().all(|&n| n == 0) && volume > 0.0
}

/// One id per group of positions within the weld tolerance (a hash grid of tolerance-sized
/// cells; a position joins the first earlier one in its own or a neighbouring cell).
fn weld(mesh: &MeshData) -> Vec<u32> {
    let Some((lo, hi)) = object_box(mesh) else { return Vec::new() };
    let eps = ((hi - lo).length() * 1e-6).max(f32::MIN_POSITIVE);
    let cell = |p: Vec3| ((p - lo) / eps).floor().as_ivec3();
    let mut grid: HashMap<glam::IVec3, Vec<u32>> = HashMap::new();
    let mut ids = Vec::with_capacity(mesh.vertices.len());
    let mut reps: Vec<Vec3> = Vec::new();
    for v in &mesh.vertices {
        let p = Vec3::from(v.position);
        let c = cell(p);
        let mut found = None;
        'search: for dz in -1..=1 {
            for dy in -1..=1 {
                for dx in -1..=1 {
                    if let Some(list) = grid.get(&(c + glam::IVec3::new(dx, dy, dz))) {
                        if let Some(&r) = list.iter().find(|&&r| reps[r as usize].distance(p) <= eps) {
                            found = Some(r);
                            break 'search;
                        }
                    }
                }
            }
        }
        let id = found.unwrap_or_else(|| {
            reps.push(p);
            let id = reps.len() as u32 - 1;
            grid.entry(c).or_default().push(id);
            id
        });
        ids.push(id);
    }
    ids
}

/// What decides, per frame, whether a closed mesh's far side can be culled: the eye, the radius
/// of the ball about it that holds the near plane's rectangle, and the far plane's distance
/// (infinite with reverse-Z).
#[derive(Clone, Copy, Debug)]
pub struct CullView {
    eye: DVec3,
    near_radius: f64,
    far: f64,
}

impl CullView {
    pub fn new(camera: &Camera, aspect: f64, reverse_z: bool) -> Self {
        // The near rectangle's corners are at near·(±t·aspect, ±t, 1) in view space,
        // t = tan(fov_y / 2); the frustum's part before the near plane lies in that ball.
        let t = (camera.fov_y.to_radians() * 0.5).tan();
        let near_radius = camera.near * (1.0 + t * t * (1.0 + aspect * aspect)).sqrt();
        Self { eye: camera.eye, near_radius, far: if reverse_z { f64::INFINITY } else { camera.far } }
    }

    /// The eye is outside `b` by more than the near ball's radius (so the eye is outside the
    /// solid and the near plane cuts nothing of it), and `b` is wholly within the far plane
    /// (conservatively: its farthest corner is nearer than the far distance).
    pub fn hides_far_side(&self, b: &Bounds) -> bool {
        let (min, max) = (b.min.as_dvec3(), b.max.as_dvec3());
        let nearest = self.eye.clamp(min, max);
        let farthest = DVec3::select(self.eye.cmpgt((min + max) * 0.5), min, max);
        self.eye.distance(nearest) > self.near_radius && self.eye.distance(farthest) < self.far
    }

    /// The faces `draw` culls this frame: its mesh's inside, if it is closed (`bounds` is then
    /// its world box) and hidden, else none.
    pub fn cull(&self, bounds: Option<&Bounds>, mirrored: bool) -> Cull {
        match bounds {
            Some(b) if self.hides_far_side(b) => {
                if mirrored {
                    Cull::Front
                } else {
                    Cull::Back
                }
            }
            _ => Cull::None,
        }
    }
}
