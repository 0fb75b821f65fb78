//! Command buffers and their submission: one-shot setup work ([`one_shot`]), and the slots of a
//! frame loop ([`CommandSlot`]: a command buffer with the fence its submissions signal, as
//! kajiya pairs them). Either way the commands are recorded through a [`Recorder`].

use std::cell::Cell;

use anyhow::Result;
use ash::vk;

use super::guard::{destroy_in_order, Destroy, Guard};
use super::{inject, sync, Check, Device, Recorder};

/// A command buffer from the device's upload pool.
struct UploadCommands(vk::CommandBuffer);

impl Destroy for UploadCommands {
    unsafe fn destroy(self, device: &Device) {
        // SAFETY: the caller's contract (no pending work); the buffer came from `upload_pool`.
        unsafe { device.raw.free_command_buffers(device.upload_pool, &[self.0]) };
        inject::freed(vk::ObjectType::COMMAND_BUFFER);
    }
}

/// `count` primary command buffers from `pool` (freed with it, or one by one by the caller).
fn allocate(device: &Device, pool: vk::CommandPool, count: u32) -> Result<Vec<vk::CommandBuffer>> {
    let info = vk::CommandBufferAllocateInfo::default()
        .command_pool(pool)
        .level(vk::CommandBufferLevel::PRIMARY)
        .command_buffer_count(count);
    inject::before("vkAllocateCommandBuffers")?;
    // SAFETY: the pool is alive and used from one thread at a time (a frame loop's, or the upload
    // pool, whose users are setup code and headless renders, never two at once on one device).
    Ok(unsafe { device.raw.allocate_command_buffers(&info) }.check("vkAllocateCommandBuffers")?)
}

/// Begins recording `cmd` (fresh, or reset) for one submission.
///
/// # Safety
/// `cmd` is from `device`, in the initial state, and no pending submission uses it.
unsafe fn begin(device: &Device, cmd: vk::CommandBuffer) -> Result<Recorder<'_>> {
    let info = vk::CommandBufferBeginInfo::default().flags(vk::CommandBufferUsageFlags::ONE_TIME_SUBMIT);
    // SAFETY: the caller's contract.
    unsafe {
        device.raw.begin_command_buffer(cmd, &info).check("vkBeginCommandBuffer")?;
        Ok(Recorder::new(device, cmd))
    }
}

/// Ends `rec` and submits it to the graphics queue, after `wait` (a semaphore and the stage that
/// waits for it), signalling `signal` and `fence`.
fn submit(
    rec: Recorder,
    wait: Option<(vk::Semaphore, vk::PipelineStageFlags)>,
    signal: &[vk::Semaphore],
    fence: vk::Fence,
) -> Result<()> {
    let (device, cmd) = (rec.device(), rec.raw());
    // SAFETY: `cmd` is recording (the recorder's contract).
    unsafe { device.raw.end_command_buffer(cmd) }.check("vkEndCommandBuffer")?;
    // At most one wait (the window's acquired image): slices of an Option, nothing allocated.
    let (wait_sem, wait_stage) = (wait.map(|w| w.0), wait.map(|w| w.1));
    let cmds = [cmd];
    let info = vk::SubmitInfo::default()
        .wait_semaphores(wait_sem.as_slice())
        .wait_dst_stage_mask(wait_stage.as_slice())
        .command_buffers(&cmds)
        .signal_semaphores(signal);
    inject::before("vkQueueSubmit")?;
    // SAFETY: the command buffer is executable and the arrays outlive the call; the fence is
    // unsignalled (the callers reset it or made it so) and no other thread submits to the queue.
    unsafe {
        device.raw.reset_fences(&[fence]).check("vkResetFences")?;
        device.raw.queue_submit(device.graphics_queue, &[info], fence).check("vkQueueSubmit")?;
    }
    Ok(())
}

/// Records `record` into a fresh command buffer, submits it to the graphics queue and waits.
/// The wait is deliberate: this is for setup and one-shot headless work, never the frame loop.
/// The command buffer and fence are freed on every path: after the wait, or (a failed wait
/// meaning a lost device, whose objects may be freed) at once.
pub fn one_shot(device: &Device, record: impl FnOnce(&Recorder)) -> Result<()> {
    let cmd = allocate(device, device.upload_pool, 1)?[0];
    inject::made(vk::ObjectType::COMMAND_BUFFER, 1);
    let cmd = Guard::new(device, UploadCommands(cmd));
    let fence = Guard::new(device, sync::fence(device, "one-shot fence", false)?);
    // SAFETY: `cmd` is fresh.
    let rec = unsafe { begin(device, cmd.0) }?;
    record(&rec);
    submit(rec, None, &[], *fence)?;
    // The guards free the command buffer and fence after this wait.
    sync::wait(device, *fence)
}

/// A pool whose command buffers are rerecorded one at a time (the frames in flight's).
pub fn frame_pool(device: &Device, name: &str) -> Result<vk::CommandPool> {
    let info = vk::CommandPoolCreateInfo::default()
        .queue_family_index(device.graphics_family)
        .flags(vk::CommandPoolCreateFlags::RESET_COMMAND_BUFFER);
    // SAFETY: a valid create info on a live device.
    let pool = inject::make("vkCreateCommandPool", || unsafe { device.raw.create_command_pool(&info, None) })?;
    device.name(pool, name);
    Ok(pool)
}

/// One frame in flight's commands: a command buffer (freed with its pool) and the fence its
/// submissions signal. The buffer is rerecorded only after [`CommandSlot::wait`] has seen the
/// last submission complete, which [`CommandSlot::begin`] checks.
pub struct CommandSlot {
    cmd: vk::CommandBuffer,
    fence: vk::Fence,
    /// No submission of the buffer is pending: none was made, or the fence was waited for since.
    idle: Cell<bool>,
}

destroy_in_order!(CommandSlot { fence } without { cmd, idle });

impl CommandSlot {
    /// A command buffer from `pool` (made by [`frame_pool`]) and a signalled fence.
    pub fn new(device: &Device, pool: vk::CommandPool, name: &str) -> Result<Self> {
        let cmd = allocate(device, pool, 1)?[0];
        device.name(cmd, &format!("{name} commands"));
        // Created signalled, so that the first wait returns at once.
        let fence = sync::fence(device, &format!("{name} fence"), true)?;
        Ok(Self { cmd, fence, idle: Cell::new(true) })
    }

    /// Blocks until the slot's last submission has completed (at once if none is pending).
    pub fn wait(&self, device: &Device) -> Result<()> {
        sync::wait(device, self.fence)?;
        self.idle.set(true);
        Ok(())
    }

    /// Begins recording the slot's command buffer anew. Its last submission must be known
    /// complete ([`CommandSlot::wait`]); recording over pending work is a bug, and panics.
    pub fn begin<'d>(&self, device: &'d Device) -> Result<Recorder<'d>> {
        assert!(self.idle.get(), "a frame slot is rerecorded before its fence was waited for");
        // SAFETY: no submission of the buffer is pending (`idle`, checked above), and its pool
        // (`frame_pool`'s) allows the reset, after which it is in the initial state.
        unsafe {
            device
                .raw
                .reset_command_buffer(self.cmd, vk::CommandBufferResetFlags::empty())
                .check("vkResetCommandBuffer")?;
            begin(device, self.cmd)
        }
    }

    /// Ends and submits `rec` (begun by [`CommandSlot::begin`]), after `wait` and signalling
    /// `signal` and the slot's fence.
    pub fn submit(
        &self,
        rec: Recorder,
        wait: Option<(vk::Semaphore, vk::PipelineStageFlags)>,
        signal: &[vk::Semaphore],
    ) -> Result<()> {
        assert_eq!(rec.raw(), self.cmd, "a recorder is submitted with the slot it was begun from");
        self.idle.set(false);
        submit(rec, wait, signal, self.fence)
    }
}
