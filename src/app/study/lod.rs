//! `lod`: the rasterizer's levels of detail (src/raster/lod.rs) as the window's camera zooms
//! out from a sphere, a torus and a cylinder: the silhouette error of the level each frame
//! chooses (its sagitta in pixels, computed analytically) and its triangles, beside the exact
//! cut for that camera (the fewest triangles within the bound). On the CPU; no device needed.

use anyhow::Result;
use glam::{DVec3, Mat4};

use super::{Axis, ChartKind, Ctx, Results, Study};
use crate::geometry::camera::Camera;
use crate::raster::lod::{self, Chain};
use crate::raster::tessellate::{plan, Plan, ViewBound, DEFAULT_MAX_ERROR_PX, MAX_SEGMENTS};
use crate::scene::Shape;

pub const STUDY: Study = Study {
    name: "lod",
    about:
        "rasterizer: levels of detail against distance, silhouette error (px) and triangles, sphere / torus / cylinder",
    full_seconds: 5,
    run,
};

/// The image height the bound is in pixels of.
const HEIGHT: u32 = 480;

/// The silhouette error in pixels of `cut` at `view`: its object-space deviation at the
/// distance of the object's nearest point (the object at the origin, unscaled).
fn error_px(view: &ViewBound, shape: &Shape, cut: &Plan, bound: f32) -> f64 {
    let d = (view.eye.length() as f64 - bound as f64).max(view.near);
    cut.error(shape) * view.pixels_per_unit(d)
}

fn run(ctx: &mut Ctx) -> Result<Results> {
    let steps = if ctx.quick { 24 } else { 96 };
    let mut r = Results::new(
        Axis::new("distance to the centre", "units"),
        Axis::new("silhouette error", "px"),
        format!(
            "the analytic shape: each cut's sagitta in pixels at its nearest point, bound {DEFAULT_MAX_ERROR_PX} px"
        ),
        ChartKind::Sweep2,
    );
    r.extra.push(Axis::new("triangles", "count"));
    r.scene = format!("one shape at the look point, 40° field of view, {HEIGHT} px high");
    r.on_cpu = true;
    let shapes = [
        ("sphere", Shape::Sphere, 1.0f32),
        ("torus R 1 r 0.35", Shape::Torus { major: 1.0, minor: 0.35 }, 1.35),
        ("cylinder", Shape::Cylinder { caps: true }, 3f32.sqrt()),
    ];
    ctx.plan(shapes.len());
    for (name, shape, bound) in shapes {
        ctx.progress(name);
        let mut camera = Camera {
            eye: DVec3::new(0.0, 0.0, 1.2 * bound as f64 + 0.3),
            look: DVec3::ZERO,
            up: DVec3::Y,
            fov_y: 40.0,
            near: 0.05,
            far: 1000.0,
        };
        let chain = Chain::new(&shape, MAX_SEGMENTS);
        // The window's zoom, from near the surface out to 400 units.
        let factor = (400.0 / camera.eye.length()).powf(1.0 / (steps - 1) as f64);
        for _ in 0..steps {
            let view = ViewBound::new(&camera, HEIGHT, DEFAULT_MAX_ERROR_PX);
            let level = &chain.levels[lod::level_for(&chain.levels, &shape, &Mat4::IDENTITY, &view)];
            let exact = plan(&shape, &Mat4::IDENTITY, &view);
            let d = camera.eye.length();
            let line = format!("{name}, chosen level");
            r.push(&line, d, None, error_px(&view, &shape, &level.plan, bound), vec![level.index_count as f64 / 3.0]);
            let line = format!("{name}, exact cut");
            r.push(&line, d, None, error_px(&view, &shape, &exact, bound), vec![exact.triangles(&shape) as f64]);
            camera.zoom(factor);
        }
    }
    Ok(r)
}
