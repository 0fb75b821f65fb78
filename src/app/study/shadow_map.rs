//! `shadow-map`: the rasterizer's shadow maps, map resolution 256…4096 × filter (hard, PCF 3×3,
//! PCSS) and a directional light's cascades 1…4, and the resolution and cascades `auto` chooses
//! from the screen, each as mean FLIP against the ray tracer's image of the same scene (exact
//! shadow rays, the same lights) and the GPU time of the shadow pass (the first frame's: the
//! maps are kept after it) plus the steady frame's scene pass. The error has a floor that is not the shadows': what else the two
//! renderers do differently (texture filtering, edges), which the row with `--shadows off`
//! shows beside it. Its stability chart is the `shadow-bias` study.

use anyhow::Result;

use super::{Axis, ChartKind, Ctx, Results, Study};
use crate::app::bench::summarise;
use crate::assets::Source;
use crate::colour::compare::mean_flip;
use crate::headless::{self, Method, Request};
use crate::raster::pass::RasterOptions;
use crate::raster::shadow::{ShadowFilter, ShadowOptions};
use crate::raytrace::gpu::TraceOptions;
use crate::scene::Scene;

pub const STUDY: Study = Study {
    name: "shadow-map",
    about:
        "rasterizer shadow maps: resolution 256…4096 and auto × hard/PCF/PCSS, cascades 1…4, mean FLIP against the ray tracer",
    full_seconds: 90,
    run,
};

/// The median GPU time of the shadow pass and of the scene pass of `frames` warm frames.
fn pass_medians(frames: &[crate::vk::query::FrameTiming]) -> (f64, f64) {
    let (stats, ..) = summarise(frames);
    let of = |name: &str| stats.iter().find(|s| s.pass == name).map_or(0.0, |s| s.median_ms);
    (of("shadow"), of("raster"))
}

fn run(ctx: &mut Ctx) -> Result<Results> {
    // Its own scene by default: untextured, so that against the ray tracer at the same pixel
    // centres what differs is the shadows (the built-in scene's textures and edges are filtered
    // differently by the two renderers, a floor of mean FLIP 0.02 that no shadow setting moves).
    let (scene_name, scene) = ctx.scene_or(|| {
        Scene::parse(
            include_str!("../../../assets/scenes/spheres_ground.toml"),
            "spheres_ground.toml",
            Source::Embedded,
        )
    })?;
    let scene_name =
        if scene_name.starts_with('(') { "assets/scenes/spheres_ground.toml".to_string() } else { scene_name };
    let (size, resolutions, warm) =
        if ctx.quick { ((128, 96), vec![256, 1024], 2) } else { ((480, 360), vec![256, 512, 1024, 2048, 4096], 5) };
    let mut r = Results::new(
        Axis::new("shadow-map resolution", "texels"),
        Axis::new("mean FLIP", "0..1"),
        "the ray tracer's image of the same scene (one centre sample per pixel, exact shadow rays)",
        ChartKind::TimeError,
    );
    r.scene = scene_name;
    r.size = Some([size.0, size.1]);
    r.extra = vec![Axis::new("shadow pass (first frame)", "ms"), Axis::new("scene pass", "ms")];
    let filters = [("hard", ShadowFilter::Hard), ("PCF 3x3", ShadowFilter::Pcf), ("PCSS", ShadowFilter::Pcss)];
    // (line, options) per resolution: each filter at one cascade, PCF at 2 and 4 cascades.
    let mut cases: Vec<(String, ShadowOptions)> = Vec::new();
    for &r in &resolutions {
        let (resolution, one) = (Some(r), Some(1));
        for (name, filter) in filters {
            cases.push((name.to_string(), ShadowOptions { filter, resolution, cascades: one, ..Default::default() }));
        }
        for cascades in [2, 4] {
            let o = ShadowOptions { cascades: Some(cascades), resolution, ..Default::default() };
            cases.push((format!("PCF 3x3, {cascades} cascades"), o));
        }
    }
    // The default: resolution and cascades from the screen (one point each, at what it chose).
    for (name, filter) in [("hard", ShadowFilter::Hard), ("PCF 3x3", ShadowFilter::Pcf)] {
        cases.push((format!("{name}, auto {}", super::chart::CHOSEN), ShadowOptions { filter, ..Default::default() }));
    }
    cases.push(("shadows off".to_string(), ShadowOptions::off()));
    ctx.plan(cases.len() + 1);
    ctx.progress("reference: the ray tracer");
    let reference =
        headless::render(ctx.device, &Request::raytrace(&scene, size.0, size.1, &TraceOptions::default()))?.image;
    for (line, shadow) in &cases {
        let texels = shadow.resolution.map_or("auto".to_string(), |r| r.to_string());
        ctx.progress(format!("{line}, {texels} texels"));
        let options = RasterOptions { shadow: *shadow, ..Default::default() };
        let req = Request::new(&scene, size.0, size.1, Method::Raster(options)).timed(true).frames(1 + warm);
        let rendered = headless::render(ctx.device, &req)?;
        // The first frame compiles pipelines on lavapipe: only the warm ones count for the scene
        // pass. The shadow pass is drawn only in the first frame (a still camera keeps the maps).
        let (_, scene_ms) = pass_medians(&rendered.frames[1..]);
        let (shadow_ms, _) = pass_medians(&rendered.frames[..1]);
        let error = mean_flip(&reference, &rendered.image);
        let chosen = rendered.shadow.as_ref().map(|c| c.resolution);
        if let (Some(c), None) = (&rendered.shadow, shadow.resolution) {
            crate::verbose!("{line}: {c}");
        }
        let param = chosen.unwrap_or(resolutions[0]) as f64;
        r.push(line, param, Some(shadow_ms + scene_ms), error, vec![shadow_ms, scene_ms]);
    }
    Ok(r)
}
