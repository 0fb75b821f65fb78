//! `ashlar study`: speed against accuracy. Each study sweeps one method family's parameter,
//! measures the time of each setting (GPU timestamps, warm frames, the median) and its error
//! against a named reference, and writes `DIR/NAME.csv` (one row per measurement, units in the
//! header), `DIR/NAME.json` (the same with the device, driver, ashlar build and reference) and
//! `DIR/NAME.png` (a chart, [`chart`]). This file holds the registry and what every study shares:
//! the progress line, the timed render, and the files. [`shadow_rays`] holds the ray tracer's
//! acne and leak scenes, which the `shadow-offset` study and tests/raytrace_stability.rs measure.

mod area_light;
mod cct;
pub(crate) mod chart;
mod depth;
mod filtering;
mod lod;
mod methods;
mod raster_aa;
mod sampling;
mod shadow_bias;
mod shadow_map;
mod shadow_offset;
pub mod shadow_rays;
mod sphere;
mod tessellation;
mod torus;

use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::Result;
use serde::Serialize;

use crate::app::bench::{summarise, timestamps_trusted};
use crate::app::cli::StudyArgs;
use crate::app::report::{BuildReport, DeviceReport};
use crate::app::session::{load_scene, Session};
use crate::error::UserError;
use crate::headless::{self, Request};
use crate::raytrace::gpu::{Control, TraceOptions, TraceRequest, Tracer};
use crate::scene::Scene;
use crate::vk::guard::Guard;
use crate::vk::Device;

/// One study: its name on the command line, one line on what it measures, and its run.
pub struct Study {
    pub name: &'static str,
    pub about: &'static str,
    /// Rough wall time of the full study (not `--quick`) on lavapipe on a 2-core machine, in
    /// seconds: said up front, before it starts.
    pub full_seconds: u32,
    pub run: fn(&mut Ctx) -> Result<Results>,
}

/// Every study, the cheap and telling ones first.
pub const STUDIES: &[Study] = &[
    sampling::STUDY,
    raster_aa::STUDY,
    methods::STUDY,
    tessellation::STUDY,
    lod::STUDY,
    filtering::STUDY,
    area_light::STUDY,
    sphere::STUDY,
    torus::STUDY,
    shadow_offset::STUDY,
    shadow_map::STUDY,
    shadow_bias::STUDY,
    depth::STUDY,
    cct::STUDY,
];

/// A quantity and its unit, as the CSV header, the JSON and the chart's axes name it.
#[derive(Serialize, Clone, Copy, Debug)]
pub struct Axis {
    pub name: &'static str,
    pub unit: &'static str,
}

impl Axis {
    pub const fn new(name: &'static str, unit: &'static str) -> Self {
        Self { name, unit }
    }

    /// `name [unit]`, the header and axis label.
    pub fn label(&self) -> String {
        format!("{} [{}]", self.name, self.unit)
    }
}

/// The kind of chart a study's results make.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub enum ChartKind {
    /// Error against time (log), one line per method through its parameter's values, the Pareto
    /// front marked: which setting buys the most accuracy per millisecond.
    TimeError,
    /// Error against the parameter (log), one line per method: where each method fails. A
    /// fraction that is often 0 reads better on a linear axis (`log_y: false`).
    Sweep { log_y: bool },
    /// [`ChartKind::Sweep`] (log) beside the first extra quantity against the same parameter
    /// (log): what the error costs.
    Sweep2,
}

/// One measurement.
#[derive(Serialize, Clone, Debug)]
pub struct Row {
    /// The line on the chart (a strategy, a formula, a depth format).
    pub method: String,
    /// The swept parameter's value.
    pub param: f64,
    /// The median GPU time of a warm frame (CPU time per call for a CPU study); `None` where the
    /// study measures no time.
    pub time_ms: Option<f64>,
    pub error: f64,
    /// The values of [`Results::extra`], in order.
    pub extra: Vec<f64>,
    /// On the Pareto front of (time, error): no other row is as fast and as accurate, and
    /// better in one.
    pub pareto: bool,
}

/// What a study measured, and against what.
pub struct Results {
    pub param: Axis,
    pub error: Axis,
    pub extra: Vec<Axis>,
    /// The reference the error is measured against, in words.
    pub reference: String,
    /// The scene ("(built-in)", a file, or the study's own), and the image size where there is one.
    pub scene: String,
    pub size: Option<[u32; 2]>,
    pub chart: ChartKind,
    /// Measured on the CPU only (no device involved): the title says so instead of the device.
    pub on_cpu: bool,
    pub rows: Vec<Row>,
}

impl Results {
    /// Results with no rows yet.
    pub fn new(param: Axis, error: Axis, reference: impl Into<String>, chart: ChartKind) -> Self {
        Self {
            param,
            error,
            extra: Vec::new(),
            reference: reference.into(),
            scene: String::new(),
            size: None,
            chart,
            on_cpu: false,
            rows: Vec::new(),
        }
    }

    pub fn push(&mut self, method: &str, param: f64, time_ms: Option<f64>, error: f64, extra: Vec<f64>) {
        self.rows.push(Row { method: method.to_string(), param, time_ms, error, extra, pareto: false });
    }

    /// Marks the rows no other row dominates in (time, error).
    fn mark_pareto(&mut self) {
        let points: Vec<Option<(f64, f64)>> = self.rows.iter().map(|r| r.time_ms.map(|t| (t, r.error))).collect();
        for (i, row) in self.rows.iter_mut().enumerate() {
            let Some((t, e)) = points[i] else { continue };
            row.pareto = !points.iter().flatten().any(|&(t2, e2)| t2 <= t && e2 <= e && (t2 < t || e2 < e));
        }
    }
}

/// What a running study gets: the device, the mode, the user's scene, and the progress line.
pub struct Ctx<'a> {
    pub device: &'a Device,
    pub quick: bool,
    user_scene: Option<&'a (String, Scene)>,
    name: &'static str,
    done: usize,
    total: usize,
    started: Instant,
}

/// A warm frame slower than this is timed once rather than several times.
const FRAME_BUDGET_MS: f64 = 1500.0;

impl<'a> Ctx<'a> {
    /// The user's scene when one was given, else the study's own default.
    pub fn scene_or(&self, default: impl FnOnce() -> Result<Scene, UserError>) -> Result<(String, Scene)> {
        match self.user_scene {
            Some((name, scene)) => Ok((name.clone(), scene.clone())),
            None => Ok(("(the study's own)".to_string(), default()?)),
        }
    }

    /// The user's scene, or the built-in one.
    pub fn scene_or_builtin(&self) -> (String, Scene) {
        match self.user_scene {
            Some((name, scene)) => (name.clone(), scene.clone()),
            None => ("(built-in)".to_string(), Scene::builtin()),
        }
    }

    /// How many measurements the study will make, for the progress line.
    pub fn plan(&mut self, total: usize) {
        self.total = total;
        self.done = 0;
    }

    /// The progress line (stderr): which study, how far, what is being measured now.
    pub fn progress(&mut self, what: impl std::fmt::Display) {
        self.done += 1;
        eprintln!(
            "study {}: [{}/{}] {what} ({:.0} s)",
            self.name,
            self.done,
            self.total.max(self.done),
            self.started.elapsed().as_secs_f64()
        );
    }

    /// Times a render made by `frames(n)` (`n` GPU-timed frames with one setup): a first call
    /// of two frames, whose second is warm (on lavapipe a new pipeline's first use compiles
    /// it), estimates the cost; a slow frame is reported from it, else a second call of one
    /// warm-up and a few timed frames gives the median. Returns the last image and the time.
    fn timed(&self, frames: impl Fn(u32) -> Result<Rendered>) -> Result<(image::RgbaImage, f64)> {
        let (image, first) = frames(2)?;
        let estimate = first.last().map_or(0.0, |f| f.wall_ms);
        if estimate > FRAME_BUDGET_MS {
            return Ok((image, median_ms(&first[1..])));
        }
        let n = if self.quick { 3 } else { 5 };
        let (image, all) = frames(1 + n)?;
        Ok((image, median_ms(&all[1..])))
    }

    /// The median GPU time of a warm frame of `req` in ms (the CPU's wall time where the
    /// timestamps missed the work, as `ashlar bench` decides), and its image.
    pub fn time_render(&self, req: &Request) -> Result<(image::RgbaImage, f64)> {
        self.timed(|n| {
            let r = headless::render(self.device, &req.clone().timed(true).frames(n))?;
            Ok((r.image, r.frames))
        })
    }

    /// [`Self::time_render`] for the ray tracer with one pipeline kept across many traces.
    pub fn time_trace(
        &self,
        tracer: &Tracer,
        scene: &Scene,
        size: (u32, u32),
        opts: &TraceOptions,
    ) -> Result<(image::RgbaImage, f64)> {
        headless::check_size(self.device, size.0, size.1)?;
        self.timed(|n| {
            let request = TraceRequest { scene, width: size.0, height: size.1, opts, timings: true, frames: n };
            let (image, frames, ..) = tracer.trace(self.device, &request, &mut Control::default())?;
            Ok((image, frames))
        })
    }
}

/// A render's last image and every frame's timing.
type Rendered = (image::RgbaImage, Vec<crate::vk::query::FrameTiming>);

fn median_ms(frames: &[crate::vk::query::FrameTiming]) -> f64 {
    let (_, total, wall) = summarise(frames);
    if timestamps_trusted(total, wall) {
        total
    } else {
        wall
    }
}

/// Runs `f` with a [`Tracer`] and destroys it whatever `f` returns.
pub fn with_tracer<T>(device: &Device, f: impl FnOnce(&Tracer) -> Result<T>) -> Result<T> {
    // Every trace `f` makes waits for its submission (Tracer::trace is synchronous), so the
    // guard frees the tracer after the GPU is done with it.
    let tracer = Guard::new(device, Tracer::new(device)?);
    f(&tracer)
}

/// `ashlar study`.
pub fn run(args: &StudyArgs, session: &mut Session) -> Result<()> {
    if args.list {
        for s in STUDIES {
            println!("{:<14} {}", s.name, s.about);
        }
        return Ok(());
    }
    let (chosen, scene_path) = parse_words(&args.words)?;
    let user_scene = match &scene_path {
        Some(p) => Some((p.display().to_string(), load_scene(Some(p))?)),
        None => None,
    };
    if !args.quick {
        let total: u32 = chosen.iter().map(|s| s.full_seconds).sum();
        eprintln!(
            "study: {} {} will take roughly {} on lavapipe on a 2-core machine (a GPU is faster; --quick takes a few minutes)",
            chosen.len(),
            if chosen.len() == 1 { "study" } else { "studies" },
            duration(total)
        );
    }
    std::fs::create_dir_all(&args.out)
        .map_err(|e| UserError::file(&args.out, format!("cannot create the output directory: {e}")))?;
    let device = session.headless_device()?;
    let device_report = DeviceReport::of(&device);
    for study in chosen {
        if !args.quick {
            eprintln!("study {}: {} (roughly {})", study.name, study.about, duration(study.full_seconds));
        }
        let mut ctx = Ctx {
            device: &device,
            quick: args.quick,
            user_scene: user_scene.as_ref(),
            name: study.name,
            done: 0,
            total: 0,
            started: Instant::now(),
        };
        let mut results = (study.run)(&mut ctx)?;
        results.mark_pareto();
        let seconds = ctx.started.elapsed().as_secs_f64();
        write_all(&args.out, study, &results, &device_report, args.quick)?;
        eprintln!(
            "study {}: wrote {} in {seconds:.0} s",
            study.name,
            args.out.join(format!("{}.{{csv,json,png}}", study.name)).display()
        );
    }
    Ok(())
}

/// The study names and the optional scene among the positional words.
fn parse_words(words: &[String]) -> Result<(Vec<&'static Study>, Option<PathBuf>), UserError> {
    let mut chosen: Vec<&'static Study> = Vec::new();
    let mut scene = None;
    for w in words {
        if let Some(s) = STUDIES.iter().find(|s| s.name == w) {
            if !chosen.iter().any(|c| c.name == s.name) {
                chosen.push(s);
            }
        } else if w.ends_with(".toml") || Path::new(w).is_file() {
            if scene.replace(PathBuf::from(w)).is_some() {
                return Err(UserError::Message("ashlar study takes one scene at most".into()));
            }
        } else {
            let names: Vec<&str> = STUDIES.iter().map(|s| s.name).collect();
            return Err(UserError::Message(format!(
                "unknown study '{w}': expected one of {} (or a .toml scene)",
                names.join(", ")
            )));
        }
    }
    if chosen.is_empty() {
        chosen = STUDIES.iter().collect();
    }
    Ok((chosen, scene))
}

fn duration(seconds: u32) -> String {
    if seconds < 90 {
        format!("{seconds} s")
    } else {
        format!("{} min", (seconds as f64 / 60.0).round())
    }
}

/// The JSON file: the measurements with their provenance.
#[derive(Serialize)]
struct Report<'a> {
    study: &'static str,
    about: &'static str,
    quick: bool,
    scene: &'a str,
    size: Option<[u32; 2]>,
    reference: &'a str,
    parameter: Axis,
    error: Axis,
    time: Axis,
    extra: &'a [Axis],
    chart: ChartKind,
    on_cpu: bool,
    device: &'a DeviceReport,
    build: BuildReport,
    rows: &'a [Row],
}

pub const TIME: Axis = Axis::new("time", "ms");

fn write_all(dir: &Path, study: &Study, r: &Results, device: &DeviceReport, quick: bool) -> Result<(), UserError> {
    let path = |ext: &str| dir.join(format!("{}.{ext}", study.name));
    let csv = csv_text(r);
    crate::app::output::write_file(&path("csv"), |w| {
        std::io::Write::write_all(w, csv.as_bytes()).map_err(|e| e.to_string())
    })?;
    let report = Report {
        study: study.name,
        about: study.about,
        quick,
        scene: &r.scene,
        size: r.size,
        reference: &r.reference,
        parameter: r.param,
        error: r.error,
        time: TIME,
        extra: &r.extra,
        chart: r.chart,
        on_cpu: r.on_cpu,
        device,
        build: BuildReport::current(),
        rows: &r.rows,
    };
    let json = serde_json::to_string_pretty(&report).map_err(|e| UserError::Message(e.to_string()))?;
    crate::app::output::write_file(&path("json"), |w| {
        std::io::Write::write_all(w, json.as_bytes()).map_err(|e| e.to_string())
    })?;
    // The driver too: the same device name (lavapipe's) covers drivers that differ in speed
    // and in the picture.
    let on = match (r.on_cpu, device.driver_info.is_empty()) {
        (true, _) => "on the CPU".to_string(),
        (false, true) => device.name.clone(),
        (false, false) => format!("{}, {}", device.name, device.driver_info),
    };
    let title = format!("{}: {} — {on}", study.name, r.error.name);
    let image = chart::draw(&title, r)?;
    crate::app::output::save_image(&image, &path("png"))
}

/// One header line (`name [unit]` per column), then one line per row; no field holds a comma.
fn csv_text(r: &Results) -> String {
    let mut head = vec!["method".to_string(), r.param.label(), TIME.label(), r.error.label()];
    head.extend(r.extra.iter().map(Axis::label));
    head.push("pareto".into());
    let mut out = head.join(",") + "\n";
    for row in &r.rows {
        let mut f = vec![row.method.replace(',', ";"), format!("{}", row.param)];
        f.push(row.time_ms.map_or(String::new(), |t| format!("{t:.4}")));
        f.push(format!("{:e}", row.error));
        f.extend(row.extra.iter().map(|x| format!("{x}")));
        f.push((row.pareto as u8).to_string());
        out += &(f.join(",") + "\n");
    }
    out
}
