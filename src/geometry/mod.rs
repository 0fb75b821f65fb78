//! The scene's geometry on the CPU: the viewing transform and projection ([`camera`]), model
//! transforms ([`transform`]), triangle meshes and the built-in shapes ([`mesh`]), OBJ and MTL
//! files ([`obj`], [`mtl`], their shared text rules in [`wavefront`]) and the triangulation of
//! polygons ([`triangulate`]).
//! Procedural shapes tessellated to a screen-space error bound are the rasterizer's
//! (`raster::tessellate`): the ray tracer keeps them analytic.

pub mod camera;
pub mod mesh;
pub mod mtl;
pub mod obj;
pub mod transform;
pub mod triangulate;
pub mod wavefront;
