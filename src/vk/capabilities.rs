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
    /// Vulkan's ray-tracing extensions, reported by `ashlar info`. Where the ray-query backend
    /// can run ([`RayTracingExtensions::missing`] is `None`), `Device::new` enables its
    /// extensions and features; the ray tracer's own BVH runs on every device.
    pub ray_tracing: RayTracingExtensions,
    /// The VK_KHR_format_feature_flags2 extension (its FormatProperties3 says whether a depth
    /// format compares: `Device::depth_compare`). Queried, nothing to enable.
    pub format_feature_flags2: bool,
}

/// Which of Vulkan's ray-tracing extensions a device offers, and the features the ray-query
/// backend needs of them.
#[derive(Clone, Copy, Debug, Default)]
pub struct RayTracingExtensions {
    pub acceleration_structure: bool,
    pub ray_query: bool,
    pub ray_tracing_pipeline: bool,
    /// VK_KHR_deferred_host_operations, which VK_KHR_acceleration_structure requires.
    pub deferred_host_operations: bool,
    /// The features `accelerationStructure`, `rayQuery` and `bufferDeviceAddress`, each offered.
    pub acceleration_structure_feature: bool,
    pub ray_query_feature: bool,
    pub buffer_device_address: bool,
}

impl RayTracingExtensions {
    /// Each extension's name with whether it is offered, in the order `ashlar info` prints them.
    pub fn listed(&self) -> [(&'static str, bool); 3] {
        [
            ("VK_KHR_acceleration_structure", self.acceleration_structure),
            ("VK_KHR_ray_query", self.ray_query),
            ("VK_KHR_ray_tracing_pipeline", self.ray_tracing_pipeline),
        ]
    }

    /// What the ray-query backend (`--rt-backend ray-query`) lacks on this device, named as
    /// Vulkan names it; `None` where it can run.
    pub fn missing(&self) -> Option<&'static str> {
        let needs = [
            (self.acceleration_structure, "VK_KHR_acceleration_structure"),
            (self.ray_query, "VK_KHR_ray_query"),
            (self.deferred_host_operations, "VK_KHR_deferred_host_operations"),
            (self.acceleration_structure_feature, "the accelerationStructure feature"),
            (self.ray_query_feature, "the rayQuery feature"),
            (self.buffer_device_address, "the bufferDeviceAddress feature"),
        ];
        needs.iter().find(|(offered, _)| !offered).map(|&(_, name)| name)
    }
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
    /// WORKAROUND(lavapipe 25.0): a big draw's per-frame allocations in the driver (its binning)
    /// lie above glibc's mmap threshold, so every frame maps, faults in and clears fresh pages
    /// and unmaps them again; raising glibc's mmap and trim thresholds keeps them in the heap
    /// (docs/bench.md#frame-allocations). Mesa 22.3's lavapipe likewise. Process-wide:
    /// [`Workarounds::apply_to_process`].
    pub frame_allocations: bool,
}

impl Workarounds {
    /// The workarounds a driver needs, from its Vulkan driver ID and its driver info text.
    /// lavapipe reports `driverVersion` 0.0.1 whatever its release, so its Mesa version is read
    /// from `driverInfo` ("Mesa 25.0.7-2~bpo12+1 (LLVM 15.0.6)"). Versions between the measured
    /// ones (23, 24), and a text that names none, are treated as the older one.
    pub fn for_driver(driver_id: vk::DriverId, driver_info: &str) -> Self {
        let lavapipe_before_25 =
            driver_id == vk::DriverId::MESA_LLVMPIPE && mesa_major(driver_info).is_none_or(|major| major < 25);
        Self {
            long_sample_loops: lavapipe_before_25,
            deferred_timestamps: lavapipe_before_25,
            frame_allocations: driver_id == vk::DriverId::MESA_LLVMPIPE,
        }
    }

    /// The workarounds that are the process's, not the device's: made when a device is.
    pub fn apply_to_process(&self) {
        if self.frame_allocations {
            keep_frame_allocations_in_the_heap();
        }
    }
}

/// glibc's `mallopt`: allocations up to 64 MiB from the heap instead of their own mappings, and
/// up to 256 MiB of free heap kept rather than returned (see `Workarounds::frame_allocations`).
#[cfg(all(target_os = "linux", target_env = "gnu"))]
fn keep_frame_allocations_in_the_heap() {
    extern "C" {
        fn mallopt(param: std::ffi::c_int, value: std::ffi::c_int) -> std::ffi::c_int;
    }
    // glibc's malloc.h: M_TRIM_THRESHOLD and M_MMAP_THRESHOLD.
    const M_TRIM_THRESHOLD: std::ffi::c_int = -1;
    const M_MMAP_THRESHOLD: std::ffi::c_int = -3;
    // SAFETY: mallopt only sets the allocator's thresholds; it is safe to call at any time from
    // any thread (glibc takes its arena locks).
    unsafe {
        mallopt(M_MMAP_THRESHOLD, 64 << 20);
        mallopt(M_TRIM_THRESHOLD, 256 << 20);
    }
}

#[cfg(not(all(target_os = "linux", target_env = "gnu")))]
fn keep_frame_allocations_in_the_heap() {}

/// The major version of a Mesa driver's info text: the number after "Mesa ".
fn mesa_major(driver_info: &str) -> Option<u32> {
    let rest = &driver_info[driver_info.find("Mesa ")? + "Mesa ".len()..];
    rest.split(|c: char| !c.is_ascii_digit()).next()?.parse().ok()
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
        let mut acceleration = vk::PhysicalDeviceAccelerationStructureFeaturesKHR::default();
        let mut ray_query = vk::PhysicalDeviceRayQueryFeaturesKHR::default();
        let mut vulkan12 = vk::PhysicalDeviceVulkan12Features::default();
        let rt_offered = has(ash::khr::acceleration_structure::NAME) && has(ash::khr::ray_query::NAME);
        if rt_offered && api >= vk::API_VERSION_1_2 {
            let mut features2 = vk::PhysicalDeviceFeatures2::default()
                .push_next(&mut acceleration)
                .push_next(&mut ray_query)
                .push_next(&mut vulkan12);
            // SAFETY: a query on the live physical device, which offers both extensions, into
            // structures that outlive the call.
            unsafe { raw.get_physical_device_features2(physical, &mut features2) };
        }
        let driver_info = driver.driver_info_as_c_str().map(|c| c.to_string_lossy().into_owned()).unwrap_or_default();
        Ok(Self {
            swapchain: has(ash::khr::swapchain::NAME),
            sampler_anisotropy: features.sampler_anisotropy == vk::TRUE,
            tessellation_shader: features.tessellation_shader == vk::TRUE,
            subgroup_arithmetic: subgroup.supported_stages.contains(vk::ShaderStageFlags::COMPUTE)
                && subgroup.supported_operations.contains(vk::SubgroupFeatureFlags::ARITHMETIC),
            workarounds: Workarounds::for_driver(driver.driver_id, &driver_info),
            format_feature_flags2: has(ash::khr::format_feature_flags2::NAME),
            ray_tracing: RayTracingExtensions {
                acceleration_structure: has(ash::khr::acceleration_structure::NAME),
                ray_query: has(ash::khr::ray_query::NAME),
                ray_tracing_pipeline: has(ash::khr::ray_tracing_pipeline::NAME),
                deferred_host_operations: has(ash::khr::deferred_host_operations::NAME),
                acceleration_structure_feature: acceleration.acceleration_structure == vk::TRUE,
                ray_query_feature: ray_query.ray_query == vk::TRUE,
                buffer_device_address: vulkan12.buffer_device_address == vk::TRUE,
            },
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lavapipe_workarounds_follow_the_mesa_version_in_its_info_text() {
        let lvp = vk::DriverId::MESA_LLVMPIPE;
        let none = Workarounds::default();
        let new = Workarounds { frame_allocations: true, ..none };
        let old = Workarounds { long_sample_loops: true, deferred_timestamps: true, frame_allocations: true };
        // lavapipe's driverVersion is 0.0.1 on both; the info text is what tells them apart.
        assert_eq!(Workarounds::for_driver(lvp, "Mesa 25.0.7-2~bpo12+1 (LLVM 15.0.6)"), new);
        assert_eq!(Workarounds::for_driver(lvp, "Mesa 26.1.0-devel (git-abc) (LLVM 19.1.7)"), new);
        assert_eq!(Workarounds::for_driver(lvp, "Mesa 22.3.6 (LLVM 15.0.6)"), old);
        assert_eq!(Workarounds::for_driver(lvp, "Mesa 24.2.8-1 (LLVM 17.0.6)"), old);
        assert_eq!(Workarounds::for_driver(lvp, "an unknown build"), old);
        assert_eq!(Workarounds::for_driver(vk::DriverId::MESA_RADV, "Mesa 22.3.6"), none);
        assert_eq!(Workarounds::for_driver(vk::DriverId::NVIDIA_PROPRIETARY, ""), none);
    }
}
