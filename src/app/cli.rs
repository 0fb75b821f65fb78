//! The command line: the arguments of every command and the global options (clap), and the
//! checked options they give. Running them is `app`'s.

use std::path::PathBuf;

use anyhow::Result;
use clap::{Parser, Subcommand};

use crate::error::UserError;
use crate::raster::shadow::{ShadowFilter, ShadowOptions};
use crate::scene::Scene;
use crate::vk::convert::PresentMode;

#[derive(Parser, Debug)]
#[command(name = "ashlar", version, about = "A low-level Vulkan renderer that makes a graphics course real")]
pub struct Args {
    /// Turn on VK_LAYER_KHRONOS_validation with synchronization validation; print every message
    /// and exit with status 3 if any validation error was reported. Also ASHLAR_VALIDATION=1.
    #[arg(long, global = true)]
    pub validation: bool,
    /// Choose the device by a substring of its name or by its index (see `ashlar info`).
    #[arg(long, global = true, value_name = "NAME-SUBSTRING|INDEX")]
    pub device: Option<String>,
    /// Print what the renderer chose (device, triangle counts, pipeline cache).
    #[arg(short, long, global = true)]
    pub verbose: bool,
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Subcommand, Debug)]
pub enum Command {
    /// Render a scene headless to a PNG (no window or display needed).
    Render(RenderArgs),
    /// Show a scene in a window with a real swapchain.
    View(ViewArgs),
    /// List the Vulkan devices and what the renderer relies on from each.
    Info(InfoArgs),
    /// Colour science: conversions, black bodies, colour temperature, ΔE, colour-vision deficiency.
    Color(crate::app::color::ColorArgs),
    /// Time scenes with GPU timestamps (raster and ray tracing), for comparing devices.
    Bench(BenchArgs),
    /// Speed against accuracy: sweep one method family's parameter, time it and measure its
    /// error against a reference; CSV, JSON and a chart per study (docs/studies.md).
    Study(StudyArgs),
}

#[derive(clap::Args, Debug)]
pub struct RenderArgs {
    /// A TOML scene (docs/scene-format.md); the built-in scene when omitted.
    pub scene: Option<PathBuf>,
    /// Output PNG.
    #[arg(short, long, default_value = "ashlar.png")]
    pub output: PathBuf,
    /// Image width in pixels (default: the scene's [render] width).
    #[arg(long)]
    pub width: Option<u32>,
    /// Image height in pixels (default: the scene's [render] height).
    #[arg(long)]
    pub height: Option<u32>,
    /// Print the GPU time of each pass and in total, in milliseconds, with the device name.
    #[arg(long)]
    pub timings: bool,
    /// Write the image as an observer with this colour-vision deficiency would see it:
    /// protanopia, deuteranopia, tritanopia, or protanomaly / deuteranomaly / tritanomaly with an
    /// optional severity, e.g. `protanomaly:0.6`.
    #[arg(long, value_name = "KIND[:SEVERITY]")]
    pub cvd: Option<crate::colour::Cvd>,
    /// Supersampling: render at k×k the size and average each block in linear light (1 = off).
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u32).range(1..=16))]
    pub ssaa: u32,
    /// Ray tracing: stop after about this many seconds of tracing (the kernel's compile before
    /// it not counted) at a whole number of samples per pixel, and say how many it reached.
    #[arg(long, value_name = "SECONDS", allow_negative_numbers = true)]
    pub time_limit: Option<f64>,
    /// No progress bar (there is none either when stderr is not a terminal).
    #[arg(short, long)]
    pub quiet: bool,
    #[command(flatten)]
    pub raster: RasterFlags,
    #[command(flatten)]
    pub trace: TraceArgs,
}

/// The rasterizer's switches, shared by `render` and `view`.
#[derive(clap::Args, Debug, Clone)]
pub struct RasterFlags {
    /// Shade every material with this model instead of its own `shading`.
    #[arg(long, value_enum)]
    pub shading: Option<crate::shading::ShadingModel>,
    /// Tessellate procedural shapes so that no point is further than this from the true surface
    /// on screen, in pixels.
    #[arg(long, default_value_t = crate::raster::tessellate::DEFAULT_MAX_ERROR_PX, allow_negative_numbers = true, value_parser = f32_arg)]
    pub max_error: f32,
    /// The z-buffer's format.
    #[arg(long, value_enum, default_value = "d32f")]
    pub depth_format: crate::raster::depth::DepthFormat,
    /// on: reverse-Z (clear 0, GREATER, infinite far plane); off: standard Z (clear 1, LESS, the
    /// camera's `far`).
    #[arg(long, default_value = "on", value_name = "on|off", hide_possible_values = true, action = clap::ArgAction::Set, value_parser = clap::builder::BoolishValueParser::new())]
    pub reverse_z: bool,
    /// Multisample anti-aliasing: samples per pixel (1 = off); only counts the device offers.
    #[arg(long, default_value_t = 1)]
    pub msaa: u32,
    /// Displacement mapping: the length, in pixels, that tessellated edges aim for.
    #[arg(long, default_value_t = 8.0, value_parser = f32_arg)]
    pub tess_edge_px: f32,
    /// Inspect the z-buffer or the normals instead of the shaded picture.
    #[arg(long, value_enum, default_value = "shaded")]
    pub show: crate::shading::Show,
    /// Render into an HDR image and tone map it: none (clip), reinhard, filmic. Any of
    /// --tonemap, --exposure and --bloom turns the HDR path on.
    #[arg(long, value_enum)]
    pub tonemap: Option<crate::raster::post::Tonemap>,
    /// Exposure in stops (the HDR image is scaled by 2^stops before the tone curve).
    #[arg(long, allow_negative_numbers = true, value_parser = f32_arg)]
    pub exposure: Option<f32>,
    /// Bloom strength (0 = off): light above --bloom-threshold glows.
    #[arg(long, allow_negative_numbers = true, value_parser = f32_arg)]
    pub bloom: Option<f32>,
    /// The luminance above which the bloom takes light.
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true, value_parser = f32_arg)]
    pub bloom_threshold: f32,
    #[command(flatten)]
    pub shadow: ShadowFlags,
}

/// The choice of method and the ray tracer's sampling, shared by `render` and `view`.
#[derive(clap::Args, Debug, Clone)]
pub struct TraceArgs {
    /// How to render: rasterize (the default) or ray-trace on the GPU (compute shader).
    #[arg(long, value_enum, default_value = "raster")]
    pub method: Method,
    /// Ray tracing: the sub-pixel sampling strategy (centre, grid, random, poisson, jittered,
    /// cmj, sobol, zsobol, adaptive).
    #[arg(long, default_value = "centre", value_name = "STRATEGY")]
    pub aa: crate::sampling::AaMode,
    /// Ray tracing: samples per pixel (adaptive: the most it may use).
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u32).range(1..=4096))]
    pub spp: u32,
    /// Ray tracing: the seed of the random sample positions.
    #[arg(long, default_value_t = 0)]
    pub seed: u32,
    /// Ray tracing, adaptive: stop once the variance of a pixel's mean luminance is at most this.
    #[arg(long, default_value_t = 1e-4, allow_negative_numbers = true, value_parser = f32_arg)]
    pub threshold: f32,
    /// Ray tracing: shadow rays to each area light per surface point, averaged (soft shadows
    /// with less noise per camera sample).
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u32).range(1..=crate::raytrace::gpu::MAX_LIGHT_SAMPLES as i64))]
    pub light_samples: u32,
    /// Ray tracing: direct light from every light (all), or from one per camera sample chosen
    /// uniformly and weighted by the light count (one: one shadow ray instead of one per light,
    /// noisier per sample) or chosen by its power and weighted by its probability (power: less
    /// noise than one where the lights differ).
    #[arg(long, value_enum, default_value_t)]
    pub light_selection: crate::raytrace::gpu::LightSelection,
    /// Ray tracing: a rectangle light's shadow-ray points uniform over the directions it fills
    /// (solid-angle: less noise where it is unoccluded) or over its area (area, the notes').
    #[arg(long, value_enum, default_value_t)]
    pub area_sampling: crate::raytrace::gpu::AreaSampling,
    /// Ray tracing: what finds the rays' hits: the compute kernel's own BVH (compute), Vulkan's
    /// acceleration structures through ray queries (ray-query: VK_KHR_ray_query), or whichever
    /// measured faster on the device (auto).
    #[arg(long, value_enum, default_value_t)]
    pub rt_backend: crate::raytrace::gpu::RtBackend,
}

/// A number as people write it, for messages: `12`, `1.5`, `1e300`, `2.5e-7` (the shortest
/// digits that read back as the number, f32 or f64, with an exponent where plain digits would run
/// long: Display writes 1e300 with 301 digits).
pub fn number(x: impl std::fmt::Debug) -> String {
    let shortest = format!("{x:?}");
    shortest.strip_suffix(".0").map_or(shortest.clone(), str::to_string)
}

/// A 32-bit float option, read as written: a number that an f32 cannot hold is refused as
/// such, where a plain f32 parse would turn 1e-300 into 0 and 1e39 into infinity, and the
/// option's own check would then report those instead.
pub fn f32_arg(text: &str) -> Result<f32, String> {
    let x: f64 = text.trim().parse().map_err(|_| format!("{text:?} is not a number"))?;
    let y = x as f32;
    if x.is_finite() && y.is_infinite() {
        return Err(format!("{text} is too large for a 32-bit float (at most {:e})", f32::MAX));
    }
    if x != 0.0 && y == 0.0 {
        return Err(format!(
            "{text} is too small for a 32-bit float: it would be 0 (the smallest positive one is {:e})",
            f32::from_bits(1)
        ));
    }
    Ok(y)
}

/// `--method`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Method {
    Raster,
    Raytrace,
}

#[derive(clap::Args, Debug)]
pub struct ViewArgs {
    /// A TOML scene; the built-in scene when omitted.
    pub scene: Option<PathBuf>,
    /// fifo = v-sync, mailbox = triple buffering, immediate = no v-sync, fifo-relaxed. A mode
    /// the surface does not offer falls back to fifo, with a message.
    #[arg(long, value_enum, default_value = "fifo")]
    pub present_mode: PresentMode,
    /// Exit after this many presented frames.
    #[arg(long)]
    pub frames: Option<u64>,
    /// Save the last presented frame to this PNG when the window closes.
    #[arg(long)]
    pub screenshot: Option<PathBuf>,
    #[command(flatten)]
    pub raster: RasterFlags,
    #[command(flatten)]
    pub trace: TraceArgs,
}

#[derive(clap::Args, Debug)]
pub struct InfoArgs {
    /// Print JSON instead of text.
    #[arg(long)]
    pub json: bool,
}

impl RasterFlags {
    /// Every material shaded with `--shading`, when given.
    pub fn apply(&self, scene: &mut Scene) {
        if let Some(model) = self.shading {
            scene.materials.iter_mut().for_each(|m| m.shading = model);
        }
    }

    /// The rasterizer's switches mean nothing to the ray tracer: given with `--method raytrace`
    /// (headless), they are an error rather than silently ignored.
    pub fn reject_for_raytrace(&self) -> Result<(), UserError> {
        let given = [
            ("--shading", self.shading.is_some()),
            ("--msaa", self.msaa != 1),
            ("--tonemap", self.tonemap.is_some()),
            ("--exposure", self.exposure.is_some()),
            ("--bloom", self.bloom.is_some()),
            ("--show", self.show != crate::shading::Show::default()),
            (self.shadow.given(), !self.shadow.given().is_empty()),
        ];
        match given.iter().find(|(_, on)| *on) {
            Some((flag, _)) => {
                Err(UserError::Message(format!("{flag} applies to --method raster, not to the ray tracer")))
            }
            None => Ok(()),
        }
    }

    /// The checked options; `ssaa` is the headless supersampling factor (1 in the window).
    pub fn options(&self, ssaa: u32) -> Result<crate::raster::pass::RasterOptions, UserError> {
        if !(self.max_error > 0.0 && self.max_error.is_finite()) {
            return Err(UserError::Message(format!(
                "--max-error must be a positive number of pixels (got {})",
                number(self.max_error)
            )));
        }
        if !(self.tess_edge_px >= 1.0 && self.tess_edge_px.is_finite()) {
            return Err(UserError::Message(format!(
                "--tess-edge-px must be at least 1 pixel (got {})",
                number(self.tess_edge_px)
            )));
        }
        Ok(crate::raster::pass::RasterOptions {
            max_error_px: self.max_error,
            depth: crate::raster::depth::DepthMode { format: self.depth_format, reverse_z: self.reverse_z },
            msaa: self.msaa,
            tess_edge_px: self.tess_edge_px,
            ssaa,
            show: self.show,
            post: self.post_options()?,
            shadow: self.shadow.options()?,
            // One camera; the window turns them on.
            levels_of_detail: false,
            instancing: true,
            view_culling: true,
        })
    }

    /// The post chain's settings, when any of its options was given.
    fn post_options(&self) -> Result<Option<crate::raster::post::PostOptions>, UserError> {
        if self.tonemap.is_none() && self.exposure.is_none() && self.bloom.is_none() {
            return Ok(None);
        }
        let post = crate::raster::post::PostOptions {
            tonemap: self.tonemap.unwrap_or_default(),
            exposure: self.exposure.unwrap_or(0.0),
            bloom: self.bloom.unwrap_or(0.0),
            bloom_threshold: self.bloom_threshold,
        };
        if !post.exposure.is_finite()
            || !(post.bloom >= 0.0 && post.bloom.is_finite())
            || !(post.bloom_threshold >= 0.0)
        {
            return Err(UserError::Message(
                "--exposure must be finite, --bloom and --bloom-threshold not negative".into(),
            ));
        }
        Ok(Some(post))
    }
}

impl TraceArgs {
    pub fn options(&self) -> Result<crate::raytrace::gpu::TraceOptions, UserError> {
        if !(self.threshold >= 0.0 && self.threshold.is_finite()) {
            return Err(UserError::Message(format!(
                "--threshold must be a finite number, not negative (got {})",
                number(self.threshold)
            )));
        }
        Ok(crate::raytrace::gpu::TraceOptions {
            aa: self.aa,
            spp: self.spp,
            seed: self.seed,
            threshold: self.threshold,
            light_samples: self.light_samples,
            light_selection: self.light_selection,
            area_sampling: self.area_sampling,
            backend: self.rt_backend,
            ..Default::default()
        })
    }
}

/// `ashlar bench`.
#[derive(clap::Args, Debug)]
#[command(args_conflicts_with_subcommands = true)]
pub struct BenchArgs {
    #[command(subcommand)]
    pub command: Option<BenchSub>,
    /// Scenes to time (TOML); the built-in scene when none is given.
    pub scenes: Vec<PathBuf>,
    /// Also time the suite of cases this file lists (each a scene, relative to the file, an
    /// image size and optionally a method): assets/bench/suite.toml in a checkout.
    #[arg(long, value_name = "SUITE.toml", num_args = 0..=1, default_missing_value = "assets/bench/suite.toml")]
    pub suite: Option<PathBuf>,
    /// Which renderers to time.
    #[arg(long, value_enum, default_value = "both")]
    pub method: BenchMethod,
    /// Timed frames per case.
    #[arg(long, default_value_t = 10, value_parser = clap::value_parser!(u32).range(1..=10000))]
    pub frames: u32,
    /// Untimed frames first, per case.
    #[arg(long, default_value_t = 2)]
    pub warmup: u32,
    #[arg(long, default_value_t = 640)]
    pub width: u32,
    #[arg(long, default_value_t = 480)]
    pub height: u32,
    /// Ray tracing: samples per pixel.
    #[arg(long, default_value_t = 16, value_parser = clap::value_parser!(u32).range(1..=4096))]
    pub spp: u32,
    /// Ray tracing: the sampling strategy.
    #[arg(long, default_value = "jittered")]
    pub aa: crate::sampling::AaMode,
    /// Ray tracing: direct light from every light, or from one per camera sample (as for
    /// `render`).
    #[arg(long, value_enum, default_value_t)]
    pub light_selection: crate::raytrace::gpu::LightSelection,
    /// Ray tracing: shadow rays to each area light per surface point (as for `render`).
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u32).range(1..=crate::raytrace::gpu::MAX_LIGHT_SAMPLES as i64))]
    pub light_samples: u32,
    /// Ray tracing: what finds the rays' hits (compute, ray-query, auto), as for `render`.
    #[arg(long, value_enum, default_value_t)]
    pub rt_backend: crate::raytrace::gpu::RtBackend,
    /// Also write the results as JSON to this file.
    #[arg(long)]
    pub json: Option<PathBuf>,
    /// The rasterizer's shadow maps (`--shadow-resolution`, …), as for `render`.
    #[command(flatten)]
    pub shadow: ShadowFlags,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum BenchMethod {
    Raster,
    Raytrace,
    Both,
}

/// `auto` (None) or a number.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct AutoOr(pub Option<u32>);

fn auto_or(s: &str) -> Result<AutoOr, String> {
    if s == "auto" {
        return Ok(AutoOr(None));
    }
    s.parse().map(|n| AutoOr(Some(n))).map_err(|_| format!("expected auto or a whole number, got {s:?}"))
}

/// The shadow switches of `render`, `view` and `bench` (the rasterizer's shadow maps).
#[derive(clap::Args, Debug, Clone)]
pub struct ShadowFlags {
    /// on: each light's `shadows` decides (default: on when the scene has more than one
    /// object); off: no shadow maps at all.
    #[arg(long, default_value = "on", value_name = "on|off", hide_possible_values = true, action = clap::ArgAction::Set, value_parser = clap::builder::BoolishValueParser::new())]
    pub shadows: bool,
    /// How shadow maps are filtered: hard (one comparison), pcf (n×n comparisons), pcss
    /// (penumbrae as wide as an area light casts them).
    #[arg(long, value_enum, default_value = "pcf")]
    pub shadow_filter: ShadowFilter,
    /// Texels along each side of a shadow map, or auto: about one texel per pixel of the
    /// receivers, from the camera and the image size (and then the cascades too, unless given).
    #[arg(long, default_value = "auto", value_name = "auto|N", value_parser = auto_or)]
    pub shadow_resolution: AutoOr,
    /// PCF's kernel width n (n×n comparisons), odd, 1..=9.
    #[arg(long, default_value_t = ShadowOptions::default().kernel)]
    pub shadow_kernel: u32,
    /// Cascades of a directional light's shadow map, 1..=4, or auto (chosen with an auto
    /// resolution, one with a given one).
    #[arg(long, default_value = "auto", value_name = "auto|N", value_parser = auto_or)]
    pub shadow_cascades: AutoOr,
    /// The constant depth bias of the shadow pass (vkCmdSetDepthBias's constant factor).
    #[arg(long, default_value_t = ShadowOptions::default().constant_bias, allow_negative_numbers = true, value_parser = f32_arg)]
    pub shadow_bias: f32,
    /// The slope-scaled depth bias of the shadow pass (vkCmdSetDepthBias's slope factor).
    #[arg(long, default_value_t = ShadowOptions::default().slope_bias, allow_negative_numbers = true, value_parser = f32_arg)]
    pub shadow_slope_bias: f32,
    /// The normal offset, in shadow-map texels.
    #[arg(long, default_value_t = ShadowOptions::default().normal_offset, allow_negative_numbers = true, value_parser = f32_arg)]
    pub shadow_normal_offset: f32,
    /// PCSS: the blocker search reads a sparse subset first and stops where it agrees (the
    /// region fully lit or fully shadowed); off: every tap, always.
    #[arg(long, default_value = "on", value_name = "on|off", hide_possible_values = true, action = clap::ArgAction::Set, value_parser = clap::builder::BoolishValueParser::new())]
    pub shadow_pcss_early: bool,
}

impl ShadowFlags {
    /// The first shadow switch given with another value than its default ("" if none): they
    /// mean nothing to the ray tracer.
    pub fn given(&self) -> &'static str {
        let d = ShadowOptions::default();
        [
            ("--shadows", !self.shadows),
            ("--shadow-filter", self.shadow_filter != d.filter),
            ("--shadow-resolution", self.shadow_resolution.0 != d.resolution),
            ("--shadow-kernel", self.shadow_kernel != d.kernel),
            ("--shadow-cascades", self.shadow_cascades.0 != d.cascades),
            ("--shadow-bias", self.shadow_bias != d.constant_bias),
            ("--shadow-slope-bias", self.shadow_slope_bias != d.slope_bias),
            ("--shadow-normal-offset", self.shadow_normal_offset != d.normal_offset),
            ("--shadow-pcss-early", self.shadow_pcss_early != d.pcss_early),
        ]
        .iter()
        .find(|(_, on)| *on)
        .map_or("", |(flag, _)| flag)
    }

    /// The checked options (the resolution is checked against the device when the maps are made).
    pub fn options(&self) -> Result<ShadowOptions, UserError> {
        if !(1..=9).contains(&self.shadow_kernel) || self.shadow_kernel.is_multiple_of(2) {
            return Err(UserError::Message(format!("--shadow-kernel must be odd, 1..=9 (got {})", self.shadow_kernel)));
        }
        if let Some(c) = self.shadow_cascades.0.filter(|c| !(1..=4).contains(c)) {
            return Err(UserError::Message(format!("--shadow-cascades must be 1..=4 (got {c})")));
        }
        let biases = [self.shadow_bias, self.shadow_slope_bias, self.shadow_normal_offset];
        if biases.iter().any(|b| !(b.is_finite() && *b >= 0.0)) {
            return Err(UserError::Message(
                "--shadow-bias, --shadow-slope-bias and --shadow-normal-offset must be finite and not negative".into(),
            ));
        }
        Ok(ShadowOptions {
            enabled: self.shadows,
            filter: self.shadow_filter,
            resolution: self.shadow_resolution.0,
            kernel: self.shadow_kernel,
            cascades: self.shadow_cascades.0,
            constant_bias: self.shadow_bias,
            slope_bias: self.shadow_slope_bias,
            normal_offset: self.shadow_normal_offset,
            pcss_early: self.shadow_pcss_early,
        })
    }
}

/// `ashlar study`.
#[derive(clap::Args, Debug)]
pub struct StudyArgs {
    /// Studies to run (all when none is named; `--list` names them), then optionally a scene
    /// (a `.toml` file) for the studies that render one.
    #[arg(value_name = "NAME|SCENE")]
    pub words: Vec<String>,
    /// Small images, few samples and frames: every study in a few minutes on lavapipe.
    #[arg(long)]
    pub quick: bool,
    /// Where NAME.csv, NAME.json and NAME.png go (created if missing).
    #[arg(long, default_value = "studies")]
    pub out: PathBuf,
    /// Name every study with one line each, and exit.
    #[arg(long)]
    pub list: bool,
}

#[derive(Subcommand, Debug)]
pub enum BenchSub {
    /// Compare two `bench --json` reports case by case (B/A and A/B); unlike cases (another scene
    /// hash, size, method or options) are refused.
    Compare(BenchCompareArgs),
}

#[derive(clap::Args, Debug)]
pub struct BenchCompareArgs {
    /// The first report (A).
    pub a: PathBuf,
    /// The second report (B).
    pub b: PathBuf,
    /// Also draw both reports' times per case into this PNG.
    #[arg(long, value_name = "FILE.png")]
    pub chart: Option<PathBuf>,
}
