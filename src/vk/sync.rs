//! Semaphores and fences: what orders a frame's submission with image acquisition and
//! presentation, and what the CPU waits on.

use anyhow::Result;
use ash::vk;

use super::{inject, Check, Device};

/// A binary semaphore, named for debugging tools.
pub fn semaphore(device: &Device, name: &str) -> Result<vk::Semaphore> {
    let info = vk::SemaphoreCreateInfo::default();
    // SAFETY: a default create info on a live device.
    let semaphore = inject::make("vkCreateSemaphore", || unsafe { device.raw.create_semaphore(&info, None) })?;
    device.name(semaphore, name);
    Ok(semaphore)
}

/// A fence, created signalled when `signalled` (so that a first wait on it returns at once).
pub fn fence(device: &Device, name: &str, signalled: bool) -> Result<vk::Fence> {
    let flags = if signalled { vk::FenceCreateFlags::SIGNALED } else { vk::FenceCreateFlags::empty() };
    let info = vk::FenceCreateInfo::default().flags(flags);
    // SAFETY: a valid create info on a live device.
    let fence = inject::make("vkCreateFence", || unsafe { device.raw.create_fence(&info, None) })?;
    device.name(fence, name);
    Ok(fence)
}

/// Blocks until `fence` signals.
pub(super) fn wait(device: &Device, fence: vk::Fence) -> Result<()> {
    // SAFETY: the fence is alive (the caller's).
    unsafe { device.raw.wait_for_fences(&[fence], true, u64::MAX) }.check("vkWaitForFences")?;
    Ok(())
}
