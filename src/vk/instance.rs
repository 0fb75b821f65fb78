//! Instance creation, the validation layer and the debug-utils messenger.
//!
//! With validation on, `VK_LAYER_KHRONOS_validation` runs with synchronization validation
//! (`VkValidationFeaturesEXT`), every message at warning level or above goes to stderr, and errors
//! are counted in [`ValidationCounters`], which outlives the instance so that the leak reports the
//! layer makes inside `vkDestroyInstance` are counted too.

use std::ffi::{c_void, CStr, CString};
use std::sync::atomic::{AtomicU32, Ordering};
use std::sync::Arc;

use anyhow::{anyhow, Context as _, Result};
use ash::vk;

use super::Check;
use crate::error::UserError;

pub const VALIDATION_LAYER: &CStr = c"VK_LAYER_KHRONOS_validation";

/// Counts of validation messages, shared between the messenger callback and the program.
#[derive(Default, Debug)]
pub struct ValidationCounters {
    errors: AtomicU32,
    warnings: AtomicU32,
}

impl ValidationCounters {
    pub fn errors(&self) -> u32 {
        self.errors.load(Ordering::SeqCst)
    }
    pub fn warnings(&self) -> u32 {
        self.warnings.load(Ordering::SeqCst)
    }
}

pub struct Instance {
    entry: ash::Entry,
    /// The loader every instance-level call goes through: this layer's alone.
    pub(super) raw: ash::Instance,
    /// Present when the debug-utils extension was enabled (always with validation; otherwise when
    /// available, so that object names and labels reach tools such as RenderDoc).
    pub(super) debug_utils: Option<ash::ext::debug_utils::Instance>,
    messenger: vk::DebugUtilsMessengerEXT,
    pub counters: Arc<ValidationCounters>,
    pub validation: bool,
    /// Surface extension loader, present when created for a window.
    pub(super) surface: Option<ash::khr::surface::Instance>,
    /// The window surface, owned here so that it is destroyed after every device object and
    /// before the instance, whichever way the program ends (error paths included).
    window_surface: vk::SurfaceKHR,
}

/// What a window surface offers on a device.
#[derive(Clone, Debug)]
pub struct SurfaceSupport {
    pub formats: Vec<vk::SurfaceFormatKHR>,
    pub present_modes: Vec<vk::PresentModeKHR>,
    pub capabilities: vk::SurfaceCapabilitiesKHR,
}

unsafe extern "system" fn debug_callback(
    severity: vk::DebugUtilsMessageSeverityFlagsEXT,
    types: vk::DebugUtilsMessageTypeFlagsEXT,
    data: *const vk::DebugUtilsMessengerCallbackDataEXT<'_>,
    user: *mut c_void,
) -> vk::Bool32 {
    // SAFETY: `user` is the `ValidationCounters` the instance keeps alive until after
    // vkDestroyInstance; `data` is valid for the duration of the callback.
    let (counters, data) = unsafe { (&*(user as *const ValidationCounters), &*data) };
    let message = if data.p_message.is_null() {
        std::borrow::Cow::Borrowed("(no message)")
    } else {
        // SAFETY: a non-null p_message is a NUL-terminated string valid during the callback.
        unsafe { CStr::from_ptr(data.p_message) }.to_string_lossy()
    };
    let level = if severity.contains(vk::DebugUtilsMessageSeverityFlagsEXT::ERROR) {
        counters.errors.fetch_add(1, Ordering::SeqCst);
        "error"
    } else if severity.contains(vk::DebugUtilsMessageSeverityFlagsEXT::WARNING) {
        counters.warnings.fetch_add(1, Ordering::SeqCst);
        "warning"
    } else {
        "info"
    };
    eprintln!("vulkan {level} [{types:?}]: {message}");
    // Returning FALSE: the call that triggered the message proceeds, as the spec requires.
    vk::FALSE
}

fn messenger_info(counters: &Arc<ValidationCounters>) -> vk::DebugUtilsMessengerCreateInfoEXT<'static> {
    vk::DebugUtilsMessengerCreateInfoEXT::default()
        .message_severity(vk::DebugUtilsMessageSeverityFlagsEXT::WARNING | vk::DebugUtilsMessageSeverityFlagsEXT::ERROR)
        .message_type(
            vk::DebugUtilsMessageTypeFlagsEXT::GENERAL
                | vk::DebugUtilsMessageTypeFlagsEXT::VALIDATION
                | vk::DebugUtilsMessageTypeFlagsEXT::PERFORMANCE,
        )
        .pfn_user_callback(Some(debug_callback))
        .user_data(Arc::as_ptr(counters) as *mut c_void)
}

impl Instance {
    /// `surface_extensions`: what `ash_window::enumerate_required_extensions` asks for a window,
    /// empty for headless use (no surface, no display needed).
    pub fn new(validation: bool, surface_extensions: &[*const i8]) -> Result<Self> {
        // SAFETY: loading the system loader library; failure is an ordinary error.
        let entry = unsafe { ash::Entry::load() }.map_err(|e| {
            UserError::Message(format!("no Vulkan loader (libvulkan.so.1): {e}; install libvulkan1 and a driver"))
        })?;

        let layers =
            // SAFETY: the entry holds a loaded Vulkan library.
            unsafe { entry.enumerate_instance_layer_properties() }.check("vkEnumerateInstanceLayerProperties")?;
        let has_layer = |name: &CStr| layers.iter().any(|l| l.layer_name_as_c_str() == Ok(name));
        if validation && !has_layer(VALIDATION_LAYER) {
            return Err(UserError::Message(format!(
                "validation was asked for but {} is not installed (Debian: vulkan-validationlayers)",
                VALIDATION_LAYER.to_string_lossy()
            ))
            .into());
        }
        // SAFETY: the entry holds a loaded Vulkan library.
        let exts = unsafe { entry.enumerate_instance_extension_properties(None) }
            .check("vkEnumerateInstanceExtensionProperties")?;
        let has_debug_utils = exts.iter().any(|e| e.extension_name_as_c_str() == Ok(ash::ext::debug_utils::NAME));

        let mut extensions: Vec<*const i8> = surface_extensions.to_vec();
        if has_debug_utils {
            extensions.push(ash::ext::debug_utils::NAME.as_ptr());
        }
        let layer_ptrs: Vec<*const i8> = if validation { vec![VALIDATION_LAYER.as_ptr()] } else { vec![] };

        let app_name = CString::new("ashlar").unwrap();
        let app = vk::ApplicationInfo::default()
            .application_name(&app_name)
            .application_version(vk::make_api_version(0, 0, 1, 0))
            .engine_name(&app_name)
            .api_version(vk::API_VERSION_1_2);

        let counters = Arc::new(ValidationCounters::default());
        let sync_validation = [vk::ValidationFeatureEnableEXT::SYNCHRONIZATION_VALIDATION];
        let mut features = vk::ValidationFeaturesEXT::default().enabled_validation_features(&sync_validation);
        // Chained into the create info so that messages from vkCreateInstance / vkDestroyInstance
        // themselves (including the leak report) reach the same callback.
        let mut chained_messenger = messenger_info(&counters);
        let mut info = vk::InstanceCreateInfo::default()
            .application_info(&app)
            .enabled_layer_names(&layer_ptrs)
            .enabled_extension_names(&extensions);
        if validation {
            info = info.push_next(&mut features);
            if has_debug_utils {
                info = info.push_next(&mut chained_messenger);
            }
        }
        // No driver, or none with the window system's extensions, is the system's to fix (exit 1).
        // SAFETY: a valid create info; the layer, extension and validation-feature arrays it points at outlive the call.
        let raw = match unsafe { entry.create_instance(&info, None) } {
            Err(vk::Result::ERROR_INCOMPATIBLE_DRIVER) => {
                return Err(UserError::Message(
                    "no Vulkan driver found (vkCreateInstance: ERROR_INCOMPATIBLE_DRIVER); install mesa-vulkan-drivers for lavapipe, or a GPU driver".into(),
                )
                .into())
            }
            Err(vk::Result::ERROR_EXTENSION_NOT_PRESENT) if !surface_extensions.is_empty() => {
                return Err(UserError::Message("the Vulkan driver lacks the window system's surface extensions: `ashlar render` needs none".into()).into())
            }
            r => r.check("vkCreateInstance")?,
        };

        let debug_utils = has_debug_utils.then(|| ash::ext::debug_utils::Instance::new(&entry, &raw));
        let messenger = match (&debug_utils, validation) {
            // SAFETY: the instance is alive; the callback's user data (the counters) outlives the messenger.
            (Some(du), true) => unsafe { du.create_debug_utils_messenger(&messenger_info(&counters), None) }
                .check("vkCreateDebugUtilsMessengerEXT")
                .context("creating the validation messenger")?,
            _ => vk::DebugUtilsMessengerEXT::null(),
        };
        let surface = (!surface_extensions.is_empty()).then(|| ash::khr::surface::Instance::new(&entry, &raw));
        Ok(Self {
            entry,
            raw,
            debug_utils,
            messenger,
            counters,
            validation,
            surface,
            window_surface: vk::SurfaceKHR::null(),
        })
    }

    /// Creates the surface of a window; the instance must have been made with that window's
    /// surface extensions, and the window must outlive the instance.
    pub fn create_window_surface(
        &mut self,
        display: raw_window_handle::RawDisplayHandle,
        window: raw_window_handle::RawWindowHandle,
    ) -> Result<vk::SurfaceKHR> {
        if self.window_surface != vk::SurfaceKHR::null() {
            return Err(anyhow!("this instance already has a window surface"));
        }
        // SAFETY: the caller keeps the window alive for the instance's lifetime.
        let surface = unsafe { ash_window::create_surface(&self.entry, &self.raw, display, window, None) }
            .check("vkCreate*SurfaceKHR")?;
        self.window_surface = surface;
        Ok(surface)
    }

    /// The instance extensions a window on `display` needs (for [`Instance::new`]).
    pub fn surface_extensions(display: raw_window_handle::RawDisplayHandle) -> Result<&'static [*const i8]> {
        Ok(ash_window::enumerate_required_extensions(display).check("enumerating surface extensions")?)
    }

    /// The optional features `physical` offers.
    pub fn features(&self, physical: vk::PhysicalDevice) -> vk::PhysicalDeviceFeatures {
        // SAFETY: the physical device comes from this live instance.
        unsafe { self.raw.get_physical_device_features(physical) }
    }

    /// What `physical` can do with `format`.
    pub fn format_properties(&self, physical: vk::PhysicalDevice, format: vk::Format) -> vk::FormatProperties {
        // SAFETY: the physical device comes from this live instance.
        unsafe { self.raw.get_physical_device_format_properties(physical, format) }
    }

    /// What `surface` offers on `physical`: its formats, present modes and capabilities.
    pub fn surface_support(&self, physical: vk::PhysicalDevice, surface: vk::SurfaceKHR) -> Result<SurfaceSupport> {
        let loader = self.surface.as_ref().expect("an instance made with a window's surface extensions");
        // SAFETY: the physical device and the surface come from this live instance.
        unsafe {
            Ok(SurfaceSupport {
                formats: loader
                    .get_physical_device_surface_formats(physical, surface)
                    .check("vkGetPhysicalDeviceSurfaceFormatsKHR")?,
                present_modes: loader
                    .get_physical_device_surface_present_modes(physical, surface)
                    .check("vkGetPhysicalDeviceSurfacePresentModesKHR")?,
                capabilities: loader
                    .get_physical_device_surface_capabilities(physical, surface)
                    .check("vkGetPhysicalDeviceSurfaceCapabilitiesKHR")?,
            })
        }
    }

    /// API version of the loader (instance-level), for `ashlar info`.
    pub fn loader_version(&self) -> u32 {
        // SAFETY: the entry holds a loaded Vulkan library.
        unsafe { self.entry.try_enumerate_instance_version() }.ok().flatten().unwrap_or(vk::API_VERSION_1_0)
    }
}

impl Drop for Instance {
    fn drop(&mut self) {
        // SAFETY: the device that used the surface and messenger is dropped before its instance (Device owns Instance), so nothing refers to them.
        unsafe {
            if let Some(loader) = &self.surface {
                if self.window_surface != vk::SurfaceKHR::null() {
                    loader.destroy_surface(self.window_surface, None);
                }
            }
            if let Some(du) = &self.debug_utils {
                if self.messenger != vk::DebugUtilsMessengerEXT::null() {
                    du.destroy_debug_utils_messenger(self.messenger, None);
                }
            }
            self.raw.destroy_instance(None);
        }
    }
}
