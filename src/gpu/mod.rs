//! What the rasterizer and the ray tracer share on the device: the Rust/GLSL interface
//! ([`abi`]), frames in flight and their set-0 uniforms ([`frame`]), textures ([`texture`]) and
//! the notes' texture filters as samplers ([`sampler`]).

pub mod abi;
pub mod frame;
pub mod sampler;
pub mod texture;
