//! `filtering`: the rasterizer's texture filters (nearest, bilinear, trilinear, anisotropic ×2…16,
//! with and without mipmaps) on a checkerboard plane running to the horizon, against the same
//! plane supersampled 16 × 16 per pixel with point samples of the texture (bilinear, no
//! mipmaps): the box integral of the texture over each pixel, which no filter under test shapes
//! (with the finest filter as the reference, a driver's anisotropic filter was measured against
//! itself).
//!
//! One picture holds every minification: the camera is 1 unit above the plane, so a row r pixels
//! below the horizon sees the ground ~1/r away, foreshortened by the grazing angle. Beside the
//! whole picture's error, each row gets the error of the image rows in one band of minification
//! (texels per pixel along the footprint's long axis, worked out from the camera's own rays):
//! where each filter starts to alias.

use anyhow::Result;
use glam::DVec2;

use super::{Axis, ChartKind, Ctx, Results, Study};
use crate::colour::compare::mean_flip;
use crate::filtering::{Filter, SamplerDesc};
use crate::headless::{Method, Request};
use crate::raster::pass::RasterOptions;
use crate::scene::Scene;

pub const STUDY: Study = Study {
    name: "filtering",
    about: "rasterizer: nearest/bilinear/trilinear/anisotropic ×2…16 ± mipmaps on a plane to the horizon, mean FLIP against SSAA 16×16",
    full_seconds: 120,
    run,
};

/// The checkerboard (256² texels, 100 × 100 tiles over an 800-unit plane: 32 texels a unit) seen
/// from 1 unit above it, lit by ambient light only, so that the picture is the texture.
const SCENE: &str = r#"
[camera]
eye = [0.0, 1.0, 0.0]
look = [0.0, 0.75, -10.0]
fov_y = 50.0
[render]
ambient = [1.0, 1.0, 1.0]
background = [0.0, 0.0, 0.0]
[[material]]
name = "checker"
ambient = [1.0, 1.0, 1.0]
diffuse = [0.0, 0.0, 0.0]
texture = "../textures/checker.png"
uv_scale = [100.0, 100.0]
[[object]]
shape = "plane"
material = "checker"
scale = [400.0, 1.0, 400.0]
"#;

/// Texels per world unit of [`SCENE`]'s plane: 100 tiles of 256 texels over 800 units.
const TEXELS_PER_UNIT: f64 = 100.0 * 256.0 / 800.0;
/// The plane's half-width: rows whose ground point lies beyond it see the background.
const PLANE_HALF: f64 = 400.0;
/// The reference's supersampling factor per axis.
const REFERENCE_SSAA: u32 = 16;

/// The bands of minification (texels per pixel, lower bound) with their columns.
const BANDS: [(f64, &str); 4] = [
    (0.0, "mean FLIP below 4 texels/px"),
    (4.0, "mean FLIP at 4-16 texels/px"),
    (16.0, "mean FLIP at 16-64 texels/px"),
    (64.0, "mean FLIP at 64+ texels/px"),
];

/// (line, parameter: the most anisotropic samples, the sampler).
fn variants(quick: bool) -> Vec<(&'static str, f64, SamplerDesc)> {
    let desc = |filter, anisotropy: f32, mipmaps| SamplerDesc { filter, anisotropy, mipmaps, ..Default::default() };
    let mut v = vec![
        ("nearest, no mipmaps", 1.0, desc(Filter::Nearest, 1.0, false)),
        ("bilinear, no mipmaps", 1.0, desc(Filter::Bilinear, 1.0, false)),
        ("nearest + mipmaps", 1.0, desc(Filter::Nearest, 1.0, true)),
        ("bilinear + mipmaps", 1.0, desc(Filter::Bilinear, 1.0, true)),
        ("trilinear", 1.0, desc(Filter::Trilinear, 1.0, true)),
    ];
    let levels: &[f32] = if quick { &[4.0, 16.0] } else { &[2.0, 4.0, 8.0, 16.0] };
    for &a in levels {
        v.push(("anisotropic", a as f64, desc(Filter::Anisotropic, a, true)));
    }
    for &a in levels {
        v.push(("anisotropic, no mipmaps", a as f64, desc(Filter::Anisotropic, a, false)));
    }
    v
}

/// Each image row's band (an index into [`BANDS`]), `None` above the horizon or past the plane.
/// The footprint's long axis is the step between the ground points of adjacent rows (the camera
/// has no roll, so a row is one distance).
fn row_bands(scene: &Scene, size: (u32, u32)) -> Vec<Option<usize>> {
    let c = &scene.camera;
    let dims = DVec2::new(size.0 as f64, size.1 as f64);
    let ground = |y: f64| {
        let d = c.primary_dir(DVec2::new(size.0 as f64 / 2.0, y), dims);
        (d.y < 0.0).then(|| c.eye + (-c.eye.y / d.y) * d)
    };
    (0..size.1)
        .map(|y| {
            let (p, q) = (ground(y as f64)?, ground(y as f64 + 1.0)?);
            if p.z.abs() > PLANE_HALF {
                return None;
            }
            let texels = p.distance(q) * TEXELS_PER_UNIT;
            BANDS.iter().rposition(|&(lo, _)| texels >= lo)
        })
        .collect()
}

/// Mean FLIP over the rows of each band (NaN for a band with no rows).
fn band_errors(reference: &image::RgbaImage, image: &image::RgbaImage, bands: &[Option<usize>]) -> Vec<f64> {
    (0..BANDS.len())
        .map(|b| {
            let rows: Vec<u32> = (0..bands.len() as u32).filter(|&y| bands[y as usize] == Some(b)).collect();
            let (Some(&y0), Some(&y1)) = (rows.first(), rows.last()) else { return f64::NAN };
            let crop =
                |img: &image::RgbaImage| image::imageops::crop_imm(img, 0, y0, img.width(), y1 - y0 + 1).to_image();
            mean_flip(&crop(reference), &crop(image))
        })
        .collect()
}

fn run(ctx: &mut Ctx) -> Result<Results> {
    let scene = Scene::parse(SCENE, "(filtering study scene)", crate::assets::Source::Embedded)?;
    let size = if ctx.quick { (96, 96) } else { (256, 256) };
    let mut r = Results::new(
        Axis::new("max anisotropy", "samples"),
        Axis::new("mean FLIP", "0..1"),
        format!(
            "the rasterizer at SSAA {REFERENCE_SSAA}×{REFERENCE_SSAA} (256 samples per pixel, box filter in linear light) of the unfiltered texture (bilinear, no mipmaps), same size"
        ),
        ChartKind::TimeError,
    );
    r.extra = BANDS.iter().map(|&(_, name)| Axis::new(name, "0..1")).collect();
    r.scene = "a checkerboard plane to the horizon, seen from 1 unit above it (the study's own)".into();
    r.size = Some([size.0, size.1]);
    let with = |desc: SamplerDesc| {
        let mut s = scene.clone();
        s.materials.iter_mut().for_each(|m| m.sampler = desc);
        s
    };
    let cases = variants(ctx.quick);
    ctx.plan(cases.len() + 1);
    ctx.progress(format!("reference: SSAA {REFERENCE_SSAA}, point samples of the bilinear texture"));
    let finest = with(SamplerDesc { filter: Filter::Bilinear, mipmaps: false, ..Default::default() });
    let options = RasterOptions { ssaa: REFERENCE_SSAA, ..Default::default() };
    let reference =
        crate::headless::render(ctx.device, &Request::new(&finest, size.0, size.1, Method::Raster(options)))?.image;
    let bands = row_bands(&scene, size);
    for (line, param, desc) in cases {
        ctx.progress(format!("{line} ×{param}"));
        let s = with(desc);
        let (image, ms) =
            ctx.time_render(&Request::new(&s, size.0, size.1, Method::Raster(RasterOptions::default())))?;
        r.push(line, param, Some(ms), mean_flip(&reference, &image), band_errors(&reference, &image, &bands));
    }
    Ok(r)
}
