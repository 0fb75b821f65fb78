//! The GPU records (std430) the trace shaders read, mirrored in `shaders/include/rt_scene.glsl`:
//! objects, materials, BVH nodes, triangles, the push constants, and the test rays and hits.

use glam::Vec3;

/// `crate::gpu::abi::OBJ_*`, as rt_scene.glsl reads them.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u32)]
pub enum ObjectKind {
    /// The unit sphere in object space: for non-uniform scale (an ellipsoid).
    Sphere = crate::gpu::abi::OBJ_SPHERE,
    /// A sphere under a similarity transform, intersected in world space with its centre and
    /// radius: transforming the ray to the unit sphere would round the origin by ε relative to the
    /// radius, e.g. 1e-3 of the height of an origin 1 unit above a sphere of radius 10⁴, more
    /// than the whole error budget of the stable formula.
    SphereWorld = crate::gpu::abi::OBJ_SPHERE_WORLD,
    Plane = crate::gpu::abi::OBJ_PLANE,
    Disc = crate::gpu::abi::OBJ_DISC,
    Cylinder = crate::gpu::abi::OBJ_CYLINDER,
    Cone = crate::gpu::abi::OBJ_CONE,
    Torus = crate::gpu::abi::OBJ_TORUS,
    Polygon = crate::gpu::abi::OBJ_POLYGON,
    Mesh = crate::gpu::abi::OBJ_MESH,
    Cube = crate::gpu::abi::OBJ_CUBE,
}

#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
pub(in crate::raytrace) struct RtObject {
    pub(in crate::raytrace) world_to_object: [[f32; 4]; 4],
    pub(in crate::raytrace) object_to_world: [[f32; 4]; 4],
    pub(in crate::raytrace) normal_cols: [[f32; 4]; 3],
    pub(in crate::raytrace) info: [u32; 4],
    pub(in crate::raytrace) params: [f32; 4],
    pub(in crate::raytrace) velocity: [f32; 4],
}

#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
pub(in crate::raytrace) struct RtMaterial {
    pub(in crate::raytrace) ka: [f32; 4],
    pub(in crate::raytrace) kd: [f32; 4],
    pub(in crate::raytrace) ks_n: [f32; 4],
    pub(in crate::raytrace) rti: [f32; 4],
    pub(in crate::raytrace) uv_scale_flags: [f32; 4],
    /// The atlas sub-rectangle (u0, v0, u1, v1).
    pub(in crate::raytrace) uv_rect: [f32; 4],
}

/// [`crate::raytrace::cpu::bvh::BvhNode`] as plain data for the upload.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, bytemuck::Pod, bytemuck::Zeroable)]
pub(in crate::raytrace) struct GpuNode {
    pub(in crate::raytrace) min: [f32; 3],
    pub(in crate::raytrace) left_or_first: u32,
    pub(in crate::raytrace) max: [f32; 3],
    pub(in crate::raytrace) count: u32,
}

#[repr(C)]
#[derive(Clone, Copy, Debug, Default, bytemuck::Pod, bytemuck::Zeroable)]
pub(in crate::raytrace) struct RtTriangle {
    pub(in crate::raytrace) p: [[f32; 4]; 3],
    pub(in crate::raytrace) n: [[f32; 4]; 3],
}

#[repr(C)]
#[derive(Clone, Copy, Debug, Default, bytemuck::Pod, bytemuck::Zeroable)]
pub(in crate::raytrace) struct Push {
    pub(in crate::raytrace) size_spp_seed: [u32; 4],
    pub(in crate::raytrace) mode: [u32; 4],
    pub(in crate::raytrace) background_threshold: [f32; 4],
    pub(in crate::raytrace) misc: [f32; 4],
    pub(in crate::raytrace) lens: [f32; 4],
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
