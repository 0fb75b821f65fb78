//! Height maps in the rasterizer (lavapipe, validation on): displacement mapping, which moves
//! the tessellated surface, and bump mapping, which only tilts its shading normal.

mod common;

use ashlar::raster::pass::RasterOptions;
use ashlar::scene::Scene;
use common::render_at_error as render;
use common::{assert_gap, assert_golden, render_with, scene_text_with};

// ---- Displacement mapping ----

/// Writes the height field `h(u, v)` ∈ [0, 1] (sampled at texel centres) as a `size`² grey PNG
/// `name` in a temporary directory, and parses `text` with that directory as its source.
fn scene_with_height_map(name: &str, size: u32, h: impl Fn(f32, f32) -> f32, text: &str) -> Scene {
    let dir = std::env::temp_dir().join(format!("ashlar-height-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let at = |i: u32| (i as f32 + 0.5) / size as f32;
    let img = image::RgbaImage::from_fn(size, size, |x, y| {
        let v = (h(at(x), at(y)).clamp(0.0, 1.0) * 255.0).round() as u8;
        image::Rgba([v, v, v, 255])
    });
    img.save(dir.join(name)).unwrap();
    Scene::parse(text, name, ashlar::assets::Source::Dir(dir)).unwrap()
}

/// A plane seen from low down, displaced by a smooth bump h = exp(−8 r²) (r from the texture's
/// centre) written to a temporary height map; `edge_px` is the tessellation target.
fn displaced_render(displaced: bool, edge_px: f32) -> image::RgbaImage {
    let displacement =
        if displaced { "displacement = \"bump.png\"\ndisplacement_scale = 0.8\nwrap = \"clamp\"" } else { "" };
    let text = scene_text_with("displaced_plane.toml", &[("displacement", displacement)]);
    let bump = |u: f32, v: f32| (-32.0 * ((u - 0.5).powi(2) + (v - 0.5).powi(2))).exp();
    let s = scene_with_height_map("bump.png", 128, bump, &text);
    let options = RasterOptions { tess_edge_px: edge_px, ..Default::default() };
    render_with(&s, 160, 120, &options)
}

#[test]
fn displacement_raises_the_surface_and_follows_the_edge_target() {
    let covered = |img: &image::RgbaImage| img.pixels().filter(|p| p[0] > 0).count();
    let (flat, fine, coarse) =
        (displaced_render(false, 8.0), displaced_render(true, 4.0), displaced_render(true, 64.0));
    eprintln!(
        "covered pixels: flat {}, displaced (4 px edges) {}, (64 px edges) {}",
        covered(&flat),
        covered(&fine),
        covered(&coarse)
    );
    // The bump rises above the plane's far edge, so more of the picture is covered.
    assert!(covered(&fine) > covered(&flat) + 300, "the bump should rise above the plane");
    // Coarse tessellation samples the bump at few points: a visibly different silhouette.
    // Coarse tessellation is a visibly different silhouette, and the golden must tell it.
    assert_golden("displacement", &fine);
    assert_gap("4 px vs 64 px edges", &fine, &coarse, &["displacement"]);
}

// ---- Bump mapping ----

/// A plane seen from straight above, lit from +x, with ripples h = ½ + ½ sin(8πu) bumped into it
/// (or not); returns the picture and the scene's half-width in world units at the plane.
fn bumped_render(bumped: bool) -> image::RgbaImage {
    let bump = if bumped { "bump = \"ripples.png\"\nbump_scale = 0.1" } else { "" };
    let text = scene_text_with("bumped_plane.toml", &[("bump", bump)]);
    let ripples = |u: f32, _| 0.5 + 0.5 * (8.0 * std::f32::consts::PI * u).sin();
    let s = scene_with_height_map("ripples.png", 256, ripples, &text);
    render(&s, 128, 128, 0.5)
}

#[test]
fn bump_mapping_shades_ripples_facing_the_light_brighter() {
    let column_means = |img: &image::RgbaImage| -> Vec<f64> {
        // Columns 10..118 lie on the plane (|x| < 1.9 of its 2).
        (10..118).map(|x| (32..96).map(|y| img.get_pixel(x, y)[0] as f64).sum::<f64>() / 64.0).collect()
    };
    let (flat, bumped) = (column_means(&bumped_render(false)), column_means(&bumped_render(true)));
    let spread = |v: &[f64]| v.iter().cloned().fold(f64::MIN, f64::max) - v.iter().cloned().fold(f64::MAX, f64::min);
    eprintln!("column brightness spread: flat {:.1}, bumped {:.1}", spread(&flat), spread(&bumped));
    assert!(spread(&flat) < 2.0 && spread(&bumped) > 20.0);
    // Where h falls towards +x the surface tilts towards the light: brighter. Column → world x
    // → u, and the slope's sign is that of cos(8πu).
    let half_width = 5.0 * 22.5f64.to_radians().tan();
    let mut agree = 0;
    let mut counted = 0;
    for (px, b) in bumped.iter().enumerate() {
        let x = ((px as f64 + 10.5) / 64.0 - 1.0) * half_width;
        let slope = (8.0 * std::f64::consts::PI * (x + 2.0) / 4.0).cos();
        if slope.abs() > 0.7 {
            counted += 1;
            agree += ((slope < 0.0) == (*b > flat[px])) as usize;
        }
    }
    assert!(agree * 10 > counted * 9, "bumps should face the light where h falls: {agree} of {counted}");
    let bumped = bumped_render(true);
    assert_golden("bump", &bumped);
    assert_gap("bumped vs flat", &bumped, &bumped_render(false), &["bump"]);
}

/// The ray tracer bumps the ripples as the rasterizer does (one formula, shaders/include/bump.glsl,
/// along the texture's directions instead of the screen's): on the analytic plane, and on the
/// same plane as an OBJ quad whose MTL names the bump map (a mesh's ∂P/∂u from its triangle).
#[test]
fn the_ray_tracer_bumps_the_ripples_as_the_rasterizer_does() {
    let column_means = |img: &image::RgbaImage| -> Vec<f64> {
        (10..118).map(|x| (32..96).map(|y| img.get_pixel(x, y)[0] as f64).sum::<f64>() / 64.0).collect()
    };
    let bump = "bump = \"ripples.png\"\nbump_scale = 0.1";
    let text = scene_text_with("bumped_plane.toml", &[("bump", bump)]);
    let ripples = |u: f32, _| 0.5 + 0.5 * (8.0 * std::f32::consts::PI * u).sin();
    let plane = scene_with_height_map("ripples.png", 256, ripples, &text);
    // The plane's quad as an OBJ (u along +x, v along +z, as the plane's), bumped by its MTL.
    let dir = match &plane.source {
        ashlar::assets::Source::Dir(d) => d.clone(),
        _ => unreachable!(),
    };
    std::fs::write(
        dir.join("quad.obj"),
        "mtllib quad.mtl\nv -2 0 -2\nv 2 0 -2\nv 2 0 2\nv -2 0 2\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvn 0 1 0\n\
         usemtl rippled\nf 4/4/1 3/3/1 2/2/1 1/1/1\n",
    )
    .unwrap();
    std::fs::write(dir.join("quad.mtl"), "newmtl rippled\nKd 0.8 0.8 0.8\nKs 0 0 0\nbump -bm 1 ripples.png\n").unwrap();
    let quad_text = text.replace(
        "shape = \"plane\"\nmaterial = \"m\"\nscale = [2.0, 1.0, 2.0]",
        "shape = \"mesh\"\npath = \"quad.obj\"",
    );
    assert_ne!(quad_text, text);
    let quad = Scene::parse(&quad_text, "quad", ashlar::assets::Source::Dir(dir)).unwrap();
    let raster = column_means(&render(&plane, 128, 128, 0.5));
    for (name, s) in [("plane", &plane), ("OBJ quad", &quad)] {
        let traced = common::with_device(|d| common::trace(d, s, 128, 128, &Default::default()).unwrap());
        let traced = column_means(&traced);
        let rmse = (raster.iter().zip(&traced).map(|(a, b)| (a - b).powi(2)).sum::<f64>() / raster.len() as f64).sqrt();
        let spread = traced.iter().cloned().fold(f64::MIN, f64::max) - traced.iter().cloned().fold(f64::MAX, f64::min);
        eprintln!("{name}: column means, raster against ray-traced: RMSE {rmse:.2} levels; spread {spread:.1}");
        // Measured 2.49 on Mesa 22.3 and 25 (the rasterizer's derivatives are per 2×2 pixels, the
        // ray tracer's per texel); unbumped, the columns would differ by the ripples' ±10 and more.
        assert!(rmse < 5.0 && spread > 20.0, "{name}: RMSE {rmse:.2}, spread {spread:.1}");
    }
}
