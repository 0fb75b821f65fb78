//! `ashlar render`: one frame, headless, by either method, to a PNG.

use anyhow::Result;

use std::time::Duration;

use crate::app::cli::{Method, RenderArgs};
use crate::app::progress;
use crate::app::session::{load_scene, Session};
use crate::error::{Interrupted, UserError};
use crate::headless::{self, Request};
use crate::raytrace::gpu::{Control, Reached, Stop};

pub fn run(args: &RenderArgs, session: &mut Session) -> Result<()> {
    let mut scene = load_scene(args.scene.as_ref())?;
    let width = args.width.unwrap_or(scene.width);
    let height = args.height.unwrap_or(scene.height);
    args.raster.apply(&mut scene);
    let method = match args.trace.method {
        Method::Raster => headless::Method::Raster(args.raster.options(args.ssaa)?),
        Method::Raytrace => {
            scene.check_files()?;
            args.raster.reject_for_raytrace()?;
            if args.ssaa > 1 {
                return Err(UserError::Message(
                    "--ssaa applies to --method raster (the ray tracer samples with --aa and --spp)".into(),
                )
                .into());
            }
            headless::Method::Raytrace(args.trace.options()?)
        }
    };
    let time_limit = time_limit(args)?;
    let device = session.headless_device()?;
    let request = Request::new(&scene, width, height, method).timed(args.timings);
    let mut rendered = match &request.method {
        headless::Method::Raytrace(opts) => {
            let limit_text = args.time_limit.map(progress::seconds);
            let bar = progress::bar(opts.spp, args.quiet, limit_text.as_deref());
            progress::set_stoppable(opts.aa != crate::sampling::AaMode::Adaptive);
            // Elapsed time and estimate count from the first sample, not from the compile.
            let mut report = |done: u32, _of: u32| if done == 0 { bar.reset() } else { bar.set_position(done as u64) };
            let mut control = Control {
                time_limit,
                interrupt: Some(progress::interrupt_flag()),
                progress: Some(&mut report),
                batch: None,
            };
            let rendered = headless::render_with(&device, &request, &mut control);
            bar.finish_and_clear();
            rendered?
        }
        headless::Method::Raster(_) => headless::render(&device, &request)?,
    };
    if let Some(stats) = rendered.rays {
        let pixels = (width as u64 * height as u64) as f64;
        if args.trace.aa == crate::sampling::AaMode::Adaptive {
            eprintln!("adaptive: {:.2} camera rays per pixel on average", stats.camera_rays as f64 / pixels);
        }
        if args.timings {
            let ms: f64 = rendered.timings().iter().map(|t| t.ms).sum();
            println!("rays: {} ({:.2} Mrays/s)", stats.all_rays, stats.all_rays as f64 / (ms * 1e3));
        }
    }
    if args.timings {
        print_timings(&device.name_string(), rendered.timings());
    }
    drop(device);

    if let Some(cvd) = &args.cvd {
        crate::colour::image::apply_cvd(&mut rendered.image, cvd);
    }
    crate::app::output::save_image(&rendered.image, &args.output)?;
    crate::verbose!("wrote {} ({width}×{height})", args.output.display());
    let interrupted = progress::interrupt_flag().load(std::sync::atomic::Ordering::SeqCst);
    match rendered.reached {
        Some(Reached { spp, of, stop: Stop::Interrupted, .. }) => {
            Err(Interrupted(format!("wrote {} with {spp} of {of} samples per pixel", args.output.display())).into())
        }
        // Adaptive sampling ran its one pass to the end after the interrupt.
        Some(Reached { spp, of, .. }) if interrupted && args.trace.aa == crate::sampling::AaMode::Adaptive => {
            Err(Interrupted(format!(
                "wrote {} with all its {spp} of {of} samples per pixel at most (adaptive sampling finishes its pass)",
                args.output.display()
            ))
            .into())
        }
        Some(Reached { spp, of, stop: Stop::TimeLimit, elapsed, next_sample, batches }) => {
            let limit = args.time_limit.map(progress::seconds).unwrap_or_default();
            let why = if batches == 1 && time_limit.is_some_and(|l| elapsed > l) {
                format!("the first batch always runs, and took {}", progress::took(elapsed))
            } else {
                format!("one more sample, about {}, would have ended past it", progress::took(next_sample))
            };
            eprintln!(
                "ashlar: time limit {limit}: stopped at {spp} of {of} samples per pixel after {} ({why})",
                progress::took(elapsed)
            );
            Ok(())
        }
        _ => Ok(()),
    }
}

/// `--time-limit`, checked: positive seconds, for a ray tracer that can stop between samples.
fn time_limit(args: &RenderArgs) -> Result<Option<Duration>, UserError> {
    let Some(seconds) = args.time_limit else { return Ok(None) };
    if !(seconds > 0.0) || seconds.is_infinite() {
        return Err(UserError::Message(format!(
            "--time-limit must be a positive number of seconds (got {})",
            crate::app::cli::number(seconds)
        )));
    }
    if args.trace.method != Method::Raytrace {
        return Err(UserError::Message("--time-limit applies to --method raytrace".into()));
    }
    if args.trace.aa == crate::sampling::AaMode::Adaptive {
        // Its stopping rule needs all of a pixel's samples in one invocation: it cannot be split.
        return Err(UserError::Message("--time-limit cannot stop --aa adaptive between samples".into()));
    }
    // Past what a Duration holds (about 585 billion years) is no limit at all.
    Ok(Some(Duration::try_from_secs_f64(seconds).unwrap_or(Duration::MAX)))
}

pub fn print_timings(device: &str, timings: &[crate::vk::query::PassTime]) {
    println!("device: {device}");
    for t in timings {
        println!("{:<10} {:>9.3} ms", t.pass, t.ms);
    }
    println!("{:<10} {:>9.3} ms", "total", timings.iter().map(|t| t.ms).sum::<f64>());
}
