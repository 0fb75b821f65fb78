//! Where a render pass's colour output goes next (read back, presented, or sampled by a later
//! pass), and the layout and dependency that follow from it: shared by the scene pass, the
//! skybox and the post chain.

use crate::vk::types as vk;

use crate::vk::barrier::{self, Use};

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
    /// How the image is used after the pass.
    pub fn next_use(self) -> Use {
        match self {
            Output::Readback => Use::TransferSrc,
            Output::Present => Use::Present,
            Output::Sampled => Use::FragmentSampled,
        }
    }

    pub fn final_layout(self) -> vk::ImageLayout {
        self.next_use().layout()
    }

    /// The dependency from a pass's colour writes to what uses the image next: the readback
    /// copy, presentation, or the next pass's fragment shader.
    pub fn dependency_out(self) -> vk::SubpassDependency {
        barrier::subpass_dependency(0, &[Use::ColorAttachmentWrite], vk::SUBPASS_EXTERNAL, &[self.next_use()])
    }
}
