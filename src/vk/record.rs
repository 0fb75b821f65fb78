//! Recording: every command the renderer records goes through a [`Recorder`], one method per
//! Vulkan command, named after it (`vkCmdDrawIndexed` is `draw_indexed`), in the manner of
//! wgpu-hal's `CommandEncoder`: the raw device stays in this layer, and the calls stay one to one.
//!
//! Commands Vulkan opens and closes in pairs are scopes that close themselves when dropped: a
//! [`RenderPass`] (whose draws exist only inside it), a debug [`Label`] and a [`Timed`] pass (a
//! label with GPU timestamps around it). Dropped in reverse order of opening, as Rust drops
//! locals, they nest as Vulkan requires. A `RenderPass` derefs to its `Recorder` for the commands
//! valid inside a pass and out (binds, push constants, labels).
//!
//! New commands come in the same style: instanced draws are `draw_indexed` with an instance
//! count and a second vertex binding; an acceleration-structure build or a `vkCmdTraceRaysKHR`
//! is a method on `Recorder` that calls the extension's loader on [`Device`]; descriptor
//! indexing changes layouts and sets, not how they are bound.

use ash::vk;

use super::barrier::{self, Use};
use super::query::PassTimer;
use super::{Buffer, Device};

/// A command buffer in the recording state, with its device.
pub struct Recorder<'d> {
    device: &'d Device,
    cmd: vk::CommandBuffer,
}

impl<'d> Recorder<'d> {
    /// # Safety
    /// `cmd` was made from `device`, is in the recording state, and nothing else records into
    /// it while the recorder lives. Every handle a method records must stay alive until the
    /// submission that runs it has completed (the callers' frames and one-shots wait for it).
    pub(super) unsafe fn new(device: &'d Device, cmd: vk::CommandBuffer) -> Self {
        Self { device, cmd }
    }

    pub(super) fn raw(&self) -> vk::CommandBuffer {
        self.cmd
    }

    pub fn device(&self) -> &'d Device {
        self.device
    }

    // ---- State: inside a render pass and out ----

    pub fn bind_pipeline(&self, bind_point: vk::PipelineBindPoint, pipeline: vk::Pipeline) {
        // SAFETY: recording (the type's contract); the pipeline is alive until the submission completes.
        unsafe { self.device.raw.cmd_bind_pipeline(self.cmd, bind_point, pipeline) };
    }

    /// `sets` bound from set number `first` (no dynamic offsets).
    pub fn bind_descriptor_sets(
        &self,
        bind_point: vk::PipelineBindPoint,
        layout: vk::PipelineLayout,
        first: u32,
        sets: &[vk::DescriptorSet],
    ) {
        // SAFETY: recording; the layout and sets are alive, and the sets' layouts are `layout`'s.
        unsafe { self.device.raw.cmd_bind_descriptor_sets(self.cmd, bind_point, layout, first, sets, &[]) };
    }

    /// `value`'s bytes at `offset` of the push constants `stages` see.
    pub fn push_constants<T: bytemuck::Pod>(
        &self,
        layout: vk::PipelineLayout,
        stages: vk::ShaderStageFlags,
        offset: u32,
        value: &T,
    ) {
        // SAFETY: recording; the bytes are copied into the command buffer.
        unsafe { self.device.raw.cmd_push_constants(self.cmd, layout, stages, offset, bytemuck::bytes_of(value)) };
    }

    // ---- Compute ----

    pub fn dispatch(&self, x: u32, y: u32, z: u32) {
        // SAFETY: recording, outside a render pass, with a compute pipeline bound.
        unsafe { self.device.raw.cmd_dispatch(self.cmd, x, y, z) };
    }

    /// Workgroup counts read from `buffer` at `offset` (a `VkDispatchIndirectCommand`).
    pub fn dispatch_indirect(&self, buffer: &Buffer, offset: vk::DeviceSize) {
        // SAFETY: recording; the buffer is alive and has INDIRECT_BUFFER usage.
        unsafe { self.device.raw.cmd_dispatch_indirect(self.cmd, buffer.raw, offset) };
    }

    // ---- Transfers and clears ----

    pub fn copy_buffer(&self, src: &Buffer, dst: &Buffer, regions: &[vk::BufferCopy]) {
        // SAFETY: recording; both buffers are alive and the regions lie within them.
        unsafe { self.device.raw.cmd_copy_buffer(self.cmd, src.raw, dst.raw, regions) };
    }

    /// `src` into `dst`, which is in `layout` (TRANSFER_DST_OPTIMAL or GENERAL).
    pub fn copy_buffer_to_image(
        &self,
        src: &Buffer,
        dst: vk::Image,
        layout: vk::ImageLayout,
        regions: &[vk::BufferImageCopy],
    ) {
        // SAFETY: recording; the buffer and image are alive and the regions lie within them.
        unsafe { self.device.raw.cmd_copy_buffer_to_image(self.cmd, src.raw, dst, layout, regions) };
    }

    /// `src`, which is in `layout` (TRANSFER_SRC_OPTIMAL or GENERAL), into `dst`.
    pub fn copy_image_to_buffer(
        &self,
        src: vk::Image,
        layout: vk::ImageLayout,
        dst: &Buffer,
        regions: &[vk::BufferImageCopy],
    ) {
        // SAFETY: as in `copy_buffer_to_image`.
        unsafe { self.device.raw.cmd_copy_image_to_buffer(self.cmd, src, layout, dst.raw, regions) };
    }

    pub fn copy_image(
        &self,
        src: vk::Image,
        src_layout: vk::ImageLayout,
        dst: vk::Image,
        dst_layout: vk::ImageLayout,
        regions: &[vk::ImageCopy],
    ) {
        // SAFETY: recording; both images are alive, in the layouts given, and the regions within them.
        unsafe { self.device.raw.cmd_copy_image(self.cmd, src, src_layout, dst, dst_layout, regions) };
    }

    pub fn blit_image(
        &self,
        src: vk::Image,
        src_layout: vk::ImageLayout,
        dst: vk::Image,
        dst_layout: vk::ImageLayout,
        regions: &[vk::ImageBlit],
        filter: vk::Filter,
    ) {
        // SAFETY: as in `copy_image`; the formats allow blits (the callers check BLIT_SRC/DST).
        unsafe { self.device.raw.cmd_blit_image(self.cmd, src, src_layout, dst, dst_layout, regions, filter) };
    }

    /// `value`'s bytes into `dst` at `offset`, in command order (at most 64 KiB).
    pub fn update_buffer<T: bytemuck::Pod>(&self, dst: &Buffer, offset: vk::DeviceSize, value: &T) {
        // SAFETY: recording, outside a render pass; the buffer has TRANSFER_DST usage and the bytes fit it.
        unsafe { self.device.raw.cmd_update_buffer(self.cmd, dst.raw, offset, bytemuck::bytes_of(value)) };
    }

    /// `size` bytes of `dst` from `offset` set to the 32-bit `word`.
    pub fn fill_buffer(&self, dst: &Buffer, offset: vk::DeviceSize, size: vk::DeviceSize, word: u32) {
        // SAFETY: recording, outside a render pass; the buffer has TRANSFER_DST usage and the range lies within it.
        unsafe { self.device.raw.cmd_fill_buffer(self.cmd, dst.raw, offset, size, word) };
    }

    /// `ranges` of `image`, in `layout` (TRANSFER_DST_OPTIMAL or GENERAL), set to `color`.
    pub fn clear_color_image(
        &self,
        image: vk::Image,
        layout: vk::ImageLayout,
        color: &vk::ClearColorValue,
        ranges: &[vk::ImageSubresourceRange],
    ) {
        // SAFETY: recording, outside a render pass; the image has TRANSFER_DST usage.
        unsafe { self.device.raw.cmd_clear_color_image(self.cmd, image, layout, color, ranges) };
    }

    // ---- Barriers, from the uses of vk/barrier.rs ----

    /// `range` of `image` from its use `prev` (and that use's layout) to `next`.
    pub fn image_barrier(&self, image: vk::Image, range: vk::ImageSubresourceRange, prev: Use, next: Use) {
        let (barrier, src, dst) = barrier::image_barrier(image, range, prev, next);
        self.pipeline_barrier(src, dst, &[], &[], &[barrier]);
    }

    /// The whole of `buffer` from its use `prev` to `next`.
    pub fn buffer_barrier(&self, buffer: &Buffer, prev: Use, next: Use) {
        let (barrier, src, dst) = barrier::buffer_barrier(buffer.raw, prev, next);
        self.pipeline_barrier(src, dst, &[], &[barrier], &[]);
    }

    /// Every use in `prev` before every use in `next`, on all memory (no layout change): for
    /// resources used several ways in one frame.
    pub fn memory_barrier(&self, prev: &[Use], next: &[Use]) {
        let (barrier, src, dst) = barrier::memory_barrier(prev, next);
        self.pipeline_barrier(src, dst, &[barrier], &[], &[]);
    }

    /// Everything recorded before it finishes before anything after it starts; no memory made
    /// visible (what the GPU timer wants around a pass).
    pub fn execution_barrier(&self) {
        let all = vk::PipelineStageFlags::ALL_COMMANDS;
        self.pipeline_barrier(all, all, &[], &[], &[]);
    }

    fn pipeline_barrier(
        &self,
        src: vk::PipelineStageFlags,
        dst: vk::PipelineStageFlags,
        memory: &[vk::MemoryBarrier],
        buffers: &[vk::BufferMemoryBarrier],
        images: &[vk::ImageMemoryBarrier],
    ) {
        let flags = vk::DependencyFlags::empty();
        // SAFETY: recording; the barriers name live resources and point at no host memory.
        unsafe { self.device.raw.cmd_pipeline_barrier(self.cmd, src, dst, flags, memory, buffers, images) };
    }

    // ---- Queries (the GPU timer's) ----

    pub(super) fn reset_query_pool(&self, pool: vk::QueryPool, first: u32, count: u32) {
        // SAFETY: recording, outside a render pass; the queries lie within the pool.
        unsafe { self.device.raw.cmd_reset_query_pool(self.cmd, pool, first, count) };
    }

    pub(super) fn write_timestamp(&self, stage: vk::PipelineStageFlags, pool: vk::QueryPool, query: u32) {
        // SAFETY: recording; the query lies within the pool and was reset since its last write.
        unsafe { self.device.raw.cmd_write_timestamp(self.cmd, stage, pool, query) };
    }

    // ---- Scopes ----

    /// Begins `render_pass` on `framebuffer` over all of `extent`, its attachments cleared to
    /// `clears` (one per attachment that clears, in order); the pass ends when the returned
    /// scope drops.
    #[must_use = "the render pass ends when this is dropped"]
    pub fn render_pass(
        &self,
        render_pass: vk::RenderPass,
        framebuffer: vk::Framebuffer,
        extent: vk::Extent2D,
        clears: &[vk::ClearValue],
    ) -> RenderPass<'_, 'd> {
        let begin = vk::RenderPassBeginInfo::default()
            .render_pass(render_pass)
            .framebuffer(framebuffer)
            .render_area(vk::Rect2D { offset: vk::Offset2D::default(), extent })
            .clear_values(clears);
        // SAFETY: recording, outside a render pass; the pass and framebuffer are alive and compatible.
        unsafe { self.device.raw.cmd_begin_render_pass(self.cmd, &begin, vk::SubpassContents::INLINE) };
        RenderPass { rec: self }
    }

    /// A debug label around the commands recorded until the returned scope drops (for
    /// RenderDoc and validation messages; nothing without VK_EXT_debug_utils).
    #[must_use = "the label ends when this is dropped"]
    pub fn label(&self, name: &str) -> Label<'_, 'd> {
        self.device.begin_label(self.cmd, name);
        Label { rec: self }
    }

    /// A labelled pass, timed on the GPU by `timer` when there is one (else only labelled),
    /// until the returned scope drops.
    #[must_use = "the timed pass ends when this is dropped"]
    pub fn timed<'r>(&'r self, timer: Option<&'r mut PassTimer>, pass: &'static str) -> Timed<'r, 'd> {
        let timer = timer.map(|t| {
            t.begin(self, pass);
            &*t
        });
        let label = self.label(pass);
        Timed { label, timer }
    }
}

/// A render pass being recorded: the draws, and the state only draws use. Ends when dropped.
pub struct RenderPass<'r, 'd> {
    rec: &'r Recorder<'d>,
}

impl<'d> std::ops::Deref for RenderPass<'_, 'd> {
    type Target = Recorder<'d>;
    fn deref(&self) -> &Recorder<'d> {
        self.rec
    }
}

impl RenderPass<'_, '_> {
    fn raw(&self) -> (&ash::Device, vk::CommandBuffer) {
        (&self.rec.device.raw, self.rec.cmd)
    }

    pub fn set_viewport(&self, viewport: &vk::Viewport) {
        let (d, cmd) = self.raw();
        // SAFETY: recording inside a pass whose pipelines take the viewport as dynamic state.
        unsafe { d.cmd_set_viewport(cmd, 0, std::slice::from_ref(viewport)) };
    }

    pub fn set_scissor(&self, scissor: &vk::Rect2D) {
        let (d, cmd) = self.raw();
        // SAFETY: as in `set_viewport`.
        unsafe { d.cmd_set_scissor(cmd, 0, std::slice::from_ref(scissor)) };
    }

    /// The viewport and scissor over all of `extent`, depth range 0..1.
    pub fn set_full_viewport(&self, extent: vk::Extent2D) {
        let (width, height) = (extent.width as f32, extent.height as f32);
        self.set_viewport(&vk::Viewport { x: 0.0, y: 0.0, width, height, min_depth: 0.0, max_depth: 1.0 });
        self.set_scissor(&vk::Rect2D { offset: vk::Offset2D::default(), extent });
    }

    /// vkCmdSetDepthBias: `constant` in units of the depth format's resolution, `slope` × the
    /// triangle's depth slope, no clamp.
    pub fn set_depth_bias(&self, constant: f32, slope: f32) {
        let (d, cmd) = self.raw();
        // SAFETY: recording inside a pass whose pipeline takes the depth bias as dynamic state.
        unsafe { d.cmd_set_depth_bias(cmd, constant, 0.0, slope) };
    }

    /// `N` vertex buffers (each with its offset) at bindings `first..first + N`: one for the
    /// vertices, a second for per-instance data.
    pub fn bind_vertex_buffers<const N: usize>(&self, first: u32, buffers: [(&Buffer, vk::DeviceSize); N]) {
        let (raw, offsets) = (buffers.map(|(b, _)| b.raw), buffers.map(|(_, o)| o));
        let (d, cmd) = self.raw();
        // SAFETY: recording; the buffers are alive and have VERTEX_BUFFER usage.
        unsafe { d.cmd_bind_vertex_buffers(cmd, first, &raw, &offsets) };
    }

    pub fn bind_index_buffer(&self, buffer: &Buffer, offset: vk::DeviceSize, index_type: vk::IndexType) {
        let (d, cmd) = self.raw();
        // SAFETY: recording; the buffer is alive and has INDEX_BUFFER usage.
        unsafe { d.cmd_bind_index_buffer(cmd, buffer.raw, offset, index_type) };
    }

    pub fn draw(&self, vertex_count: u32, instance_count: u32, first_vertex: u32, first_instance: u32) {
        let (d, cmd) = self.raw();
        // SAFETY: recording inside a render pass, with a graphics pipeline and its state bound.
        unsafe { d.cmd_draw(cmd, vertex_count, instance_count, first_vertex, first_instance) };
    }

    pub fn draw_indexed(
        &self,
        index_count: u32,
        instance_count: u32,
        first_index: u32,
        vertex_offset: i32,
        first_instance: u32,
    ) {
        let (d, cmd) = self.raw();
        // SAFETY: as in `draw`, with an index buffer bound.
        unsafe { d.cmd_draw_indexed(cmd, index_count, instance_count, first_index, vertex_offset, first_instance) };
    }

    /// `count` draws read from `buffer` at `offset`, `stride` bytes apart (`VkDrawIndirectCommand`).
    pub fn draw_indirect(&self, buffer: &Buffer, offset: vk::DeviceSize, count: u32, stride: u32) {
        let (d, cmd) = self.raw();
        // SAFETY: as in `draw`; the buffer has INDIRECT_BUFFER usage and holds the commands.
        unsafe { d.cmd_draw_indirect(cmd, buffer.raw, offset, count, stride) };
    }

    /// As `draw_indirect`, of `VkDrawIndexedIndirectCommand`s.
    pub fn draw_indexed_indirect(&self, buffer: &Buffer, offset: vk::DeviceSize, count: u32, stride: u32) {
        let (d, cmd) = self.raw();
        // SAFETY: as in `draw_indirect`, with an index buffer bound.
        unsafe { d.cmd_draw_indexed_indirect(cmd, buffer.raw, offset, count, stride) };
    }
}

impl Drop for RenderPass<'_, '_> {
    fn drop(&mut self) {
        let (d, cmd) = self.raw();
        // SAFETY: recording inside the render pass this scope began.
        unsafe { d.cmd_end_render_pass(cmd) };
    }
}

/// A debug label's region; ends when dropped.
pub struct Label<'r, 'd> {
    rec: &'r Recorder<'d>,
}

impl Drop for Label<'_, '_> {
    fn drop(&mut self) {
        self.rec.device.end_label(self.rec.cmd);
    }
}

/// A timed, labelled pass; its closing timestamp is written when dropped.
pub struct Timed<'r, 'd> {
    label: Label<'r, 'd>,
    timer: Option<&'r PassTimer>,
}

impl Drop for Timed<'_, '_> {
    fn drop(&mut self) {
        if let Some(t) = self.timer {
            t.end(self.label.rec);
        }
        // The label ends after this body, around the closing timestamp too.
    }
}
