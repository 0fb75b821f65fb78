//! `shadow-bias` (stability, the `shadow-map` study's second chart): shadow acne and light leaks
//! ("peter-panning") of the rasterizer's shadow maps against the bias, at three scene scales,
//! for a constant depth bias alone and for slope-scaled bias with normal offset. Acne is
//! measured on a plane lit at grazing incidence (10°), which nothing shadows; the gap on a
//! sphere resting on the ground, against the ray tracer's exact shadow (src/raster/shadow/measure.rs,
//! the measures tests/shadows.rs asserts at the default bias).

use anyhow::Result;

use super::{Axis, ChartKind, Ctx, Results, Study};
use crate::headless::{self, Method, Request};
use crate::raster::pass::RasterOptions;
use crate::raster::shadow::measure::{bias_scene, Mask};
use crate::raster::shadow::ShadowOptions;
use crate::raytrace::gpu::TraceOptions;
use crate::scene::Scene;

pub const STUDY: Study = Study {
    name: "shadow-bias",
    about: "stability: shadow-map bias 0.25…4e6 at scene scales 1e-2/1/1e2, constant vs slope + normal offset: acne and contact gap",
    full_seconds: 60,
    run,
};

/// The two ways to bias, at bias value `b`: the constant factor alone, or the default constant
/// with slope-scaled bias and normal offset growing with b (b = 2 is the default).
fn methods(b: f32) -> [(&'static str, ShadowOptions); 2] {
    [
        (
            "constant only",
            ShadowOptions { constant_bias: b, slope_bias: 0.0, normal_offset: 0.0, ..Default::default() },
        ),
        ("slope + normal offset", ShadowOptions { slope_bias: 0.75 * b, normal_offset: 0.5 * b, ..Default::default() }),
    ]
}

fn run(ctx: &mut Ctx) -> Result<Results> {
    let (size, scales, biases): ((u32, u32), Vec<f64>, Vec<f32>) = if ctx.quick {
        ((128, 96), vec![1e-2, 1e2], vec![0.25, 16.0, 1024.0, 65536.0, 4194304.0])
    } else {
        ((160, 120), vec![1e-2, 1.0, 1e2], (0..=12).map(|i| 0.25 * 4f32.powi(i)).collect())
    };
    let mut r = Results::new(
        Axis::new("bias b (constant alone; or slope 0.75 b + normal offset 0.5 b)", "depth units"),
        Axis::new("failing pixels", "count"),
        "acne: the plane's pixels darker than with shadows off (nothing shadows it); gap: pixels the ray tracer's shadow rays shadow and the map lights, away from the edges",
        ChartKind::Sweep { log_y: true },
    );
    r.scene = "a plane at grazing light (10°) and a sphere resting on the ground, every length × the scale".into();
    r.size = Some([size.0, size.1]);
    r.extra = vec![Axis::new("acne fraction", "lit pixels"), Axis::new("reference shadow", "pixels")];
    ctx.plan(scales.len() * biases.len());
    let raster = |s: &Scene, shadow: ShadowOptions| -> Result<image::RgbaImage> {
        let options = RasterOptions { shadow, ..Default::default() };
        Ok(headless::render(ctx.device, &Request::new(s, size.0, size.1, Method::Raster(options)))?.image)
    };
    for &k in &scales {
        let (grazing, resting) = (bias_scene(true, k)?, bias_scene(false, k)?);
        let grazing_off = raster(&grazing, ShadowOptions::off())?;
        let lit = grazing_off.pixels().filter(|p| p[0] > 30).count();
        let resting_off = raster(&resting, ShadowOptions::off())?;
        let traced =
            headless::render(ctx.device, &Request::raytrace(&resting, size.0, size.1, &TraceOptions::default()))?;
        let reference = Mask::shadowed(&traced.image, &resting_off);
        for &b in &biases {
            ctx.progress(format!("scale {k:e}, bias {b}"));
            for (name, shadow) in methods(b) {
                let acne = Mask::shadowed(&raster(&grazing, shadow)?, &grazing_off).count();
                let gap = reference.leaks(&Mask::shadowed(&raster(&resting, shadow)?, &resting_off));
                let fraction = acne as f64 / lit.max(1) as f64;
                let reference_pixels = reference.count() as f64;
                r.push(
                    &format!("{name}: acne, scale {k:e}"),
                    b as f64,
                    None,
                    acne as f64,
                    vec![fraction, reference_pixels],
                );
                r.push(
                    &format!("{name}: gap, scale {k:e}"),
                    b as f64,
                    None,
                    gap as f64,
                    vec![fraction, reference_pixels],
                );
            }
        }
    }
    Ok(r)
}
