//! Where a render pass's colour output goes next (read back, presented, or sampled by a later
//! pass), and the layout and dependency that follow from it: shared by the scene pass, the
//! skybox and the post chain.

use ash::vk;

/// What happens to the colour attachment after the pass.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Output {
    /// Copied to a buffer for a PNG (headless).
    Readback,
    /// Presented to a window.
    Present,
    /// Sampled by a later pass (the HDR image the post chain reads).
    Sampled,
}

impl Output {
    pub fn final_layout(self) -> vk::ImageLayout {
        match self {
            Output::Readback => vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
            Output::Present => vk::ImageLayout::PRESENT_SRC_KHR,
            Output::Sampled => vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL,
        }
    }

    /// The dependency from a pass's colour writes to what uses the image next: the readback
    /// copy, presentation, or the next pass's fragment shader.
    pub fn dependency_out(self) -> vk::SubpassDependency {
        let (stage, access) = match self {
            Output::Readback => (vk::PipelineStageFlags::TRANSFER, vk::AccessFlags::TRANSFER_READ),
            Output::Present => (vk::PipelineStageFlags::BOTTOM_OF_PIPE, vk::AccessFlags::empty()),
            Output::Sampled => (vk::PipelineStageFlags::FRAGMENT_SHADER, vk::AccessFlags::SHADER_READ),
        };
        vk::SubpassDependency::default()
            .src_subpass(0)
            .dst_subpass(vk::SUBPASS_EXTERNAL)
            .src_stage_mask(vk::PipelineStageFlags::COLOR_ATTACHMENT_OUTPUT)
            .src_access_mask(vk::AccessFlags::COLOR_ATTACHMENT_WRITE)
            .dst_stage_mask(stage)
            .dst_access_mask(access)
    }
}
