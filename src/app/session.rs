//! What one run of `ashlar` shares across its commands: the global options, the Vulkan
//! instances it made (with their validation counters, read after every object is gone), and the
//! scene named on the command line.

use std::path::PathBuf;
use std::sync::Arc;

use anyhow::Result;

use crate::app::cli::Args;
use crate::error::UserError;
use crate::scene::Scene;
use crate::vk::{Device, DeviceRequest, Instance, ValidationCounters};

/// What a run shares across commands: the global options and the validation counters of every
/// instance it made (checked after all Vulkan objects are gone, so leaks count too).
pub struct Session {
    pub validation: bool,
    pub device: Option<String>,
    counters: Vec<Arc<ValidationCounters>>,
}

impl Session {
    pub fn new(args: &Args) -> Self {
        let env = std::env::var("ASHLAR_VALIDATION").is_ok_and(|v| v == "1");
        Self { validation: args.validation || env, device: args.device.clone(), counters: Vec::new() }
    }

    pub fn instance(&mut self, surface_extensions: &[*const i8]) -> Result<Instance> {
        let instance = Instance::new(self.validation, surface_extensions)?;
        self.counters.push(instance.counters.clone());
        Ok(instance)
    }

    /// A headless device.
    pub fn headless_device(&mut self) -> Result<Device> {
        let instance = self.instance(&[])?;
        Device::new(instance, &DeviceRequest { selector: self.device.as_deref(), surface: None })
    }

    pub fn validation_errors(&self) -> u32 {
        self.counters.iter().map(|c| c.errors()).sum()
    }
}

pub fn load_scene(path: Option<&PathBuf>) -> Result<Scene, UserError> {
    match path {
        Some(p) => Scene::load(p),
        None => Ok(Scene::builtin()),
    }
}
