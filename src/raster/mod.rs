//! The rasterizer, one file per concept: the render pass and pipelines ([`pass`]), where its
//! output goes ([`output`]), the z-buffer ([`depth`]), the attachments of a frame ([`targets`]),
//! the scene's resources, loaded and on the GPU ([`resources`], its meshes packed in [`mesh_buffers`]), what its pipelines compile in ([`specialize`]), the sky
//! cube map ([`sky`]), the HDR post chain ([`post`]), procedural shapes tessellated to a
//! screen-space error bound ([`tessellate`]) with levels of detail chosen per frame ([`lod`]),
//! shadow maps ([`shadow`]), the culling of closed meshes' hidden insides ([`cull`]) and of
//! objects outside the view ([`frustum`]), instanced draws ([`instances`]), the whole
//! rasterizer as one object ([`renderer`]) and headless rendering ([`offscreen`]).

pub mod cull;
pub mod depth;
pub mod frustum;
pub mod instances;
pub mod lod;
pub mod mesh_buffers;
pub mod offscreen;
pub mod output;
pub mod pass;
pub mod post;
pub mod renderer;
pub mod resources;
pub mod shadow;
pub mod sky;
pub mod specialize;
pub mod targets;
pub mod tessellate;
