//! One cleanup idiom for constructors that make several Vulkan objects: each object goes into a
//! [`Guard`] as soon as it exists, and the constructor [`Guard::disarm`]s them all when it
//! succeeds. A `?` midway drops the guards made so far, which free their objects in reverse
//! order of creation (Rust drops locals in reverse order), so an error leaves nothing behind.
//! A guard that is never disarmed is a scoped object: a shader module freed after pipeline
//! creation, or a headless frame's attachments freed once its fence has signalled.

use ash::vk;

use super::Device;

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
                unsafe { device.raw.$call(self, None) }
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
    vk::Sampler => destroy_sampler,
    vk::ShaderModule => destroy_shader_module,
    vk::CommandPool => destroy_command_pool,
    vk::QueryPool => destroy_query_pool,
);

impl Destroy for vk::SwapchainKHR {
    unsafe fn destroy(self, device: &Device) {
        let loader = device.swapchain_loader.as_ref().expect("a swapchain exists only on a device made with a surface");
        // SAFETY: the caller's contract.
        unsafe { loader.destroy_swapchain(self, None) }
    }
}

/// Memory from the device's allocator.
impl Destroy for gpu_allocator::vulkan::Allocation {
    unsafe fn destroy(self, device: &Device) {
        // Freeing only fails for a foreign allocation, which none of the device's is.
        let _ = device.allocator().free(self);
    }
}

/// `Destroy` for types that free themselves with an `unsafe fn destroy(self, &Device)` of their
/// own, whose contract is the trait's.
macro_rules! impl_destroy {
    ($($ty:ty),* $(,)?) => {
        $(impl $crate::vk::guard::Destroy for $ty {
            unsafe fn destroy(self, device: &$crate::vk::Device) {
                // SAFETY: the same contract, passed on.
                unsafe { <$ty>::destroy(self, device) }
            }
        })*
    };
}
pub(crate) use impl_destroy;

impl_destroy!(super::Image, super::Buffer);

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

    /// The object, now owned by the caller (who frees it in its own `destroy`).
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
