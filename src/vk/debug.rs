//! Debug names on objects and labels on command-buffer regions (VK_EXT_debug_utils), so that a
//! RenderDoc capture or a validation message names things (labels through [`super::Recorder::label`]).
//! No-ops when the extension is absent.

use std::ffi::CString;

use ash::vk;

use super::Device;

impl Device {
    pub fn name<H: vk::Handle>(&self, handle: H, name: &str) {
        let Some(du) = &self.debug_utils else { return };
        let Ok(name) = CString::new(name) else { return };
        let info = vk::DebugUtilsObjectNameInfoEXT::default().object_handle(handle).object_name(&name);
        // Naming is best effort: a failure changes nothing the renderer relies on.
        // SAFETY: the handle is alive and the name a NUL-terminated string that outlives the call.
        let _ = unsafe { du.set_debug_utils_object_name(&info) };
    }

    pub(super) fn begin_label(&self, cmd: vk::CommandBuffer, label: &str) {
        let Some(du) = &self.debug_utils else { return };
        let Ok(name) = CString::new(label) else { return };
        let info = vk::DebugUtilsLabelEXT::default().label_name(&name).color([0.3, 0.6, 0.9, 1.0]);
        // SAFETY: `cmd` is recording; the label string outlives the call.
        unsafe { du.cmd_begin_debug_utils_label(cmd, &info) };
    }

    pub(super) fn end_label(&self, cmd: vk::CommandBuffer) {
        if let Some(du) = &self.debug_utils {
            // SAFETY: `cmd` is recording, inside the label begun above.
            unsafe { du.cmd_end_debug_utils_label(cmd) };
        }
    }
}
