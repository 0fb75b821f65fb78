//! `tessellation`: the rasterizer's `--max-error` bound on procedural shapes, 4 px down to
//! 0.05 px, against the ray tracer's analytic shapes (exact silhouettes and normals), with the
//! triangles each bound costs.
//!
//! The scene is lit straight down the torus's axis by one directional light, with the sphere
//! beside it: no surface can shadow another, so the ray tracer's shadows change nothing and the
//! two techniques differ only by the tessellation (and MSAA against many rays per pixel).

use anyhow::Result;

use super::{Axis, ChartKind, Ctx, Results, Study};
use crate::colour::compare::mean_flip;
use crate::error::UserError;
use crate::geometry::transform::model_matrix;
use crate::headless::{Method, Request};
use crate::raster::pass::RasterOptions;
use crate::raster::tessellate::{triangle_count, ViewBound};
use crate::raytrace::gpu::TraceOptions;
use crate::sampling::{AaMode, Pattern};
use crate::scene::{Scene, Shape};

pub const STUDY: Study = Study {
    name: "tessellation",
    about: "rasterizer: --max-error 4…0.05 px, mean FLIP against the ray-traced analytic shapes; triangles",
    full_seconds: 400,
    run,
};

const SCENE: &str = r#"
[camera]
eye = [0.0, 2.6, 4.2]
look = [0.0, 0.0, 0.0]
fov_y = 40.0
[render]
background = [0.0, 0.0, 0.0]
ambient = [0.1, 0.1, 0.1]
[[light]]
kind = "directional"
direction = [0.0, -1.0, 0.0]
intensity = 1.0
[[material]]
name = "clay"
ambient = [0.8, 0.5, 0.3]
diffuse = [0.8, 0.5, 0.3]
specular = [0.4, 0.4, 0.4]
shininess = 24.0
shading = "phong"
[[object]]
shape = "torus"
major_radius = 1.0
minor_radius = 0.35
material = "clay"
translate = [-0.7, 0.0, 0.0]
[[object]]
shape = "sphere"
material = "clay"
translate = [1.3, 0.2, -0.2]
scale = 0.55
"#;

fn scene() -> Result<Scene, UserError> {
    Scene::parse(SCENE, "(tessellation study scene)", crate::assets::Source::Embedded)
}

/// The triangles the rasterizer draws for the procedural shapes at `max_error` px (as
/// `raster::resources` counts them before tessellating).
fn triangles(scene: &Scene, height: u32, max_error: f32) -> u64 {
    let view = ViewBound::new(&scene.camera, height, max_error);
    scene
        .objects
        .iter()
        .filter(|o| !matches!(o.shape, Shape::Mesh { .. }))
        .map(|o| triangle_count(&o.shape, &model_matrix(o.translate, o.rotate, o.scale), &view))
        .sum()
}

fn run(ctx: &mut Ctx) -> Result<Results> {
    let (scene_name, scene) = ctx.scene_or(scene)?;
    let (size, bounds, reference_spp): ((u32, u32), &[f32], u32) = if ctx.quick {
        ((128, 96), &[4.0, 1.0, 0.25, 0.05], 64)
    } else {
        ((480, 360), &[4.0, 2.0, 1.0, 0.5, 0.25, 0.1, 0.05], 256)
    };
    let limits = &ctx.device.properties.limits;
    let msaa = if (limits.framebuffer_color_sample_counts & limits.framebuffer_depth_sample_counts)
        .contains(crate::vk::types::SampleCountFlags::TYPE_4)
    {
        4
    } else {
        1
    };
    let mut r = Results::new(
        Axis::new("max error", "px"),
        Axis::new("mean FLIP", "0..1"),
        format!("ray tracer, analytic shapes, jittered {reference_spp} spp, same size"),
        ChartKind::TimeError,
    );
    r.extra.push(Axis::new("triangles", "count"));
    r.scene = scene_name;
    r.size = Some([size.0, size.1]);
    ctx.plan(bounds.len() + 1);
    ctx.progress(format!("reference: ray tracer, {reference_spp} spp"));
    let opts = TraceOptions { aa: AaMode::Fixed(Pattern::Jittered), spp: reference_spp, ..Default::default() };
    let reference = crate::headless::render(ctx.device, &Request::raytrace(&scene, size.0, size.1, &opts))?.image;
    let line = format!("raster MSAA {msaa}");
    for &e in bounds {
        ctx.progress(format!("--max-error {e} px"));
        let options = RasterOptions { max_error_px: e, msaa, ..Default::default() };
        let (image, ms) = ctx.time_render(&Request::new(&scene, size.0, size.1, Method::Raster(options)))?;
        let error = mean_flip(&reference, &image);
        r.push(&line, e as f64, Some(ms), error, vec![triangles(&scene, size.1, e) as f64]);
    }
    Ok(r)
}
