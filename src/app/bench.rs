//! `ashlar bench`: the same scenes timed with GPU timestamps on any Vulkan device, so that
//! lavapipe and a real GPU (or raster and ray tracing) can be compared.
//!
//! Each case renders `warmup + frames` frames with one renderer and reports the GPU time of the
//! warm frames only: the first frames pay one-time costs (on lavapipe, the first use of a
//! pipeline is many times slower than the next). Times are medians with min and 90th
//! percentile; comparisons are printed as ratios measured in the same run, since absolute times
//! on a shared machine are noisy.

use std::collections::BTreeMap;

use anyhow::Result;
use serde::{Deserialize, Serialize};

use crate::app::cli::{BenchArgs, BenchMethod};
use crate::app::report::{BuildReport, DeviceReport};
use crate::app::session::{load_scene, Session};
use crate::error::UserError;
use crate::headless::{self, Method, Request};
use crate::limits::FileKind;
use crate::raster::pass::RasterOptions;
use crate::raster::shadow::resolution::Choice;
use crate::raytrace::gpu::TraceOptions;
use crate::scene::Scene;
use crate::vk::query::FrameTiming;
use std::path::{Path, PathBuf};

/// The `schema` field of every report this code writes (docs/bench.md "JSON schema"); a change
/// that renames or removes a field, or changes a meaning, gets a new number.
pub const SCHEMA: &str = "ashlar-bench/1";

/// Summary statistics of one pass over the timed frames, in milliseconds.
#[derive(Serialize, Deserialize, Debug, Clone)]
pub struct PassStats {
    pub pass: String,
    pub median_ms: f64,
    pub min_ms: f64,
    pub p90_ms: f64,
}

#[derive(Serialize, Deserialize, Debug, Clone)]
pub struct CaseResult {
    pub scene: String,
    /// FNV-1a (64-bit, hex) of the scene's TOML text and every file it refers to, in order: two
    /// reports timed the same work only if these agree.
    pub scene_hash: String,
    pub method: String,
    pub width: u32,
    pub height: u32,
    /// Ray tracing only.
    pub spp: Option<u32>,
    /// The method's options that change the work, by name (values as text).
    pub options: BTreeMap<String, String>,
    pub frames: u32,
    /// The steady frames' (the timed ones, after the warm-up).
    pub passes: Vec<PassStats>,
    /// Median of the per-frame sums of all passes.
    pub total_median_ms: f64,
    /// Median wall-clock time per frame seen from the CPU (recording, submission, fence).
    pub wall_median_ms: f64,
    /// Ray tracing only: every ray traced (camera, shadow, secondary) per second of the median
    /// trace pass.
    pub mrays_per_s: Option<f64>,
    /// The first frame, which no median includes: it pays the one-time costs (on lavapipe a
    /// pipeline's first use; the rasterizer's shadow maps, which later frames reuse while the
    /// camera and lights stay). Absent in reports from before it was recorded.
    #[serde(default)]
    pub first: Option<FirstFrame>,
}

/// One frame's GPU time per pass, their sum, and its wall time, in milliseconds.
#[derive(Serialize, Deserialize, Debug, Clone)]
pub struct FirstFrame {
    pub passes: BTreeMap<String, f64>,
    pub total_ms: f64,
    pub wall_ms: f64,
}

impl FirstFrame {
    fn of(frame: &FrameTiming) -> Self {
        let mut passes = BTreeMap::new();
        for p in &frame.passes {
            *passes.entry(p.pass.to_string()).or_insert(0.0) += p.ms;
        }
        Self { total_ms: passes.values().sum(), passes, wall_ms: frame.wall_ms }
    }
}

impl CaseResult {
    /// GPU time far below the CPU's wall time means the timestamps missed the work: a safety
    /// net, since lavapipe 22.3 did exactly that until PassTimer put a barrier after its opening
    /// timestamp (docs/bench.md#timestamp-barrier).
    pub fn timestamps_trusted(&self) -> bool {
        timestamps_trusted(self.total_median_ms, self.wall_median_ms)
    }
}

/// Whether a GPU time of `gpu_ms` can be believed against a wall time of `wall_ms` (see
/// [`CaseResult::timestamps_trusted`]).
pub fn timestamps_trusted(gpu_ms: f64, wall_ms: f64) -> bool {
    !(wall_ms > 50.0 && gpu_ms < 0.25 * wall_ms)
}

#[derive(Serialize, Deserialize, Debug)]
pub struct Report {
    pub schema: String,
    pub device: DeviceReport,
    pub build: BuildReport,
    /// Untimed frames before the timed ones, per case.
    pub warmup: u32,
    pub cases: Vec<CaseResult>,
}

/// FNV-1a, 64-bit: a content hash with no dependency (not cryptographic; it tells versions of
/// a scene apart).
fn fnv1a(hash: u64, bytes: &[u8]) -> u64 {
    bytes.iter().fold(hash, |h, &b| (h ^ b as u64).wrapping_mul(0x0100_0000_01b3))
}

/// The hash of a scene's text and the files it refers to (read as the renderer reads them).
pub fn scene_hash(text: &[u8], scene: &Scene) -> Result<String, UserError> {
    let mut h = fnv1a(0xcbf2_9ce4_8422_2325, text);
    for rel in scene.referenced_files() {
        let kind = if rel.to_ascii_lowercase().ends_with(".obj") { FileKind::Mesh } else { FileKind::Image };
        h = fnv1a(h, rel.as_bytes());
        h = fnv1a(h, &scene.source.read(rel, kind)?);
    }
    Ok(format!("{h:016x}"))
}

/// What `method` does that changes the work, as text by name; `shadow`: the shadow maps'
/// resolution and cascades as the render chose them.
fn options_of(method: &Method, shadow: Option<&Choice>) -> BTreeMap<String, String> {
    let mut o = BTreeMap::new();
    match method {
        Method::Raster(r) => {
            o.insert("msaa".into(), r.msaa.to_string());
            o.insert("ssaa".into(), r.ssaa.to_string());
            o.insert("max_error_px".into(), r.max_error_px.to_string());
            o.insert("depth".into(), format!("{:?} reverse_z={}", r.depth.format, r.depth.reverse_z));
            o.insert("post".into(), format!("{:?}", r.post.is_some()));
            // The shadow maps' settings (`--shadows off` included): runs that differ in them
            // timed different work.
            let s = &r.shadow;
            o.insert("shadows".into(), if s.enabled { "on" } else { "off" }.into());
            if s.enabled {
                o.insert("shadow_filter".into(), format!("{:?}", s.filter).to_lowercase());
                // What the render chose ("1024 (auto)"), or what was given.
                let chosen = |given: Option<u32>, chosen: Option<u32>| match (given, chosen) {
                    (Some(n), _) => n.to_string(),
                    (None, Some(n)) => format!("{n} (auto)"),
                    (None, None) => "auto".into(),
                };
                let (res, cascades) = (shadow.map(|c| c.resolution), shadow.map(|c| c.cascades));
                o.insert("shadow_resolution".into(), chosen(s.resolution, res));
                o.insert("shadow_kernel".into(), s.kernel.to_string());
                if s.filter == crate::raster::shadow::ShadowFilter::Pcss {
                    o.insert("shadow_pcss_early".into(), if s.pcss_early { "on" } else { "off" }.into());
                }
                o.insert("shadow_cascades".into(), chosen(s.cascades, cascades));
                o.insert(
                    "shadow_bias".into(),
                    format!("{} slope={} normal={}", s.constant_bias, s.slope_bias, s.normal_offset),
                );
            }
        }
        Method::Raytrace(t) => {
            o.insert("aa".into(), format!("{:?}", t.aa));
            o.insert("spp".into(), t.spp.to_string());
            o.insert("seed".into(), t.seed.to_string());
            o.insert("threshold".into(), t.threshold.to_string());
            o.insert("light_selection".into(), format!("{:?}", t.light_selection).to_lowercase());
            o.insert("light_samples".into(), t.light_samples.to_string());
            // Runs of different backends trace the same picture but are different work.
            o.insert("rt_backend".into(), t.backend.name().into());
        }
    }
    o
}

/// One case of the suite (`assets/bench/suite.toml`).
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SuiteCase {
    scene: String,
    width: u32,
    height: u32,
    #[serde(default)]
    method: Option<String>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Suite {
    case: Vec<SuiteCase>,
}

/// A scene to time: its name, text's hash, the scene, size, and which methods.
struct Work {
    name: String,
    hash: String,
    scene: Scene,
    size: (u32, u32),
    method: BenchMethod,
}

fn work_of(path: Option<&PathBuf>, size: (u32, u32), method: BenchMethod) -> Result<Work, UserError> {
    let (name, text) = match path {
        None => ("(built-in)".to_string(), crate::scene::DEFAULT_SCENE.as_bytes().to_vec()),
        Some(p) => (p.display().to_string(), crate::limits::read_file(p, FileKind::Scene)?),
    };
    let scene = load_scene(path)?;
    Ok(Work { hash: scene_hash(&text, &scene)?, name, scene, size, method })
}

/// The suite's cases; scene paths are relative to the suite file.
fn suite(path: &Path, default: BenchMethod) -> Result<Vec<Work>, UserError> {
    let bytes = crate::limits::read_file(path, FileKind::Scene)?;
    let text = String::from_utf8(bytes).map_err(|e| UserError::file(path, format!("not UTF-8 text ({e})")))?;
    let suite: Suite = toml::from_str(&text).map_err(|e| UserError::file(path, e.message()))?;
    let dir = path.parent().unwrap_or(Path::new("."));
    suite
        .case
        .iter()
        .map(|c| {
            let method = match c.method.as_deref() {
                None => default,
                Some("raster") => BenchMethod::Raster,
                Some("raytrace") => BenchMethod::Raytrace,
                Some("both") => BenchMethod::Both,
                Some(m) => {
                    return Err(UserError::file(
                        path,
                        format!("case {}: unknown method '{m}' (raster, raytrace, both)", c.scene),
                    ))
                }
            };
            work_of(Some(&dir.join(&c.scene)), (c.width, c.height), method)
        })
        .collect()
}

/// The `p` quantile of `sorted` (the nearest of its values by rank).
pub(crate) fn percentile(sorted: &[f64], p: f64) -> f64 {
    if sorted.is_empty() {
        return 0.0;
    }
    let i = ((sorted.len() - 1) as f64 * p).round() as usize;
    sorted[i.min(sorted.len() - 1)]
}

/// Statistics per pass (in order of first appearance), and the medians of the per-frame GPU
/// totals and wall-clock times.
pub fn summarise(frames: &[FrameTiming]) -> (Vec<PassStats>, f64, f64) {
    let mut names: Vec<&'static str> = Vec::new();
    for f in frames {
        for t in &f.passes {
            if !names.contains(&t.pass) {
                names.push(t.pass);
            }
        }
    }
    let stats = names
        .iter()
        .map(|&name| {
            let mut v: Vec<f64> =
                frames.iter().flat_map(|f| f.passes.iter().filter(|t| t.pass == name).map(|t| t.ms)).collect();
            v.sort_by(f64::total_cmp);
            PassStats {
                pass: name.to_string(),
                median_ms: percentile(&v, 0.5),
                min_ms: v.first().copied().unwrap_or(0.0),
                p90_ms: percentile(&v, 0.9),
            }
        })
        .collect();
    let mut totals: Vec<f64> = frames.iter().map(|f| f.passes.iter().map(|t| t.ms).sum()).collect();
    totals.sort_by(f64::total_cmp);
    let mut walls: Vec<f64> = frames.iter().map(|f| f.wall_ms).collect();
    walls.sort_by(f64::total_cmp);
    (stats, percentile(&totals, 0.5), percentile(&walls, 0.5))
}

pub fn run(args: &BenchArgs, session: &mut Session) -> Result<()> {
    let size = (args.width, args.height);
    let mut work = Vec::new();
    if let Some(path) = &args.suite {
        work.extend(suite(path, args.method)?);
    }
    if args.scenes.is_empty() && args.suite.is_none() {
        work.push(work_of(None, size, args.method)?);
    }
    for p in &args.scenes {
        work.push(work_of(Some(p), size, args.method)?);
    }
    let device = session.headless_device()?;
    let total_frames = args.warmup + args.frames;
    let shadow = args.shadow.options()?;
    let mut cases = Vec::new();
    for w in &work {
        let mut methods = Vec::new();
        if matches!(w.method, BenchMethod::Raster | BenchMethod::Both) {
            methods.push(Method::Raster(RasterOptions { shadow, ..Default::default() }));
        }
        if matches!(w.method, BenchMethod::Raytrace | BenchMethod::Both) {
            methods.push(Method::Raytrace(TraceOptions {
                aa: args.aa,
                spp: args.spp,
                light_selection: args.light_selection,
                light_samples: args.light_samples,
                backend: args.rt_backend,
                ..Default::default()
            }));
        }
        for method in &methods {
            let request = Request::new(&w.scene, w.size.0, w.size.1, method.clone()).timed(true).frames(total_frames);
            let rendered = headless::render(&device, &request)?;
            let (passes, total, wall) = summarise(&rendered.frames[args.warmup as usize..]);
            let mut case = CaseResult {
                scene: w.name.clone(),
                scene_hash: w.hash.clone(),
                method: method.name().to_string(),
                width: w.size.0,
                height: w.size.1,
                spp: matches!(method, Method::Raytrace(_)).then_some(args.spp),
                options: options_of(method, rendered.shadow.as_ref()),
                frames: args.frames,
                passes,
                total_median_ms: total,
                wall_median_ms: wall,
                mrays_per_s: None,
                first: rendered.frames.first().map(FirstFrame::of),
            };
            if let Some(stats) = rendered.rays {
                let trace_ms = case.passes.iter().find(|p| p.pass == "trace").map_or(total, |p| p.median_ms);
                let ms = if case.timestamps_trusted() { trace_ms } else { wall };
                case.mrays_per_s = Some(stats.all_rays as f64 / (ms * 1e3));
            }
            cases.push(case);
        }
    }
    let report = Report {
        schema: SCHEMA.into(),
        device: DeviceReport::of(&device),
        build: BuildReport::current(),
        warmup: args.warmup,
        cases,
    };
    drop(device);
    print_report(&report);
    if let Some(path) = &args.json {
        let json = serde_json::to_string_pretty(&report)?;
        crate::app::output::write_file(path, |w| {
            std::io::Write::write_all(w, json.as_bytes()).map_err(|e| e.to_string())
        })?;
    }
    Ok(())
}

fn print_report(r: &Report) {
    println!("device: {} ({}, {} {})", r.device.name, r.device.kind, r.device.driver_name, r.device.driver_info);
    println!("steady frames: {} warm-up frames, then the medians over the timed frames", r.warmup);
    println!(
        "{:<24} {:<9} {:>9} {:>5} {:<10} {:>10} {:>10} {:>10} {:>10}",
        "scene", "method", "size", "spp", "pass", "median ms", "min ms", "p90 ms", "Mrays/s"
    );
    for c in &r.cases {
        let size = format!("{}x{}", c.width, c.height);
        let spp = c.spp.map_or("-".to_string(), |s| s.to_string());
        for p in &c.passes {
            let rays = match (c.mrays_per_s, p.pass.as_str()) {
                (Some(m), "trace") => format!("{m:.2}"),
                _ => "-".into(),
            };
            println!(
                "{:<24} {:<9} {:>9} {:>5} {:<10} {:>10.3} {:>10.3} {:>10.3} {:>10}",
                truncate(&c.scene, 24),
                c.method,
                size,
                spp,
                p.pass,
                p.median_ms,
                p.min_ms,
                p.p90_ms,
                rays
            );
        }
        for (row, ms) in [("total", c.total_median_ms), ("wall", c.wall_median_ms)] {
            println!("{:<24} {:<9} {:>9} {:>5} {:<10} {:>10.3}", truncate(&c.scene, 24), c.method, size, spp, row, ms);
        }
        if let Some(f) = &c.first {
            let passes: Vec<String> = f.passes.iter().map(|(p, ms)| format!("{p} {ms:.3}")).collect();
            println!(
                "  first frame (one-time costs, not in the medians): total {:.3} ms, wall {:.3} ms ({})",
                f.total_ms,
                f.wall_ms,
                passes.join(", ")
            );
        }
        if !c.timestamps_trusted() {
            println!("  warning: the GPU timestamps ({:.3} ms) cover less than a quarter of the wall time ({:.3} ms); trust the wall time for this case", c.total_median_ms, c.wall_median_ms);
        }
    }
    // Ratios within this run: ray tracing over rasterization, per scene, on GPU time where the
    // timestamps are trustworthy for both, else on wall time.
    for c in r.cases.iter().filter(|c| c.method == "raytrace") {
        if let Some(raster) = r.cases.iter().find(|x| x.method == "raster" && x.scene == c.scene) {
            let (a, b, basis) = if c.timestamps_trusted() && raster.timestamps_trusted() {
                (c.total_median_ms, raster.total_median_ms, "GPU time")
            } else {
                (c.wall_median_ms, raster.wall_median_ms, "wall time")
            };
            if b > 0.0 {
                println!("{}: ray tracing ({} spp) / raster = {:.1}× ({basis})", c.scene, c.spp.unwrap_or(1), a / b);
            }
        }
    }
}

fn truncate(s: &str, n: usize) -> String {
    if s.chars().count() <= n {
        s.to_string()
    } else {
        let tail: String = s.chars().rev().take(n - 1).collect::<Vec<_>>().into_iter().rev().collect();
        format!("…{tail}")
    }
}
