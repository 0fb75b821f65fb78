//! The trace pipeline kept across renders. Compiling `trace.comp` is most of a small render's
//! time on lavapipe (about a second, against milliseconds for a 64×48 frame), so a study that
//! traces many small scenes ([`crate::raytrace::stability`]) makes one [`Tracer`] and renders
//! every scene with it. [`render`] is a tracer used once.

use anyhow::Result;
use ash::vk;

use super::compute::{trace_compute, Compute};
use super::batches::{Control, Reached};
use super::headless::{check_trace_format, trace_scene, Traced};
use super::scene::scene_layout;
use super::{TraceOptions, TraceStats};
use crate::readback::Rendered;
use crate::scene::Scene;
use crate::vk::guard::Guard;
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
        let layout = Guard::new(device, scene_layout(device)?);
        let compute = trace_compute(device, *layout)?;
        Ok(Self { layout: layout.disarm(), compute })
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
        self.trace(device, scene, width, height, opts, false, 1, &mut Control::default())
            .map(|(r, _, stats, _)| (r, stats))
    }

    /// [`crate::raytrace::gpu::render_controlled`] with this pipeline.
    pub fn render_controlled(
        &self,
        device: &Device,
        scene: &Scene,
        width: u32,
        height: u32,
        opts: &TraceOptions,
        control: &mut Control,
    ) -> Result<(Rendered, TraceStats, Reached)> {
        self.trace(device, scene, width, height, opts, false, 1, control).map(|(r, _, stats, reached)| (r, stats, reached))
    }

    /// `frames` traces of one frame under `control`: the last image, every frame's GPU times
    /// (with `timings`), the last frame's ray counters, and how far its samples got.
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
        control: &mut Control,
    ) -> Result<Traced> {
        trace_scene(device, &self.compute, scene, width, height, opts, timings, frames, control)
    }

    pub fn destroy(self, device: &Device) {
        self.compute.destroy(device);
        unsafe { device.raw.destroy_descriptor_set_layout(self.layout, None) };
    }
}

/// Ray-traces `scene` at `width`×`height`; with `timings`, the GPU time of the "trace" pass.
pub fn render(
    device: &Device,
    scene: &Scene,
    width: u32,
    height: u32,
    opts: &TraceOptions,
    timings: bool,
) -> Result<Rendered> {
    render_with_stats(device, scene, width, height, opts, timings).map(|(r, _)| r)
}

/// [`render`], and the shader's ray counters.
pub fn render_with_stats(
    device: &Device,
    scene: &Scene,
    width: u32,
    height: u32,
    opts: &TraceOptions,
    timings: bool,
) -> Result<(Rendered, TraceStats)> {
    render_controlled(device, scene, width, height, opts, timings, &mut Control::default())
        .map(|(r, stats, _)| (r, stats))
}

/// [`render_with_stats`] as a long render: in batches of samples, stopping early at `control`'s
/// time limit or interrupt, with its progress reported ([`crate::raytrace::gpu::batches`]).
pub fn render_controlled(
    device: &Device,
    scene: &Scene,
    width: u32,
    height: u32,
    opts: &TraceOptions,
    timings: bool,
    control: &mut Control,
) -> Result<(Rendered, TraceStats, Reached)> {
    trace_with(device, scene, width, height, opts, timings, 1, control).map(|(r, _, stats, reached)| (r, stats, reached))
}

/// Traces the same frame `frames` times with one setup, for the benchmark: the GPU times of
/// every frame, and the ray counters of the last.
pub fn trace_frames(
    device: &Device,
    scene: &Scene,
    width: u32,
    height: u32,
    opts: &TraceOptions,
    frames: u32,
) -> Result<(Vec<FrameTiming>, TraceStats)> {
    trace_with(device, scene, width, height, opts, true, frames.max(1), &mut Control::default())
        .map(|(_, all, stats, _)| (all, stats))
}

#[allow(clippy::too_many_arguments)]
fn trace_with(
    device: &Device,
    scene: &Scene,
    width: u32,
    height: u32,
    opts: &TraceOptions,
    timings: bool,
    frames: u32,
    control: &mut Control,
) -> Result<Traced> {
    let tracer = Tracer::new(device)?;
    let result = tracer.trace(device, scene, width, height, opts, timings, frames, control);
    tracer.destroy(device);
    result
}
