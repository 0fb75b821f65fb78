//! The trace pipelines kept across renders. Compiling `trace.comp` is most of a small render's
//! time on lavapipe (docs/bench.md#compile-time), so a study that traces many small scenes (the
//! shadow-ray scenes, `app::study::shadow_rays`) makes one [`Tracer`] and renders every scene
//! with it: it compiles each kernel variant ([`super::variant`]) once, when a scene first needs
//! it. [`render_frames`] is a tracer used once.

use std::cell::{Ref, RefCell};

use anyhow::Result;

use super::batches::{Control, Reached};
use super::compute::{trace_compute, Compute};
use super::scene_set::scene_layout;
use super::trace::{check_trace_format, trace_scene, TraceRequest, Traced};
use super::variant::Variant;
use super::{TraceOptions, TraceStats};
use crate::scene::Scene;
use crate::vk::guard::{destroy_in_order, Guard};
use crate::vk::types as vk;
use crate::vk::Device;

/// The trace pipelines made so far, one per kernel variant, and the set-0 layout they were made
/// with; any scene's set is compatible with it (every scene's layout is defined the same way).
pub struct Tracer {
    layout: vk::DescriptorSetLayout,
    kernels: RefCell<Vec<Kernel>>,
}

// The pipelines go (newest first) before the set layout they were made with.
destroy_in_order!(Tracer { kernels, layout });

/// One kernel variant's pipeline.
struct Kernel {
    variant: Variant,
    compute: Compute,
}

destroy_in_order!(Kernel { compute } without { variant });

impl Tracer {
    pub fn new(device: &Device) -> Result<Self> {
        check_trace_format(device)?;
        let layout = scene_layout(device)?;
        Ok(Self { layout, kernels: RefCell::new(Vec::new()) })
    }

    /// The pipeline of `variant`, compiled on first use.
    fn kernel(&self, device: &Device, variant: &Variant) -> Result<Ref<'_, Compute>> {
        let position = |kernels: &[Kernel]| kernels.iter().position(|k| k.variant == *variant);
        if position(&self.kernels.borrow()).is_none() {
            let start = std::time::Instant::now();
            let compute = trace_compute(device, self.layout, variant)?;
            crate::verbose!("trace: pipeline {variant:?} created in {:.2} s", start.elapsed().as_secs_f64());
            self.kernels.borrow_mut().push(Kernel { variant: *variant, compute });
        }
        let i = position(&self.kernels.borrow()).expect("just made");
        Ok(Ref::map(self.kernels.borrow(), |k| &k[i].compute))
    }

    /// One untimed frame with this pipeline: the image and the ray counters.
    pub fn render(
        &self,
        device: &Device,
        scene: &Scene,
        width: u32,
        height: u32,
        opts: &TraceOptions,
    ) -> Result<(image::RgbaImage, TraceStats)> {
        self.render_controlled(device, scene, width, height, opts, &mut Control::default())
            .map(|(r, stats, _)| (r, stats))
    }

    /// [`Tracer::render`] as a long render: in batches of samples, stopping early at `control`'s
    /// time limit or interrupt, with its progress reported ([`crate::raytrace::gpu::batches`]).
    pub fn render_controlled(
        &self,
        device: &Device,
        scene: &Scene,
        width: u32,
        height: u32,
        opts: &TraceOptions,
        control: &mut Control,
    ) -> Result<(image::RgbaImage, TraceStats, Reached)> {
        let request = TraceRequest { scene, width, height, opts, timings: false, frames: 1 };
        self.trace(device, &request, control).map(|(r, _, stats, reached)| (r, stats, reached))
    }

    /// The request's frames: the last image, every frame's GPU times (with `timings`), the last
    /// frame's ray counters and how far its samples got under `control`.
    pub fn trace(&self, device: &Device, request: &TraceRequest, control: &mut Control) -> Result<Traced> {
        trace_scene(device, |v| self.kernel(device, v), request, control)
    }
}

/// [`Tracer::trace`] with a tracer used once. Callers go through
/// [`crate::headless::render_with`].
pub fn render_frames(device: &Device, request: &TraceRequest, control: &mut Control) -> Result<Traced> {
    // The trace waits for its work: the guard frees the pipeline after the GPU is done.
    let tracer = Guard::new(device, Tracer::new(device)?);
    tracer.trace(device, &TraceRequest { frames: request.frames.max(1), ..*request }, control)
}
