//! The thin Vulkan layer. Every object here owns its handles and frees them in `destroy` (or
//! `Drop` for the two roots, [`Instance`] and [`Device`]), in reverse order of creation. Calls
//! to Vulkan stay visible in the code that needs them; this layer only removes repetition.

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
pub mod instance;
pub mod pipeline;
pub mod pipeline_cache;
pub mod query;
pub mod readback;
pub mod samplers;

pub use buffer::Buffer;
pub use device::{Device, DeviceRequest};
pub use image::Image;
pub use instance::{Instance, ValidationCounters};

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
