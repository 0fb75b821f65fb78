//! `depth` (stability): z-fighting. Two parallel planes face the camera 100 units away, the
//! green one nearer than the red one by a fraction of that distance; the error is the fraction
//! of pixels where the far (red) plane wins. Each depth format with reverse-Z (infinite far
//! plane) and with the standard mapping (far plane 1000), and for the full study the standard
//! D24 buffer at three near-plane distances, the notes' demonstration that precision is spent
//! near the near plane.

use anyhow::Result;

use super::{Axis, ChartKind, Ctx, Results, Study};
use crate::error::UserError;
use crate::headless::{Method, Request};
use crate::raster::depth::{DepthFormat, DepthMode};
use crate::raster::pass::RasterOptions;
use crate::scene::Scene;

pub const STUDY: Study = Study {
    name: "depth",
    about: "stability: depth format × reverse-Z × near plane × separation of two planes, fraction of wrong pixels",
    full_seconds: 15,
    run,
};

const DISTANCE: f64 = 100.0;

fn scene(near: f64, separation: f64) -> Result<Scene, UserError> {
    let plane = |z: f64, material: &str| {
        format!(
            "[[object]]\nshape = \"plane\"\nmaterial = \"{material}\"\ntranslate = [0.0, 0.0, {z:?}]\nrotate = {{ axis = [1.0, 0.0, 0.0], angle = 90.0 }}\nscale = {DISTANCE:?}\n"
        )
    };
    let text = format!(
        "[camera]\neye = [0.0, 0.0, 0.0]\nlook = [0.0, 0.0, -1.0]\nfov_y = 40.0\nnear = {near:?}\nfar = 1000.0\n\
         [render]\nbackground = [0.0, 0.0, 0.0]\nambient = [1.0, 1.0, 1.0]\n\
         [[light]]\nkind = \"directional\"\ndirection = [0.0, 0.0, -1.0]\nintensity = 0.0\n\
         [[material]]\nname = \"far\"\nambient = [1.0, 0.0, 0.0]\ndiffuse = [0.0, 0.0, 0.0]\nspecular = [0.0, 0.0, 0.0]\n\
         [[material]]\nname = \"near\"\nambient = [0.0, 1.0, 0.0]\ndiffuse = [0.0, 0.0, 0.0]\nspecular = [0.0, 0.0, 0.0]\n{}{}",
        plane(-DISTANCE, "far"),
        plane(-DISTANCE + separation * DISTANCE, "near")
    );
    Scene::parse(&text, "(depth study scene)", crate::assets::Source::Embedded)
}

/// The fraction of pixels where the far plane's red beats the near plane's green.
fn wrong(image: &image::RgbaImage) -> f64 {
    let bad = image.pixels().filter(|p| p[0] > p[1]).count();
    bad as f64 / (image.width() * image.height()).max(1) as f64
}

fn name(format: DepthFormat) -> &'static str {
    match format {
        DepthFormat::D16 => "D16",
        DepthFormat::D24 => "D24",
        DepthFormat::D32f => "D32F",
    }
}

fn run(ctx: &mut Ctx) -> Result<Results> {
    let (size, separations): ((u32, u32), Vec<f64>) = if ctx.quick {
        ((64, 48), vec![1e-1, 1e-3, 1e-5, 1e-7])
    } else {
        ((160, 120), (2..=14).map(|i| 10f64.powf(-(i as f64) * 0.5)).collect())
    };
    let mut cases: Vec<(String, DepthMode, f64)> = Vec::new();
    for format in [DepthFormat::D16, DepthFormat::D24, DepthFormat::D32f] {
        for reverse_z in [true, false] {
            let label = format!("{} {} near 0.1", name(format), if reverse_z { "reverse-Z" } else { "standard" });
            cases.push((label, DepthMode { format, reverse_z }, 0.1));
        }
    }
    if !ctx.quick {
        for near in [0.01, 1.0] {
            cases.push((
                format!("D24 standard near {near}"),
                DepthMode { format: DepthFormat::D24, reverse_z: false },
                near,
            ));
        }
    }
    let mut r = Results::new(
        Axis::new("separation", "fraction of the distance"),
        Axis::new("wrong plane wins", "fraction of pixels"),
        "the nearer plane covers every pixel",
        ChartKind::Sweep { log_y: false },
    );
    r.scene = format!("two parallel planes {DISTANCE} units away, the near plane's far plane at 1000 (standard)");
    r.size = Some([size.0, size.1]);
    ctx.plan(cases.len() * separations.len());
    for (label, depth, near) in &cases {
        for &s in &separations {
            ctx.progress(format!("{label}, separation {s:e}"));
            let scene = scene(*near, s)?;
            let options = RasterOptions { depth: *depth, ..Default::default() };
            let image =
                crate::headless::render(ctx.device, &Request::new(&scene, size.0, size.1, Method::Raster(options)))?
                    .image;
            r.push(label, s, None, wrong(&image), vec![*near]);
        }
    }
    r.extra.push(Axis::new("near plane", "world units"));
    Ok(r)
}
