//! Environment mapping in the rasterizer (lavapipe, validation on): reflective and refractive
//! materials sampling the environment cube map, cube maps from six files or an equirectangular
//! image, and the resources made only for scenes that use them.

mod common;

use ashlar::raster::cull::Cull;
use ashlar::raster::offscreen::OFFSCREEN_FORMAT;
use ashlar::raster::output::Output;
use ashlar::raster::pass::RasterOptions;
use ashlar::raster::renderer::Renderer;
use ashlar::raster::sky::{equirect_direction, equirect_uv, face_direction, sky_faces, sky_radiance, FACE_SIZE};
use ashlar::raster::tessellate::ViewBound;
use ashlar::scene::Scene;
use ashlar::vk::guard::Destroy;
use common::{assert_gap, assert_golden, mean_flip, render_default, scratch_dir, with_device};
use glam::Vec3;

/// A scene from TOML whose relative paths resolve from `dir`.
fn scene_in(dir: &std::path::Path, toml: &str) -> anyhow::Result<Scene> {
    Ok(Scene::parse(toml, "(test scene)", ashlar::assets::Source::Dir(dir.to_path_buf()))?)
}

/// A unit sphere at the origin seen from (0, 3, 4), a mirror (k_a = k_d = k_s = 0, so the
/// local colour is black and only the reflection shows), `render` keys given.
fn mirror_scene(render_keys: &str, material_keys: &str) -> String {
    common::scene_text_with("mirror.toml", &[("render_keys", render_keys), ("material_keys", material_keys)])
}

fn encode(c: Vec3) -> [f64; 3] {
    c.to_array().map(|v| ashlar::colour::srgb_encode(v.clamp(0.0, 1.0) as f64) * 255.0)
}

/// The sphere's pixel facing the camera: its normal points at the eye, so the reflected ray
/// goes back towards the eye, and the mirror must show the sky in that direction.
#[test]
fn mirror_shows_the_sky_in_the_reflected_direction() {
    let s = common::scene(&mirror_scene("", "reflectivity = 1.0"));
    let (w, h) = (96, 96);
    let img = render_default(&s, w, h);
    // The eye ray through the centre of pixel (48, 48) (half a pixel off the axis) hits the
    // unit sphere at n ≈ (0, 0.6, 0.8); the mirror shows sky_radiance(reflect(d, n)).
    let eye = Vec3::new(0.0, 3.0, 4.0);
    let forward = (-eye).normalize();
    let right = forward.cross(Vec3::Y).normalize();
    let up = right.cross(forward);
    let half = (20.0f32).to_radians().tan();
    let (nx, ny) = (2.0 * 48.5 / w as f32 - 1.0, 1.0 - 2.0 * 48.5 / h as f32);
    let d = (forward + nx * half * right + ny * half * up).normalize();
    let b = eye.dot(d);
    let t = -b - (b * b - eye.length_squared() + 1.0).sqrt();
    let n = eye + t * d;
    let expected = encode(sky_radiance(d - 2.0 * d.dot(n) * n));
    let p = img.get_pixel(w / 2, h / 2);
    let worst = (0..3).map(|i| (p[i] as f64 - expected[i]).abs()).fold(0.0, f64::max);
    eprintln!("mirror centre {p:?}, sky_radiance {expected:?}, worst channel {worst:.2}");
    // Measured on lavapipe: worst channel 1.3 of 255 (8-bit sRGB faces, a trilinear lookup of a
    // smooth gradient, the tessellated sphere's interpolated normal); 3 leaves room for other
    // devices' filtering.
    assert!(worst <= 3.0, "mirror {p:?} vs sky {expected:?}");
    // Without reflectivity the black sphere stays black: the sky comes from the reflection.
    let black = render_default(&common::scene(&mirror_scene("", "")), w, h);
    assert!(black.get_pixel(w / 2, h / 2).0[..3].iter().all(|&c| c < 3));
}

/// A mirror (left) and a glass sphere (ior 1.5, right) in front of the skybox.
fn spheres_scene(extra_render: &str) -> String {
    common::scene_text_with("sky_spheres.toml", &[("extra_render", extra_render)])
}

#[test]
fn reflective_and_refractive_spheres_golden() {
    let img = render_default(&common::scene(&spheres_scene("")), 160, 96);
    // The glass sphere refracts: seen through it the world is flipped, so its top half shows
    // the ground (darker than the sky above it) and its bottom half the sky.
    let (top, bottom) = (img.get_pixel(112, 30), img.get_pixel(112, 58));
    eprintln!("glass top {top:?} bottom {bottom:?}");
    assert!((bottom[2] as i32) > top[2] as i32 + 20, "refraction inverts: {top:?} above {bottom:?}");
    assert_golden("environment-spheres", &img);
    // The golden tells glass (n = 1.5) from water (n = 1.33).
    let water = render_default(&common::scene(&spheres_scene("").replace("ior = 1.5", "ior = 1.33")), 160, 96);
    assert_gap("glass vs water", &img, &water, &["environment-spheres"]);
}

/// The procedural sky written as six face files and as an equirectangular image: the first must
/// render exactly as the built-in sky, the second within resampling error.
#[test]
fn cube_maps_from_six_faces_and_from_an_equirectangular_image() {
    let dir = scratch_dir("env-files");
    let faces = sky_faces();
    let names = ["px", "nx", "py", "ny", "pz", "nz"];
    for (i, n) in names.iter().enumerate() {
        let face = image::imageops::crop_imm(&faces, 0, i as u32 * FACE_SIZE, FACE_SIZE, FACE_SIZE).to_image();
        face.save(dir.join(format!("{n}.png"))).unwrap();
    }
    let (ew, eh) = (1024, 512);
    let equirect = image::RgbaImage::from_fn(ew, eh, |x, y| {
        let d = equirect_direction((x as f32 + 0.5) / ew as f32, (y as f32 + 0.5) / eh as f32);
        let c = encode(sky_radiance(d));
        image::Rgba([c[0].round() as u8, c[1].round() as u8, c[2].round() as u8, 255])
    });
    equirect.save(dir.join("sky.png")).unwrap();

    let (w, h) = (160, 96);
    let reference = render_default(&common::scene(&spheres_scene("")), w, h);
    let list = names.map(|n| format!("\"{n}.png\"")).join(", ");
    let six = render_default(&scene_in(&dir, &spheres_scene(&format!("environment = [{list}]"))).unwrap(), w, h);
    assert_eq!(six, reference, "six faces of the sky render as the sky");
    let from_equirect = render_default(&scene_in(&dir, &spheres_scene("environment = \"sky.png\"")).unwrap(), w, h);
    let flip = mean_flip(&reference, &from_equirect, None);
    eprintln!("equirect vs procedural: mean FLIP {flip:.4}");
    // Measured on lavapipe: 0.0136 (two resamplings, 8-bit each; the sun's disc blurs).
    assert!(flip < 0.03, "mean FLIP {flip}");
}

#[test]
fn equirect_mapping_round_trips() {
    for face in 0..6 {
        for (s, t) in [(0.1, 0.2), (0.5, 0.5), (0.9, 0.7)] {
            let d = face_direction(face, s, t);
            let (u, v) = equirect_uv(d);
            assert!(equirect_direction(u, v).distance(d) < 1e-5, "face {face} ({s}, {t})");
        }
    }
    assert!(equirect_direction(0.5, 0.5).distance(Vec3::NEG_Z) < 1e-6);
    assert!(equirect_direction(0.75, 0.5).distance(Vec3::X) < 1e-6);
    assert!(equirect_direction(0.3, 0.0).distance(Vec3::Y) < 1e-6);
}

#[test]
fn bad_environment_files_are_errors_naming_them() {
    let dir = scratch_dir("env-bad");
    image::RgbaImage::new(8, 4).save(dir.join("wide.png")).unwrap();
    image::RgbaImage::new(8, 8).save(dir.join("a.png")).unwrap();
    image::RgbaImage::new(4, 4).save(dir.join("small.png")).unwrap();
    std::fs::write(dir.join("junk.png"), b"not a png").unwrap();
    let error = |render_keys: &str| -> String {
        let s = match scene_in(&dir, &mirror_scene(render_keys, "reflectivity = 1.0")) {
            Ok(s) => s,
            Err(e) => return e.to_string(),
        };
        with_device(|d| common::raster(d, &s, 16, 16, &RasterOptions::default()).expect_err("an error").to_string())
    };
    let missing = error("environment = \"nowhere.png\"");
    assert!(missing.contains("nowhere.png"), "{missing}");
    let junk = error("environment = \"junk.png\"");
    assert!(junk.contains("junk.png") && junk.contains("decode"), "{junk}");
    let five = error(r#"environment = ["a.png", "a.png", "a.png", "a.png", "a.png"]"#);
    assert!(five.contains("six faces") && five.contains('5'), "{five}");
    let wide = error(r#"environment = ["a.png", "a.png", "wide.png", "a.png", "a.png", "a.png"]"#);
    assert!(wide.contains("wide.png") && wide.contains("square"), "{wide}");
    let mixed = error(r#"environment = ["a.png", "a.png", "a.png", "small.png", "a.png", "a.png"]"#);
    assert!(mixed.contains("small.png") && mixed.contains("one size"), "{mixed}");
    // The ray tracer refuses the same missing file (it checks every referenced file).
    let s = scene_in(&dir, &mirror_scene("environment = \"nowhere.png\"", "")).unwrap();
    assert!(s.check_files().unwrap_err().to_string().contains("nowhere.png"));
}

/// The cube map exists only for scenes whose skybox or materials sample it; set 2 and the
/// environment pipeline only for the materials that do.
#[test]
fn environment_made_only_when_used() {
    let made = |toml: &str| {
        let s = common::scene(toml);
        with_device(|d| {
            let view = ViewBound::new(&s.camera, 32, 0.5);
            let r = Renderer::new(d, &s, OFFSCREEN_FORMAT, Output::Readback, &view, &RasterOptions::default()).unwrap();
            let out = (
                r.environment.is_some(),
                r.sky.is_some(),
                // Unculled variants only: a closed mesh also gets a culled one (src/raster/cull.rs).
                r.raster.keys.iter().filter(|k| k.environment && k.cull == Cull::None).count(),
            );
            // SAFETY: nothing was submitted with the renderer.
            unsafe { r.destroy(d) };
            out
        })
    };
    assert_eq!(made(&mirror_scene("", "")), (false, false, 0));
    assert_eq!(made(&mirror_scene("", "reflectivity = 0.5")), (true, false, 1));
    assert_eq!(made(&mirror_scene("sky = true", "")), (true, true, 0));
    assert_eq!(made(&mirror_scene("sky = true", "transparency = 0.5\nior = 1.3")), (true, true, 1));
}
