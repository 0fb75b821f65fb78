//! The commands: `ashlar`'s dispatch from the parsed [`Args`] to each command, and `render`.

use anyhow::Result;

use crate::cli::{Args, Command, Method, RenderArgs};
use crate::error::UserError;
use crate::session::{load_scene, Session};

pub fn run(args: &Args, session: &mut Session) -> Result<()> {
    match &args.command {
        Command::Render(r) => render(r, session),
        Command::View(v) => crate::view::run(v, session),
        Command::Info(i) => crate::info::run(i, session),
        // Everything `color` refuses is its arguments' fault (it touches no device or file).
        Command::Color(c) => crate::colour::cli::run(c).map_err(|e| {
            let chain: Vec<String> = e.chain().map(|c| c.to_string()).collect();
            UserError::Message(chain.join(": ")).into()
        }),
        Command::Bench(b) => crate::bench::run(b, session),
    }
}

fn render(args: &RenderArgs, session: &mut Session) -> Result<()> {
    let scene = load_scene(args.scene.as_ref())?;
    let width = args.width.unwrap_or(scene.width);
    let height = args.height.unwrap_or(scene.height);
    if width == 0 || height == 0 || width > 16384 || height > 16384 {
        return Err(UserError::Message(format!("--width and --height must be 1..=16384 (got {width}×{height})")).into());
    }
    let mut scene = scene;
    args.raster.apply(&mut scene);
    let options = args.raster.options(args.ssaa)?;
    let device = session.headless_device()?;
    let mut rendered = match args.trace.method {
        Method::Raster => {
            crate::offscreen::render_with_options(&device, &scene, width, height, args.timings, &options)?
        }
        Method::Raytrace => {
            scene.check_files()?;
            args.raster.reject_for_raytrace()?;
            if args.ssaa > 1 {
                return Err(UserError::Message(
                    "--ssaa applies to --method raster (the ray tracer samples with --aa and --spp)".into(),
                )
                .into());
            }
            let opts = args.trace.options()?;
            let (rendered, stats) =
                crate::raytrace::gpu::render_with_stats(&device, &scene, width, height, &opts, args.timings)?;
            let pixels = (width as u64 * height as u64) as f64;
            if args.trace.aa == crate::sampling::AaMode::Adaptive {
                eprintln!("adaptive: {:.2} camera rays per pixel on average", stats.camera_rays as f64 / pixels);
            }
            if args.timings {
                let ms: f64 = rendered.timings.iter().map(|t| t.ms).sum();
                println!("rays: {} ({:.2} Mrays/s)", stats.all_rays, stats.all_rays as f64 / (ms * 1e3));
            }
            rendered
        }
    };
    if args.timings {
        print_timings(&device.name_string(), &rendered.timings);
    }
    drop(device);

    if let Some(cvd) = &args.cvd {
        crate::post::apply_cvd(&mut rendered.image, cvd);
    }
    crate::output::save_image(&rendered.image, &args.output)?;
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
