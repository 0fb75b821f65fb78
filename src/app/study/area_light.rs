//! `area-light`: the ray tracer's soft light, shadow samples per area light (`--light-samples`)
//! × camera samples per pixel, against the closed-form irradiance of a rectangle light on a
//! diffuse ground (Lambert's contour integral, [`crate::scene::area_light::polygon_irradiance`]).
//!
//! Nothing occludes the light, so the only error is the Monte Carlo estimate of E (and the
//! 8-bit output's rounding, a floor near 0.2 %): how fast each way of spending rays buys it down.

use anyhow::Result;

use super::{with_tracer, Axis, ChartKind, Ctx, Results, Study};
use crate::colour::transfer::srgb_decode;
use crate::raytrace::gpu::TraceOptions;
use crate::sampling::{AaMode, Pattern};
use crate::scene::area_light::{ground_pixel_mean, polygon_irradiance, radiance, rectangle_corners};
use crate::scene::Scene;

pub const STUDY: Study = Study {
    name: "area-light",
    about: "ray tracing: shadow samples per area light × spp, relative RMSE against the closed-form irradiance",
    full_seconds: 60,
    run,
};

/// The ground's diffuse reflectance: a pixel's linear value is K_D·E.
const K_D: f64 = 0.5;

/// A 1 × 0.6 rectangle light facing down from 0.8 above a diffuse ground, seen straight down
/// (tests/area_lights.rs checks the ray tracer against the same closed form on this setup).
const SCENE: &str = r#"
[camera]
eye = [0.0, 3.0, 0.0]
look = [0.0, 0.0, 0.0]
up = [0.0, 0.0, -1.0]
fov_y = 40.0
[render]
background = [0.0, 0.0, 0.0]
ambient = [0.0, 0.0, 0.0]
[[light]]
kind = "area"
shape = "rectangle"
position = [0.0, 0.8, 0.0]
size = [1.0, 0.6]
normal = [0.0, -1.0, 0.0]
intensity = 1.0
[[material]]
name = "ground"
ambient = [0.0, 0.0, 0.0]
diffuse = [0.5, 0.5, 0.5]
[[object]]
shape = "plane"
material = "ground"
scale = 20.0
"#;

/// RMSE of the image's linear values against the truth, over the mean truth.
fn relative_rmse(image: &image::RgbaImage, truth: &[f64]) -> f64 {
    let sq: f64 = image.pixels().zip(truth).map(|(p, &t)| (srgb_decode(p[1] as f64 / 255.0) - t).powi(2)).sum::<f64>();
    let mean = truth.iter().sum::<f64>() / truth.len() as f64;
    (sq / truth.len() as f64).sqrt() / mean
}

fn run(ctx: &mut Ctx) -> Result<Results> {
    let scene = Scene::parse(SCENE, "(area-light study scene)", crate::assets::Source::Embedded)?;
    let (size, light_samples, spps): ((u32, u32), &[u32], &[u32]) =
        if ctx.quick { ((32, 32), &[1, 4, 16], &[1, 4, 16]) } else { ((64, 64), &[1, 4, 16, 64], &[1, 4, 16, 64]) };
    let mut r = Results::new(
        Axis::new("samples per pixel", "1/pixel"),
        Axis::new("relative RMSE", "fraction"),
        "the closed form k_d·πL·F (F the rectangle's form factor by Lambert's contour integral, Baum et al. 1989), averaged over each pixel's 8×8 ground points; RMSE of linear values over their mean",
        ChartKind::TimeError,
    );
    r.extra.push(Axis::new("shadow rays per pixel", "1/pixel"));
    r.scene = "a 1 × 0.6 rectangle light 0.8 above a diffuse ground, seen from above (the study's own)".into();
    r.size = Some([size.0, size.1]);
    let light = &scene.lights[0];
    let (verts, front) = rectangle_corners(light).expect("the study's light is a rectangle");
    let l = radiance(light).expect("an area light").y as f64;
    let truth: Vec<f64> = (0..size.0 * size.1)
        .map(|i| {
            let (x, y) = (i % size.0, i / size.0);
            K_D * ground_pixel_mean(&scene.camera, x, y, size, &|p| polygon_irradiance(l, &verts, front, p))
        })
        .collect();
    ctx.plan(light_samples.len() * spps.len());
    with_tracer(ctx.device, |tracer| {
        for &n in light_samples {
            let line = format!("{n} shadow ray{} per light", if n == 1 { "" } else { "s" });
            for &spp in spps {
                ctx.progress(format!("{line}, {spp} spp"));
                let opts =
                    TraceOptions { aa: AaMode::Fixed(Pattern::Jittered), spp, light_samples: n, ..Default::default() };
                let (image, ms) = ctx.time_trace(tracer, &scene, size, &opts)?;
                r.push(&line, spp as f64, Some(ms), relative_rmse(&image, &truth), vec![(n * spp) as f64]);
            }
        }
        Ok(())
    })?;
    Ok(r)
}
