//! `ashlar info`: each device, and what the renderer relies on from it: depth formats, sample
//! counts, limits, optional features, and (when a display exists) the window surface's present
//! modes and formats.

use anyhow::{Context as _, Result};
use raw_window_handle::{HasDisplayHandle, HasWindowHandle};
use serde::Serialize;

use crate::app::cli::InfoArgs;
use crate::app::session::Session;
use crate::raytrace::gpu::MAX_BATCH;
use crate::vk::capabilities::{self, Capabilities, Kind, Workarounds};
use crate::vk::convert::{device_type_name, format_name, present_mode_name, sample_counts};
use crate::vk::device::{device_name, driver_strings, enumerate};
use crate::vk::types as vk;
use crate::vk::Instance;

#[derive(Serialize)]
struct DeviceInfo {
    index: usize,
    name: String,
    kind: &'static str,
    api_version: String,
    driver_version: u32,
    /// `VkPhysicalDeviceDriverProperties`: e.g. `llvmpipe`, `Mesa 25.0.7-2~bpo12+1 (LLVM 15.0.6)`.
    driver_name: String,
    driver_info: String,
    vendor_id: u32,
    device_id: u32,
    depth_formats: Vec<String>,
    color_sample_counts: Vec<u32>,
    depth_sample_counts: Vec<u32>,
    limits: Limits,
    features: Features,
    /// ashlar's optional extensions, features and properties: offered or not, and what each does.
    optional: Vec<OptionalInfo>,
    /// The driver defects ashlar works around on this device (docs/bench.md#mesa-25).
    workarounds: Vec<String>,
    /// Vulkan's ray-tracing extensions: offered or not.
    ray_tracing: Vec<ExtensionInfo>,
    /// What the ray-query backend (`--rt-backend ray-query`) lacks here, named as Vulkan names
    /// it; `None` where it runs.
    ray_query_lacks: Option<&'static str>,
    surface: Option<SurfaceInfo>,
}

#[derive(Serialize)]
struct OptionalInfo {
    name: &'static str,
    kind: &'static str,
    offered: bool,
    enables: &'static str,
    without: &'static str,
}

#[derive(Serialize)]
struct ExtensionInfo {
    name: &'static str,
    offered: bool,
}

#[derive(Serialize)]
struct Limits {
    max_image_dimension_2d: u32,
    max_push_constants_size: u32,
    max_uniform_buffer_range: u32,
    max_storage_buffer_range: u32,
    max_bound_descriptor_sets: u32,
    min_uniform_buffer_offset_alignment: u64,
    max_sampler_anisotropy: f32,
    max_compute_work_group_invocations: u32,
    max_compute_shared_memory_size: u32,
    max_tessellation_generation_level: u32,
    timestamp_compute_and_graphics: bool,
    timestamp_period_ns: f32,
}

#[derive(Serialize)]
struct Features {
    sampler_anisotropy: bool,
    tessellation_shader: bool,
    geometry_shader: bool,
    fill_mode_non_solid: bool,
    sample_rate_shading: bool,
    shader_float64: bool,
}

#[derive(Serialize, Clone)]
struct SurfaceInfo {
    present_modes: Vec<String>,
    formats: Vec<String>,
    min_image_count: u32,
    /// 0 = no limit.
    max_image_count: u32,
}

const DEPTH_CANDIDATES: [vk::Format; 5] = [
    vk::Format::D16_UNORM,
    vk::Format::X8_D24_UNORM_PACK32,
    vk::Format::D32_SFLOAT,
    vk::Format::D24_UNORM_S8_UINT,
    vk::Format::D32_SFLOAT_S8_UINT,
];

fn describe(
    instance: &Instance,
    index: usize,
    pd: vk::PhysicalDevice,
    p: &vk::PhysicalDeviceProperties,
    surface: Option<vk::SurfaceKHR>,
) -> DeviceInfo {
    let f = instance.features(pd);
    let l = &p.limits;
    // A device whose extensions cannot be listed offers none of them, as far as ashlar can tell.
    let (driver_name, driver_info) = driver_strings(instance, pd);
    let caps = Capabilities::probe(instance, pd).unwrap_or_default();
    let optional = capabilities::TABLE
        .iter()
        .map(|c| OptionalInfo {
            name: c.name,
            kind: match c.kind {
                Kind::Extension => "extension",
                Kind::Feature => "feature",
                Kind::Property => "property",
            },
            offered: caps.offers(c),
            enables: c.enables,
            without: c.without,
        })
        .collect();
    let depth_formats = DEPTH_CANDIDATES
        .iter()
        .filter(|&&fmt| {
            let props = instance.format_properties(pd, fmt);
            props.optimal_tiling_features.contains(vk::FormatFeatureFlags::DEPTH_STENCIL_ATTACHMENT)
        })
        .map(|&fmt| format_name(fmt))
        .collect();
    let surface = surface.and_then(|s| {
        let support = instance.surface_support(pd, s).ok()?;
        Some(SurfaceInfo {
            present_modes: support.present_modes.iter().map(|&m| present_mode_name(m)).collect(),
            formats: support.formats.iter().map(|f| format!("{:?} {:?}", f.format, f.color_space)).collect(),
            min_image_count: support.capabilities.min_image_count,
            max_image_count: support.capabilities.max_image_count,
        })
    });
    DeviceInfo {
        index,
        name: device_name(p),
        kind: device_type_name(p.device_type),
        api_version: format!(
            "{}.{}.{}",
            vk::api_version_major(p.api_version),
            vk::api_version_minor(p.api_version),
            vk::api_version_patch(p.api_version)
        ),
        driver_version: p.driver_version,
        driver_name,
        driver_info,
        vendor_id: p.vendor_id,
        device_id: p.device_id,
        depth_formats,
        color_sample_counts: sample_counts(l.framebuffer_color_sample_counts),
        depth_sample_counts: sample_counts(l.framebuffer_depth_sample_counts),
        limits: Limits {
            max_image_dimension_2d: l.max_image_dimension2_d,
            max_push_constants_size: l.max_push_constants_size,
            max_uniform_buffer_range: l.max_uniform_buffer_range,
            max_storage_buffer_range: l.max_storage_buffer_range,
            max_bound_descriptor_sets: l.max_bound_descriptor_sets,
            min_uniform_buffer_offset_alignment: l.min_uniform_buffer_offset_alignment,
            max_sampler_anisotropy: l.max_sampler_anisotropy,
            max_compute_work_group_invocations: l.max_compute_work_group_invocations,
            max_compute_shared_memory_size: l.max_compute_shared_memory_size,
            max_tessellation_generation_level: l.max_tessellation_generation_level,
            timestamp_compute_and_graphics: l.timestamp_compute_and_graphics == vk::TRUE,
            timestamp_period_ns: l.timestamp_period,
        },
        features: Features {
            sampler_anisotropy: f.sampler_anisotropy == vk::TRUE,
            tessellation_shader: f.tessellation_shader == vk::TRUE,
            geometry_shader: f.geometry_shader == vk::TRUE,
            fill_mode_non_solid: f.fill_mode_non_solid == vk::TRUE,
            sample_rate_shading: f.sample_rate_shading == vk::TRUE,
            shader_float64: f.shader_float64 == vk::TRUE,
        },
        optional,
        workarounds: workarounds(&caps.workarounds),
        ray_tracing: caps.ray_tracing.listed().map(|(name, offered)| ExtensionInfo { name, offered }).into(),
        ray_query_lacks: caps.ray_tracing.missing(),
        surface,
    }
}

/// What each driver workaround on a device does, in words.
fn workarounds(w: &Workarounds) -> Vec<String> {
    let mut out = Vec::new();
    if w.long_sample_loops {
        out.push(format!("a dispatch traces at most {MAX_BATCH} samples per pixel (long sample loops drift)"));
    }
    if w.deferred_timestamps {
        out.push("a barrier after each pass's opening timestamp (timestamps deferred)".to_string());
    }
    if w.frame_allocations {
        out.push("glibc's mmap and trim thresholds raised (the driver's per-frame allocations)".to_string());
    }
    out
}

fn has_display() -> bool {
    std::env::var_os("DISPLAY").is_some() || std::env::var_os("WAYLAND_DISPLAY").is_some()
}

/// With a display: an invisible window, so that the surface's modes and formats can be listed.
fn infos_with_surface(session: &mut Session) -> Result<Vec<DeviceInfo>> {
    use winit::application::ApplicationHandler;
    use winit::event_loop::{ActiveEventLoop, EventLoop};

    struct Probe<'a> {
        session: &'a mut Session,
        result: Option<Result<Vec<DeviceInfo>>>,
    }
    impl ApplicationHandler for Probe<'_> {
        fn resumed(&mut self, el: &ActiveEventLoop) {
            if self.result.is_none() {
                self.result = Some(probe(el, self.session));
            }
            el.exit();
        }
        fn window_event(&mut self, _: &ActiveEventLoop, _: winit::window::WindowId, _: winit::event::WindowEvent) {}
    }
    fn probe(el: &ActiveEventLoop, session: &mut Session) -> Result<Vec<DeviceInfo>> {
        let window = el
            .create_window(winit::window::Window::default_attributes().with_visible(false).with_title("ashlar info"))
            .context("creating a probe window")?;
        let display = window.display_handle().context("display handle")?.as_raw();
        let handle = window.window_handle().context("window handle")?.as_raw();
        let mut instance = session.instance(Instance::surface_extensions(display)?)?;
        let surface = instance.create_window_surface(display, handle)?;
        let infos = enumerate(&instance).map(|list| {
            list.iter().enumerate().map(|(i, (pd, p))| describe(&instance, i, *pd, p, Some(surface))).collect()
        });
        drop(instance);
        drop(window);
        infos
    }

    let event_loop = EventLoop::new().context("opening the display")?;
    let mut app = Probe { session, result: None };
    event_loop.run_app(&mut app).context("probe event loop")?;
    app.result.unwrap_or_else(|| Ok(Vec::new()))
}

pub fn run(args: &InfoArgs, session: &mut Session) -> Result<()> {
    let instance_version = {
        let instance = session.instance(&[])?;
        let v = instance.loader_version();
        format!("{}.{}.{}", vk::api_version_major(v), vk::api_version_minor(v), vk::api_version_patch(v))
    };
    let infos = if has_display() {
        match infos_with_surface(session) {
            Ok(i) => i,
            Err(e) => {
                eprintln!("ashlar: cannot probe the window surface ({e:#}); listing devices without it");
                headless_infos(session)?
            }
        }
    } else {
        headless_infos(session)?
    };
    if args.json {
        let out = serde_json::json!({ "loader_version": instance_version, "devices": infos });
        println!("{}", serde_json::to_string_pretty(&out)?);
        return Ok(());
    }
    println!("Vulkan loader {instance_version}");
    for d in &infos {
        println!(
            "[{}] {} ({}, Vulkan {}, vendor {:04x}, device {:04x})",
            d.index, d.name, d.kind, d.api_version, d.vendor_id, d.device_id
        );
        println!("    driver: {} {}", d.driver_name, d.driver_info);
        println!("    depth formats: {}", d.depth_formats.join(", "));
        println!("    sample counts: colour {:?}, depth {:?}", d.color_sample_counts, d.depth_sample_counts);
        let l = &d.limits;
        println!(
            "    limits: image 2D {}, push constants {} B, uniform range {} B, storage range {} B, sets {}, UBO align {} B",
            l.max_image_dimension_2d, l.max_push_constants_size, l.max_uniform_buffer_range, l.max_storage_buffer_range,
            l.max_bound_descriptor_sets, l.min_uniform_buffer_offset_alignment
        );
        println!(
            "            anisotropy {}, compute invocations {}, shared memory {} B, tessellation level {}, timestamps {} ({} ns/tick)",
            l.max_sampler_anisotropy, l.max_compute_work_group_invocations, l.max_compute_shared_memory_size,
            l.max_tessellation_generation_level, l.timestamp_compute_and_graphics, l.timestamp_period_ns
        );
        let f = &d.features;
        println!(
            "    features: anisotropy {}, tessellation {}, geometry {}, wireframe {}, sample shading {}, float64 {}",
            f.sampler_anisotropy,
            f.tessellation_shader,
            f.geometry_shader,
            f.fill_mode_non_solid,
            f.sample_rate_shading,
            f.shader_float64
        );
        println!("    optional (what each enables; without it):");
        let width = d.optional.iter().map(|o| o.name.len()).max().unwrap_or(0);
        for o in &d.optional {
            let (mark, what) = if o.offered { ("yes", o.enables) } else { ("no ", o.without) };
            println!("      {:width$}  {mark}  {what}", o.name);
        }
        let rt: Vec<String> =
            d.ray_tracing.iter().map(|e| format!("{} {}", e.name, if e.offered { "yes" } else { "no" })).collect();
        let backend = match d.ray_query_lacks {
            None => "--rt-backend ray-query runs here".to_string(),
            Some(missing) => format!("--rt-backend ray-query lacks {missing}"),
        };
        println!("    ray-tracing extensions ({backend}): {}", rt.join(", "));
        match d.workarounds.is_empty() {
            true => println!("    driver workarounds: none"),
            false => println!("    driver workarounds: {}", d.workarounds.join("; ")),
        }
        match &d.surface {
            Some(s) => {
                println!("    present modes: {}", s.present_modes.join(", "));
                println!("    surface formats: {}", s.formats.join(", "));
                let max = if s.max_image_count == 0 { "no limit".to_string() } else { s.max_image_count.to_string() };
                println!("    swapchain images: {} to {max}", s.min_image_count);
            }
            None => println!("    surface: none (no display)"),
        }
    }
    Ok(())
}

fn headless_infos(session: &mut Session) -> Result<Vec<DeviceInfo>> {
    let instance = session.instance(&[])?;
    Ok(enumerate(&instance)?.iter().enumerate().map(|(i, (pd, p))| describe(&instance, i, *pd, p, None)).collect())
}
