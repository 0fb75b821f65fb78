//! What a measurement was made on and with, for the files `ashlar study` and `ashlar bench --json`
//! write: the device as Vulkan describes it (name, type, IDs, driver, API version) and this build
//! of ashlar (version, git commit), so that two reports can be told apart and compared.

use crate::vk::types as vk;
use serde::{Deserialize, Serialize};

use crate::vk::convert::device_type_name;
use crate::vk::Device;

/// The device a report was measured on.
#[derive(Serialize, Deserialize, Debug, Clone, PartialEq)]
pub struct DeviceReport {
    pub name: String,
    /// `discrete GPU`, `integrated GPU`, `virtual GPU`, `CPU` or `other`.
    #[serde(rename = "type")]
    pub kind: String,
    pub vendor_id: u32,
    pub device_id: u32,
    /// VkPhysicalDeviceDriverProperties (Vulkan 1.2): e.g. `llvmpipe`, `NVIDIA`.
    pub driver_name: String,
    /// The driver's own version text, e.g. `Mesa 22.3.6 (LLVM 15.0.6)`.
    pub driver_info: String,
    /// `VkPhysicalDeviceProperties::driverVersion`, encoded as the vendor encodes it.
    pub driver_version: u32,
    /// The Vulkan version the device supports, `major.minor.patch`.
    pub api_version: String,
}

/// The build that measured.
#[derive(Serialize, Deserialize, Debug, Clone, PartialEq)]
pub struct BuildReport {
    pub ashlar_version: String,
    /// `git rev-parse HEAD` at build time, `unknown` outside a git checkout.
    pub git_commit: String,
}

impl DeviceReport {
    pub fn of(device: &Device) -> Self {
        let p = &device.properties;
        let (driver_name, driver_info) = device.driver_strings();
        Self {
            name: device.name_string(),
            kind: device_type_name(p.device_type).to_string(),
            vendor_id: p.vendor_id,
            device_id: p.device_id,
            driver_name,
            driver_info,
            driver_version: p.driver_version,
            api_version: format!(
                "{}.{}.{}",
                vk::api_version_major(p.api_version),
                vk::api_version_minor(p.api_version),
                vk::api_version_patch(p.api_version)
            ),
        }
    }
}

impl BuildReport {
    pub fn current() -> Self {
        Self {
            ashlar_version: env!("CARGO_PKG_VERSION").to_string(),
            git_commit: env!("ASHLAR_GIT_COMMIT").to_string(),
        }
    }
}
