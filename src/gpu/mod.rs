//! What the rasterizer and the ray tracer share on the device: frames in flight and their set-0
//! uniforms ([`frame`]), textures ([`texture`]) and the notes' texture filters as samplers
//! ([`sampler`]). The Rust/GLSL interface they both speak is [`crate::abi`].

pub mod frame;
pub mod sampler;
pub mod texture;
