//! The thin Vulkan layer, and the only code that calls Vulkan: `ash`'s loaders (the device, the
//! instance and their extensions) are private to it. Everything above names Vulkan's own types
//! through [`types`] and calls through this layer's functions, one per Vulkan call it needs:
//!
//! - **objects** are made by a function or constructor here ([`buffer`], [`image`], [`pipeline`],
//!   [`descriptors`], [`commands`], [`sync`], [`query`], [`swapchain`]) and freed through
//!   [`guard::Destroy`], which an owner of several gets from `guard::destroy_in_order!`;
//! - **commands** are recorded through a [`Recorder`] ([`record`]), a method per Vulkan command,
//!   with the render pass, the debug label and the GPU timer as scopes that end themselves;
//! - **barriers** are written as uses ([`barrier`]).
//!
//! Calls stay visible in the code that needs them: this layer removes repetition and the raw
//! handles, not the structure of the Vulkan program.

pub mod acceleration;
pub mod barrier;
pub mod buffer;
pub mod capabilities;
pub mod commands;
pub mod convert;
pub mod debug;
pub mod descriptors;
pub mod device;
pub mod guard;
pub mod image;
pub mod inject;
pub mod instance;
pub mod pipeline;
pub mod pipeline_cache;
pub mod query;
pub mod readback;
pub mod record;
pub mod samplers;
pub mod swapchain;
pub mod sync;

pub use buffer::Buffer;
pub use device::{DepthCompare, Device, DeviceRequest};
pub use image::Image;
pub use instance::{Instance, ValidationCounters};
pub use record::{Recorder, RenderPass};

/// Vulkan's own types (structs, enums, flags and handles), for the layers above to name formats,
/// extents, stages and handles with. They carry no way to call Vulkan: that needs the loaders,
/// which are this layer's alone. Code above writes `use crate::vk::types as vk;`.
pub use ash::vk as types;

/// A Vulkan failure that is not the user's fault: the call that failed and its result code.
#[derive(Debug, thiserror::Error)]
#[error("{call} failed: {result}")]
pub struct VkError {
    pub call: &'static str,
    pub result: ash::vk::Result,
}

/// Attach the name of the failing call to a `VkResult`.
pub trait Check<T> {
    fn check(self, call: &'static str) -> Result<T, VkError>;
}

impl<T> Check<T> for ash::prelude::VkResult<T> {
    fn check(self, call: &'static str) -> Result<T, VkError> {
        self.map_err(|result| VkError { call, result })
    }
}
