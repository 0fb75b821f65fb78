//! `ashlar bench`: the same scenes timed with GPU timestamps on any Vulkan device, so that
//! lavapipe and a real GPU (or raster and ray tracing) can be compared.
//!
//! Each case renders `warmup + frames` frames with one renderer and reports the GPU time of the
//! warm frames only: the first frames pay one-time costs (on lavapipe, the first use of a
//! pipeline is many times slower than the next). Times are medians with min and 90th
//! percentile; comparisons are printed as ratios measured in the same run, since absolute times
//! on a shared machine are noisy.

use anyhow::Result;
use serde::Serialize;

use crate::app::cli::{BenchArgs, BenchMethod};
use crate::app::session::{load_scene, Session};
use crate::headless::{self, Method, Request};
use crate::raster::pass::RasterOptions;
use crate::raytrace::gpu::TraceOptions;
use crate::vk::query::FrameTiming;

/// Summary statistics of one pass over the timed frames, in milliseconds.
#[derive(Serialize, Debug, Clone)]
pub struct PassStats {
    pub pass: String,
    pub median_ms: f64,
    pub min_ms: f64,
    pub p90_ms: f64,
}

#[derive(Serialize, Debug, Clone)]
pub struct CaseResult {
    pub scene: String,
    pub method: &'static str,
    pub width: u32,
    pub height: u32,
    /// Ray tracing only.
    pub spp: Option<u32>,
    pub frames: u32,
    pub passes: Vec<PassStats>,
    /// Median of the per-frame sums of all passes.
    pub total_median_ms: f64,
    /// Median wall-clock time per frame seen from the CPU (recording, submission, fence).
    pub wall_median_ms: f64,
    /// Ray tracing only: every ray traced (camera, shadow, secondary) per second of the median
    /// trace pass.
    pub mrays_per_s: Option<f64>,
}

impl CaseResult {
    /// GPU time far below the CPU's wall time means the timestamps missed the work: a safety
    /// net, since lavapipe did exactly that (a 60 s trace read as 0.05 ms) until PassTimer put a
    /// barrier after its opening timestamp.
    pub fn timestamps_trusted(&self) -> bool {
        timestamps_trusted(self.total_median_ms, self.wall_median_ms)
    }
}

/// Whether a GPU time of `gpu_ms` can be believed against a wall time of `wall_ms` (see
/// [`CaseResult::timestamps_trusted`]).
pub fn timestamps_trusted(gpu_ms: f64, wall_ms: f64) -> bool {
    !(wall_ms > 50.0 && gpu_ms < 0.25 * wall_ms)
}

#[derive(Serialize, Debug)]
pub struct Report {
    pub device: String,
    pub cases: Vec<CaseResult>,
}

fn percentile(sorted: &[f64], p: f64) -> f64 {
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
    let mut scenes = Vec::new();
    if args.scenes.is_empty() {
        scenes.push(("(built-in)".to_string(), load_scene(None)?));
    }
    for p in &args.scenes {
        scenes.push((p.display().to_string(), load_scene(Some(p))?));
    }
    let device = session.headless_device()?;
    let total_frames = args.warmup + args.frames;
    let mut methods = Vec::new();
    if matches!(args.method, BenchMethod::Raster | BenchMethod::Both) {
        methods.push(Method::Raster(RasterOptions::default()));
    }
    if matches!(args.method, BenchMethod::Raytrace | BenchMethod::Both) {
        methods.push(Method::Raytrace(TraceOptions { aa: args.aa, spp: args.spp, ..Default::default() }));
    }
    let mut cases = Vec::new();
    for (name, scene) in &scenes {
        for method in &methods {
            let request = Request::new(scene, args.width, args.height, method.clone()).timed(true).frames(total_frames);
            let rendered = headless::render(&device, &request)?;
            let (passes, total, wall) = summarise(&rendered.frames[args.warmup as usize..]);
            let mut case = CaseResult {
                scene: name.clone(),
                method: method.name(),
                width: args.width,
                height: args.height,
                spp: matches!(method, Method::Raytrace(_)).then_some(args.spp),
                frames: args.frames,
                passes,
                total_median_ms: total,
                wall_median_ms: wall,
                mrays_per_s: None,
            };
            if let Some(stats) = rendered.rays {
                let trace_ms = case.passes.iter().find(|p| p.pass == "trace").map_or(total, |p| p.median_ms);
                let ms = if case.timestamps_trusted() { trace_ms } else { wall };
                case.mrays_per_s = Some(stats.all_rays as f64 / (ms * 1e3));
            }
            cases.push(case);
        }
    }
    let report = Report { device: device.name_string(), cases };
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
    println!("device: {}", r.device);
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
