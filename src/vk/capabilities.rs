//! What ashlar can use beyond Vulkan 1.2's core, probed once per physical device: one table of
//! optional extensions, features and properties, each with what it enables and what ashlar does
//! without it. [`Device::new`](super::Device::new) enables what the table lists and the device
//! offers; `ashlar info` prints the table; each user falls back (with a `-v` line) or refuses
//! (naming the extension or feature) where its entry says so.

use std::ffi::CStr;

use ash::vk;

use super::{Check, Instance, VkError};

/// How a capability is offered.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// A device extension, enabled by name.
    Extension,
    /// A `VkPhysicalDeviceFeatures` member, enabled when offered.
    Feature,
    /// A property the device reports; nothing to enable.
    Property,
}

/// One row of the table.
#[derive(Clone, Copy, Debug)]
pub struct Capability {
    /// The Vulkan name: `VK_KHR_swapchain`, `samplerAnisotropy`, …
    pub name: &'static str,
    pub kind: Kind,
    /// What ashlar does with it.
    pub enables: &'static str,
    /// What ashlar does on a device without it.
    pub without: &'static str,
}

pub const SWAPCHAIN: Capability = Capability {
    name: "VK_KHR_swapchain",
    kind: Kind::Extension,
    enables: "the window (`view`)",
    without: "`view` refuses, naming the extension; headless commands run",
};
pub const SAMPLER_ANISOTROPY: Capability = Capability {
    name: "samplerAnisotropy",
    kind: Kind::Feature,
    enables: "filter = \"anisotropic\"",
    without: "filters trilinearly, with a warning naming the material",
};
pub const TESSELLATION_SHADER: Capability = Capability {
    name: "tessellationShader",
    kind: Kind::Feature,
    enables: "displacement mapping on the GPU (the tessellation stages)",
    without: "a scene with displacement mapping is refused, naming the feature",
};
pub const SUBGROUP_ARITHMETIC: Capability = Capability {
    name: "subgroup arithmetic in compute",
    kind: Kind::Property,
    enables: "the ray tracer's ray counters summed per subgroup (one atomic per subgroup)",
    without: "the kernel built without it counts per invocation, with a -v line",
};

/// Every row, in the order `ashlar info` prints them.
pub const TABLE: [Capability; 4] = [SWAPCHAIN, SAMPLER_ANISOTROPY, TESSELLATION_SHADER, SUBGROUP_ARITHMETIC];

/// What one physical device offers of [`TABLE`], and the driver defects ashlar works around on it.
#[derive(Clone, Copy, Debug, Default)]
pub struct Capabilities {
    pub swapchain: bool,
    pub sampler_anisotropy: bool,
    pub tessellation_shader: bool,
    pub subgroup_arithmetic: bool,
    pub workarounds: Workarounds,
}

/// Driver defects ashlar works around, each applied only on the drivers where it was measured
/// (docs/bench.md#mesa-25) and tagged with the driver and version where it is applied.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Workarounds {
    /// WORKAROUND(lavapipe 22.3): an invocation whose sample loop runs past about 64
    /// iterations returns other values for its later samples, so a dispatch traces at most 64
    /// samples per pixel (docs/bench.md#batch-cap). Mesa 25's lavapipe gives one dispatch's
    /// picture bit for bit.
    pub long_sample_loops: bool,
    /// WORKAROUND(lavapipe 22.3): a pass's opening timestamp was deferred until the driver's
    /// next flush, after the pass had run, so the timer puts a barrier after it
    /// (docs/bench.md#timestamp-barrier). Mesa 25's lavapipe times a pass without it.
    pub deferred_timestamps: bool,
}

impl Workarounds {
    /// The workarounds a driver needs, from its Vulkan driver ID and version. Mesa encodes its
    /// own version in `driverVersion` as Vulkan does (22.3.6 → 22.3.6). Versions between the
    /// measured ones (23, 24) are treated as the older one.
    pub fn for_driver(driver_id: vk::DriverId, driver_version: u32) -> Self {
        let lavapipe_before_25 = driver_id == vk::DriverId::MESA_LLVMPIPE && vk::api_version_major(driver_version) < 25;
        Self { long_sample_loops: lavapipe_before_25, deferred_timestamps: lavapipe_before_25 }
    }
}

impl Capabilities {
    pub fn probe(instance: &Instance, physical: vk::PhysicalDevice) -> Result<Self, VkError> {
        let raw = &instance.raw;
        // SAFETY: `physical` was enumerated from this live instance.
        let extensions = unsafe { raw.enumerate_device_extension_properties(physical) }
            .check("vkEnumerateDeviceExtensionProperties")?;
        let has = |name: &CStr| extensions.iter().any(|e| e.extension_name_as_c_str() == Ok(name));
        // SAFETY: as above.
        let features = unsafe { raw.get_physical_device_features(physical) };
        let mut subgroup = vk::PhysicalDeviceSubgroupProperties::default();
        let mut driver = vk::PhysicalDeviceDriverProperties::default();
        // SAFETY: as above.
        let api = unsafe { raw.get_physical_device_properties(physical) }.api_version;
        let mut props2 = vk::PhysicalDeviceProperties2::default().push_next(&mut subgroup);
        // VkPhysicalDeviceDriverProperties is core from Vulkan 1.2 only.
        if api >= vk::API_VERSION_1_2 {
            props2 = props2.push_next(&mut driver);
        }
        // SAFETY: a query on the live physical device into structures that outlive the call.
        unsafe { raw.get_physical_device_properties2(physical, &mut props2) };
        let driver_version = props2.properties.driver_version;
        Ok(Self {
            swapchain: has(ash::khr::swapchain::NAME),
            sampler_anisotropy: features.sampler_anisotropy == vk::TRUE,
            tessellation_shader: features.tessellation_shader == vk::TRUE,
            subgroup_arithmetic: subgroup.supported_stages.contains(vk::ShaderStageFlags::COMPUTE)
                && subgroup.supported_operations.contains(vk::SubgroupFeatureFlags::ARITHMETIC),
            workarounds: Workarounds::for_driver(driver.driver_id, driver_version),
        })
    }

    /// Whether the device offers `c` (one of [`TABLE`]).
    pub fn offers(&self, c: &Capability) -> bool {
        match c.name {
            n if n == SWAPCHAIN.name => self.swapchain,
            n if n == SAMPLER_ANISOTROPY.name => self.sampler_anisotropy,
            n if n == TESSELLATION_SHADER.name => self.tessellation_shader,
            n if n == SUBGROUP_ARITHMETIC.name => self.subgroup_arithmetic,
            _ => false,
        }
    }

    /// The features to enable: the table's features that the device offers, nothing else.
    pub fn enabled_features(&self) -> vk::PhysicalDeviceFeatures {
        vk::PhysicalDeviceFeatures {
            sampler_anisotropy: self.sampler_anisotropy.into(),
            tessellation_shader: self.tessellation_shader.into(),
            ..Default::default()
        }
    }
}
