//! The scene's geometry on the CPU: the viewing transform and projection ([`camera`]), model
//! transforms ([`transform`]), triangle meshes from OBJ and the built-in shapes ([`mesh`]), and
//! procedural shapes tessellated to a screen-space error bound ([`tessellate`]).

pub mod camera;
pub mod mesh;
pub mod tessellate;
pub mod transform;
