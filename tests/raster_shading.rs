//! Shading models in the rasterizer (lavapipe, validation on): flat, Gouraud and Phong, their
//! goldens, and the normal and depth inspection views.

mod common;

use ashlar::raster::depth::{DepthFormat, DepthMode};
use ashlar::raster::pass::RasterOptions;
use ashlar::raster::tessellate::{sphere_segments, ViewBound};
use ashlar::scene::Scene;
use ashlar::shading::ShadingModel;
use common::render_at_error as render;
use common::{ashlar, assert_gap, assert_golden, render_with, scene_file, stderr};
use glam::Mat4;

fn with_shading(mut s: Scene, model: ShadingModel) -> Scene {
    s.materials.iter_mut().for_each(|m| m.shading = model);
    s
}

/// A sphere coarse enough that its quads are wide, with a sharp highlight aimed at the middle of
/// the quad facing the camera (between vertices).
fn highlight_scene() -> Scene {
    scene_file("highlight.toml")
}

#[test]
fn phong_shows_a_highlight_between_vertices_that_gouraud_loses() {
    let s = highlight_scene();
    let max_error = 3.0;
    // The sphere faces the camera at φ = 3π/2, θ = π/2: between vertices when N ≡ 2 (mod 4).
    let tol = ViewBound::new(&s.camera, 128, max_error).object_tolerance(&Mat4::IDENTITY, 1.0);
    let n = sphere_segments(1.0, tol);
    assert_eq!(n % 4, 2, "{n} segments put a vertex at the highlight; the test needs N ≡ 2 mod 4");
    let phong = render(&with_shading(s.clone(), ShadingModel::Phong), 128, 128, max_error);
    let gouraud = render(&with_shading(s, ShadingModel::Gouraud), 128, 128, max_error);
    let (p, g) = (phong.get_pixel(64, 64), gouraud.get_pixel(64, 64));
    eprintln!("{n} segments; centre pixel: Phong {p:?}, Gouraud {g:?}");
    assert!(p[1] > 200, "Phong should show the white highlight at the centre: {p:?}");
    assert!(g[1] < 40, "Gouraud should miss it (no vertex is near it): {g:?}");
    assert!(g[0] > 60, "Gouraud still shows the diffuse red there: {g:?}");
}

#[test]
fn flat_shading_gives_one_colour_per_face() {
    let s = with_shading(highlight_scene(), ShadingModel::Flat);
    let img = render(&s, 128, 128, 3.0);
    // Two pixels well inside the quad facing the camera (≈ 12 px wide here) see the same normal;
    // under a directional light and ambient 0 only the view vector differs, which moves the
    // diffuse term not at all.
    let (a, b) = (img.get_pixel(62, 63), img.get_pixel(66, 65));
    assert_eq!(a[0], b[0], "flat shading: one diffuse colour per face ({a:?} vs {b:?})");
    let smooth = render(&with_shading(highlight_scene(), ShadingModel::Phong), 128, 128, 3.0);
    let (c, e) = (smooth.get_pixel(50, 64), smooth.get_pixel(58, 64));
    assert_ne!(c[0], e[0], "Phong shading varies within a face");
}

#[test]
fn shading_model_goldens() {
    let mut images = Vec::new();
    for model in ShadingModel::ALL {
        let s = with_shading(Scene::builtin(), model);
        let img = render(&s, 160, 120, 0.5);
        assert_golden(&format!("shading-{}", model.name()), &img);
        images.push(img);
    }
    // The goldens' thresholds must tell the models apart, or a wrong model would pass.
    for i in 0..images.len() {
        for j in i + 1..images.len() {
            let (a, b) = (ShadingModel::ALL[i].name(), ShadingModel::ALL[j].name());
            let goldens = [format!("shading-{a}"), format!("shading-{b}")];
            assert_gap(&format!("{a} vs {b}"), &images[i], &images[j], &[&goldens[0], &goldens[1]]);
        }
    }
}

#[test]
fn a_bad_shading_name_is_an_error_with_its_line() {
    let dir = std::env::temp_dir().join("ashlar-raster-course-bad");
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("bad.toml");
    std::fs::write(
        &path,
        "[camera]\neye = [0, 0, 5]\nlook = [0, 0, 0]\n[[material]]\nname = \"m\"\nshading = \"toon\"\n",
    )
    .unwrap();
    let o = ashlar(&["render", path.to_str().unwrap(), "-o", dir.join("x.png").to_str().unwrap()]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(err.contains("bad.toml:6") && err.contains("toon"), "{err}");
}

// ---- Inspection views ----

#[test]
fn show_normals_and_depth() {
    use ashlar::shading::Show;
    let s = Scene::builtin();
    let view = |show: Show, reverse_z: bool| {
        let options =
            RasterOptions { show, depth: DepthMode { format: DepthFormat::D32f, reverse_z }, ..Default::default() };
        render_with(&s, 160, 120, &options)
    };
    let normals = view(Show::Normals, true);
    // The floor's normal is +y: (0.5, 1, 0.5) as a colour.
    let floor = normals.get_pixel(80, 115);
    assert_eq!(floor[1], 255, "{floor:?}");
    assert!((floor[0] as i32 - 128).abs() <= 4 && (floor[2] as i32 - 128).abs() <= 4, "{floor:?}");
    let (reverse, standard) = (view(Show::Depth, true), view(Show::Depth, false));
    let (near, far) = (reverse.get_pixel(80, 115)[0], reverse.get_pixel(80, 62)[0]);
    assert!(near > far + 5, "nearer floor is brighter: {near} vs {far}");
    // The same distances, whichever way the z-buffer stores them.
    for (a, b) in reverse.pixels().zip(standard.pixels()) {
        assert!((a[0] as i32 - b[0] as i32).abs() <= 3, "{a:?} vs {b:?}");
    }
}

/// (R·V)^n for a whole n is repeated squaring in the pipeline (`POWER`), pow for any other n:
/// the highlight scene with n = 200 and with the next f32 above 200 (pow's path) must match to
/// a level, and a wrong exponent (a bit dropped: n = 136) must not.
#[test]
fn whole_shininess_by_squaring_matches_pow() {
    use ashlar::shading::integer_power;
    let nudged = f32::from_bits(200f32.to_bits() + 1);
    assert_eq!((integer_power(200.0), integer_power(nudged), integer_power(0.0)), (200, 0, 0));
    assert_eq!((integer_power(1023.0), integer_power(1024.0), integer_power(2.5)), (1023, 0, 0));
    let with_shininess = |n: f32| {
        let mut s = highlight_scene();
        s.materials.iter_mut().for_each(|m| m.shininess = n);
        render(&s, 128, 128, 3.0)
    };
    let (squared, powed, wrong) = (with_shininess(200.0), with_shininess(nudged), with_shininess(136.0));
    let max_diff = |a: &image::RgbaImage, b: &image::RgbaImage| {
        a.pixels().zip(b.pixels()).flat_map(|(p, q)| (0..3).map(move |c| (p[c] as i32 - q[c] as i32).abs())).max()
    };
    let (same, other) = (max_diff(&squared, &powed), max_diff(&squared, &wrong));
    eprintln!("max level difference: squaring vs pow {same:?}, n = 200 vs 136 {other:?}");
    assert!(same <= Some(1), "c^200 by squaring differs from pow by {same:?} levels");
    assert!(other >= Some(8), "n = 136 should visibly widen the highlight: {other:?}");
}
