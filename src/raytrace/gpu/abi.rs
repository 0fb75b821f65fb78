//! The ray tracer's side of the GPU interface: the object kinds, and the test rays and hits as
//! the API gives them. The std430 records themselves (objects, materials, BVH nodes, triangles,
//! the push constants) are written once in src/abi/records.rs, with their GLSL.

use glam::Vec3;

/// `crate::abi::OBJ_*`, as raytrace/traversal.glsl reads them.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u32)]
pub enum ObjectKind {
    /// The unit sphere in object space: for non-uniform scale (an ellipsoid).
    Sphere = crate::abi::OBJ_SPHERE,
    /// A sphere under a similarity transform, intersected in world space with its centre and
    /// radius: transforming the ray to the unit sphere would round the origin by ε relative to the
    /// radius, e.g. 1e-3 of the height of an origin 1 unit above a sphere of radius 10⁴, more
    /// than the whole error budget of the stable formula.
    SphereWorld = crate::abi::OBJ_SPHERE_WORLD,
    Plane = crate::abi::OBJ_PLANE,
    Disc = crate::abi::OBJ_DISC,
    Cylinder = crate::abi::OBJ_CYLINDER,
    Cone = crate::abi::OBJ_CONE,
    Torus = crate::abi::OBJ_TORUS,
    Polygon = crate::abi::OBJ_POLYGON,
    Mesh = crate::abi::OBJ_MESH,
    Cube = crate::abi::OBJ_CUBE,
}

pub use crate::abi::{GpuNode, RtMaterial, RtObject, RtTriangle, TracePush as Push};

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
