//! What the rasterizer and the ray tracer share on the device: frames in flight and their set-0
//! uniforms ([`frame`]), textures ([`texture`]), the notes' texture filters as samplers
//! ([`sampler`]) and the input bounds of [`crate::limits`] for a device ([`budget`]). The
//! Rust/GLSL interface they both speak is [`crate::abi`].

pub mod budget;
pub mod frame;
pub mod sampler;
pub mod texture;
