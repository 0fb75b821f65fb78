//! Physical-device choice, the logical device and its queues, and the memory allocator.
//!
//! [`Device`] is the one owner of shared device state (as in wgpu-hal): everything else borrows
//! it. It owns the [`Instance`] too, so that dropping a `Device` tears down in reverse order of
//! creation: allocator, samplers, command pool, device, messenger, instance.

use std::mem::ManuallyDrop;
use std::sync::Mutex;

use anyhow::{Context as _, Result};
use ash::vk;
use gpu_allocator::vulkan::{Allocator, AllocatorCreateDesc};

use super::capabilities::Capabilities;
use super::convert::device_type_name;
use super::samplers::SamplerCache;
use super::{Check, Instance};
use crate::error::UserError;

/// What the caller needs from a device.
#[derive(Default, Clone)]
pub struct DeviceRequest<'a> {
    /// `--device`: a case-insensitive substring of the device name, or an index into the list.
    pub selector: Option<&'a str>,
    /// The window surface the graphics queue must present to; `None` headless.
    pub surface: Option<vk::SurfaceKHR>,
}

/// What [`Device::depth_compare`] found for a depth format.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct DepthCompare {
    /// A comparison sampler may read it, with a linear filter too.
    pub compare: bool,
    /// ... whose linear filter weighs the four comparisons bilinearly, as the PCF kernel in pairs of texels
    /// relies on (shaders/include/shadow.glsl).
    pub bilinear: bool,
}

pub struct Device {
    /// The loader every device-level call goes through: this layer's alone.
    pub(super) raw: ash::Device,
    pub physical: vk::PhysicalDevice,
    pub properties: vk::PhysicalDeviceProperties,
    /// The features enabled: those of [`Capabilities::enabled_features`].
    pub features: vk::PhysicalDeviceFeatures,
    /// What the device offers of ashlar's optional extensions, features and properties.
    pub capabilities: Capabilities,
    /// The graphics queue; it also presents when a surface was given.
    pub(super) graphics_queue: vk::Queue,
    pub graphics_family: u32,
    /// A compute queue: a dedicated family when there is one, else the graphics queue.
    pub compute_queue: vk::Queue,
    pub compute_family: u32,
    pub(super) debug_utils: Option<ash::ext::debug_utils::Device>,
    pub(super) swapchain_loader: Option<ash::khr::swapchain::Device>,
    /// VK_KHR_acceleration_structure's loader, where the ray-query backend can run
    /// ([`Device::ray_query`]).
    pub(super) acceleration: Option<ash::khr::acceleration_structure::Device>,
    allocator: ManuallyDrop<Mutex<Allocator>>,
    /// Every sampler, shared by key ([`Device::sampler`]).
    pub(super) samplers: SamplerCache,
    /// For one-time uploads and setup work, never for per-frame recording.
    pub(super) upload_pool: vk::CommandPool,
    pub instance: Instance,
}

/// Ranking of device types: discrete > integrated > virtual > CPU > other.
fn type_rank(t: vk::PhysicalDeviceType) -> u32 {
    match t {
        vk::PhysicalDeviceType::DISCRETE_GPU => 4,
        vk::PhysicalDeviceType::INTEGRATED_GPU => 3,
        vk::PhysicalDeviceType::VIRTUAL_GPU => 2,
        vk::PhysicalDeviceType::CPU => 1,
        _ => 0,
    }
}

pub fn device_name(props: &vk::PhysicalDeviceProperties) -> String {
    props.device_name_as_c_str().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default()
}

/// Every physical device with its properties, in the loader's order (the order `--device INDEX`
/// refers to).
pub fn enumerate(instance: &Instance) -> Result<Vec<(vk::PhysicalDevice, vk::PhysicalDeviceProperties)>> {
    // SAFETY: the instance is alive.
    let devices = unsafe { instance.raw.enumerate_physical_devices() }.check("vkEnumeratePhysicalDevices")?;
    // SAFETY: the physical device (and surface) come from this live instance.
    Ok(devices.into_iter().map(|d| (d, unsafe { instance.raw.get_physical_device_properties(d) })).collect())
}

/// The driver's name and version text of a physical device of `instance` (empty on a device
/// older than Vulkan 1.2, which has no `VkPhysicalDeviceDriverProperties`).
pub fn driver_strings(instance: &Instance, physical: vk::PhysicalDevice) -> (String, String) {
    // SAFETY: `physical` was enumerated from this live instance.
    let props = unsafe { instance.raw.get_physical_device_properties(physical) };
    if props.api_version < vk::API_VERSION_1_2 {
        return Default::default();
    }
    let mut driver = vk::PhysicalDeviceDriverProperties::default();
    let mut props2 = vk::PhysicalDeviceProperties2::default().push_next(&mut driver);
    // SAFETY: a query on the live physical device into structures that outlive the call.
    unsafe { instance.raw.get_physical_device_properties2(physical, &mut props2) };
    let text = |c: Result<&std::ffi::CStr, _>| c.map(|c| c.to_string_lossy().into_owned()).unwrap_or_default();
    (text(driver.driver_name_as_c_str()), text(driver.driver_info_as_c_str()))
}

impl Device {
    pub fn new(instance: Instance, request: &DeviceRequest) -> Result<Self> {
        let candidates = enumerate(&instance)?;
        if candidates.is_empty() {
            return Err(UserError::Message(
                "no Vulkan device found (install mesa-vulkan-drivers for lavapipe, or a GPU driver)".into(),
            )
            .into());
        }

        // Usable = a Vulkan 1.2 device with a graphics queue that can present to the surface.
        let graphics_family = |pd: vk::PhysicalDevice| -> Option<u32> {
            // SAFETY: the physical device (and surface) come from this live instance.
            let families = unsafe { instance.raw.get_physical_device_queue_family_properties(pd) };
            families.iter().enumerate().find_map(|(i, f)| {
                let i = i as u32;
                let graphics = f.queue_flags.contains(vk::QueueFlags::GRAPHICS | vk::QueueFlags::COMPUTE);
                let present = match (request.surface, &instance.surface) {
                    // SAFETY: `pd` and the surface come from this live instance; `i` is one of
                    // `pd`'s queue families.
                    (Some(s), Some(loader)) => unsafe {
                        loader.get_physical_device_surface_support(pd, i, s).unwrap_or(false)
                    },
                    _ => true,
                };
                (graphics && present).then_some(i)
            })
        };
        let usable = |pd: vk::PhysicalDevice, p: &vk::PhysicalDeviceProperties| {
            p.api_version >= vk::API_VERSION_1_2 && graphics_family(pd).is_some()
        };

        let (physical, properties) = match request.selector {
            Some(sel) => {
                let found = match sel.parse::<usize>() {
                    Ok(i) => candidates.get(i).copied(),
                    Err(_) => {
                        let needle = sel.to_lowercase();
                        candidates.iter().copied().find(|(_, p)| device_name(p).to_lowercase().contains(&needle))
                    }
                };
                let (pd, p) = found.ok_or_else(|| {
                    let names: Vec<String> =
                        candidates.iter().enumerate().map(|(i, (_, p))| format!("{i}: {}", device_name(p))).collect();
                    UserError::Message(format!("--device {sel:?} matches no device; available: {}", names.join(", ")))
                })?;
                if !usable(pd, &p) {
                    return Err(UserError::Message(format!(
                        "device {:?} cannot be used: it needs Vulkan 1.2 and a graphics queue{}",
                        device_name(&p),
                        if request.surface.is_some() { " that presents to the window" } else { "" }
                    ))
                    .into());
                }
                (pd, p)
            }
            None => candidates
                .iter()
                .copied()
                .filter(|(pd, p)| usable(*pd, p))
                .max_by_key(|(_, p)| type_rank(p.device_type))
                .ok_or_else(|| UserError::Message("no Vulkan 1.2 device with a graphics queue was found".into()))?,
        };
        crate::verbose!(
            "using device {:?} ({}, Vulkan {}.{}.{})",
            device_name(&properties),
            device_type_name(properties.device_type),
            vk::api_version_major(properties.api_version),
            vk::api_version_minor(properties.api_version),
            vk::api_version_patch(properties.api_version)
        );

        let graphics_family = graphics_family(physical).unwrap();
        // SAFETY: the physical device (and surface) come from this live instance.
        let families = unsafe { instance.raw.get_physical_device_queue_family_properties(physical) };
        let compute_family = families
            .iter()
            .position(|f| {
                f.queue_flags.contains(vk::QueueFlags::COMPUTE) && !f.queue_flags.contains(vk::QueueFlags::GRAPHICS)
            })
            .map(|i| i as u32)
            .unwrap_or(graphics_family);

        let priorities = [1.0f32];
        let mut queue_infos = vec![vk::DeviceQueueCreateInfo::default()
            .queue_family_index(graphics_family)
            .queue_priorities(&priorities)];
        if compute_family != graphics_family {
            queue_infos.push(
                vk::DeviceQueueCreateInfo::default().queue_family_index(compute_family).queue_priorities(&priorities),
            );
        }

        // Enable only what the capability table lists and the device offers; users of a
        // capability check `capabilities` and fall back or name the missing one.
        let capabilities = Capabilities::probe(&instance, physical)?;
        capabilities.workarounds.apply_to_process();
        let features = capabilities.enabled_features();
        let mut extensions: Vec<*const i8> = Vec::new();
        if request.surface.is_some() {
            if !capabilities.swapchain {
                return Err(UserError::Message(format!(
                    "device {:?} lacks VK_KHR_swapchain, needed for a window",
                    device_name(&properties)
                ))
                .into());
            }
            extensions.push(ash::khr::swapchain::NAME.as_ptr());
        }

        // The ray-query backend's extensions and features, only where it can run at all.
        let ray_query = capabilities.ray_tracing.missing().is_none();
        let mut acceleration_features =
            vk::PhysicalDeviceAccelerationStructureFeaturesKHR::default().acceleration_structure(true);
        let mut ray_query_features = vk::PhysicalDeviceRayQueryFeaturesKHR::default().ray_query(true);
        let mut vulkan12 = vk::PhysicalDeviceVulkan12Features::default().buffer_device_address(true);
        let mut info = vk::DeviceCreateInfo::default().queue_create_infos(&queue_infos).enabled_features(&features);
        if ray_query {
            extensions.extend([
                ash::khr::acceleration_structure::NAME.as_ptr(),
                ash::khr::ray_query::NAME.as_ptr(),
                ash::khr::deferred_host_operations::NAME.as_ptr(),
            ]);
            info =
                info.push_next(&mut acceleration_features).push_next(&mut ray_query_features).push_next(&mut vulkan12);
        }
        let info = info.enabled_extension_names(&extensions);
        // SAFETY: `physical` was enumerated from this instance; `info` and its queue, extension and feature arrays outlive the call.
        let raw = unsafe { instance.raw.create_device(physical, &info, None) }.check("vkCreateDevice")?;
        // SAFETY: `raw` was created with a queue of this family.
        let graphics_queue = unsafe { raw.get_device_queue(graphics_family, 0) };
        // SAFETY: `raw` was created with a queue of this family.
        let compute_queue = unsafe { raw.get_device_queue(compute_family, 0) };

        let allocator = Allocator::new(&AllocatorCreateDesc {
            instance: instance.raw.clone(),
            device: raw.clone(),
            physical_device: physical,
            debug_settings: gpu_allocator::AllocatorDebugSettings { log_leaks_on_shutdown: true, ..Default::default() },
            buffer_device_address: ray_query,
            allocation_sizes: Default::default(),
        })
        .context("creating the GPU memory allocator")?;

        // SAFETY: a valid create info on a live device (the pool or layouts it names are alive); what it points at outlives the call.
        let upload_pool = unsafe {
            raw.create_command_pool(
                &vk::CommandPoolCreateInfo::default()
                    .queue_family_index(graphics_family)
                    .flags(vk::CommandPoolCreateFlags::TRANSIENT),
                None,
            )
        }
        .check("vkCreateCommandPool")?;

        let debug_utils =
            instance.debug_utils.as_ref().map(|_| ash::ext::debug_utils::Device::new(&instance.raw, &raw));
        let swapchain_loader = request.surface.map(|_| ash::khr::swapchain::Device::new(&instance.raw, &raw));
        let acceleration = ray_query.then(|| ash::khr::acceleration_structure::Device::new(&instance.raw, &raw));

        let device = Self {
            raw,
            physical,
            properties,
            features,
            capabilities,
            graphics_queue,
            graphics_family,
            compute_queue,
            compute_family,
            debug_utils,
            swapchain_loader,
            acceleration,
            allocator: ManuallyDrop::new(Mutex::new(allocator)),
            samplers: SamplerCache::default(),
            upload_pool,
            instance,
        };
        device.name(device.graphics_queue, "graphics queue");
        device.name(upload_pool, "upload command pool");
        Ok(device)
    }

    /// Whether the ray-query backend's extensions and features are enabled (the device offers
    /// them all); else what it lacks, named as Vulkan names it.
    pub fn ray_query(&self) -> Result<(), &'static str> {
        match self.acceleration {
            Some(_) => Ok(()),
            None => Err(self.capabilities.ray_tracing.missing().unwrap_or("VK_KHR_acceleration_structure")),
        }
    }

    pub fn name_string(&self) -> String {
        device_name(&self.properties)
    }

    /// The driver's name and version text (`VkPhysicalDeviceDriverProperties`, core in Vulkan
    /// 1.2, which [`Device::new`] requires): e.g. `llvmpipe` and `Mesa 25.0.7-2~bpo12+1 (LLVM 15.0.6)`.
    pub fn driver_strings(&self) -> (String, String) {
        driver_strings(&self.instance, self.physical)
    }

    /// What the device can do with `format` in each tiling (and in buffers).
    pub fn format_properties(&self, format: vk::Format) -> vk::FormatProperties {
        self.instance.format_properties(self.physical, format)
    }

    /// How the device samples the depth format `format` through a comparison sampler. Format
    /// features 2 (VK_KHR_format_feature_flags2, core in Vulkan 1.3) say whether it compares at
    /// all (SAMPLED_IMAGE_DEPTH_COMPARISON); before them every sampled depth format did. A
    /// linear comparison sampler is allowed wherever the format compares, but only with
    /// SAMPLED_IMAGE_FILTER_LINEAR (in either set of flags) does it weigh the four comparisons
    /// bilinearly; without it what it computes is the implementation's (Vulkan spec, "Format
    /// Feature Flags"), as on lavapipe 22.3, which lacks the bit for D32_SFLOAT and has it in 25.
    pub fn depth_compare(&self, format: vk::Format) -> DepthCompare {
        let sampled = self.format_properties(format).optimal_tiling_features;
        let legacy_linear = sampled.contains(vk::FormatFeatureFlags::SAMPLED_IMAGE_FILTER_LINEAR);
        if !self.capabilities.format_feature_flags2 {
            let compare = sampled.contains(vk::FormatFeatureFlags::SAMPLED_IMAGE);
            return DepthCompare { compare, bilinear: compare && legacy_linear };
        }
        let mut props3 = vk::FormatProperties3::default();
        let mut props2 = vk::FormatProperties2::default().push_next(&mut props3);
        // SAFETY: a query on the live physical device, which offers format features 2, into
        // structures that outlive the call.
        unsafe { self.instance.raw.get_physical_device_format_properties2(self.physical, format, &mut props2) };
        let features = props3.optimal_tiling_features;
        let compare = features.contains(vk::FormatFeatureFlags2::SAMPLED_IMAGE_DEPTH_COMPARISON);
        let linear = legacy_linear || features.contains(vk::FormatFeatureFlags2::SAMPLED_IMAGE_FILTER_LINEAR);
        DepthCompare { compare, bilinear: compare && linear }
    }

    /// The largest single allocation the device makes (`maxMemoryAllocationSize`, Vulkan 1.1's
    /// `VkPhysicalDeviceMaintenance3Properties`): 2 GiB on lavapipe.
    pub fn max_allocation(&self) -> u64 {
        let mut maintenance3 = vk::PhysicalDeviceMaintenance3Properties::default();
        let mut props2 = vk::PhysicalDeviceProperties2::default().push_next(&mut maintenance3);
        // SAFETY: a query on the live physical device into structures that outlive the call.
        unsafe { self.instance.raw.get_physical_device_properties2(self.physical, &mut props2) };
        maintenance3.max_memory_allocation_size
    }

    /// The size of the device's largest device-local memory heap, in bytes.
    pub fn largest_device_local_heap(&self) -> u64 {
        // SAFETY: a query on the live physical device.
        let memory = unsafe { self.instance.raw.get_physical_device_memory_properties(self.physical) };
        let heaps = memory.memory_heaps_as_slice().iter();
        heaps.filter(|h| h.flags.contains(vk::MemoryHeapFlags::DEVICE_LOCAL)).map(|h| h.size).max().unwrap_or(0)
    }

    pub(super) fn allocator(&self) -> std::sync::MutexGuard<'_, Allocator> {
        // A poisoned lock means a panic elsewhere already; the allocator itself is still sound.
        self.allocator.lock().unwrap_or_else(|e| e.into_inner())
    }

    /// Blocks until the device is idle. Only for teardown, resize and one-shot headless work.
    pub fn wait_idle(&self) -> Result<()> {
        // SAFETY: a live device; callers use it only where no other thread records on its queues.
        unsafe { self.raw.device_wait_idle() }.check("vkDeviceWaitIdle")?;
        Ok(())
    }
}

impl Drop for Device {
    fn drop(&mut self) {
        // SAFETY: `drop` has the device to itself; after the wait nothing is in flight, and every object made from it was freed by its owner (the samplers and the upload pool are freed here, before the device).
        unsafe {
            // Nothing may be in flight while we free; errors here cannot be acted on.
            let _ = self.raw.device_wait_idle();
            ManuallyDrop::drop(&mut self.allocator);
            self.samplers.destroy(&self.raw);
            self.raw.destroy_command_pool(self.upload_pool, None);
            self.raw.destroy_device(None);
        }
        // `instance` drops after this body: messenger, then instance.
    }
}
