//! One-shot command submission for setup work (uploads, mipmap generation, readbacks).

use anyhow::Result;
use ash::vk;

use super::guard::{Destroy, Guard};
use super::{Check, Device};

/// A command buffer from the device's upload pool.
struct UploadCommands(vk::CommandBuffer);

impl Destroy for UploadCommands {
    unsafe fn destroy(self, device: &Device) {
        // SAFETY: the caller's contract (no pending work); the buffer came from `upload_pool`.
        unsafe { device.raw.free_command_buffers(device.upload_pool, &[self.0]) };
    }
}

/// Records `record` into a fresh command buffer, submits it to the graphics queue and waits.
/// The wait is deliberate: this is for setup and one-shot headless work, never the frame loop.
/// The command buffer and fence are freed on every path: after the wait, or (a failed wait
/// meaning a lost device, whose objects may be freed) at once.
pub fn one_shot(device: &Device, record: impl FnOnce(vk::CommandBuffer)) -> Result<()> {
    let d = &device.raw;
    let alloc = vk::CommandBufferAllocateInfo::default()
        .command_pool(device.upload_pool)
        .level(vk::CommandBufferLevel::PRIMARY)
        .command_buffer_count(1);
    // SAFETY: the upload pool is the device's and used from one thread at a time (its users
    // are setup code and headless renders, never two at once on one device).
    let cmd = unsafe { d.allocate_command_buffers(&alloc) }.check("vkAllocateCommandBuffers")?[0];
    let cmd = Guard::new(device, UploadCommands(cmd));
    // SAFETY: a default create info on a live device.
    let fence =
        Guard::new(device, unsafe { d.create_fence(&vk::FenceCreateInfo::default(), None) }.check("vkCreateFence")?);
    let begin = vk::CommandBufferBeginInfo::default().flags(vk::CommandBufferUsageFlags::ONE_TIME_SUBMIT);
    // SAFETY: `cmd` is fresh (initial state).
    unsafe { d.begin_command_buffer(cmd.0, &begin) }.check("vkBeginCommandBuffer")?;
    record(cmd.0);
    let cmds = [cmd.0];
    let submit = vk::SubmitInfo::default().command_buffers(&cmds);
    // SAFETY: `cmd` is recording and then executable; the fence is unsignalled and waited on
    // before the guards free either.
    unsafe {
        d.end_command_buffer(cmd.0).check("vkEndCommandBuffer")?;
        d.queue_submit(device.graphics_queue, &[submit], *fence).check("vkQueueSubmit")?;
        d.wait_for_fences(&[*fence], true, u64::MAX).check("vkWaitForFences")?;
    }
    Ok(())
}
