//! One cleanup idiom for constructors that make several Vulkan objects: each object goes into a
//! [`Guard`] as soon as it exists, and the constructor [`Guard::disarm`]s them all when it
//! succeeds. A `?` midway drops the guards made so far, which free their objects in reverse
//! order of creation (Rust drops locals in reverse order), so an error leaves nothing behind.
//! A guard that is never disarmed is a scoped object: a shader module freed after pipeline
//! creation, or a headless frame's attachments freed once its fence has signalled.
//!
//! [`Destroy`] is the one way an object is freed. The Vulkan handles get it here, from one table;
//! an owner of several objects gets it from [`destroy_in_order!`], which lists its fields in the
//! order they are freed; `Vec`, `Option`, pairs, triples and `RefCell` of owners free what they
//! hold. Only the two roots, [`super::Instance`] and [`super::Device`], free themselves in `Drop`.

use ash::vk;

use super::{inject, Device};

/// A Vulkan object, or a group of them, that can be freed.
pub trait Destroy {
    /// Frees the object(s).
    ///
    /// # Safety
    /// The GPU must be done with them (no pending submission refers to them) and nothing may
    /// use them afterwards.
    unsafe fn destroy(self, device: &Device);
}

macro_rules! destroy_handles {
    ($($ty:ty => $call:ident),* $(,)?) => {
        $(impl Destroy for $ty {
            unsafe fn destroy(self, device: &Device) {
                // SAFETY: the caller's contract (see the trait).
                unsafe { device.raw.$call(self, None) };
                inject::freed(<$ty as vk::Handle>::TYPE);
            }
        })*
    };
}

destroy_handles!(
    vk::Image => destroy_image,
    vk::Buffer => destroy_buffer,
    vk::Framebuffer => destroy_framebuffer,
    vk::ImageView => destroy_image_view,
    vk::Semaphore => destroy_semaphore,
    vk::Fence => destroy_fence,
    vk::RenderPass => destroy_render_pass,
    vk::Pipeline => destroy_pipeline,
    vk::PipelineLayout => destroy_pipeline_layout,
    vk::DescriptorSetLayout => destroy_descriptor_set_layout,
    vk::DescriptorPool => destroy_descriptor_pool,
    vk::ShaderModule => destroy_shader_module,
    vk::CommandPool => destroy_command_pool,
    vk::QueryPool => destroy_query_pool,
);

/// Memory from the device's allocator.
impl Destroy for gpu_allocator::vulkan::Allocation {
    unsafe fn destroy(self, device: &Device) {
        // Freeing only fails for a foreign allocation, which none of the device's is.
        let _ = device.allocator().free(self);
        inject::freed(vk::ObjectType::DEVICE_MEMORY);
    }
}

/// `Destroy` for a struct that owns Vulkan objects, from one list of its fields: those in the
/// braces are freed in the order listed (the reverse of creation), those after `without` own
/// nothing of their own (plain data, a descriptor set that goes with its pool, a sampler of the
/// device's cache). Every field is named in one list or the other, or the owner does not
/// compile: a field added later must be placed.
///
/// ```ignore
/// destroy_in_order!(
///     PostPass { pool, pipeline, pipeline_layout, set_layout, render_pass }
///     without { set, sampler, push }
/// );
/// ```
macro_rules! destroy_in_order {
    ($ty:ident { $($field:ident),* $(,)? } $(without { $($plain:ident),* $(,)? })?) => {
        impl $crate::vk::guard::Destroy for $ty {
            unsafe fn destroy(self, device: &$crate::vk::Device) {
                let $ty { $($field,)* $($($plain: _,)*)? } = self;
                // SAFETY: the caller's contract covers every object the owner holds, and each is
                // freed once, after those made from it.
                unsafe { $($crate::vk::guard::Destroy::destroy($field, device);)* }
            }
        }
    };
}
pub(crate) use destroy_in_order;

/// In reverse order: the last made is freed first.
impl<T: Destroy> Destroy for Vec<T> {
    unsafe fn destroy(self, device: &Device) {
        for x in self.into_iter().rev() {
            // SAFETY: the caller's contract covers every element.
            unsafe { x.destroy(device) };
        }
    }
}

/// The second first: a pair made in order.
impl<A: Destroy, B: Destroy> Destroy for (A, B) {
    unsafe fn destroy(self, device: &Device) {
        // SAFETY: the caller's contract covers both.
        unsafe {
            self.1.destroy(device);
            self.0.destroy(device);
        }
    }
}

/// The last first: a triple made in order.
impl<A: Destroy, B: Destroy, C: Destroy> Destroy for (A, B, C) {
    unsafe fn destroy(self, device: &Device) {
        // SAFETY: the caller's contract covers all three.
        unsafe {
            self.2.destroy(device);
            self.1.destroy(device);
            self.0.destroy(device);
        }
    }
}

impl<T: Destroy> Destroy for std::cell::RefCell<T> {
    unsafe fn destroy(self, device: &Device) {
        // SAFETY: the caller's contract.
        unsafe { self.into_inner().destroy(device) };
    }
}

impl<T: Destroy> Destroy for Option<T> {
    unsafe fn destroy(self, device: &Device) {
        if let Some(x) = self {
            // SAFETY: the caller's contract.
            unsafe { x.destroy(device) };
        }
    }
}

/// Frees its object when dropped, unless [`disarm`](Guard::disarm)ed. The holder promises that
/// no pending submission uses the object when the guard drops: a constructor that has submitted
/// nothing with it, or a scope that waited for its work.
pub struct Guard<'d, T: Destroy> {
    device: &'d Device,
    value: Option<T>,
}

impl<'d, T: Destroy> Guard<'d, T> {
    pub fn new(device: &'d Device, value: T) -> Self {
        Self { device, value: Some(value) }
    }

    /// The object, now owned by the caller (who frees it through its own `Destroy`).
    pub fn disarm(mut self) -> T {
        self.value.take().expect("a guard holds its value until disarmed")
    }
}

impl<T: Destroy> std::ops::Deref for Guard<'_, T> {
    type Target = T;
    fn deref(&self) -> &T {
        self.value.as_ref().expect("a guard holds its value until disarmed")
    }
}

impl<T: Destroy> std::ops::DerefMut for Guard<'_, T> {
    fn deref_mut(&mut self) -> &mut T {
        self.value.as_mut().expect("a guard holds its value until disarmed")
    }
}

impl<T: Destroy> Drop for Guard<'_, T> {
    fn drop(&mut self) {
        if let Some(v) = self.value.take() {
            // SAFETY: the holder's promise (see the type): no pending work uses the object, and it
            // was not handed out, so nothing refers to it afterwards.
            unsafe { v.destroy(self.device) };
        }
    }
}
