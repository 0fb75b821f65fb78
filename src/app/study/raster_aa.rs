//! `raster-aa`: the rasterizer's anti-aliasing, MSAA (the sample counts the device offers),
//! supersampling 1…4 and both together, against supersampling 8.

use anyhow::Result;

use super::{Axis, ChartKind, Ctx, Results, Study};
use crate::colour::compare::mean_flip;
use crate::headless::{Method, Request};
use crate::raster::pass::RasterOptions;
use crate::vk::convert::sample_counts;

pub const STUDY: Study = Study {
    name: "raster-aa",
    about: "rasterizer: MSAA 1/4, SSAA 1…4 and both, mean FLIP against SSAA 8",
    full_seconds: 70,
    run,
};

const REFERENCE_SSAA: u32 = 8;

fn run(ctx: &mut Ctx) -> Result<Results> {
    let (scene_name, scene) = ctx.scene_or_builtin();
    let size = if ctx.quick { (128, 96) } else { (480, 360) };
    let mut r = Results::new(
        Axis::new("samples per pixel", "1/pixel"),
        Axis::new("mean FLIP", "0..1"),
        format!("SSAA {REFERENCE_SSAA} (64 samples per pixel, box filter in linear light), no MSAA"),
        ChartKind::TimeError,
    );
    r.scene = scene_name;
    r.size = Some([size.0, size.1]);
    let limits = &ctx.device.properties.limits;
    let offered = sample_counts(limits.framebuffer_color_sample_counts & limits.framebuffer_depth_sample_counts);
    let msaa: Vec<u32> = [1, 2, 4, 8].into_iter().filter(|n| offered.contains(n)).collect();
    let best = *msaa.last().unwrap_or(&1);
    // (line, MSAA samples, SSAA factor)
    let mut cases: Vec<(String, u32, u32)> = msaa.iter().map(|&m| ("MSAA".to_string(), m, 1)).collect();
    cases.extend((1..=4).map(|k| ("SSAA".to_string(), 1, k)));
    if best > 1 {
        cases.extend((1..=4).map(|k| (format!("MSAA {best} + SSAA"), best, k)));
    }
    ctx.plan(cases.len() + 1);
    let render = |msaa: u32, ssaa: u32| {
        let options = RasterOptions { msaa, ssaa, ..Default::default() };
        Request::new(&scene, size.0, size.1, Method::Raster(options))
    };
    ctx.progress(format!("reference: SSAA {REFERENCE_SSAA}"));
    let reference = crate::headless::render(ctx.device, &render(1, REFERENCE_SSAA))?.image;
    for (line, m, k) in &cases {
        ctx.progress(format!("MSAA {m} SSAA {k}"));
        let (image, ms) = ctx.time_render(&render(*m, *k))?;
        r.push(line, (m * k * k) as f64, Some(ms), mean_flip(&reference, &image), vec![]);
    }
    Ok(r)
}
