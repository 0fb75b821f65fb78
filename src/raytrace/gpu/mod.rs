//! The Vulkan compute ray tracer: the scene in storage buffers, dispatches of
//! `shaders/raytrace/trace.comp` (8×8 workgroups, one invocation per pixel; the samples per
//! pixel in batches, one submission each: [`batches`]) into an
//! `R8G8B8A8_UNORM` storage image that the shader sRGB-encodes itself, read back like the
//! rasterizer's headless path ([`crate::vk::readback::record_readback`]).
//!
//! Analytic shapes stay analytic: each object carries its inverse model matrix, and the shader
//! intersects the ray in object space (a sphere under a similarity transform is intersected in
//! world space instead, which keeps the stable formula's accuracy: see [`ObjectKind`]). Meshes are
//! triangles with a CPU-built SAH BVH ([`crate::raytrace::cpu::bvh`]) traversed on the GPU.
//!
//! [`trace_rays`] runs `shaders/raytrace/rays.comp` on a batch of given rays against the same
//! scene buffers, for the intersection tests.

mod abi;
mod accel;
pub mod batches;
mod chunks;
mod compute;
mod pack;
mod progressive;
mod rays;
mod scene_set;
mod tlas;
mod trace;
mod tracer;
mod variant;

pub use abi::{GpuHit, GpuRay, ObjectKind};
pub use batches::{max_batch, Control, Reached, Stop, MAX_BATCH};
pub use compute::ACCUM_FORMAT;
pub use progressive::Progressive;
pub use rays::trace_rays;
pub use trace::TraceRequest;
pub use tracer::{render_frames, Tracer};

use anyhow::Result;

use crate::error::UserError;
use crate::sampling::{poisson_disc, AaMode, Pattern, Rng};
use crate::scene::Scene;
use crate::vk::types as vk;

use self::abi::Push;
use self::pack::SceneData;

/// The storage image format: lavapipe offers no sRGB storage images, so the shader encodes.
pub const TRACE_FORMAT: vk::Format = vk::Format::R8G8B8A8_UNORM;
/// Distinct albedo textures one scene may use (`MAX_TEXTURES` in raytrace/bindings.glsl).
pub const MAX_TEXTURES: usize = crate::abi::MAX_TEXTURES as usize;
/// Poisson-disc patterns uploaded per render; each pixel picks one by a hash (raytrace/sampling.glsl).
pub const POISSON_PATTERNS: usize = crate::abi::POISSON_PATTERNS as usize;
/// The BVH traversal stack in raytrace/traversal.glsl (`BVH_STACK`).
/// The most shadow samples per area light a trace takes ([`TraceOptions::light_samples`]).
pub const MAX_LIGHT_SAMPLES: u32 = 256;

const BVH_STACK: usize = crate::abi::BVH_STACK as usize;

/// Variants for the tests: the comparison methods the stability tests show failing.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct TraceFlags(pub u32);

impl TraceFlags {
    /// The notes' textbook sphere quadratic instead of the stable one.
    pub const NAIVE_SPHERE: Self = Self(crate::abi::FLAG_NAIVE_SPHERE);
    /// `p + ε·n` with [`TraceOptions::naive_epsilon`] instead of the offset past the hit point's
    /// error bound.
    pub const NAIVE_OFFSET: Self = Self(crate::abi::FLAG_NAIVE_OFFSET);
    /// Shadow rays ignore the object they leave (a reference without self-intersection, exact
    /// for convex objects; for the acne test only).
    pub const SHADOW_SKIP_SELF: Self = Self(crate::abi::FLAG_SHADOW_SKIP_SELF);

    pub fn contains(self, other: Self) -> bool {
        self.0 & other.0 == other.0
    }
}

impl std::ops::BitOr for TraceFlags {
    type Output = Self;
    fn bitor(self, rhs: Self) -> Self {
        Self(self.0 | rhs.0)
    }
}

/// Which lights a surface point's direct light is gathered from (`--light-selection`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, clap::ValueEnum)]
pub enum LightSelection {
    /// Every light, one shadow ray each (the notes' Σ over the lights).
    #[default]
    All,
    /// One light per camera sample, chosen uniformly (its own stratified sample dimension),
    /// its term × the light count: an unbiased estimate of the sum with one shadow ray instead
    /// of one per light, noisier per sample (Mitsuba's `direct` integrator does this).
    One,
    /// One light per camera sample, chosen in proportion to its power (area_light::power), its
    /// term divided by its probability: as unbiased as `one`, with less noise where the lights'
    /// powers differ (a few bright lights among many dim ones cost about what one does).
    Power,
}

/// How a rectangle light's shadow rays choose their points (`--area-sampling`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, clap::ValueEnum)]
pub enum AreaSampling {
    /// Uniform over the directions it fills seen from the shaded point (Ureña et al. 2013):
    /// where it is unoccluded the estimate has no 1/r² or emitter cosine in it, only the
    /// receiver's cosine.
    #[default]
    SolidAngle,
    /// Uniform over its area (the notes' distributed ray tracing): each sample carries
    /// cos θ_e / r², noisier wherever the light is large or near.
    Area,
}

/// What finds a ray's hits (`--rt-backend`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, clap::ValueEnum, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum RtBackend {
    /// The compute kernel's own two-level BVH (tlas.rs over the meshes' BVHs): every device.
    Compute,
    /// Vulkan's acceleration structures through ray queries (VK_KHR_acceleration_structure,
    /// VK_KHR_ray_query): where the device has them, else an error naming what it lacks.
    RayQuery,
    /// Whichever measured faster on the device (trace.rs's `use_ray_query`: the compute path on
    /// lavapipe, the one device measured).
    #[default]
    Auto,
}

impl RtBackend {
    pub fn name(self) -> &'static str {
        match self {
            Self::Compute => "compute",
            Self::RayQuery => "ray-query",
            Self::Auto => "auto",
        }
    }
}

/// How to sample and trace.
#[derive(Clone, Debug, PartialEq)]
pub struct TraceOptions {
    pub aa: AaMode,
    /// Samples per pixel (adaptive: the most it may use).
    pub spp: u32,
    pub seed: u32,
    /// Adaptive: stop once the variance of the pixel's mean luminance is at most this.
    pub threshold: f32,
    /// `None`: the scene's `max_depth`.
    pub max_depth: Option<u32>,
    pub flags: TraceFlags,
    /// The ε of [`TraceFlags::NAIVE_OFFSET`], in world units.
    pub naive_epsilon: f32,
    /// Shadow rays to each area light per surface point (the `area-light` study's knob; a
    /// point or directional light takes one whatever this says).
    pub light_samples: u32,
    pub light_selection: LightSelection,
    pub area_sampling: AreaSampling,
    pub backend: RtBackend,
}

impl Default for TraceOptions {
    fn default() -> Self {
        Self {
            aa: AaMode::Fixed(Pattern::Centre),
            spp: 1,
            seed: 0,
            threshold: 1e-4,
            max_depth: None,
            flags: TraceFlags::default(),
            naive_epsilon: 1e-4,
            light_samples: 1,
            light_selection: LightSelection::All,
            area_sampling: AreaSampling::SolidAngle,
            backend: RtBackend::Auto,
        }
    }
}

/// Counters the shader keeps.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct TraceStats {
    /// Camera rays shot (adaptive: what it chose to use).
    pub camera_rays: u64,
    /// Every ray traced: camera, shadow, reflected and refracted.
    pub all_rays: u64,
}

/// The `crate::abi::AA_*` code raytrace/sampling.glsl reads.
fn aa_code(aa: AaMode) -> u32 {
    match aa {
        AaMode::Fixed(Pattern::Centre) => crate::abi::AA_CENTRE,
        AaMode::Fixed(Pattern::Grid) => crate::abi::AA_GRID,
        AaMode::Fixed(Pattern::Random) => crate::abi::AA_RANDOM,
        AaMode::Fixed(Pattern::Poisson) => crate::abi::AA_POISSON,
        AaMode::Fixed(Pattern::Jittered) => crate::abi::AA_JITTERED,
        AaMode::Fixed(Pattern::Cmj) => crate::abi::AA_CMJ,
        AaMode::Fixed(Pattern::Sobol) => crate::abi::AA_SOBOL,
        AaMode::Fixed(Pattern::ZSobol) => crate::abi::AA_ZSOBOL,
        AaMode::Adaptive => crate::abi::AA_ADAPTIVE,
    }
}

fn push_constants(scene: &Scene, data: &SceneData, opts: &TraceOptions, size: [u32; 2]) -> Result<Push, UserError> {
    let depth = opts.max_depth.unwrap_or(scene.max_depth);
    if depth == 0 || depth > crate::scene::MAX_TRACE_DEPTH {
        return Err(UserError::Message(format!("max depth must be 1..={}", crate::scene::MAX_TRACE_DEPTH)));
    }
    if !(1..=MAX_LIGHT_SAMPLES).contains(&opts.light_samples) {
        return Err(UserError::Message(format!("light samples must be 1..={MAX_LIGHT_SAMPLES}")));
    }
    Ok(Push {
        width: size[0],
        height: size[1],
        spp: opts.spp.max(1),
        seed: opts.seed,
        aa: aa_code(opts.aa),
        max_depth: depth,
        flags: opts.flags.0
            | match opts.light_selection {
                LightSelection::All => 0,
                LightSelection::One => crate::abi::FLAG_ONE_LIGHT,
                LightSelection::Power => crate::abi::FLAG_ONE_LIGHT | crate::abi::FLAG_LIGHT_POWER,
            }
            | if opts.area_sampling == AreaSampling::Area { crate::abi::FLAG_AREA_BY_AREA } else { 0 },
        object_count: data.objects.len() as u32,
        background: scene.background.into(),
        threshold: opts.threshold,
        naive_epsilon: opts.naive_epsilon,
        accumulated: 0,
        blue_first: 0,
        accumulate: 0,
        lens_radius: 0.5 * scene.lens.aperture,
        focus_distance: scene.lens.focus_distance,
        shutter_open: scene.lens.shutter[0],
        shutter_close: scene.lens.shutter[1],
        batch_first: 0,
        batch_count: opts.spp.max(1),
        batch_flags: 0,
        light_samples: opts.light_samples,
    })
}

/// The Poisson-disc table: [`POISSON_PATTERNS`] patterns of `spp` points by
/// [`crate::sampling::poisson_disc`] (dart throwing, exactly `spp` points, the minimum distance
/// relaxed from 0.8/√spp only when darts run out), seeded from `seed`.
fn poisson_table(spp: u32, seed: u32) -> Vec<[f32; 2]> {
    let mut rng = Rng::new(seed as u64, 0x9015_5011);
    (0..POISSON_PATTERNS).flat_map(|_| poisson_disc(spp, &mut rng).points).collect()
}
