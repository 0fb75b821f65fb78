//! `ashlar render`: one frame, headless, by either method, to a PNG.

use anyhow::Result;

use crate::app::cli::{Method, RenderArgs};
use crate::app::session::{load_scene, Session};
use crate::error::UserError;
use crate::headless::{self, Request};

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
    let device = session.headless_device()?;
    let request = Request::new(&scene, width, height, method).timed(args.timings);
    let mut rendered = headless::render(&device, &request)?;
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
    Ok(())
}

pub fn print_timings(device: &str, timings: &[crate::vk::query::PassTime]) {
    println!("device: {device}");
    for t in timings {
        println!("{:<10} {:>9.3} ms", t.pass, t.ms);
    }
    println!("{:<10} {:>9.3} ms", "total", timings.iter().map(|t| t.ms).sum::<f64>());
}
