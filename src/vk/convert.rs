//! Every conversion between Vulkan enums and the names users type or read, in one place.

use ash::vk;

pub fn device_type_name(t: vk::PhysicalDeviceType) -> &'static str {
    match t {
        vk::PhysicalDeviceType::DISCRETE_GPU => "discrete GPU",
        vk::PhysicalDeviceType::INTEGRATED_GPU => "integrated GPU",
        vk::PhysicalDeviceType::VIRTUAL_GPU => "virtual GPU",
        vk::PhysicalDeviceType::CPU => "CPU",
        _ => "other",
    }
}

/// The present modes a user can ask for, by name.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum PresentMode {
    /// v-sync: the queue of images waits for the vertical blank (double buffering at 2 images).
    Fifo,
    /// Triple buffering: the newest finished image replaces the queued one; no tearing, no wait.
    Mailbox,
    /// No v-sync: images are shown at once, and may tear.
    Immediate,
    /// v-sync unless a frame is late, then it shows at once (tears rather than stutters).
    FifoRelaxed,
}

impl PresentMode {
    pub const ALL: [PresentMode; 4] = [Self::Fifo, Self::Mailbox, Self::Immediate, Self::FifoRelaxed];

    pub fn to_vk(self) -> vk::PresentModeKHR {
        match self {
            Self::Fifo => vk::PresentModeKHR::FIFO,
            Self::Mailbox => vk::PresentModeKHR::MAILBOX,
            Self::Immediate => vk::PresentModeKHR::IMMEDIATE,
            Self::FifoRelaxed => vk::PresentModeKHR::FIFO_RELAXED,
        }
    }

    pub fn from_vk(m: vk::PresentModeKHR) -> Option<Self> {
        Self::ALL.into_iter().find(|p| p.to_vk() == m)
    }

    pub fn name(self) -> &'static str {
        match self {
            Self::Fifo => "fifo",
            Self::Mailbox => "mailbox",
            Self::Immediate => "immediate",
            Self::FifoRelaxed => "fifo-relaxed",
        }
    }

    /// The next mode in a fixed cycle, for the key that switches modes at run time.
    pub fn next(self) -> Self {
        let i = Self::ALL.iter().position(|&m| m == self).unwrap();
        Self::ALL[(i + 1) % Self::ALL.len()]
    }
}

pub fn present_mode_name(m: vk::PresentModeKHR) -> String {
    PresentMode::from_vk(m).map(|p| p.name().to_string()).unwrap_or_else(|| format!("{m:?}"))
}

pub fn format_name(f: vk::Format) -> String {
    format!("{f:?}")
}

pub fn sample_counts(flags: vk::SampleCountFlags) -> Vec<u32> {
    [1u32, 2, 4, 8, 16, 32, 64].into_iter().filter(|&n| flags.contains(vk::SampleCountFlags::from_raw(n))).collect()
}

/// Bytes per texel of the colour formats the renderer reads back.
pub fn bytes_per_pixel(f: vk::Format) -> Option<u32> {
    match f {
        vk::Format::R8G8B8A8_SRGB
        | vk::Format::R8G8B8A8_UNORM
        | vk::Format::B8G8R8A8_SRGB
        | vk::Format::B8G8R8A8_UNORM => Some(4),
        vk::Format::R16G16B16A16_SFLOAT => Some(8),
        _ => None,
    }
}

/// Whether the 8-bit format stores blue first (swapchain formats often do).
pub fn is_bgra(f: vk::Format) -> bool {
    matches!(f, vk::Format::B8G8R8A8_SRGB | vk::Format::B8G8R8A8_UNORM)
}

pub fn is_srgb(f: vk::Format) -> bool {
    matches!(f, vk::Format::R8G8B8A8_SRGB | vk::Format::B8G8R8A8_SRGB)
}
