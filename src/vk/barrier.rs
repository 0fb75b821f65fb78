//! Barriers from a small vocabulary of uses, in the manner of vk-sync / kajiya's `AccessType`:
//! code names how a resource was used before and how it is used next, and [`Use::scope`]'s one
//! table turns each use into its pipeline stage, access mask and image layout. A barrier's
//! first scope keeps only the previous uses' writes (a read needs no availability operation);
//! its second scope takes every access of the next uses. [`super::Recorder`]'s
//! `image_barrier`, `buffer_barrier` and `memory_barrier` record them.

use ash::vk;

/// How a resource is used by a command (or, for the first few, by no command at all).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Use {
    /// Not used yet, or its contents are no longer wanted: layout UNDEFINED, nothing to wait for.
    Nothing,
    /// A swapchain image just acquired, whose submission waits for the acquisition at TRANSFER:
    /// contents discarded, and TRANSFER as the first scope so the barrier chains with that wait.
    AcquiredForTransfer,
    /// Written as a colour attachment.
    ColorAttachmentWrite,
    /// A colour attachment whose render pass ended in PRESENT_SRC_KHR (the window's pass). The
    /// first scope is ALL_COMMANDS so that it chains with the pass's final layout transition.
    PresentableColorAttachment,
    /// Read and written as the depth attachment (the depth test).
    DepthAttachment,
    /// Sampled in a fragment shader.
    FragmentSampled,
    /// Read as a uniform buffer by a compute shader.
    ComputeUniformRead,
    /// Written as a storage image or buffer by a compute shader.
    ComputeWrite,
    /// Read and written as a storage image or buffer by a compute shader.
    ComputeReadWrite,
    /// The source of a copy or blit.
    TransferSrc,
    /// The destination of a copy, blit or vkCmdUpdateBuffer.
    TransferDst,
    /// Handed to the presentation engine.
    Present,
    /// Read by the host after the submission's fence.
    HostRead,
    /// Read and written by an acceleration-structure build (the structures and their scratch).
    AccelerationBuild,
    /// An acceleration structure traced by a compute shader's ray queries.
    ComputeAccelerationRead,
}

/// What one use means to Vulkan.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Scope {
    pub stage: vk::PipelineStageFlags,
    pub access: vk::AccessFlags,
    /// The image layout the use needs (buffers ignore it).
    pub layout: vk::ImageLayout,
}

/// The access bits that write; only these go into a barrier's first scope.
const WRITES: vk::AccessFlags = vk::AccessFlags::from_raw(
    vk::AccessFlags::SHADER_WRITE.as_raw()
        | vk::AccessFlags::COLOR_ATTACHMENT_WRITE.as_raw()
        | vk::AccessFlags::DEPTH_STENCIL_ATTACHMENT_WRITE.as_raw()
        | vk::AccessFlags::TRANSFER_WRITE.as_raw()
        | vk::AccessFlags::HOST_WRITE.as_raw()
        | vk::AccessFlags::MEMORY_WRITE.as_raw()
        | vk::AccessFlags::ACCELERATION_STRUCTURE_WRITE_KHR.as_raw(),
);

impl Use {
    /// The table: every use's stage, access and layout.
    pub const fn scope(self) -> Scope {
        use vk::{AccessFlags as A, ImageLayout as L, PipelineStageFlags as S};
        let (stage, access, layout) = match self {
            Use::Nothing => (S::TOP_OF_PIPE, A::empty(), L::UNDEFINED),
            Use::AcquiredForTransfer => (S::TRANSFER, A::empty(), L::UNDEFINED),
            Use::ColorAttachmentWrite => {
                (S::COLOR_ATTACHMENT_OUTPUT, A::COLOR_ATTACHMENT_WRITE, L::COLOR_ATTACHMENT_OPTIMAL)
            }
            Use::PresentableColorAttachment => (S::ALL_COMMANDS, A::COLOR_ATTACHMENT_WRITE, L::PRESENT_SRC_KHR),
            Use::DepthAttachment => (
                S::from_raw(S::EARLY_FRAGMENT_TESTS.as_raw() | S::LATE_FRAGMENT_TESTS.as_raw()),
                A::from_raw(A::DEPTH_STENCIL_ATTACHMENT_READ.as_raw() | A::DEPTH_STENCIL_ATTACHMENT_WRITE.as_raw()),
                L::DEPTH_STENCIL_ATTACHMENT_OPTIMAL,
            ),
            Use::FragmentSampled => (S::FRAGMENT_SHADER, A::SHADER_READ, L::SHADER_READ_ONLY_OPTIMAL),
            Use::ComputeUniformRead => (S::COMPUTE_SHADER, A::UNIFORM_READ, L::GENERAL),
            Use::ComputeWrite => (S::COMPUTE_SHADER, A::SHADER_WRITE, L::GENERAL),
            Use::ComputeReadWrite => {
                (S::COMPUTE_SHADER, A::from_raw(A::SHADER_READ.as_raw() | A::SHADER_WRITE.as_raw()), L::GENERAL)
            }
            Use::TransferSrc => (S::TRANSFER, A::TRANSFER_READ, L::TRANSFER_SRC_OPTIMAL),
            Use::TransferDst => (S::TRANSFER, A::TRANSFER_WRITE, L::TRANSFER_DST_OPTIMAL),
            Use::Present => (S::BOTTOM_OF_PIPE, A::empty(), L::PRESENT_SRC_KHR),
            Use::HostRead => (S::HOST, A::HOST_READ, L::GENERAL),
            Use::AccelerationBuild => (
                S::ACCELERATION_STRUCTURE_BUILD_KHR,
                A::from_raw(A::ACCELERATION_STRUCTURE_READ_KHR.as_raw() | A::ACCELERATION_STRUCTURE_WRITE_KHR.as_raw()),
                L::GENERAL,
            ),
            Use::ComputeAccelerationRead => (S::COMPUTE_SHADER, A::ACCELERATION_STRUCTURE_READ_KHR, L::GENERAL),
        };
        Scope { stage, access, layout }
    }

    pub fn layout(self) -> vk::ImageLayout {
        self.scope().layout
    }
}

/// The two scopes of a dependency between the uses `prev` and the uses `next`: (src stage,
/// src access, dst stage, dst access). The first scope keeps only writes.
pub fn scopes(
    prev: &[Use],
    next: &[Use],
) -> (vk::PipelineStageFlags, vk::AccessFlags, vk::PipelineStageFlags, vk::AccessFlags) {
    let union = |uses: &[Use]| {
        uses.iter().fold((vk::PipelineStageFlags::empty(), vk::AccessFlags::empty()), |(s, a), u| {
            let scope = u.scope();
            (s | scope.stage, a | scope.access)
        })
    };
    let (src_stage, src_access) = union(prev);
    let (dst_stage, dst_access) = union(next);
    (src_stage, src_access & WRITES, dst_stage, dst_access)
}

/// The barrier that takes `range` of `image` from `prev` (and its layout) to `next`, with the
/// two stage masks to record it with.
pub fn image_barrier(
    image: vk::Image,
    range: vk::ImageSubresourceRange,
    prev: Use,
    next: Use,
) -> (vk::ImageMemoryBarrier<'static>, vk::PipelineStageFlags, vk::PipelineStageFlags) {
    let (src_stage, src_access, dst_stage, dst_access) = scopes(&[prev], &[next]);
    let barrier = vk::ImageMemoryBarrier::default()
        .old_layout(prev.layout())
        .new_layout(next.layout())
        .src_access_mask(src_access)
        .dst_access_mask(dst_access)
        .src_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
        .dst_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
        .image(image)
        .subresource_range(range);
    (barrier, src_stage, dst_stage)
}

/// The barrier on the whole of `buffer` from `prev` to `next`, with its two stage masks.
pub fn buffer_barrier(
    buffer: vk::Buffer,
    prev: Use,
    next: Use,
) -> (vk::BufferMemoryBarrier<'static>, vk::PipelineStageFlags, vk::PipelineStageFlags) {
    let (src_stage, src_access, dst_stage, dst_access) = scopes(&[prev], &[next]);
    let barrier = vk::BufferMemoryBarrier::default()
        .src_access_mask(src_access)
        .dst_access_mask(dst_access)
        .src_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
        .dst_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
        .buffer(buffer)
        .offset(0)
        .size(vk::WHOLE_SIZE);
    (barrier, src_stage, dst_stage)
}

/// The global memory barrier from every use in `prev` to every use in `next` (no layout
/// change), with its two stage masks.
pub fn memory_barrier(
    prev: &[Use],
    next: &[Use],
) -> (vk::MemoryBarrier<'static>, vk::PipelineStageFlags, vk::PipelineStageFlags) {
    let (src_stage, src_access, dst_stage, dst_access) = scopes(prev, next);
    (vk::MemoryBarrier::default().src_access_mask(src_access).dst_access_mask(dst_access), src_stage, dst_stage)
}

/// A subpass dependency from the uses `prev` in `src` to the uses `next` in `dst` (either may
/// be SUBPASS_EXTERNAL); the layouts are the attachments' business.
pub fn subpass_dependency(src: u32, prev: &[Use], dst: u32, next: &[Use]) -> vk::SubpassDependency {
    let (src_stage, src_access, dst_stage, dst_access) = scopes(prev, next);
    vk::SubpassDependency::default()
        .src_subpass(src)
        .dst_subpass(dst)
        .src_stage_mask(src_stage)
        .src_access_mask(src_access)
        .dst_stage_mask(dst_stage)
        .dst_access_mask(dst_access)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_read_before_the_barrier_makes_nothing_available() {
        let (src, src_access, dst, dst_access) = scopes(&[Use::TransferSrc], &[Use::FragmentSampled]);
        assert_eq!((src, src_access), (vk::PipelineStageFlags::TRANSFER, vk::AccessFlags::empty()));
        assert_eq!((dst, dst_access), (vk::PipelineStageFlags::FRAGMENT_SHADER, vk::AccessFlags::SHADER_READ));
    }

    #[test]
    fn several_uses_join_their_stages_and_accesses() {
        let (src, src_access, dst, dst_access) =
            scopes(&[Use::ComputeReadWrite, Use::TransferSrc], &[Use::TransferDst, Use::ComputeReadWrite]);
        let both = vk::PipelineStageFlags::COMPUTE_SHADER | vk::PipelineStageFlags::TRANSFER;
        assert_eq!((src, src_access), (both, vk::AccessFlags::SHADER_WRITE));
        assert_eq!(dst, both);
        assert_eq!(
            dst_access,
            vk::AccessFlags::TRANSFER_WRITE | vk::AccessFlags::SHADER_READ | vk::AccessFlags::SHADER_WRITE
        );
    }

    #[test]
    fn an_image_barrier_takes_its_layouts_from_the_uses() {
        let (b, src, dst) =
            image_barrier(vk::Image::null(), super::super::image::COLOR_RANGE, Use::Nothing, Use::TransferDst);
        assert_eq!((b.old_layout, b.new_layout), (vk::ImageLayout::UNDEFINED, vk::ImageLayout::TRANSFER_DST_OPTIMAL));
        assert_eq!((src, dst), (vk::PipelineStageFlags::TOP_OF_PIPE, vk::PipelineStageFlags::TRANSFER));
        assert_eq!((b.src_access_mask, b.dst_access_mask), (vk::AccessFlags::empty(), vk::AccessFlags::TRANSFER_WRITE));
    }

    #[test]
    fn the_depth_test_reads_and_writes() {
        let d = subpass_dependency(vk::SUBPASS_EXTERNAL, &[Use::DepthAttachment], 0, &[Use::DepthAttachment]);
        assert_eq!(d.src_access_mask, vk::AccessFlags::DEPTH_STENCIL_ATTACHMENT_WRITE);
        assert_eq!(
            d.dst_access_mask,
            vk::AccessFlags::DEPTH_STENCIL_ATTACHMENT_READ | vk::AccessFlags::DEPTH_STENCIL_ATTACHMENT_WRITE
        );
    }
}
