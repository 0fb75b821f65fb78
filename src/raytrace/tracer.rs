//! The trace pipeline kept across renders. Compiling `trace.comp` is most of a small render's
//! time on lavapipe (about a second, against milliseconds for a 64×48 frame), so a study that
//! traces many small scenes ([`crate::raytrace::stability`]) makes one [`Tracer`] and renders
//! every scene with it. [`crate::raytrace::gpu::render`] is a tracer used once.

use anyhow::Result;
use ash::vk;

use super::gpu::{check_trace_format, scene_layout, trace_compute, trace_scene, Compute, TraceOptions, TraceStats};
use crate::offscreen::Rendered;
use crate::scene::Scene;
use crate::vk::query::FrameTiming;
use crate::vk::Device;

/// The trace pipeline and the set-0 layout it was made with; any scene's set is compatible
/// with it (every scene's layout is defined the same way).
pub struct Tracer {
    layout: vk::DescriptorSetLayout,
    compute: Compute,
}

impl Tracer {
    pub fn new(device: &Device) -> Result<Self> {
        check_trace_format(device)?;
        let layout = scene_layout(device)?;
        match trace_compute(device, layout) {
            Ok(compute) => Ok(Self { layout, compute }),
            Err(e) => {
                unsafe { device.raw.destroy_descriptor_set_layout(layout, None) };
                Err(e)
            }
        }
    }

    /// [`crate::raytrace::gpu::render_with_stats`] with this pipeline.
    pub fn render(
        &self,
        device: &Device,
        scene: &Scene,
        width: u32,
        height: u32,
        opts: &TraceOptions,
    ) -> Result<(Rendered, TraceStats)> {
        self.trace(device, scene, width, height, opts, false, 1).map(|(r, _, stats)| (r, stats))
    }

    /// `frames` traces of one frame: the last image, every frame's GPU times (with `timings`),
    /// and the last frame's ray counters.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn trace(
        &self,
        device: &Device,
        scene: &Scene,
        width: u32,
        height: u32,
        opts: &TraceOptions,
        timings: bool,
        frames: u32,
    ) -> Result<(Rendered, Vec<FrameTiming>, TraceStats)> {
        trace_scene(device, &self.compute, scene, width, height, opts, timings, frames)
    }

    pub fn destroy(self, device: &Device) {
        self.compute.destroy(device);
        unsafe { device.raw.destroy_descriptor_set_layout(self.layout, None) };
    }
}
