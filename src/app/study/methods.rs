//! `methods`: the two techniques on one scene. The rasterizer with each shading model, without
//! and with MSAA, against the ray tracer at several sample counts, all against the ray tracer's
//! high-spp render. The rasterizer has no shadows or reflections, so its error has a floor the
//! ray tracer's does not: the chart shows what that costs and what it saves.

use anyhow::Result;

use super::{with_tracer, Axis, ChartKind, Ctx, Results, Study};
use crate::colour::compare::mean_flip;
use crate::headless::{Method, Request};
use crate::raster::pass::RasterOptions;
use crate::raytrace::gpu::TraceOptions;
use crate::sampling::{AaMode, Pattern};
use crate::shading::ShadingModel;
use crate::vk::convert::sample_counts;

pub const STUDY: Study = Study {
    name: "methods",
    about:
        "raster (each shading model, ± MSAA) against ray tracing at several spp, mean FLIP against 1024 jittered spp",
    full_seconds: 100,
    run,
};

const MODELS: [(&str, ShadingModel); 4] = [
    ("flat", ShadingModel::Flat),
    ("gouraud", ShadingModel::Gouraud),
    ("phong", ShadingModel::Phong),
    ("blinn-phong", ShadingModel::BlinnPhong),
];

fn run(ctx: &mut Ctx) -> Result<Results> {
    let (scene_name, scene) = ctx.scene_or_builtin();
    let (size, spps, reference_spp): ((u32, u32), &[u32], u32) =
        if ctx.quick { ((80, 60), &[1, 4, 16], 256) } else { ((160, 120), &[1, 4, 16, 64, 256], 1024) };
    let limits = &ctx.device.properties.limits;
    let offered = sample_counts(limits.framebuffer_color_sample_counts & limits.framebuffer_depth_sample_counts);
    let msaa: Vec<u32> = [1, 4].into_iter().filter(|n| offered.contains(n)).collect();
    let mut r = Results::new(
        Axis::new("samples per pixel", "1/pixel"),
        Axis::new("mean FLIP", "0..1"),
        format!("ray tracer, jittered, {reference_spp} spp, seed {}, same size", super::sampling::REFERENCE_SEED),
        ChartKind::TimeError,
    );
    r.scene = scene_name;
    r.size = Some([size.0, size.1]);
    ctx.plan(1 + MODELS.len() * msaa.len() + spps.len());
    with_tracer(ctx.device, |tracer| {
        ctx.progress(format!("reference: ray tracer, jittered {reference_spp} spp"));
        let jittered = AaMode::Fixed(Pattern::Jittered);
        let reference_opts = TraceOptions {
            aa: jittered,
            spp: reference_spp,
            seed: super::sampling::REFERENCE_SEED,
            ..Default::default()
        };
        let reference = tracer.render(ctx.device, &scene, size.0, size.1, &reference_opts)?.0;
        for (name, model) in MODELS {
            let mut shaded = scene.clone();
            shaded.materials.iter_mut().for_each(|m| m.shading = model);
            for &m in &msaa {
                ctx.progress(format!("raster {name}, MSAA {m}"));
                let options = RasterOptions { msaa: m, ..Default::default() };
                let (image, ms) = ctx.time_render(&Request::new(&shaded, size.0, size.1, Method::Raster(options)))?;
                r.push(&format!("raster {name}"), m as f64, Some(ms), mean_flip(&reference, &image), vec![]);
            }
        }
        for &spp in spps {
            ctx.progress(format!("ray tracer, jittered {spp} spp"));
            let opts = TraceOptions { aa: jittered, spp, ..Default::default() };
            let (image, ms) = ctx.time_trace(tracer, &scene, size, &opts)?;
            r.push("ray tracer jittered", spp as f64, Some(ms), mean_flip(&reference, &image), vec![]);
        }
        Ok(())
    })?;
    Ok(r)
}
