//! The scene's geometry on the CPU: the viewing transform and projection ([`camera`]), model
//! transforms ([`transform`]), triangle meshes from OBJ and the built-in shapes ([`mesh`]) and
//! the triangulation of polygons ([`triangulate`]).
//! Procedural shapes tessellated to a screen-space error bound are the rasterizer's
//! (`raster::tessellate`): the ray tracer keeps them analytic.

pub mod camera;
pub mod mesh;
pub mod transform;
pub mod triangulate;
